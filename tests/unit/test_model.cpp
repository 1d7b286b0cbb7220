// The dry model's own properties (its Coulomb projection, the dry state) and the batched
// central-upwind flux; the properties every model shares are tests/unit/test_model_properties.cpp.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include "models/dry.hpp"
#include "scheme/central_upwind.hpp"

using namespace granfv;

namespace {
struct RandomStates {
  std::mt19937 rng{12345};
  std::uniform_real_distribution<double> depth{0.0, 0.5}, speed{-3.0, 3.0}, angle{0.0, 2 * M_PI};
  void prim(double* P) { P[0] = depth(rng), P[1] = speed(rng), P[2] = speed(rng); }
  std::pair<double, double> normal() { const double a = angle(rng); return {std::cos(a), std::sin(a)}; }
};
}  // namespace

TEST(DryModel, RoundTripAndDryState) {
  DryModel model;
  const double P[3] = {0.2, 1.5, -0.5};
  double U[3];
  model.conserved(P, U);
  EXPECT_DOUBLE_EQ(U[1] / U[0], 1.5);
  EXPECT_DOUBLE_EQ(U[2] / U[0], -0.5);
  const double dry[3] = {0, 0, 0};
  double H[3];
  EXPECT_EQ(central_upwind_flux(model, dry, dry, 1.0, 0.0, 1.0, true, H), 0.0);
  for (double h : H) EXPECT_EQ(h, 0.0);
}

TEST(DryModel, CoulombProjectionNeverReversesOrStartsMotion) {
  DryModel::Parameters p;
  p.basal_friction_angle = 30 * M_PI / 180;
  DryModel model(p);
  const SlopeGeometry flat{0.0, 1.0, 0.0};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> q(-1, 1), dt(0, 0.2);
  for (int k = 0; k < 1000; ++k) {
    double U[3] = {0.1, q(rng), q(rng)};
    const double qx = U[1], qy = U[2], step = dt(rng);
    const double stage[3] = {U[0], U[1], U[2]};
    model.implicit_step(U, stage, flat, step);
    const double impulse = step * std::tan(p.basal_friction_angle) * 0.1 * 9.81;
    const double before = std::hypot(qx, qy), after = std::hypot(U[1], U[2]);
    if (before <= impulse) {
      EXPECT_EQ(U[1], 0.0);
      EXPECT_EQ(U[2], 0.0);
    } else {
      EXPECT_NEAR(after, before - impulse, 1e-14);
      EXPECT_GE(U[1] * qx + U[2] * qy, 0.0);  // same direction
    }
  }
  // lift-off: where g cos zeta + kappa u^2 < 0 there is no normal stress and no friction
  double U[3] = {0.1, 0.5, 0.0};
  const double stage[3] = {0.1, 0.5, 0.0};  // u = 5
  model.implicit_step(U, stage, SlopeGeometry{0.0, 1.0, -1.0}, 0.1);
  EXPECT_EQ(U[1], 0.5);
}

TEST(DryModel, FrictionTakesItsNormalLoadFromTheStageInput) {
  // the normal load is the stage's input state's, not the tentative state's: a cell that drained
  // from 0.2 to 0.1 m in the stage loses the impulse of 0.2 m, one filled from empty none
  DryModel::Parameters p;
  p.basal_friction_angle = 30 * M_PI / 180;
  const DryModel model(p);
  const SlopeGeometry flat{0.0, 1.0, 0.0};
  const double tan_delta = std::tan(p.basal_friction_angle);
  double drained[3] = {0.1, 0.3, 0.0};
  const double deeper[3] = {0.2, 0.2, 0.0};
  model.implicit_step(drained, deeper, flat, 0.01);
  EXPECT_NEAR(drained[1], 0.3 - 0.01 * tan_delta * 0.2 * 9.81, 1e-15);
  double filled[3] = {0.1, 0.3, 0.0};
  const double empty[3] = {0.0, 0.0, 0.0};
  model.implicit_step(filled, empty, flat, 0.01);
  EXPECT_EQ(filled[1], 0.3);
}

// The solver computes the fluxes of batches of edge points in vector lanes. Each lane must give
// the one-point flux (to round-off: the compiler may fuse a multiply and an add differently in
// the two) and its bits must not depend on its lane nor on the other lanes, with dry and at-rest
// points among them (the selected cases).
TEST(DryModel, BatchedCentralUpwindIsTheOnePointFluxInEveryLane) {
  DryModel model(DryModel::Parameters{9.81, 0.3, 1.0});
  RandomStates r;
  constexpr int n = 4096;
  std::vector<std::array<double, 3>> left(n), right(n);
  std::vector<std::array<double, 3>> geometry(n);  // nx, ny, cos zeta
  for (int i = 0; i < n; ++i) {
    r.prim(left[i].data()), r.prim(right[i].data());
    if (i % 7 == 0) left[i] = {0.0, 0.0, 0.0};                                  // dry
    if (i % 5 == 0) left[i][1] = left[i][2] = right[i][1] = right[i][2] = 0.0;  // at rest
    const auto [nx, ny] = r.normal();
    geometry[i] = {nx, ny, 0.6 + 0.4 * std::abs(ny)};
  }
  auto batched = [&](const std::vector<int>& order, std::vector<std::array<double, 4>>& out) {
    for (int first = 0; first < n; first += batch_width) {
      Batch PL[3], PR[3], nx, ny, cos_zeta, H[3];
      for (int l = 0; l < batch_width; ++l) {
        const int i = order[first + l];
        for (int v = 0; v < 3; ++v) PL[v][l] = left[i][v], PR[v][l] = right[i][v];
        nx[l] = geometry[i][0], ny[l] = geometry[i][1], cos_zeta[l] = geometry[i][2];
      }
      const Batch speed = central_upwind_flux(model, PL, PR, nx, ny, cos_zeta, true, H);
      for (int l = 0; l < batch_width; ++l) out[order[first + l]] = {H[0][l], H[1][l], H[2][l], speed[l]};
    }
  };
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::array<double, 4>> in_order(n), shuffled(n);
  batched(order, in_order);
  std::shuffle(order.begin(), order.end(), r.rng);
  batched(order, shuffled);
  int at_rest = 0;
  for (int i = 0; i < n; ++i) {
    double H[3];
    const double speed = central_upwind_flux(model, left[i].data(), right[i].data(), geometry[i][0], geometry[i][1],
                                             geometry[i][2], true, H);
    ASSERT_EQ(std::memcmp(in_order[i].data(), shuffled[i].data(), 4 * sizeof(double)), 0) << i;
    for (int v = 0; v < 3; ++v) ASSERT_NEAR(in_order[i][v], H[v], 1e-13 * (1 + std::abs(H[v]))) << i << " " << v;
    ASSERT_NEAR(in_order[i][3], speed, 1e-14 * speed) << i;
    at_rest += H[0] == 0.0 && speed > 0.0;
  }
  EXPECT_GT(at_rest, n / 10);  // the rest-preserving case was taken
}
