// Results are bitwise identical for any thread count and with the active set on or off.
#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "app/simulation.hpp"
#include "models/dry.hpp"
#include "models/mixture.hpp"
#include "solver/solver.hpp"
#include "../unit/test_support.hpp"

using namespace granfv;

namespace {
using test::dam_mesh, test::deg, test::set_threads;
const ChuteProfile darmstadt = test::darmstadt_chute();

template <class Model>
std::vector<double> run(const Mesh& mesh, const Model& model, bool active, int threads, long* active_steps = nullptr) {
  set_threads(threads);
  SchemeOptions opt;
  opt.active_set = active;
  std::vector<BoundaryCondition> bc(mesh.boundary_names.size());
  for (std::size_t i = 0; i < bc.size(); ++i)
    bc[i].kind = mesh.boundary_names[i] == "outflow" ? BoundaryKind::outflow : BoundaryKind::wall;
  Solver<Model> s(mesh, darmstadt, model, opt, bc);
  InitialCondition ic;
  ic.kind = "spherical_cap", ic.center = {0.3135, 0.0}, ic.radius = 0.238, ic.offset = 0.178, ic.solid_fraction = 0.61;
  set_initial_state(s, ic);
  for (int k = 0; k < 250; ++k) s.step(1.0);
  if (active_steps) *active_steps = s.active_cell_steps;
  set_threads(2);
  return std::vector<double>(s.cons(0), s.cons(0) + static_cast<std::size_t>(Model::n_cons) * mesh.n_cells);
}
}  // namespace

TEST(Determinism, DryModelIdenticalForThreadsAndActiveSet) {
  const Mesh mesh = dam_mesh();
  DryModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  long active_steps = 0;
  const auto ref = run(mesh, DryModel(p), false, 1);
  EXPECT_EQ(run(mesh, DryModel(p), false, 2), ref);
  EXPECT_EQ(run(mesh, DryModel(p), true, 1), ref);
  EXPECT_EQ(run(mesh, DryModel(p), true, 2, &active_steps), ref);
  // and the active set did skip most of the chute
  EXPECT_LT(active_steps, 0.5 * 250 * mesh.n_cells);
}

TEST(Determinism, MixtureModelIdenticalForThreadsAndActiveSet) {
  const Mesh mesh = dam_mesh();
  MixtureModel::Parameters p;
  p.basal_friction_angle = 24 * deg, p.dilatancy_k1 = 1.0, p.dilatancy_k2 = 0.5;
  const auto ref = run(mesh, MixtureModel(p), false, 1);
  EXPECT_EQ(run(mesh, MixtureModel(p), false, 2), ref);
  EXPECT_EQ(run(mesh, MixtureModel(p), true, 2), ref);
}

namespace {
// A dry horizontal channel fed through its left side by an inflow (prescribed depth and speed)
// or a fixed depth; the right side is an outflow.
std::vector<double> fill_dry_channel(const Mesh& mesh, BoundaryCondition inlet, bool active, double* mass) {
  SchemeOptions opt;
  opt.active_set = active;
  // a fixed depth at rest beside a dry cell at rest passes nothing with the rest-preserving flux
  // (docs/scheme.md): without it the depth difference drives an inflow
  opt.rest_preserving = inlet.kind != BoundaryKind::fixed_depth;
  std::vector<BoundaryCondition> bc;
  for (const auto& name : mesh.boundary_names)
    bc.push_back(name == "inlet" ? inlet : BoundaryCondition{name == "outflow" ? BoundaryKind::outflow : BoundaryKind::wall, {}});
  const ChuteProfile flat({ChuteSegment{4.0, 0.0, 0.0}});
  DryModel::Parameters p;
  p.basal_friction_angle = 10 * deg;
  Solver<DryModel> s(mesh, flat, DryModel(p), opt, bc);
  while (s.time < 0.4) s.step(1.0);
  *mass = test::total_mass(s);
  return std::vector<double>(s.cons(0), s.cons(0) + 3 * static_cast<std::size_t>(mesh.n_cells));
}
}  // namespace

