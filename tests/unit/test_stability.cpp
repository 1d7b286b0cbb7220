// The linear stability analysis of the mixture's uniform flow (verification/stability.hpp)
// against closed forms: without dilatancy the uniform speed balances reduced gravity against
// the linear drag, u0 = g h (rho sin zeta - tan delta (rho - rho_f) cos zeta) / (k_fb (1 - phi)),
// and the layer is unstable exactly when the kinematic wave (dq/dh = 2 u0: u0 grows like h)
// outruns the fast gravity wave u0 + c, i.e. for a Froude number above 1 (Whitham's criterion).
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "verification/stability.hpp"

using namespace granfv;
using namespace granfv::verification;

namespace {

using test::deg;

MixtureModel table1(double k1) {
  MixtureModel::Parameters p;  // paper Table 1 densities, drag 50, k = 1e-8
  p.basal_friction_angle = 40.7 * deg;
  p.dilatancy_k1 = k1;
  p.dilatancy_k2 = 0.5;
  return MixtureModel(p);
}

const std::vector<double> wavelengths = {0.001, 0.01, 0.1, 1, 10, 100};

double largest_growth(const StabilityResult& r) {
  double g = -INFINITY;
  for (const auto& rate : r.rates) g = std::max(g, rate.growth);
  return g;
}

}  // namespace

TEST(Stability, WithoutDilatancyTheUniformSpeedIsTheClosedForm) {
  const MixtureModel m = table1(0.0);
  const double h = 0.015, zeta = 31 * deg, phi = 0.61;
  const auto r = uniform_flow_stability(m, h, zeta, wavelengths, phi);
  ASSERT_TRUE(r.flow.exists);
  const double rho = m.density(phi), g = m.param.gravity;
  const double u0 = g * h * (rho * std::sin(zeta) - std::tan(40.7 * deg) * (rho - m.param.fluid_density) * std::cos(zeta)) /
                    (m.param.drag_coefficient * (1 - phi));
  EXPECT_NEAR(r.flow.speed / u0, 1.0, 1e-6);
  EXPECT_EQ(r.flow.solid_fraction, phi);
  EXPECT_NEAR(r.flow.pore_pressure_ratio, m.param.fluid_density / rho, 1e-9);  // hydrostatic
}

TEST(Stability, WithoutDilatancyItIsUnstableExactlyAboveFroudeOne) {
  // the Froude number grows like sqrt(h): about 0.64 at 0.1 mm and 2 at 1 mm on 31 degrees
  const MixtureModel m = table1(0.0);
  const auto thin = uniform_flow_stability(m, 1e-4, 31 * deg, wavelengths, 0.61);
  const auto thick = uniform_flow_stability(m, 1e-3, 31 * deg, wavelengths, 0.61);
  ASSERT_TRUE(thin.flow.exists && thick.flow.exists);
  EXPECT_LT(thin.flow.froude, 1.0);
  EXPECT_GT(thick.flow.froude, 1.0);
  EXPECT_LE(largest_growth(thin), 1e-6);
  EXPECT_GT(largest_growth(thick), 1e-3);
}

TEST(Stability, WithDilatancyTheUniformLayerIsSteadyAndGrowsFastest) {
  // the flume's tail: 1.5 cm on 31 degrees. The uniform state has tan psi = 0 and no momentum
  // rate; every wavelength grows, and the dilatancy coupling makes short waves grow five times
  // faster than without it (measured 10.0 against 1.9 per second at 1 mm)
  const MixtureModel m = table1(1.0);
  const auto r = uniform_flow_stability(m, 0.015, 31 * deg, wavelengths, 0.61);
  ASSERT_TRUE(r.flow.exists);
  const auto c = m.closure(0.015, r.flow.speed, r.flow.solid_fraction, std::cos(31 * deg));
  EXPECT_LT(std::abs(c.tan_psi), 1e-9);
  for (const auto& g : r.rates) EXPECT_GT(g.growth, 0.0) << g.wavelength;
  const auto plain = uniform_flow_stability(table1(0.0), 0.015, 31 * deg, wavelengths, 0.61);
  EXPECT_GT(r.rates[0].growth, 3.0 * plain.rates[0].growth);
}

TEST(Stability, NoUniformFlowOnTheRunoutSlope) {
  const MixtureModel m = table1(1.0);
  EXPECT_FALSE(uniform_flow_stability(m, 0.015, 2.4 * deg, wavelengths, 0.61).flow.exists);
}

TEST(Stability, TheMixtureViscosityDampsTheShortWavesOnly) {
  // mu_m d2u/dx2 adds -(mu_m / rho) k^2 to the momentum's rate: the short waves that grew at
  // every wavelength (the model's roll waves have no cutoff) decay below a wavelength that grows
  // like sqrt(mu_m), and the long waves keep their growth
  MixtureModel::Parameters p = table1(1.0).param;
  const auto inviscid = uniform_flow_stability(MixtureModel(p), 0.015, 31 * deg, wavelengths, 0.61);
  p.mixture_viscosity = 100.0;
  const auto viscous = uniform_flow_stability(MixtureModel(p), 0.015, 31 * deg, wavelengths, 0.61);
  ASSERT_TRUE(inviscid.flow.exists && viscous.flow.exists);
  EXPECT_EQ(viscous.flow.speed, inviscid.flow.speed);  // the uniform flow has no shear along x
  for (std::size_t i = 0; i < wavelengths.size(); ++i) {
    EXPECT_GT(inviscid.rates[i].growth, 0.0) << wavelengths[i];
    if (wavelengths[i] <= 0.1) EXPECT_LT(viscous.rates[i].growth, 0.0) << wavelengths[i];
    if (wavelengths[i] >= 10) EXPECT_NEAR(viscous.rates[i].growth, inviscid.rates[i].growth, 0.05 * inviscid.rates[i].growth);
  }
}
