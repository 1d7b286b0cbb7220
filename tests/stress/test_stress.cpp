// The stress suite (docs/stability.md): the cases where depth-averaged schemes break, each a
// scene in scenes/stress (run here on coarser meshes and shorter times; GRANFV_STRESS_FULL=1, or
// tools/stress, runs the scenes as shipped). Every step is watched: no negative depth, no NaN,
// mass conserved with the boundary fluxes, speeds within the stated physical bound, the time step
// within a stated factor of the bulk flow's CFL step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>

#include "app/simulation.hpp"
#include "io/scene.hpp"
#include "models/dry.hpp"
#include "models/mixture.hpp"
#include "solver/solver.hpp"
#include "../unit/test_support.hpp"

using namespace granfv;

namespace {

using test::deg;
constexpr double g = 9.81;

bool full_size() { return std::getenv("GRANFV_STRESS_FULL") != nullptr; }

// A stress scene; the reduced run's mesh parameters replace the scene's unless full_size().
// GRANFV_STRESS_TIME_LEVELS=N runs the dry scenes with N levels of local time steps,
// GRANFV_STRESS_TIME_INTEGRATOR=NAME every scene with that integrator (docs/stability.md).
Scene stress_scene(const std::string& name, const GeoParameters& reduced = {}) {
  Scene sc = read_scene(test::source_path("scenes/stress/" + name + ".toml"));
  if (const char* levels = std::getenv("GRANFV_STRESS_TIME_LEVELS"); levels && sc.model == "dry")
    sc.numerics.time_levels = std::atoi(levels);
  if (const char* integrator = std::getenv("GRANFV_STRESS_TIME_INTEGRATOR")) {
    bool found = false;
    for (TimeIntegrator t : {TimeIntegrator::euler, TimeIntegrator::ssp_rk2, TimeIntegrator::ssp_rk3,
                             TimeIntegrator::ssp_rk32, TimeIntegrator::ssp_rk42})
      if (std::string(integrator) == to_string(t)) sc.numerics.time_integrator = t, found = true;
    if (!found) throw std::invalid_argument(std::string("GRANFV_STRESS_TIME_INTEGRATOR: no integrator ") + integrator);
  }
  if (!full_size())
    for (const auto& [key, value] : reduced) {
      bool found = false;
      for (auto& p : sc.geo_parameters)
        if (p.first == key) p.second = value, found = true;
      if (!found) sc.geo_parameters.emplace_back(key, value);
    }
  return sc;
}

double end_time(const Scene& sc, double reduced) { return full_size() ? sc.end_time : reduced; }

template <class Model>
Model model_of(const Scene& sc) {
  return sc.model_of<Model>();
}

// A scene's mesh and solver, in its initial state.
template <class Model = DryModel>
struct Case {
  Mesh mesh;
  std::unique_ptr<Solver<Model>> solver;
  explicit Case(const Scene& sc) : mesh(load_scene_mesh(sc)) {
    solver = std::make_unique<Solver<Model>>(mesh, ChuteProfile(sc.chute, sc.chute_x_start), model_of<Model>(sc), sc.numerics,
                                             boundary_conditions(sc, mesh));
    set_initial_state(*solver, sc.initial);
  }
};

struct Limits {
  double speed = INFINITY;   // a physical bound on |u|
  double dt_ratio = 0;       // dt >= dt_ratio * the CFL step of the bulk (cells deeper than bulk_depth)
  double bulk_depth = 1e-3;
};

struct Watch {
  double min_depth = INFINITY, max_speed = 0, min_dt_ratio = INFINITY, mass_error = 0;
};

// Runs to t_end, checking every step; each_step (optional) sees the solver after each step.
template <class Model>
Watch run_watched(Solver<Model>& s, double t_end, const Limits& lim = {},
                  const std::function<void(const Solver<Model>&)>& each_step = nullptr) {
  const Mesh& m = s.mesh();
  auto mass = [&] { return test::total_mass(s); };
  const double mass0 = mass(), outflow0 = s.boundary_outflow;
  Watch w;
  while (s.time < t_end * (1 - 1e-14)) {
    double bulk_dt = INFINITY;
    if (lim.dt_ratio > 0)
      for (int c = 0; c < m.n_cells; ++c) {
        double P[Model::n_prim];
        s.primitive(c, P);
        if (P[0] <= lim.bulk_depth) continue;
        const double speed = std::hypot(P[1], P[2]) + s.model().celerity(P, s.slope(c).cos_zeta);
        bulk_dt = std::min(bulk_dt, s.options().cfl * m.inradius[c] / speed);
      }
    const double remaining = t_end - s.time;
    const double dt = s.step(remaining);
    if (dt < remaining && std::isfinite(bulk_dt)) w.min_dt_ratio = std::min(w.min_dt_ratio, dt / bulk_dt);
    for (int c = 0; c < m.n_cells; ++c) {
      double P[Model::n_prim];
      s.primitive(c, P);
      for (int v = 0; v < Model::n_cons; ++v)
        if (!std::isfinite(s.cons(v)[c])) ADD_FAILURE() << "non-finite state in cell " << c << " at t = " << s.time;
      w.min_depth = std::min(w.min_depth, s.depth(c));
      w.max_speed = std::max(w.max_speed, std::hypot(P[1], P[2]));
    }
    if (each_step) each_step(s);
  }
  w.mass_error = std::abs(mass() + (s.boundary_outflow - outflow0) - mass0) / mass0;
  EXPECT_GE(w.min_depth, 0.0);
  EXPECT_LE(w.max_speed, lim.speed);
  if (lim.dt_ratio > 0) EXPECT_GE(w.min_dt_ratio, lim.dt_ratio);
  EXPECT_LT(w.mass_error, 1e-12);
  return w;
}

// Runs 10 s and checks that nothing moved: momentum exactly 0 and the depth bit for bit.
void expect_exactly_at_rest_for_10_seconds(Solver<DryModel>& s) {
  const std::vector<double> h0(s.cons(0), s.cons(0) + s.n_cells());
  run_watched(s, 10.0);
  for (int k = 0; k < s.n_cells(); ++k) {
    ASSERT_EQ(s.cons(1)[k], 0.0) << k;
    ASSERT_EQ(s.cons(2)[k], 0.0) << k;
    ASSERT_EQ(s.cons(0)[k], h0[k]) << k;
  }
}

// Prandtl-Meyer function of the shallow-water equations (docs/stability.md, "The theory"), radians.
double prandtl_meyer(double F) { return std::sqrt(3.0) * std::atan(std::sqrt((F * F - 1) / 3)) - std::atan(std::sqrt(F * F - 1)); }

}  // namespace

