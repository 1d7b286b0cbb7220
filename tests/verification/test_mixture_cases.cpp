// The mixture model through the solver: its limits (dry grains, shallow water with drag),
// conservation of m, the dilatancy budget of m_s, and bounds on phi.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "app/simulation.hpp"
#include "models/dry.hpp"
#include "models/mixture.hpp"
#include "solver/solver.hpp"
#include "../unit/test_support.hpp"

using namespace granfv;

namespace {
using test::deg;
using test::walls;
MixtureModel::Parameters table1() {
  MixtureModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  p.solid_density = 2700, p.fluid_density = 1100, p.critical_solid_fraction = 0.64;
  p.permeability = 1e-8, p.fluid_viscosity = 0.01, p.drag_coefficient = 50;
  p.dilatancy_k1 = 2.0, p.dilatancy_k2 = 0.5;
  return p;
}
const ChuteProfile incline({ChuteSegment{0.6, 40 * deg, 40 * deg}, ChuteSegment{0.3, 40 * deg, 0.0}, ChuteSegment{1.0, 0.0, 0.0}});
}  // namespace

TEST(MixtureLimits, WithoutFluidItReproducesTheDryModel) {
  // rho_f~ = 0, k1 = 0, k_fb = 0, phi = 1: the mixture is the dry model times rho_s~; with the
  // rest-preserving flux and without it (without, a subnormal film's 1/m overflowed and the
  // drag's 0 * inf stopped the mixture at step 6 with NaN momenta).
  // Without the rest-preserving flux the two agree to round-off, step by step. With it, the
  // result is not continuous in the data: the flux switches where both sides are exactly at rest,
  // and the cap's rear rim starts held by friction (its surface slope outweighs the chute's), so a
  // rim cell a round-off apart moves or stays and lets a film into its dry neighbour or not (the
  // dry model alone, its release 1e-14 higher, differs by 2.6e-4 of the depth after 50 steps).
  // There the mixture must be as close to the dry model as the dry model is to itself so
  // perturbed, within a factor 10.
  for (const bool rest_preserving : {true, false}) {
    const Mesh mesh = test::rectangle(0, 1.9, -0.3, 0.3, 0.03);
    DryModel::Parameters dp;
    dp.basal_friction_angle = 24 * deg;
    auto mp = table1();
    mp.fluid_density = 0.0, mp.dilatancy_k1 = 0.0, mp.drag_coefficient = 0.0;
    SchemeOptions options;
    options.rest_preserving = rest_preserving;
    Solver<DryModel> dry(mesh, incline, DryModel(dp), options, walls(mesh));
    Solver<DryModel> perturbed(mesh, incline, DryModel(dp), options, walls(mesh));
    Solver<MixtureModel> mix(mesh, incline, MixtureModel(mp), options, walls(mesh));
    InitialCondition ic;
    ic.kind = "spherical_cap";
    ic.center = {0.3, 0.0}, ic.radius = 0.238, ic.offset = 0.178;
    ic.solid_fraction = 1.0;
    set_initial_state(dry, ic);
    set_initial_state(mix, ic);
    ic.offset *= 1.0 + 1e-14;
    set_initial_state(perturbed, ic);
    for (int k = 0; k < 300; ++k) {
      const double dt = dry.step(1.0);
      const double dt2 = mix.step(dt);
      perturbed.step(dt);
      if (!rest_preserving) ASSERT_NEAR(dt2, dt, 1e-12 * dt) << "step " << k;
    }
    double diff = 0, conditioning = 0, hmax = 0;
    for (int c = 0; c < mesh.n_cells; ++c) {
      diff = std::max(diff, std::abs(mix.depth(c) - dry.depth(c)));
      conditioning = std::max(conditioning, std::abs(perturbed.depth(c) - dry.depth(c)));
      hmax = std::max(hmax, dry.depth(c));
    }
    EXPECT_GT(dry.time, 0.3);
    if (rest_preserving) {
      EXPECT_GT(conditioning, 1e-6 * hmax) << "the rest-preserving run is continuous in its data here: assert round-off";
      EXPECT_LT(diff, 10 * conditioning);
    } else {
      EXPECT_LT(diff, 1e-10 * hmax);
    }
  }
}

