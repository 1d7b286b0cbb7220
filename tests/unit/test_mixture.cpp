// The mixture model's physics: the coupled closure, pore pressure from dilatancy, limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include "models/mixture.hpp"
#include "scheme/central_upwind.hpp"

using namespace granfv;

namespace {
MixtureModel::Parameters table1(double k1 = 2.0, double k2 = 0.5) {
  MixtureModel::Parameters p;  // paper Table 1
  p.basal_friction_angle = 40.7 * M_PI / 180;
  p.solid_density = 2700, p.fluid_density = 1100, p.critical_solid_fraction = 0.64;
  p.permeability = 1e-8, p.fluid_viscosity = 0.01, p.drag_coefficient = 50;
  p.dilatancy_k1 = k1, p.dilatancy_k2 = k2;
  return p;
}
}  // namespace

TEST(MixtureClosure, RootSolvesTheCoupledEquationWithNonNegativeEffectiveStress) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> depth(1e-4, 2.0), speed(0.0, 20.0), phi(0.3, 0.75), lk(-12, -4), kk(0, 5), cz(0.1, 1.0);
  for (int i = 0; i < 20000; ++i) {
    auto p = table1(kk(rng), kk(rng) / 5);
    p.permeability = std::pow(10.0, lk(rng));
    const MixtureModel model(p);
    const double h = depth(rng), u = speed(rng), f = phi(rng), c = cz(rng);
    const MixtureClosure cl = model.closure(h, u, f, c);
    // the definitions, each checked: sigma_e = rho g h c - p_bed, p_bed = rho_f g h c - E tan psi,
    // tan psi = k1 (phi - phi_eq) with phi_eq = phi_c - k2 mu_f gdot / sigma_e
    const double rho = model.density(f), gc = 9.81 * c;
    const double E = p.fluid_viscosity * h * h * cl.shear_rate / (2 * p.permeability);
    const double A = (rho - p.fluid_density) * gc * h;
    ASSERT_GE(cl.effective_stress, 0.0);
    EXPECT_NEAR(cl.effective_stress, rho * gc * h - cl.pore_pressure, 1e-12 * rho * gc * h);
    const double D = p.dilatancy_k1 * (f - p.critical_solid_fraction);
    const double K = p.dilatancy_k1 * p.dilatancy_k2 * p.fluid_viscosity * cl.shear_rate;
    const double T = cl.tan_psi;
    const double residual = E * T * T + (A - D * E) * T - (D * A + K);
    const double scale = std::abs(E * T * T) + std::abs((A - D * E) * T) + std::abs(D * A) + K + 1e-300;
    EXPECT_LT(std::abs(residual) / scale, 1e-12) << "h " << h << " u " << u << " phi " << f;
    if (cl.effective_stress > 1e-9 * A) {
      EXPECT_NEAR(cl.effective_stress, A + E * T, 1e-9 * (A + std::abs(E * T)));
      EXPECT_NEAR(T, p.dilatancy_k1 * (f - cl.phi_eq), 1e-9 * (1 + std::abs(T)));
    }
  }
}

TEST(MixtureClosure, ShearedLooseLayerRaisesPorePressureAndDenseLowersIt) {
  const MixtureModel model(table1());
  const double h = 0.2, u = 5.0, c = std::cos(31 * M_PI / 180);
  const double hydrostatic = 1100 * 9.81 * c * h;
  const auto loose = model.closure(h, u, 0.55, c);
  const auto dense = model.closure(h, u, 0.70, c);
  EXPECT_GT(loose.pore_pressure, hydrostatic * 1.1);
  EXPECT_LT(loose.tan_psi, 0.0);  // contracting
  EXPECT_LT(dense.pore_pressure, hydrostatic * 0.9);
  EXPECT_GT(dense.tan_psi, 0.0);  // dilating
  // at rest the pore pressure is hydrostatic
  EXPECT_NEAR(model.closure(h, 0.0, 0.55, c).pore_pressure, hydrostatic, 1e-9 * hydrostatic);
  // the basal friction follows delta + psi
  EXPECT_LT(loose.friction, std::tan(40.7 * M_PI / 180));
  EXPECT_GT(dense.friction, std::tan(40.7 * M_PI / 180));
}