// 1. A vertical-faced step higher than the flow.
TEST(Stress, StreamHitsABlockHigherThanItselfWithin275MetresPerSecond) {
  // bound: |u0| + sqrt(2 g (h0 + b_max)) = 1.5 + sqrt(2 g 0.08) = 2.753 m/s (flat, frictionless)
  const double bound = 1.5 + std::sqrt(2 * g * (0.02 + 0.06));
  for (const char* name : {"step_block", "step_block_steep"}) {
    const Scene sc = stress_scene(name, {{"size_far", 0.02}, {"size_near", 0.008}});
    Case c(sc);
    const Watch w = run_watched(*c.solver, end_time(sc, std::string(name) == "step_block" ? 0.3 : 0.08), {bound});
    RecordProperty(std::string(name) + "_max_speed", std::to_string(w.max_speed));
    EXPECT_GT(w.max_speed, 1.5) << name;  // the stream did move
  }
}

// 2. Dry islands: a lake over an obstacle that pierces it, and a granular layer at rest against it.
TEST(Stress, LakeAroundAnEmergedBlockStaysExact) {
  const Scene sc = stress_scene("dry_island", {{"size_far", 0.02}, {"size_near", 0.008}});
  Case c(sc);
  Solver<DryModel>& s = *c.solver;
  const std::vector<double> h0(s.cons(0), s.cons(0) + s.n_cells());
  int dry = 0;
  for (double h : h0) dry += h == 0.0;
  ASSERT_GT(dry, 5);  // the block's top
  run_watched(s, end_time(sc, 0.5));
  double dh = 0, q = 0;
  for (int k = 0; k < s.n_cells(); ++k) {
    dh = std::max(dh, std::abs(s.cons(0)[k] - h0[k]));
    q = std::max(q, std::hypot(s.cons(1)[k], s.cons(2)[k]));
  }
  EXPECT_LT(dh, 1e-13);
  EXPECT_LT(q, 1e-13);
}