TEST(Determinism, ActiveSetLetsMaterialInThroughInflowAndFixedDepthBoundaries) {
  // material enters a dry mesh only through its boundary: the active set must start there
  const Mesh mesh = test::rectangle(0.0, 4.0, 0.0, 0.5, 0.05, nullptr, {"wall", "outflow", "wall", "inlet"});
  BoundaryCondition inflow{BoundaryKind::inflow, {}};
  inflow.inflow = {0.05, 0.5, 0.0};
  BoundaryCondition fixed{BoundaryKind::fixed_depth, {}};
  fixed.depth = 0.05;
  for (const BoundaryCondition& inlet : {inflow, fixed}) {
    double mass_all = 0.0, mass_active = 0.0;
    const auto all = fill_dry_channel(mesh, inlet, false, &mass_all);
    EXPECT_GT(mass_all, 0.01 * 0.05 * 0.5);  // a front came in (at least 1 cm of channel filled)
    EXPECT_EQ(fill_dry_channel(mesh, inlet, true, &mass_active), all);
  }
}

TEST(Determinism, RestoredStepIsRetakenIdentically) {
  // the step's start is saved only for the cells the last step changed: undoing a step and taking
  // it again gives the same bits as never undoing it
  const Mesh mesh = dam_mesh();
  DryModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  const ChuteProfile& chute = darmstadt;
  auto make = [&] {
    Solver<DryModel> s(mesh, chute, DryModel(p), SchemeOptions{}, test::walls_and_outflow(mesh));
    InitialCondition ic;
    ic.kind = "spherical_cap", ic.center = {0.3135, 0.0}, ic.radius = 0.238, ic.offset = 0.178;
    set_initial_state(s, ic);
    return s;
  };
  Solver<DryModel> straight = make(), undone = make();
  for (int k = 0; k < 120; ++k) {
    straight.step(1.0);
    undone.step(1.0);
    if (k % 40 == 39) {  // undo one step, then take it again
      undone.restore_previous();
      undone.step(1.0);
    }
  }
  EXPECT_EQ(undone.time, straight.time);
  const auto state = [&](const Solver<DryModel>& s) { return std::vector<double>(s.cons(0), s.cons(0) + 3 * static_cast<std::size_t>(mesh.n_cells)); };
  EXPECT_EQ(state(undone), state(straight));
}

namespace {
// The cap of the dam chute and, from just below it (x = 0.5 m) on, a film at rest thinner than
// the dry depth (the residue a passing flow leaves): films far from the flow are frozen until
// the avalanche comes over them.
constexpr double film_from = 0.5;
template <class Model>
std::vector<double> run_with_film(const Mesh& mesh, const Model& model, bool active, bool with_cap, long* active_steps,
                                  double* time) {
  SchemeOptions opt;
  opt.active_set = active;
  Solver<Model> s(mesh, darmstadt, model, opt, test::walls_and_outflow(mesh));
  if (with_cap) {
    InitialCondition ic;
    ic.kind = "spherical_cap", ic.center = {0.3135, 0.0}, ic.radius = 0.238, ic.offset = 0.178, ic.solid_fraction = 0.61;
    set_initial_state(s, ic);
  }
  for (int c = 0; c < mesh.n_cells; ++c)
    if (mesh.centroid_x[c] > film_from) {
      const double P[4] = {opt.dry_depth * (0.3 + 0.2 * std::sin(40 * mesh.centroid_y[c])), 0.0, 0.0, 0.6};
      s.set_primitive(c, P);
    }
  for (int k = 0; k < 250; ++k) s.step(1.0);
  *active_steps = s.active_cell_steps;
  *time = s.time;
  return std::vector<double>(s.cons(0), s.cons(0) + static_cast<std::size_t>(Model::n_cons) * mesh.n_cells);
}
}  // namespace

TEST(Determinism, FrozenFilmsLeftOutChangeNoBit) {
  const Mesh mesh = dam_mesh();
  int film_cells = 0;
  for (int c = 0; c < mesh.n_cells; ++c) film_cells += mesh.centroid_x[c] > film_from;
  DryModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  MixtureModel::Parameters pm;
  pm.basal_friction_angle = 24 * deg, pm.dilatancy_k1 = 1.0, pm.dilatancy_k2 = 0.5;
  long all_steps = 0, active_steps = 0;
  double t_all = 0, t_active = 0;
  const auto dry_all = run_with_film(mesh, DryModel(p), false, true, &all_steps, &t_all);
  EXPECT_EQ(run_with_film(mesh, DryModel(p), true, true, &active_steps, &t_active), dry_all);
  EXPECT_EQ(t_active, t_all);
  // the film's cells were left out: they alone would be computed 250 times without freezing
  EXPECT_LT(active_steps, 250L * film_cells);
  const auto mixture_all = run_with_film(mesh, MixtureModel(pm), false, true, &all_steps, &t_all);
  EXPECT_EQ(run_with_film(mesh, MixtureModel(pm), true, true, &active_steps, &t_active), mixture_all);
  EXPECT_LT(active_steps, 250L * film_cells);
}

