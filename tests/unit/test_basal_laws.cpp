// The dry model's basal laws (models/basal_laws.hpp): each never reverses nor starts motion and
// stops exactly where it allows rest; a uniform layer on a slope reaches the law's closed-form
// terminal velocity (Voellmy: sqrt(xi h (sin zeta - tan delta cos zeta)); Pouliquen–Forterre:
// Fr = (beta h / L)(tan zeta - tan delta1)/(tan delta2 - tan zeta)), and Voellmy's approach to it
// follows u_t tanh(A t / u_t), A = g (sin zeta - tan delta cos zeta).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "models/dry.hpp"
#include "test_support.hpp"

using namespace granfv;

namespace {

using test::deg;

DryModel::Parameters law(const char* name, double delta, std::array<double, 4> values) {
  DryModel::Parameters p;
  p.basal_friction_angle = delta;
  p.basal_law = basal_law_index(name);
  p.basal_parameters = values;
  return p;
}

// A uniform layer (h, u) on an incline zeta, a strip with transmissive ends: every cell follows
// the same ODE (the fluxes balance). Returns the solver after t_end.
Solver<DryModel> uniform_layer(const DryModel::Parameters& p, double zeta, double h, double u, double t_end,
                               double cfl = SchemeOptions{}.cfl) {
  static const Mesh mesh = test::rectangle(0, 4, 0, 0.5, 0.25, nullptr, {"wall", "outflow", "wall", "outflow"});
  SchemeOptions o;
  o.cfl = cfl;
  Solver<DryModel> s(mesh, ChuteProfile({{4.0, zeta, zeta}}), DryModel(p), o, test::walls_and_outflow(mesh));
  for (int c = 0; c < mesh.n_cells; ++c) {
    const double P[3] = {h, u, 0.0};
    s.set_primitive(c, P);
  }
  while (s.time < t_end) s.step(t_end - s.time);
  return s;
}

// samosAT with AvaFrame's constants (Rs0 0.222, kappa 0.43, R 0.05 m, B 4.13)
DryModel::Parameters samos_at(double delta) { return law("samos_at", delta, {0.222, 0.43, 0.05, 4.13}); }

double speed_of_cell(const Solver<DryModel>& s, int c) {
  double P[3];
  s.primitive(c, P);
  return P[1];
}

}  // namespace

TEST(BasalLaws, TheTableNamesEachLawOnce) {
  EXPECT_EQ(basal_law_index("coulomb"), 0);
  EXPECT_GE(basal_law_index("voellmy"), 1);
  EXPECT_GE(basal_law_index("pouliquen_forterre"), 1);
  EXPECT_EQ(basal_law_index("glue"), -1);
}

TEST(BasalLaws, NeverReverseNorStartMotion) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0), H(1e-4, 0.2);
  for (const auto& p : {law("coulomb", 20 * deg, {}), law("voellmy", 20 * deg, {400.0}),
                        law("pouliquen_forterre", 20 * deg, {32 * deg, 0.136, 1e-3}), samos_at(20 * deg)}) {
    const DryModel m(p);
    for (int k = 0; k < 2000; ++k) {
      const double h = H(rng), dt = 0.01 * (1 + U(rng));
      double state[3] = {h, h * U(rng), h * U(rng)};
      const double q0x = state[1], q0y = state[2];
      const double stage[3] = {state[0], state[1], state[2]};
      m.implicit_step(state, stage, 0.9, 0.0, dt);
      const double q0 = std::hypot(q0x, q0y), q = std::hypot(state[1], state[2]);
      ASSERT_LE(q, q0 * (1 + 1e-15)) << "law " << p.basal_law;
      ASSERT_GE(state[1] * q0x + state[2] * q0y, 0.0);                               // never reverses
      ASSERT_NEAR(state[1] * q0y - state[2] * q0x, 0.0, 1e-14 * (q0 * q0 + 1e-300));  // keeps its direction
      double rest[3] = {h, 0.0, 0.0};
      const double at_rest[3] = {h, 0.0, 0.0};
      m.implicit_step(rest, at_rest, 0.9, 0.0, dt);
      ASSERT_EQ(rest[1], 0.0);  // never starts
      ASSERT_EQ(rest[2], 0.0);
    }
  }
}

TEST(BasalLaws, VoellmyLayerReachesItsTerminalVelocityAlongTheTanhLaw) {
  const double zeta = 30 * deg, delta = 20 * deg, xi = 500.0, h = 0.01, g = 9.81;
  const double A = g * (std::sin(zeta) - std::tan(delta) * std::cos(zeta));
  const double terminal = std::sqrt(xi * h * (std::sin(zeta) - std::tan(delta) * std::cos(zeta)));
  // the approach: the implicit friction step is first order in time (docs/scheme.md), the error
  // at 0.3 s 1.7 % at the default CFL number 0.45 (7 steps), halving with the step
  const double exact_early = terminal * std::tanh(A * 0.3 / terminal);
  double error[3];
  int k = 0;
  for (double cfl : {0.45, 0.1, 0.05}) {
    const auto early = uniform_layer(law("voellmy", delta, {xi}), zeta, h, 0.0, 0.3, cfl);
    error[k++] = std::abs(speed_of_cell(early, 0) / exact_early - 1);
  }
  EXPECT_LT(error[0], 0.02);
  EXPECT_LT(error[2], error[1] / 1.8);  // at least first order
  const auto late = uniform_layer(law("voellmy", delta, {xi}), zeta, h, 0.0, 6.0);
  for (int c = 0; c < late.n_cells(); ++c) ASSERT_NEAR(speed_of_cell(late, c), terminal, 1e-9 * terminal);
}

