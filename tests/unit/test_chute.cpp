#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "chute/profile.hpp"

using namespace granfv;

namespace {
using test::deg;
ChuteProfile darmstadt() { return test::darmstadt_chute(); }
}  // namespace

TEST(Chute, InclinationAndCurvatureOfTheDarmstadtChute) {
  const auto c = darmstadt();
  EXPECT_DOUBLE_EQ(c.zeta(0.3), 40 * deg);
  EXPECT_NEAR(c.zeta(0.9335 + 0.1465 / 2), 20 * deg, 1e-14);
  EXPECT_DOUBLE_EQ(c.zeta(1.5), 0.0);
  EXPECT_NEAR(c.kappa(1.0), 40 * deg / 0.1465, 1e-12);  // ~4.77 1/m (docs/scheme.md, "Geometry")
  EXPECT_NEAR(c.kappa(1.0), 4.765, 1e-3);
  EXPECT_EQ(c.kappa(0.5), 0.0);
  EXPECT_EQ(c.kappa(1.5), 0.0);
}

TEST(Chute, PhysicalEmbeddingIsContinuousAndArcLengthParametrised) {
  const auto c = darmstadt();
  // |dr/dx| = 1 along the reference curve, everywhere including segment joints
  for (double x = 0.0005; x < 1.915; x += 0.001) {
    const auto a = c.to_physical(x - 0.0005, 0, 0), b = c.to_physical(x + 0.0005, 0, 0);
    EXPECT_NEAR(std::hypot(b[0] - a[0], b[2] - a[2]), 0.001, 1e-9) << "at x = " << x;
  }
  // the runout is horizontal and lies below the incline's end by the transition's drop
  const auto top = c.to_physical(0, 0, 0), end = c.to_physical(1.915, 0, 0), mid = c.to_physical(1.5, 0, 0);
  EXPECT_NEAR(end[2], mid[2], 1e-12);
  const double k = 40 * deg / 0.1465;
  const double drop = 0.9335 * std::sin(40 * deg) + (1 - std::cos(40 * deg)) / k;
  EXPECT_NEAR(top[2] - end[2], drop, 1e-12);
  // a normal elevation e moves the point along the local normal (sin zeta, 0, cos zeta)
  const auto p = c.to_physical(0.5, 0.2, 0.08), q = c.to_physical(0.5, 0.2, 0.0);
  EXPECT_NEAR(p[0] - q[0], 0.08 * std::sin(40 * deg), 1e-14);
  EXPECT_NEAR(p[2] - q[2], 0.08 * std::cos(40 * deg), 1e-14);
  EXPECT_EQ(p[1], 0.2);
}