TEST(Determinism, StepsOfFilmsAloneAreSetByTheFilmsEdges) {
  // nothing but films at rest: every one is frozen, yet their edges' wave speeds set the step of
  // the all-cells run; the step is taken again with them (frozen_dt_bound), so the times agree
  const Mesh mesh = dam_mesh();
  DryModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  long all_steps = 0, active_steps = 0;
  double t_all = 0, t_active = 0;
  const auto all = run_with_film(mesh, DryModel(p), false, false, &all_steps, &t_all);
  EXPECT_EQ(run_with_film(mesh, DryModel(p), true, false, &active_steps, &t_active), all);
  EXPECT_EQ(t_active, t_all);
  EXPECT_LT(t_all, 250.0);  // the films' edges did limit the step below dt_max = 1 s
}

TEST(Determinism, ASolverOnASubMeshGivesItsInnerCellsTheWholeMeshsBits) {
  // What a rank holding only its region would compute (docs/distributed.md, "What is not
  // built"): the part of the mesh left of x = 0.55 m, renumbered, its cut edges walls, the cut
  // through the released cap (its centre at 0.5 m), so the walls reflect the flow. A step
  // reads 9 rings of cells at most (halo_depth_for(2)), so after K steps every cell farther
  // than 9 K rings from the cut must hold the whole mesh's bits: the numbering changes none.
  const Mesh mesh = test::rectangle(0.0, 1.915, -0.55, 0.55, 0.008, [](double x, double y) {
    return std::max(0.0, 0.02 - 4.0 * ((x - 0.9) * (x - 0.9) + y * y));  // a bump the flow meets
  });
  std::vector<unsigned char> keep(mesh.n_cells);
  for (int c = 0; c < mesh.n_cells; ++c) keep[c] = mesh.centroid_x[c] < 0.55;
  const SubMesh part = sub_mesh(mesh, keep, "cut");
  ASSERT_EQ(part.mesh.boundary_names.back(), "cut");
  DryModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  const auto start = [&](const Mesh& m) {
    Solver<DryModel> s(m, darmstadt, DryModel(p), SchemeOptions{}, test::walls(m));
    InitialCondition ic;
    ic.kind = "spherical_cap", ic.center = {0.5, 0.0}, ic.radius = 0.3, ic.offset = 0.178;
    set_initial_state(s, ic);
    return s;
  };
  Solver<DryModel> whole = start(mesh), local = start(part.mesh);
  // one step length for both (below either's stability bound: the bound is a minimum over
  // different edges)
  Solver<DryModel> probe = start(mesh);
  const double dt = 0.5 * probe.step(1.0);
  constexpr int steps = 4;
  for (int k = 0; k < steps; ++k) {
    ASSERT_EQ(whole.step(dt), dt);
    ASSERT_EQ(local.step(dt), dt);
  }
  // rings from the cut, over the part's cells
  const int n = part.mesh.n_cells, cut = static_cast<int>(part.mesh.boundary_names.size()) - 1;
  std::vector<int> ring(n, -1), front;
  for (int c = 0; c < n; ++c)
    for (const int e : part.mesh.cell_edges[c])
      if (part.mesh.edge_boundary[e] == cut && ring[c] < 0) ring[c] = 0, front.push_back(c);
  ASSERT_FALSE(front.empty());
  for (std::size_t k = 0; k < front.size(); ++k)
    for (const int nb : part.mesh.cell_neighbors[front[k]])
      if (nb >= 0 && ring[nb] < 0) ring[nb] = ring[front[k]] + 1, front.push_back(nb);
  int compared = 0, moved = 0, near_cut_differ = 0;
  for (int c = 0; c < n; ++c) {
    if (ring[c] <= 9 * steps) {
      near_cut_differ += local.cons(1)[c] != whole.cons(1)[part.cell[c]];
      continue;
    }
    ++compared;
    const int g = part.cell[c];
    moved += whole.cons(1)[g] != 0.0;
    for (int v = 0; v < DryModel::n_cons; ++v)
      ASSERT_EQ(local.cons(v)[c], whole.cons(v)[g]) << "cell " << c << " (whole mesh " << g << "), component " << v;
  }
  EXPECT_GT(compared, n / 2);
  EXPECT_GT(moved, 500);           // the cap flows: the comparison sees moving material
  EXPECT_GT(near_cut_differ, 100);  // and the walls do change the cells near the cut
}
