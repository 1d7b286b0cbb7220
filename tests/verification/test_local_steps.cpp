// Local time steps (numerics.time_levels, solver/local_steps.cpp): the exact-rest properties,
// conservation and positivity, the same bits for any thread count and with the active set on or
// off, an undone macro step taken again identically, the budget closing, and the dam chute's
// front within 2 mm of the global steps'.
#include <gtest/gtest.h>

#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "app/simulation.hpp"
#include "models/dry.hpp"
#include "solver/solver.hpp"
#include "../unit/test_support.hpp"

using namespace granfv;

namespace {
using test::dam_mesh, test::deg, test::set_threads;
const ChuteProfile darmstadt = test::darmstadt_chute();
SchemeOptions local(int levels) {
  SchemeOptions opt;
  opt.time_levels = levels;
  return opt;
}
Solver<DryModel> cap_on_dam_chute(const Mesh& mesh, const SchemeOptions& opt) {
  DryModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  Solver<DryModel> s(mesh, darmstadt, DryModel(p), opt, test::walls_and_outflow(mesh));
  InitialCondition ic;
  ic.kind = "spherical_cap", ic.center = {0.3135, 0.0}, ic.radius = 0.238, ic.offset = 0.178;
  set_initial_state(s, ic);
  return s;
}
std::vector<double> state(const Solver<DryModel>& s) {
  return std::vector<double>(s.cons(0), s.cons(0) + 3 * static_cast<std::size_t>(s.n_cells()));
}
}  // namespace

TEST(LocalSteps, LakeAtRestStaysExactAcrossLevels) {
  // the emerged and the immersed bump (LakeAtRest.EmergedAndImmersedBumpStayExactFor1000Steps):
  // deeper water is faster, so the cells take different levels
  const Mesh mesh = test::rectangle(0, 1, 0, 1, 0.04, test::island_bump);
  for (const int levels : {2, 3})
  for (const int order : {1, 2})
  for (const double level : {0.2, 0.5})
  for (const int gp : {1, 2}) {
    SchemeOptions opt = local(levels);
    opt.order = order;
    opt.edge_gauss_points = gp;
    Solver<DryModel> s(mesh, ChuteProfile(), DryModel(), opt, test::walls(mesh));
    InitialCondition ic;
    ic.kind = "lake";
    ic.level = level;
    set_initial_state(s, ic);
    const std::vector<double> h0(s.cons(0), s.cons(0) + s.n_cells());
    const int steps = 300;
    for (int k = 0; k < steps; ++k) s.step(1.0);
    double dh = 0, q = 0;
    for (int c = 0; c < s.n_cells(); ++c) {
      dh = std::max(dh, std::abs(s.cons(0)[c] - h0[c]));
      q = std::max(q, std::hypot(s.cons(1)[c], s.cons(2)[c]));
    }
    const std::string what = "levels " + std::to_string(levels) + ", order " + std::to_string(order) + ", " +
                             std::to_string(gp) + " Gauss points, level " + std::to_string(level);
    EXPECT_LT(dh, 1e-13) << what;
    EXPECT_LT(q, 1e-13) << what;
    // the shallow shores of the emerged bump take coarser levels: fewer cell updates than every
    // cell at the finest step (under the immersed one the speeds differ by less than 2)
    if (level < 0.3) EXPECT_LT(s.active_cell_steps, 0.9 * (1 << (levels - 1)) * steps * s.n_cells()) << what;
    EXPECT_EQ(s.local_retakes, 0) << what;
  }
}

TEST(LocalSteps, DamBreakInABoxKeepsItsMassAndStaysPositive) {
  // wet/dry fronts over the bump, reflections, draining, three levels
  const Mesh mesh = test::rectangle(0, 1, 0, 1, 0.03, test::island_bump);
  Solver<DryModel> s(mesh, ChuteProfile(), DryModel(), local(3), test::walls(mesh));
  InitialCondition ic;
  ic.kind = "dam_break";
  ic.x0 = 0.4, ic.depth_left = 0.5, ic.depth_right = 0.0;
  set_initial_state(s, ic);
  const double mass0 = test::total_mass(s);
  double smallest = INFINITY;
  while (s.time < 0.5) {
    s.step(0.5 - s.time);
    for (int c = 0; c < s.n_cells(); ++c) smallest = std::min(smallest, s.cons(0)[c]);
  }
  EXPECT_NEAR(test::total_mass(s) / mass0 - 1.0, 0.0, 1e-13);
  EXPECT_GE(smallest, 0.0);
  EXPECT_DOUBLE_EQ(s.time, 0.5);
}