TEST(MixtureClosure, EqualDensitiesCarryNoLoad) {
  auto p = table1(0.0, 0.0);
  p.fluid_density = p.solid_density;
  const MixtureModel model(p);
  for (double u : {0.0, 1.0, 10.0}) {
    const auto cl = model.closure(0.3, u, 0.6, 0.9);
    EXPECT_EQ(cl.effective_stress, 0.0);
    double P[4] = {0.3, u, 0.0, 0.6}, out[5];
    model.outputs(P, SlopeGeometry{0.0, 0.9, 0.0}, out);
    EXPECT_NEAR(out[2], 1.0, 1e-14);  // lambda: full liquefaction
  }
}

TEST(MixtureModel, DilatancyRelaxesTowardsEquilibriumWithinBounds) {
  const MixtureModel model(table1(5.0, 1.0));
  const SlopeGeometry s{std::sin(0.5), std::cos(0.5), 0.0};
  for (double phi0 : {0.45, 0.60, 0.63, 0.70, 0.80}) {
    double P[4] = {0.2, 4.0, 0.0, phi0}, U[4];
    model.conserved(P, U);
    const double m = U[0];
    for (int k = 0; k < 2000; ++k) {
      U[2] = m * 4.0;  // keep shearing
      const double stage[4] = {U[0], U[1], U[2], U[3]};
      model.implicit_step(U, stage, s, 1e-3);
      const double phi = model.solid_fraction(U[0], U[1]);
      ASSERT_GT(phi, 0.0);
      ASSERT_LT(phi, 1.0);
      ASSERT_EQ(U[0], m);  // the mixture mass does not change
    }
    const double phi = model.solid_fraction(U[0], U[1]);
    const auto cl = model.closure(model.depth(U), 4.0, phi, s.cos_zeta);
    EXPECT_NEAR(phi, cl.phi_eq, 1e-3) << phi0;  // at equilibrium tan psi = 0
  }
}

TEST(MixtureClosure, FrictionIsTanOfDeltaPlusPsiClampedToZeroAnd89Degrees) {
  // mu_s = tan(clamp(delta + atan(tan psi), 0, 89 deg)), by the addition formula in the model
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> depth(1e-3, 1.0), speed(0.0, 20.0), phi(0.05, 0.95), lk(-12, -4), kk(0, 50);
  int low = 0, high = 0;
  for (double delta_deg : {0.0, 10.0, 24.0, 40.7, 80.0, 88.5}) {
    for (int i = 0; i < 5000; ++i) {
      auto p = table1(kk(rng), kk(rng) / 5);
      p.basal_friction_angle = delta_deg * M_PI / 180;
      p.permeability = std::pow(10.0, lk(rng));
      const MixtureModel model(p);
      const MixtureClosure cl = model.closure(depth(rng), speed(rng), phi(rng), 0.8);
      const double angle = std::clamp(p.basal_friction_angle + std::atan(cl.tan_psi), 0.0, 89.0 * M_PI / 180);
      low += angle == 0.0, high += angle == 89.0 * M_PI / 180;
      ASSERT_NEAR(cl.friction, std::tan(angle), 1e-12 * std::max(1.0, std::tan(angle))) << delta_deg << " " << cl.tan_psi;
    }
  }
  EXPECT_GT(low, 0);   // both clamps were reached
  EXPECT_GT(high, 0);
}