TEST(MixtureLimits, EqualDensitiesGiveShallowWaterWithLinearDrag) {
  // rho_s~ = rho_f~, k1 = 0: no grain load, no friction; a uniform layer on a 20 degree slope
  // accelerates as m du/dt = m g sin(zeta) - k_fb (1 - phi) u (paper eq. 6):
  // u(t) = u_inf + (u0 - u_inf) exp(-t/tau), tau = m / (k_fb (1 - phi)), u_inf = g sin(zeta) tau
  const Mesh mesh = test::rectangle(0, 1, 0, 0.2, 0.05, nullptr, {"wall", "outflow", "wall", "outflow"});
  auto mp = table1();
  mp.fluid_density = mp.solid_density = 1500, mp.dilatancy_k1 = 0.0, mp.drag_coefficient = 400;
  std::vector<BoundaryCondition> bc(mesh.boundary_names.size());
  for (std::size_t i = 0; i < bc.size(); ++i)
    bc[i].kind = mesh.boundary_names[i] == "outflow" ? BoundaryKind::outflow : BoundaryKind::wall;
  const ChuteProfile slope({ChuteSegment{10.0, 20 * deg, 20 * deg}});
  Solver<MixtureModel> s(mesh, slope, MixtureModel(mp), SchemeOptions{}, bc);
  InitialCondition ic;
  ic.kind = "uniform", ic.depth = 0.1, ic.velocity = {0.5, 0.0}, ic.solid_fraction = 0.6;
  set_initial_state(s, ic);
  while (s.time < 1.0) s.step(1.0 - s.time);
  const double m = 1500 * 0.1, tau = m / (400 * 0.4), u_inf = 9.81 * std::sin(20 * deg) * tau;
  const double exact = u_inf + (0.5 - u_inf) * std::exp(-1.0 / tau);
  double P[4];
  s.primitive(mesh.n_cells / 2, P);
  EXPECT_NEAR(P[1], exact, 2e-3 * exact);  // implicit drag per stage: first order in dt
  EXPECT_NEAR(P[0], 0.1, 1e-12);
}

TEST(MixtureConservation, MassExactSolidMassByTheDilatancyBudgetPhiBounded) {
  const Mesh mesh = test::rectangle(0, 1.9, -0.3, 0.3, 0.03);
  Solver<MixtureModel> s(mesh, incline, MixtureModel(table1()), SchemeOptions{}, walls(mesh));
  InitialCondition ic;
  ic.kind = "spherical_cap";
  ic.center = {0.3, 0.0}, ic.radius = 0.238, ic.offset = 0.178;
  ic.solid_fraction = 0.58;  // loose: contracts under shear
  set_initial_state(s, ic);
  auto total = [&](int v) {
    double t = 0;
    for (int c = 0; c < mesh.n_cells; ++c) t += s.cons(v)[c] * mesh.area[c];
    return t;
  };
  const double m0 = total(0), ms0 = total(1);
  double phi_min = 1, phi_max = 0;
  while (s.time < 0.8) {
    s.step(0.8 - s.time);
    for (int c = 0; c < mesh.n_cells; ++c) {
      if (s.cons(0)[c] <= 0) continue;
      const double phi = s.model().solid_fraction(s.cons(0)[c], s.cons(1)[c]);
      phi_min = std::min(phi_min, phi), phi_max = std::max(phi_max, phi);
    }
  }
  EXPECT_LT(std::abs(total(0) - m0) / m0, 1e-12);
  EXPECT_GT(std::abs(s.fraction_source), 1e-4 * ms0);  // dilatancy did act
  EXPECT_LT(std::abs(total(1) - ms0 - s.fraction_source) / ms0, 1e-12);
  EXPECT_GT(phi_min, 0.0);
  EXPECT_LT(phi_max, 1.0);
  EXPECT_GT(phi_max, 0.58);  // contraction raised phi somewhere
}

TEST(MixtureLimits, LakeAtRestOverAnEmergedBumpStaysExact) {
  // uniform phi: rho is the same everywhere, and the well-balanced bed source cancels the
  // pressure flux as for the dry model, across the shoreline too
  const auto& bump = test::island_bump;
  const Mesh mesh = test::rectangle(0, 1, 0, 1, 0.04, bump);
  auto p = table1();
  Solver<MixtureModel> s(mesh, ChuteProfile(), MixtureModel(p), SchemeOptions{}, walls(mesh));
  InitialCondition ic;
  ic.kind = "lake", ic.level = 0.2, ic.solid_fraction = 0.6;
  set_initial_state(s, ic);
  std::vector<double> m0(s.cons(0), s.cons(0) + mesh.n_cells), ms0(s.cons(1), s.cons(1) + mesh.n_cells);
  for (int k = 0; k < 1000; ++k) s.step(1.0);
  double dm = 0, dms = 0, q = 0;
  for (int c = 0; c < mesh.n_cells; ++c) {
    dm = std::max(dm, std::abs(s.cons(0)[c] - m0[c]));
    dms = std::max(dms, std::abs(s.cons(1)[c] - ms0[c]));
    q = std::max(q, std::hypot(s.cons(2)[c], s.cons(3)[c]));
  }
  const double m_scale = 2000 * 0.2;  // rho h
  EXPECT_LT(dm, 1e-13 * m_scale);
  EXPECT_LT(dms, 1e-13 * m_scale);
  EXPECT_LT(q, 1e-13 * m_scale);
}