TEST(LocalSteps, IdenticalForThreadsAndActiveSet) {
  const Mesh mesh = dam_mesh();
  auto run = [&](int threads, bool active) {
    set_threads(threads);
    SchemeOptions opt = local(3);
    opt.active_set = active;
    Solver<DryModel> s = cap_on_dam_chute(mesh, opt);
    for (int k = 0; k < 120; ++k) s.step(1.0);
    set_threads(2);
    return state(s);
  };
  const auto ref = run(1, true);
  EXPECT_EQ(run(2, true), ref);
  EXPECT_EQ(run(1, false), ref);
  EXPECT_EQ(run(2, false), ref);
}

TEST(LocalSteps, RestoredMacroStepIsRetakenIdentically) {
  const Mesh mesh = dam_mesh();
  Solver<DryModel> straight = cap_on_dam_chute(mesh, local(3)), undone = cap_on_dam_chute(mesh, local(3));
  for (int k = 0; k < 60; ++k) {
    straight.step(1.0);
    undone.step(1.0);
    if (k % 20 == 19) {
      undone.restore_previous();
      undone.step(1.0);
    }
  }
  EXPECT_EQ(undone.time, straight.time);
  EXPECT_EQ(state(undone), state(straight));
}

TEST(LocalSteps, EveryCellsChangeIsTheSumOfItsBudget) {
  // the budget (solver.hpp, CellBudget) of every cell over a macro step: edges, bed, source and
  // the rest add up to the cell's change, to round-off
  const Mesh mesh = dam_mesh();
  Solver<DryModel> s = cap_on_dam_chute(mesh, local(3));
  for (int k = 0; k < 40; ++k) s.step(1.0);
  std::vector<int> all(mesh.n_cells);
  for (int c = 0; c < mesh.n_cells; ++c) all[c] = c;
  s.set_budget_cells(all);
  const auto before = state(s);
  s.step(1.0);
  const auto after = state(s);
  double worst = 0, scale = 0;
  const int n = mesh.n_cells;
  for (int c = 0; c < n; ++c) {
    const auto& b = s.budget()[c];
    for (int v = 0; v < 3; ++v) {
      double sum = b.source[v] + b.rest[v];
      for (int i = 0; i < 3; ++i) sum += b.edge_in[i][v];
      if (v > 0) sum += b.bed[v - 1];
      const double change = (after[v * n + c] - before[v * n + c]) * mesh.area[c];
      worst = std::max(worst, std::abs(sum - change));
      scale = std::max(scale, std::abs(change));
    }
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-12 * scale);
}

TEST(LocalSteps, RefusedWhereNotBuilt) {
  const Mesh mesh = test::rectangle(0, 1, 0, 1, 0.1, test::island_bump);
  SchemeOptions rk3 = local(2);
  rk3.time_integrator = TimeIntegrator::ssp_rk3;
  EXPECT_THROW(Solver<DryModel>(mesh, ChuteProfile(), DryModel(), rk3, test::walls(mesh)), std::invalid_argument);
  SchemeOptions too_many = local(SchemeOptions::max_time_levels + 1);
  EXPECT_THROW(Solver<DryModel>(mesh, ChuteProfile(), DryModel(), too_many, test::walls(mesh)), std::invalid_argument);
}

namespace {
// The front: the largest x where the depth crosses 1 mm between two neighbouring cells, by linear
// interpolation between their centroids (a fraction of a cell).
double front_x(const Mesh& mesh, const Solver<DryModel>& s) {
  const double* h = s.cons(0);
  double front = -INFINITY;
  for (int e = 0; e < mesh.n_edges; ++e) {
    const int a = mesh.edge_cells[e][0], b = mesh.edge_cells[e][1];
    if (b < 0 || (h[a] > 1e-3) == (h[b] > 1e-3)) continue;
    const double w = (1e-3 - h[a]) / (h[b] - h[a]);
    front = std::max(front, mesh.centroid_x[a] + w * (mesh.centroid_x[b] - mesh.centroid_x[a]));
  }
  return front;
}
}  // namespace

TEST(LocalSteps, DamChuteFrontWithinTwoMillimetresOfTheGlobalSteps) {
  // issue 16's bar on a coarser dam chute (3 cm cells, 8 mm at the dam): three levels' front
  // within 2 mm of the global steps' at the paper's times. Measured: at most 0.30 mm; with
  // friction's load from the tentative state (first order in time) 9.3 mm.
  const Mesh mesh = dam_mesh();
  Solver<DryModel> global = cap_on_dam_chute(mesh, local(1)), three = cap_on_dam_chute(mesh, local(3));
  double largest = 0.0;
  for (const double t : {0.397, 0.663, 0.93, 1.197}) {
    for (Solver<DryModel>* s : {&global, &three})
      while (s->time < t) s->step(t - s->time);
    largest = std::max(largest, std::abs(front_x(mesh, global) - front_x(mesh, three)));
  }
  EXPECT_LT(largest, 2e-3);
}