// 2 and 6. A layer below its friction angle, around and against the block, for 10 s.
TEST(Stress, GranularLayerAgainstABlockStaysExactlyAtRestFor10Seconds) {
  const Scene sc = stress_scene("heap_against_block", {{"size_far", 0.03}, {"size_near", 0.01}});
  Case c(sc);
  expect_exactly_at_rest_for_10_seconds(*c.solver);
}

// 6. A heap with a sloping surface, below its friction angle, for 10 s.
TEST(Stress, HeapBelowItsFrictionAngleStaysExactlyAtRestFor10Seconds) {
  const Scene sc = stress_scene("heap_cap", {{"size_far", 0.03}});
  Case c(sc);
  const std::vector<double> h0(c.solver->cons(0), c.solver->cons(0) + c.mesh.n_cells);
  expect_exactly_at_rest_for_10_seconds(*c.solver);
  // without numerics.rest_preserving the central-upwind diffusion moves the resting heap's mass
  Scene naive_scene = sc;
  naive_scene.numerics.rest_preserving = false;
  Case naive(naive_scene);
  run_watched(*naive.solver, 2.0);
  double moved = 0;
  for (int k = 0; k < c.mesh.n_cells; ++k) moved = std::max(moved, std::abs(naive.solver->cons(0)[k] - h0[k]));
  RecordProperty("naive_depth_change", std::to_string(moved));
  EXPECT_GT(moved, 1e-4);
}

// 3. Vacuum behind obstacles at high Froude number.
TEST(Stress, GrainFreeRegionBehindABlockStaysEmptyWithoutOvershoot) {
  const Scene sc = stress_scene("vacuum_block", {{"size_far", 0.01}, {"size_near", 0.004}});
  Case c(sc);
  Solver<DryModel>& s = *c.solver;
  const double h0 = 0.01, u0 = 0.9, F = u0 / std::sqrt(g * std::cos(30 * deg) * h0);
  // behind a corner the flow turns at most nu(inf) - nu(F) (docs/stability.md): the region behind
  // the block within that angle of its rear corners receives no grains
  const double turn = M_PI / 2 * (std::sqrt(3.0) - 1) - prandtl_meyer(F);
  EXPECT_NEAR(turn / deg, 34.2, 0.5);
  const double half = 0.05 + 0.002, x_back = 0.5 + half;  // footprint half-width, rear edge
  const double apex = half / std::tan(turn);              // the empty triangle's length
  run_watched(s, end_time(sc, 0.6), {u0 + std::sqrt(2 * g * std::cos(30 * deg) * (h0 + 0.1))});
  const Mesh& m = c.mesh;
  double lee_max = 0, side_max = 0;
  int lee_cells = 0;
  for (int k = 0; k < m.n_cells; ++k) {
    const double x = m.centroid_x[k], y = std::abs(m.centroid_y[k]), h = s.depth(k);
    // inside the empty triangle, kept one refined cell (4 mm) off its edges
    if (x > x_back + 0.004 && y < half * (1 - (x - x_back) / apex) - 0.004) lee_max = std::max(lee_max, h), ++lee_cells;
    // the flow along the block's sides: the upstream state of the expansion into the lee
    if (x > 0.5 - half && x < x_back && y > half && y < half + 0.05) side_max = std::max(side_max, h);
  }
  ASSERT_GT(lee_cells, 20);
  // no more than a film: 1.3e-5 m measured (0.13 % of h0, left by the front's passage; with
  // tan delta = tan zeta a film at rest stays where it is)
  EXPECT_LT(lee_max, 2e-3 * h0);
  RecordProperty("lee_max", std::to_string(lee_max));
  double wake_max = 0;       // no overshoot at the vacuum's edge: the expansion stays below its source
  for (int k = 0; k < m.n_cells; ++k)
    if (m.centroid_x[k] > x_back && m.centroid_x[k] < x_back + 0.15 && std::abs(m.centroid_y[k]) < half + 0.02)
      wake_max = std::max(wake_max, s.depth(k));
  EXPECT_LE(wake_max, side_max);
}