TEST(BasalLaws, PouliquenForterreLayerReachesItsTerminalFroudeNumber) {
  const double zeta = 26 * deg, delta1 = 21 * deg, delta2 = 33 * deg, beta = 0.136, L = 1e-3, h = 0.005, g = 9.81;
  const double froude = (beta * h / L) * (std::tan(zeta) - std::tan(delta1)) / (std::tan(delta2) - std::tan(zeta));
  const double terminal = froude * std::sqrt(g * std::cos(zeta) * h);
  const auto s = uniform_layer(law("pouliquen_forterre", delta1, {delta2, beta, L}), zeta, h, 0.0, 8.0);
  for (int c = 0; c < s.n_cells(); ++c) ASSERT_NEAR(speed_of_cell(s, c), terminal, 1e-9 * terminal);
}

TEST(BasalLaws, SamosAtLayerReachesItsTerminalVelocity) {
  // g h sin = mu N (1 + Rs0 N / (Rs0 N + X)) + X / C², X = u², N = g cos h: with A = g h sin - mu N
  // a quadratic, X² / C² - (A - Rs0 N / C²) X - Rs0 N (A - mu N) = 0, of one positive root
  // (thin layers: they approach their terminal speed within seconds, over a time scale h C² / 2u)
  const double zeta = 35 * deg, mu = 0.155, h = 0.1, g = 9.81;
  const double N = g * std::cos(zeta) * h, A = g * h * std::sin(zeta) - mu * N;
  const double C = std::log(h / 0.05) / 0.43 + 4.13, rs0 = 0.222;
  const double p = A - rs0 * N / (C * C), X = 0.5 * C * C * (p + std::sqrt(p * p + 4 * rs0 * N * (A - mu * N) / (C * C)));
  const double terminal = std::sqrt(X);
  const auto s = uniform_layer(samos_at(std::atan(mu)), zeta, h, 0.0, 12.0);
  for (int c = 0; c < s.n_cells(); ++c) ASSERT_NEAR(speed_of_cell(s, c), terminal, 1e-9 * terminal);
  // a thin layer (h < R: ln(h/R) taken as 0, C = B) reaches its own
  const double h2 = 0.02, N2 = g * std::cos(zeta) * h2, A2 = g * h2 * std::sin(zeta) - mu * N2, B = 4.13;
  const double p2 = A2 - rs0 * N2 / (B * B);
  const double terminal2 = std::sqrt(0.5 * B * B * (p2 + std::sqrt(p2 * p2 + 4 * rs0 * N2 * (A2 - mu * N2) / (B * B))));
  const auto thin = uniform_layer(samos_at(std::atan(mu)), zeta, h2, 0.0, 6.0);
  ASSERT_NEAR(speed_of_cell(thin, 0), terminal2, 1e-9 * terminal2);
}

TEST(BasalLaws, SamosAtHoldsALayerUntilThePullExceedsTwiceItsCoulombPart) {
  // at rest the Coulomb part is 2 mu N: a layer at rest on tan(zeta) = 1.9 mu stays, at 2.1 mu it starts
  const double mu = 0.2;
  EXPECT_EQ(speed_of_cell(uniform_layer(samos_at(std::atan(mu)), std::atan(1.9 * mu), 0.5, 0.0, 1.0), 0), 0.0);
  EXPECT_GT(speed_of_cell(uniform_layer(samos_at(std::atan(mu)), std::atan(2.1 * mu), 0.5, 0.0, 1.0), 0), 0.01);
}

TEST(BasalLaws, EachLawStopsALayerExactlyBelowItsFrictionAngle) {
  // 1 m/s on 15 degrees, friction angle 20: every law decelerates it to exactly zero, and it stays
  for (const auto& p : {law("coulomb", 20 * deg, {}), law("voellmy", 20 * deg, {400.0}),
                        law("pouliquen_forterre", 20 * deg, {32 * deg, 0.136, 1e-3}), samos_at(20 * deg)}) {
    const auto s = uniform_layer(p, 15 * deg, 0.01, 1.0, 3.0);
    for (int c = 0; c < s.n_cells(); ++c) {
      ASSERT_EQ(s.cons(1)[c], 0.0) << "law " << p.basal_law;
      ASSERT_EQ(s.cons(2)[c], 0.0);
    }
  }
}