namespace {
// A layer of depth 0.1 m over a flat bed with u = U0 profile(y), v = 0, walls at y = 0 and
// W = 0.4 m, transmissive ends at x = 0 and 1.6 m; no friction or drag (equal densities,
// k1 = 0, k_fb = 0), mixture viscosity mu_m; run to `time`. The ends' disturbances (at
// sqrt(g h) ~ 1 m/s) do not reach 0.6 < x < 1 by 0.5 s: the checks look there only.
constexpr double layer_width = 0.4, layer_speed = 0.01;
Solver<MixtureModel> sheared_layer(const Mesh& mesh, double viscosity, double time, double (*profile)(double)) {
  auto mp = table1();
  mp.fluid_density = mp.solid_density = 1500, mp.dilatancy_k1 = 0.0, mp.drag_coefficient = 0.0;
  mp.basal_friction_angle = 0.0, mp.mixture_viscosity = viscosity;
  Solver<MixtureModel> s(mesh, ChuteProfile(), MixtureModel(mp), SchemeOptions{}, test::walls_and_outflow(mesh));
  for (int c = 0; c < mesh.n_cells; ++c) {
    const double P[4] = {0.1, layer_speed * profile(mesh.centroid_y[c]), 0.0, 0.6};
    s.set_primitive(c, P);
  }
  while (s.time < time) s.step(time - s.time);
  return s;
}
bool in_the_middle(const Mesh& mesh, int c) { return mesh.centroid_x[c] > 0.6 && mesh.centroid_x[c] < 1.0; }
double cosine_mode(double y) { return std::cos(M_PI * y / layer_width); }
double linear_profile(double y) { return y / layer_width; }
// the amplitude of u's mode cos(pi y / W) in the middle, over U0
double mode_amplitude(const Solver<MixtureModel>& s) {
  double projection = 0.0, norm = 0.0;
  for (int c = 0; c < s.n_cells(); ++c) {
    if (!in_the_middle(s.mesh(), c)) continue;
    double P[4];
    s.primitive(c, P);
    const double mode = cosine_mode(s.mesh().centroid_y[c]);
    projection += s.mesh().area[c] * P[1] * mode, norm += s.mesh().area[c] * mode * mode;
  }
  return projection / norm / layer_speed;
}
}  // namespace

TEST(MixtureViscosity, AShearLayerDecaysAtTheViscousRate) {
  // d(rho h u)/dt = d/dy (mu_m h du/dy) with h uniform: the mode decays as exp(-(mu_m / rho)
  // (pi / W)^2 t). mu_m = 15 Pa s, rho = 1500: nu = 0.01 m^2/s, exp(-0.617 t); to 0.5 s: 0.735.
  const Mesh mesh = test::rectangle(0, 1.6, 0, layer_width, 0.02, nullptr, {"wall", "outflow", "wall", "outflow"});
  const double exact = std::exp(-0.01 * (M_PI / layer_width) * (M_PI / layer_width) * 0.5);
  EXPECT_NEAR(mode_amplitude(sheared_layer(mesh, 15.0, 0.5, cosine_mode)), exact, 1e-3 * exact);
  EXPECT_NEAR(mode_amplitude(sheared_layer(mesh, 0.0, 0.5, cosine_mode)), 1.0, 1e-3);  // not the scheme's diffusion
}

TEST(MixtureViscosity, ALinearShearCarriesNoStressDivergenceOnSkewedTriangles) {
  // u = U0 y / W has a uniform stress: no cell's velocity changes. Walls at y = 0 and 0.8 m (no
  // stress through them) diffuse in over sqrt(nu t) = 3 cm (nu = 0.01 m^2/s, 0.1 s): the band
  // 0.35 < y < 0.45 is far from both. A two-point gradient (u_R - u_L) / |r| along the line of
  // the centroids, r, misses the tangential gradient where r is skew to the edge.
  auto triangles = mesh_rectangle(0, 1.6, 0, 0.8, 0.02, {"wall", "outflow", "wall", "outflow"}, nullptr);
  std::mt19937 random(7);  // the inner nodes moved by up to a quarter of the cell size: skewed triangles
  std::uniform_real_distribution<double> shift(-0.005, 0.005);
  for (auto& node : triangles.nodes)
    if (node[0] > 1e-9 && node[0] < 1.6 - 1e-9 && node[1] > 1e-9 && node[1] < 0.8 - 1e-9) node[0] += shift(random), node[1] += shift(random);
  const Mesh mesh = build_mesh(triangles);
  const auto s = sheared_layer(mesh, 15.0, 0.1, linear_profile);
  double worst = 0.0;
  int checked = 0;
  for (int c = 0; c < mesh.n_cells; ++c) {
    const double y = mesh.centroid_y[c];
    if (!in_the_middle(mesh, c) || y < 0.35 || y > 0.45) continue;
    double P[4];
    s.primitive(c, P);
    worst = std::max(worst, std::abs(P[1] - layer_speed * linear_profile(y)));
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst, 1e-5 * layer_speed);  // measured: 7.0e-9 m/s; the two-point gradient 5.7e-5
}