TEST(Stress, FlowPastAWedgeAtHighFroudeStaysPositive) {
  const Scene sc = stress_scene("vacuum_wedge", {{"size_far", 0.015}, {"size_near", 0.005}});
  Case c(sc);
  run_watched(*c.solver, end_time(sc, 0.5), {0.9 + std::sqrt(2 * g * std::cos(30 * deg) * (0.01 + 0.1))});
}

// 4. Thin layers with finite momenta on a steep slope.
TEST(Stress, ThinLayersWithFiniteMomentaNeitherBlowUpNorCollapseTheTimeStep) {
  const Mesh mesh = test::rectangle(0, 1, 0, 0.2, 0.01, nullptr, {"wall", "outflow", "wall", "wall"});
  DryModel::Parameters p;
  p.basal_friction_angle = 30 * deg;
  const ChuteProfile plane({ChuteSegment{1.0, 40 * deg, 40 * deg}});
  const std::vector<BoundaryCondition> bc = test::walls_and_outflow(mesh);
  auto run = [&](double dry_depth, double desingularisation_depth, double dt_ratio) {
    SchemeOptions opt;
    opt.dry_depth = dry_depth;
    opt.desingularisation_depth = desingularisation_depth;
    Solver<DryModel> s(mesh, plane, DryModel(p), opt, bc);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0, 1);
    for (int c = 0; c < mesh.n_cells; ++c) {
      // the bulk: 5 cm at 2 m/s in the upper 30 cm; elsewhere films of 1e-12 to 1e-6 m at up to 50 m/s
      const bool bulk = mesh.centroid_x[c] < 0.3;
      const double h = bulk ? 0.05 : std::pow(10.0, -12 + 6 * unit(rng));
      const double P[3] = {h, bulk ? 2.0 : 100 * (unit(rng) - 0.5), bulk ? 0.0 : 100 * (unit(rng) - 0.5)};
      s.set_primitive(c, P);
    }
    return run_watched(s, 0.2, {INFINITY, dt_ratio});
  };
  // the step may not fall below half the bulk's CFL step (measured: 0.99 of it)
  const SchemeOptions d;
  const Watch w = run(d.dry_depth, d.desingularisation_depth, 0.5);
  RecordProperty("min_dt_ratio", std::to_string(w.min_dt_ratio));
  // without the desingularised velocity (eps = 1e-5 m) and the dry depth the films keep their
  // 50 m/s and set the step: the safeguards matter
  const Watch naive = run(0.0, 1e-300, 1e-300);
  RecordProperty("naive_min_dt_ratio", std::to_string(naive.min_dt_ratio));
  EXPECT_LT(naive.min_dt_ratio, 0.2);
}

// 5. Extreme dam breaks on the 40 degree incline and over the transition.
TEST(Stress, DamBreaksWithRatioOneMillionAndOntoDryBed) {
  for (const char* name : {"dam_break_ratio", "dam_break_dry"}) {
    const Scene sc = stress_scene(name, {{"size_far", 0.02}});
    Case c(sc);
    // frictionless: at most the dam break's 2 sqrt(g h0) plus the free fall over the chute's
    // drop from the release (X from 0 to 1.08 m: 0.9335 sin 40 + the arc's 0.05 m)
    const double drop = 0.9335 * std::sin(40 * deg) + 0.06;
    const Watch w = run_watched(*c.solver, end_time(sc, 0.5), {2 * std::sqrt(g * 0.1) + std::sqrt(2 * g * drop)});
    EXPECT_GT(w.max_speed, 1.0) << name;
  }
}

