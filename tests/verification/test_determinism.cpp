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
constexpr double deg = M_PI / 180;
void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  (void)n;  // a build without OpenMP runs one thread whatever is asked
#endif
}
const ChuteProfile darmstadt({ChuteSegment{0.9335, 40 * deg, 40 * deg}, ChuteSegment{0.1465, 40 * deg, 0.0},
                              ChuteSegment{0.835, 0.0, 0.0}});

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

// the dam chute, coarse: wet/dry fronts, the obstacle, partially flooded cells
Mesh dam_mesh() {
  return build_mesh(mesh_geo(test::source_path("geo/chute_dam.geo"), {{"size_far", 0.03}, {"size_near", 0.008}}));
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
