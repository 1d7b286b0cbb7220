// The boundary kinds' ghost states (scheme/boundaries.hpp): each kind's struct against what its
// description says, on a primitive state (h, u, v, a fraction) and an outward normal; and the
// table in the enum's order.
#include <gtest/gtest.h>

#include <cmath>

#include "scheme/boundaries.hpp"

using namespace granfv;

namespace {

constexpr int NP = 4;
const double inside[NP] = {0.2, 1.0, -0.5, 0.6};
const double nx = 0.6, ny = 0.8;  // outward unit normal
const GhostContext at{0.0, 1e-5};

template <class Kind>
std::array<double, NP> ghost_of(const BoundaryCondition& bc, const double* P = inside) {
  std::array<double, NP> G{};
  Kind::template ghost<NP>(bc, P, nx, ny, at, G.data());
  return G;
}

double normal(const std::array<double, NP>& G) { return G[1] * nx + G[2] * ny; }
double tangential(const double* P) { return -P[1] * ny + P[2] * nx; }

}  // namespace

TEST(BoundaryKinds, TheTableListsEachKindInTheEnumsOrder) {
  const auto& kinds = boundary_kinds();
  ASSERT_EQ(kinds.size(), std::tuple_size_v<BoundaryKindList>);
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(kinds[i].kind), i);
    EXPECT_EQ(find_boundary_kind(kinds[i].name), &kinds[i]);
  }
  EXPECT_EQ(find_boundary_kind("glue"), nullptr);
}

TEST(BoundaryKinds, EachGhostIsWhatItsKindSays) {
  const BoundaryCondition none;
  const double un = inside[1] * nx + inside[2] * ny;
  // wall: the normal velocity mirrored, the tangential kept
  const auto wall = ghost_of<WallBoundary>(none);
  EXPECT_NEAR(normal(wall), -un, 1e-15);
  EXPECT_NEAR(-wall[1] * ny + wall[2] * nx, tangential(inside), 1e-15);
  EXPECT_EQ(wall[0], inside[0]);
  // outflow: the inside state
  EXPECT_EQ(ghost_of<OutflowBoundary>(none), (std::array<double, NP>{inside[0], inside[1], inside[2], inside[3]}));
  // inflow: the prescribed state
  BoundaryCondition inflow;
  inflow.kind = BoundaryKind::inflow;
  inflow.inflow = {0.1, 2.0, 0.0, 0.5};
  EXPECT_EQ(ghost_of<InflowBoundary>(inflow), (std::array<double, NP>{0.1, 2.0, 0.0, 0.5}));
  EXPECT_TRUE(InflowBoundary::brings_material(inflow));
  // discharge: the inward normal velocity q / h at the inside depth, the prescribed fraction;
  // none into a dry cell
  BoundaryCondition discharge;
  discharge.kind = BoundaryKind::discharge;
  discharge.discharge = 0.3;
  discharge.inflow = {1.0, 0.0, 0.0, 0.55};
  const auto q = ghost_of<DischargeBoundary>(discharge);
  EXPECT_NEAR(normal(q) * q[0], -0.3, 1e-15);
  EXPECT_EQ(q[3], 0.55);
  const double dry[NP] = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(normal(ghost_of<DischargeBoundary>(discharge, dry)), 0.0);
  // fixed depth: the prescribed depth, the inside discharge
  BoundaryCondition fixed;
  fixed.kind = BoundaryKind::fixed_depth;
  fixed.depth = 0.4;
  const auto f = ghost_of<FixedDepthBoundary>(fixed);
  EXPECT_EQ(f[0], 0.4);
  EXPECT_NEAR(f[1] * f[0], inside[1] * inside[0], 1e-15);
  EXPECT_NEAR(f[2] * f[0], inside[2] * inside[0], 1e-15);
  EXPECT_TRUE(FixedDepthBoundary::brings_material(fixed));
}