// 6. Deceleration never reversing the flow: Friction.UniformLayerStopsAtTheExactTimeWithoutReversing
// (tests/verification) checks it step by step on the layer of docs/stability.md.

// 7. Lift-off over a convex bend.
TEST(Stress, LiftOffOverAConvexBendStaysFiniteAndPositive) {
  const Scene sc = stress_scene("lift_off", {{"size_far", 0.02}});
  Case c(sc);
  double most_negative = 0;  // min over cells and steps of g cos zeta + kappa u²
  const double drop = 0.3 * (1 - std::cos(40 * deg)) / (40 * deg) + 0.8 * std::sin(40 * deg);  // arc + plane
  run_watched<DryModel>(*c.solver, end_time(sc, 0.4), {3.0 + std::sqrt(2 * g * (drop + 0.01))}, [&](const Solver<DryModel>& s) {
    for (int k = 0; k < s.n_cells(); ++k) {
      if (s.depth(k) < 1e-4) continue;
      double P[3];
      s.primitive(k, P);
      const auto& sl = s.slope(k);
      most_negative = std::min(most_negative, g * sl.cos_zeta + sl.kappa * (P[1] * P[1] + P[2] * P[2]));
    }
  });
  EXPECT_LT(most_negative, -1.0);  // the case does lift off
}

// 8. Mixture extremes: liquefaction, strong dilatancy, phi near its bounds, permeability 1e-12..1e-4.
TEST(Stress, MixtureExtremesKeepTheSolidFractionInsideItsBounds) {
  struct Variation {
    const char* what;
    double permeability, k1, phi;
  };
  const Variation variations[] = {{"tight, near liquefaction", 1e-12, 1.0, 0.45},
                                  {"open", 1e-4, 1.0, 0.6},
                                  {"strong dilatancy, dense", 1e-8, 50.0, 0.70},
                                  {"phi near 0", 1e-8, 1.0, 0.02},
                                  {"phi near 1", 1e-8, 1.0, 0.98}};
  for (const auto& v : variations) {
    Scene sc = stress_scene("mixture_extremes", {{"size_far", 0.02}});
    sc.parameters_of<MixtureModel>().permeability = v.permeability;
    sc.parameters_of<MixtureModel>().dilatancy_k1 = v.k1;
    sc.initial.solid_fraction = v.phi;
    Case<MixtureModel> c(sc);
    double phi_min = 1, phi_max = 0, p_bed_max = 0, tan_psi_max = 0;
    bool finite = true;
    run_watched<MixtureModel>(*c.solver, end_time(sc, 0.4), {}, [&](const Solver<MixtureModel>& s) {
      for (int k = 0; k < s.n_cells(); ++k) {
        if (s.cons(0)[k] <= 0) continue;
        double P[4], out[5];
        s.primitive(k, P);
        s.model().outputs(P, s.slope(k), out);
        phi_min = std::min(phi_min, P[3]);
        phi_max = std::max(phi_max, P[3]);
        for (double o : out) finite = finite && std::isfinite(o);
        p_bed_max = std::max(p_bed_max, out[1]);
        tan_psi_max = std::max(tan_psi_max, out[4]);
      }
    });
    EXPECT_GT(phi_min, 0.0) << v.what;
    EXPECT_LT(phi_max, 1.0) << v.what;
    EXPECT_TRUE(finite) << v.what;
    EXPECT_GT(p_bed_max, 0.0) << v.what;
    // the strong dilatancy does drive delta + psi towards 90 degrees
    if (v.k1 > 10) EXPECT_GT(sc.parameters_of<MixtureModel>().basal_friction_angle + std::atan(tan_psi_max), 80 * deg) << v.what;
  }
}