// The solver runs the mixture's implicit step on batches of cells in vector lanes
// (implicit_step_lanes). Each lane must give the one-cell step (to round-off: the compiler may
// fuse a multiply and an add differently in the two), and a cell's bits must not depend on its
// lane nor on what the other lanes hold: the active set and the thread split place cells in
// different lanes.
TEST(MixtureModel, BatchedImplicitStepIsTheOneCellStepInEveryLane) {
  static_assert(MixtureModel::implicit_step_lanes == batch_width);
  const MixtureModel model(table1(2.0, 0.5));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int n = 4096;
  std::vector<std::array<double, 4>> states(n);  // the stage's input of state i: state i + 1's
  std::vector<std::array<double, 2>> extra(n);   // cos zeta, kappa
  for (int i = 0; i < n; ++i) {
    const double kind = unit(rng);
    double P[4] = {kind < 0.1 ? 0.0 : (kind < 0.2 ? 1e-5 * unit(rng) : 0.3 * unit(rng)), 6 * (unit(rng) - 0.5),
                   6 * (unit(rng) - 0.5), 0.35 + 0.4 * unit(rng)};
    if (kind > 0.9) P[1] = P[2] = 0.0;  // at rest
    model.conserved(P, states[i].data());
    extra[i] = {0.6 + 0.4 * unit(rng), 0.5 * (unit(rng) - 0.5)};
  }
  const double tau = 2e-3;
  auto batched = [&](const std::vector<int>& order) {  // cells in this order, 8 to a batch
    std::vector<std::array<double, 4>> out(n);
    for (int first = 0; first < n; first += batch_width) {
      Batch U[4], Ustage[4], cos_zeta, kappa;
      for (int l = 0; l < batch_width; ++l) {
        const int i = order[first + l];
        for (int v = 0; v < 4; ++v) U[v][l] = states[i][v], Ustage[v][l] = states[(i + 1) % n][v];
        cos_zeta[l] = extra[i][0], kappa[l] = extra[i][1];
      }
      model.implicit_step(U, Ustage, cos_zeta, kappa, tau);
      for (int l = 0; l < batch_width; ++l)
        for (int v = 0; v < 4; ++v) out[order[first + l]][v] = U[v][l];
    }
    return out;
  };
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto in_order = batched(order);
  std::shuffle(order.begin(), order.end(), rng);
  const auto shuffled = batched(order);
  int moved = 0, stopped = 0, dilated = 0;
  for (int i = 0; i < n; ++i) {
    double U[4];
    std::copy(states[i].begin(), states[i].end(), U);
    model.implicit_step(U, states[(i + 1) % n].data(), SlopeGeometry{0.5, extra[i][0], extra[i][1]}, tau);
    for (int v = 0; v < 4; ++v) {
      ASSERT_EQ(std::memcmp(&in_order[i][v], &shuffled[i][v], sizeof(double)), 0) << i << " " << v;
      ASSERT_NEAR(in_order[i][v], U[v], 1e-13 * (std::abs(U[v]) + std::abs(states[i][v]))) << i << " " << v;
    }
    moved += U[2] != 0.0, stopped += U[2] == 0.0 && states[i][2] != 0.0, dilated += U[1] != states[i][1];
  }
  // every branch of the step was taken
  EXPECT_GT(moved, n / 4);
  EXPECT_GT(stopped, 10);
  EXPECT_GT(dilated, n / 4);
}

TEST(MixtureClosure, GrainDiameterBoundsTheShearRateOfThinLayersOnly) {
  // docs/mixture.md "Thin layers": gdot = 3|u|/max(h, 3d), at most |u|/d
  auto p = table1();
  const MixtureModel plain(p);
  p.grain_diameter = 4e-3;
  const MixtureModel grains(p);
  const double u = 2.0, c = 0.8;
  for (double h : {0.012, 0.05, 0.3}) {  // 3 d and deeper: the same bits
    const auto a = plain.closure(h, u, 0.6, c), b = grains.closure(h, u, 0.6, c);
    EXPECT_EQ(a.shear_rate, b.shear_rate) << h;
    EXPECT_EQ(a.tan_psi, b.tan_psi) << h;
    EXPECT_EQ(a.pore_pressure, b.pore_pressure) << h;
  }
  for (double h : {1e-5, 1e-3, 0.011}) {  // thinner: |u|/d, where 3|u|/h grows without bound
    EXPECT_NEAR(grains.closure(h, u, 0.6, c).shear_rate, u / 4e-3, 1e-12 * u / 4e-3) << h;
    EXPECT_GT(plain.closure(h, u, 0.6, c).shear_rate, u / 4e-3) << h;
  }
  // a slow 0.1 mm film's equilibrium fraction stays a packing (0.48) where the unbounded rate
  // sends it below zero (-0.08)
  const double h = 1e-4;
  EXPECT_GT(grains.closure(h, 0.1, 0.6, c).phi_eq, 0.4);
  EXPECT_LT(plain.closure(h, 0.1, 0.6, c).phi_eq, 0.0);
  // and its dilatancy source is h gdot tan psi: one shear step of a dense thin layer moves phi
  // less with the bound (a smaller rate and a smaller tan psi)
  const SlopeGeometry s{std::sin(0.5), std::cos(0.5), 0.0};
  double P[4] = {h, u, 0.0, 0.62}, Ua[4], Ub[4];
  plain.conserved(P, Ua);
  grains.conserved(P, Ub);
  const double stage_a[4] = {Ua[0], Ua[1], Ua[2], Ua[3]}, stage_b[4] = {Ub[0], Ub[1], Ub[2], Ub[3]};
  plain.implicit_step(Ua, stage_a, s, 1e-4);
  grains.implicit_step(Ub, stage_b, s, 1e-4);
  const double moved_plain = 0.62 - plain.solid_fraction(Ua[0], Ua[1]);
  const double moved_grains = 0.62 - grains.solid_fraction(Ub[0], Ub[1]);
  EXPECT_GT(moved_plain, 0.0);
  EXPECT_LT(std::abs(moved_grains), moved_plain);
}
