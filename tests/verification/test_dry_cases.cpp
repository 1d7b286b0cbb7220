// Verification of the dry model and the scheme against exact properties and solutions
// (docs/accuracy.md), on gmsh unstructured triangles.
#include <gtest/gtest.h>

#include <cmath>

#include "app/simulation.hpp"
#include "models/dry.hpp"
#include "solver/solver.hpp"
#include "../unit/test_support.hpp"

using namespace granfv;

namespace {
using test::deg;

using test::walls;
double mass(const Solver<DryModel>& s) { return test::total_mass(s); }
const auto& bump = test::island_bump;
}  // namespace

TEST(LakeAtRest, EmergedAndImmersedBumpStayExactFor1000Steps) {
  // Well-balancing with a wet/dry front: w = 0.2 where wet, the bump's top (0.3) stays dry; and
  // with the bump under w = 0.5.
  const Mesh mesh = test::rectangle(0, 1, 0, 1, 0.04, bump);
  for (const int order : {1, 2})
  for (const double level : {0.2, 0.5})
  for (int gp : {1, 2}) {
    SchemeOptions opt;
    opt.order = order;
    opt.edge_gauss_points = gp;
    Solver<DryModel> s(mesh, ChuteProfile(), DryModel(), opt, walls(mesh));
    InitialCondition ic;
    ic.kind = "lake";
    ic.level = level;
    set_initial_state(s, ic);
    std::vector<double> h0(s.cons(0), s.cons(0) + s.n_cells());
    int dry = 0, partial = 0;
    for (int c = 0; c < s.n_cells(); ++c) {
      dry += h0[c] == 0.0;
      double bmax = 0;
      for (int n : mesh.cell_nodes[c]) bmax = std::max(bmax, mesh.node_b[n]);
      partial += h0[c] > 0.0 && bmax > 0.2;
    }
    if (level < 0.3) {
      ASSERT_GT(dry, 10);
      ASSERT_GT(partial, 10);
    } else {
      ASSERT_EQ(dry, 0);
    }
    for (int k = 0; k < 1000; ++k) s.step(1.0);
    double dh = 0, q = 0;
    for (int c = 0; c < s.n_cells(); ++c) {
      dh = std::max(dh, std::abs(s.cons(0)[c] - h0[c]));
      q = std::max(q, std::hypot(s.cons(1)[c], s.cons(2)[c]));
    }
    EXPECT_LT(dh, 1e-13) << "order " << order << ", " << gp << " Gauss points, level " << level;
    EXPECT_LT(q, 1e-13) << "order " << order << ", " << gp << " Gauss points, level " << level;
  }
}

TEST(Conservation, MassInAClosedBoxToRoundOff) {
  // A dam break over the bump, in a box with walls: wet/dry fronts, draining, reflections.
  const Mesh mesh = test::rectangle(0, 1, 0, 1, 0.03, bump);
  Solver<DryModel> s(mesh, ChuteProfile(), DryModel(), SchemeOptions{}, walls(mesh));
  InitialCondition ic;
  ic.kind = "dam_break";
  ic.x0 = 0.3;
  ic.depth_left = 0.4;
  ic.depth_right = 0.0;
  set_initial_state(s, ic);
  const double m0 = mass(s);
  double hmin = 0;
  for (int k = 0; k < 400; ++k) {
    s.step(1.0);
    for (int c = 0; c < s.n_cells(); ++c) hmin = std::min(hmin, s.cons(0)[c]);
  }
  EXPECT_GT(s.time, 0.3);
  EXPECT_LT(std::abs(mass(s) - m0) / m0, 1e-12);
  EXPECT_GE(hmin, 0.0);
}

TEST(Friction, HeapBelowItsFrictionAngleStaysExactlyAtRest) {
  // A flat heap on a 20 degree bed with delta = 24 degrees: the driving stress never exceeds the
  // Coulomb bound, so u = 0 exactly and h never changes, for 2 s.
  const Mesh mesh = test::rectangle(-0.5, 0.5, -0.5, 0.5, 0.02);
  DryModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  const ChuteProfile plane({ChuteSegment{10.0, 20 * deg, 20 * deg}});
  Solver<DryModel> s(mesh, plane, DryModel(p), SchemeOptions{}, walls(mesh));
  InitialCondition ic;
  ic.kind = "spherical_cap";
  ic.center = {0.0, 0.0};
  ic.radius = 5.0;
  ic.offset = 4.99;  // 10 mm high, footprint radius 0.316 m, surface slope <= 0.064
  set_initial_state(s, ic);
  std::vector<double> h0(s.cons(0), s.cons(0) + s.n_cells());
  while (s.time < 2.0) s.step(2.0 - s.time);
  for (int c = 0; c < s.n_cells(); ++c) {
    ASSERT_EQ(s.cons(1)[c], 0.0) << c;
    ASSERT_EQ(s.cons(2)[c], 0.0) << c;
    ASSERT_EQ(s.cons(0)[c], h0[c]) << c;
  }
}

TEST(Friction, UniformLayerStopsAtTheExactTimeWithoutReversing) {
  // docs/stability.md, "The theory the cases check": zeta = 20, delta = 24 degrees, u0 = 2 m/s decelerates at
  // g cos zeta (tan delta - tan zeta) and stops after 2.66997 s; then stays at rest. At no step
  // does any cell's momentum grow or change sign (stress case 6, docs/stability.md).
  const Mesh mesh = test::rectangle(0, 1, 0, 0.2, 0.05, nullptr, {"wall", "outflow", "wall", "outflow"});
  DryModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  const ChuteProfile plane({ChuteSegment{10.0, 20 * deg, 20 * deg}});
  Solver<DryModel> s(mesh, plane, DryModel(p), SchemeOptions{}, test::walls_and_outflow(mesh));
  InitialCondition ic;
  ic.kind = "uniform";
  ic.depth = 0.05;
  ic.velocity = {2.0, 0.0};
  set_initial_state(s, ic);
  const double decel = 9.81 * std::cos(20 * deg) * (std::tan(24 * deg) - std::tan(20 * deg));
  EXPECT_NEAR(2.0 / decel, 2.66997, 1e-5);
  std::vector<double> previous(s.cons(1), s.cons(1) + s.n_cells());
  int reversed = 0, grew = 0;
  auto advance_to = [&](double t) {
    while (s.time < t) {
      s.step(t - s.time);
      for (int c = 0; c < s.n_cells(); ++c) {
        reversed += s.cons(1)[c] < 0.0;
        grew += s.cons(1)[c] > previous[c];
        previous[c] = s.cons(1)[c];
      }
    }
  };
  advance_to(2.0);
  double P[3];
  s.primitive(s.n_cells() / 2, P);
  EXPECT_NEAR(P[1], 2.0 - decel * 2.0, 1e-10);
  advance_to(10.0);
  for (int c = 0; c < s.n_cells(); ++c) ASSERT_EQ(s.cons(1)[c], 0.0);
  EXPECT_EQ(reversed, 0);
  EXPECT_EQ(grew, 0);
}