// 9. Bad meshes that are still valid.
TEST(Stress, DamBreakOnSliversGradedAndAnisotropicMeshesIsStable) {
  for (const double kind : {0.0, 1.0, 2.0}) {
    Scene sc = stress_scene("bad_mesh");
    for (auto& p : sc.geo_parameters)
      if (p.first == "mesh_kind") p.second = kind;
    Case c(sc);
    // Ritter: no speed above 2 sqrt(g h0)
    const Watch w = run_watched(*c.solver, sc.end_time, {2 * std::sqrt(g * 0.1)});
    EXPECT_GT(w.max_speed, 1.0) << "mesh_kind " << kind;
  }
}

// 10. An oblique shock at a wedge: angle and depth ratio against theory (docs/stability.md).
TEST(Stress, ObliqueShockAtAWedgeStandsAtTheTheoreticalAngle) {
  const double h1 = 0.01, F1 = 3.0;
  for (const double theta_deg : {10.0, 20.0}) {
    Scene sc = stress_scene("oblique_shock", {{"size_far", 0.012}, {"size_near", 0.004}});
    for (auto& p : sc.geo_parameters)
      if (p.first == "wedge_half_angle") p.second = theta_deg;
    Case c(sc);
    const double u1 = F1 * std::sqrt(g * h1);  // horizontal chute
    run_watched(*c.solver, end_time(sc, 0.9), {u1 + std::sqrt(2 * g * (h1 + 0.1))});
    // theory: the weak shock, tan(beta - theta) = tan(beta) h1/h2, h2/h1 = (sqrt(1 + 8 Fn²) - 1)/2
    const double theta = theta_deg * deg;
    auto ratio = [&](double beta) { return (std::sqrt(1 + 8 * std::pow(F1 * std::sin(beta), 2)) - 1) / 2; };
    double lo = std::asin(1 / F1) + 1e-9, hi = lo + 0.5;  // the weak branch lies just above the Mach angle
    auto residual = [&](double beta) { return std::tan(beta - theta) - std::tan(beta) / ratio(beta); };
    for (int k = 0; k < 200; ++k) ((residual(0.5 * (lo + hi)) < 0) ? lo : hi) = 0.5 * (lo + hi);
    const double beta = 0.5 * (lo + hi), h2 = h1 * ratio(beta);
    // measured: per station x - apex = d in [0.04, 0.14] m on both sides, the outermost cell
    // deeper than (h1 + h2)/2; beta from the least-squares line through the apex
    const Mesh& m = c.mesh;
    // the wall the flow meets is the footprint: the top triangle offset by the 2 mm ramps, whose
    // mitred apex lies 2 mm / sin(theta) upslope of the top's
    const double apex = 0.3 - 0.002 / std::sin(theta), threshold = 0.5 * (h1 + h2);
    double syd = 0, sdd = 0, h2_sum = 0;
    int h2_n = 0;
    for (int side : {-1, 1})
      for (double d = 0.04; d <= 0.14 + 1e-9; d += 0.01) {
        double y_shock = 0;
        for (int k = 0; k < m.n_cells; ++k) {
          const double x = m.centroid_x[k] - apex, y = side * m.centroid_y[k];
          if (std::abs(x - d) > 0.005 || y < x * std::tan(theta) + 0.006) continue;
          const double h = c.solver->depth(k);
          if (h > threshold) y_shock = std::max(y_shock, y);
          // between the wall and the shock, away from both: the shocked state
          if (y < x * std::tan(theta) + 0.5 * x * (std::tan(beta) - std::tan(theta))) h2_sum += h, ++h2_n;
        }
        syd += y_shock * d, sdd += d * d;
      }
    const double measured = std::atan(syd / sdd);
    RecordProperty("beta_" + std::to_string(int(theta_deg)), std::to_string(measured / deg));
    EXPECT_NEAR(measured / deg, beta / deg, 1.5) << "half-angle " << theta_deg;
    ASSERT_GT(h2_n, 10);
    RecordProperty("ratio_" + std::to_string(int(theta_deg)), std::to_string(h2_sum / h2_n / h1) + " theory " + std::to_string(h2 / h1));
    EXPECT_NEAR(h2_sum / h2_n / h1, h2 / h1, 0.05 * h2 / h1) << "half-angle " << theta_deg << ", theory beta " << beta / deg;
  }
}
