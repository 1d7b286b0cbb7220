// The dry model on a plan-view terrain (docs/terrain.md, "The equations"): a uniform layer on a
// plane given as a DEM follows the inclined chute's equations to round-off, along the steepest
// descent whatever the plane's azimuth; a pile whose surface is flatter than its friction angle
// stays at rest in a bowl; a layer sliding past a wall in the DEM is not pushed along it.
#include <gtest/gtest.h>

#include <cmath>

#include "models/dry.hpp"
#include "test_support.hpp"

using namespace granfv;

namespace {

using test::deg;

Mesh terrain_rectangle(double x0, double x1, double y0, double y1, double size, std::function<double(double, double)> bed,
                       std::array<std::string, 4> names = {"outflow", "outflow", "outflow", "outflow"}) {
  Mesh m = test::rectangle(x0, x1, y0, y1, size, std::move(bed), names);
  m.plan_view = true;
  return m;
}

DryModel::Parameters samos_at(double delta) {
  DryModel::Parameters p;
  p.basal_friction_angle = delta;
  p.basal_law = basal_law_index("samos_at");
  p.basal_parameters = {0.222, 0.43, 0.05, 4.13};
  return p;
}

// the cell nearest (x, y)
int cell_near(const Mesh& m, double x, double y) {
  int best = 0;
  for (int c = 1; c < m.n_cells; ++c)
    if (std::hypot(m.centroid_x[c] - x, m.centroid_y[c] - y) < std::hypot(m.centroid_x[best] - x, m.centroid_y[best] - y)) best = c;
  return best;
}

}  // namespace

TEST(TerrainFlow, AUniformLayerOnAPlaneDemFollowsTheInclinedChute) {
  // samosAT on 30 degrees, 0.2 m normal to the slope, from rest, steps of 5 ms: the chute's
  // surface speed u and the terrain's 3-D speed |(V, grad b . V)| follow the same ODE,
  // d(h u)/dt = g sin(theta) h - tau(h, u, g cos(theta) h), to round-off, at every azimuth
  // (the plane is wide enough that its corners' disturbances do not reach the middle)
  const double theta = 30 * deg, h = 0.2, dt = 0.005, t_end = 2.0;
  const DryModel model(samos_at(std::atan(0.22)));
  const Mesh strip = test::rectangle(0, 4, 0, 1, 0.5, nullptr, {"wall", "outflow", "wall", "outflow"});
  Solver<DryModel> chute(strip, ChuteProfile({{4.0, theta, theta}}), model, SchemeOptions{}, test::walls_and_outflow(strip));
  for (int c = 0; c < strip.n_cells; ++c) {
    const double P[3] = {h, 0.0, 0.0};
    chute.set_primitive(c, P);
  }
  while (chute.time < t_end - 1e-12) chute.step(std::min(dt, t_end - chute.time));
  double Pc[3];
  chute.primitive(cell_near(strip, 2.0, 0.5), Pc);
  ASSERT_GT(Pc[1], 3.0);  // it slides
  for (const double azimuth : {0.0, 30 * deg, 135 * deg}) {
    const double ex = std::cos(azimuth), ey = std::sin(azimuth), slope = std::tan(theta);
    const Mesh plane = terrain_rectangle(-5, 5, -5, 5, 0.5, [&](double x, double y) { return -slope * (x * ex + y * ey); });
    SchemeOptions o;
    o.wet_dry_reconstruction = false;  // (a layer on a slope is no lake: docs/terrain.md)
    Solver<DryModel> terrain(plane, ChuteProfile(), model, o, test::walls_and_outflow(plane));
    for (int c = 0; c < plane.n_cells; ++c) {
      const double P[3] = {h / std::cos(theta), 0.0, 0.0};  // the column's depth per plan area
      terrain.set_primitive(c, P);
    }
    while (terrain.time < t_end - 1e-12) terrain.step(std::min(dt, t_end - terrain.time));
    const int c = cell_near(plane, 0.0, 0.0);
    double P[3];
    terrain.primitive(c, P);
    const SlopeGeometry& s = terrain.slope(c);
    EXPECT_NEAR(s.surface_speed(P[1], P[2]), Pc[1], 1e-9 * Pc[1]) << "azimuth " << azimuth;
    EXPECT_NEAR(s.normal_thickness(P[0]), h, 1e-12);
    EXPECT_NEAR(P[1] * ey - P[2] * ex, 0.0, 1e-9 * Pc[1]);  // down the steepest descent
  }
}

TEST(TerrainFlow, APileFlatterThanItsFrictionAngleStaysAtRestInABowl) {
  // a cone 0.5 m high and 5 m wide in a bowl b = 0.02 r² (its bed at most 11 degrees under it,
  // the surface at most 17), Coulomb friction of 25 degrees: the friction holds every cell
  const Mesh bowl = terrain_rectangle(-8, 8, -8, 8, 0.5, [](double x, double y) { return 0.02 * (x * x + y * y); },
                                      {"wall", "wall", "wall", "wall"});
  DryModel::Parameters p;
  p.basal_friction_angle = 25 * deg;
  Solver<DryModel> s(bowl, ChuteProfile(), DryModel(p), SchemeOptions{}, test::walls(bowl));
  double volume = 0.0;
  for (int c = 0; c < bowl.n_cells; ++c) {
    const double r = std::hypot(bowl.centroid_x[c] - 1.0, bowl.centroid_y[c]);
    const double P[3] = {std::max(0.0, 0.5 * (1.0 - r / 5.0)), 0.0, 0.0};
    s.set_primitive(c, P);
    volume += P[0] * bowl.area[c];
  }
  for (int k = 0; k < 300; ++k) s.step(0.05);
  double fastest = 0.0;
  for (int c = 0; c < bowl.n_cells; ++c) {
    double P[3];
    s.primitive(c, P);
    fastest = std::max(fastest, s.slope(c).surface_speed(P[1], P[2]));
  }
  EXPECT_GT(s.time, 1.0);
  EXPECT_LT(fastest, 1e-10);
  EXPECT_NEAR(test::total_mass(s), volume, 1e-12 * volume);
}

TEST(TerrainFlow, AStreamKeepsItsEnergyOverTheBedsKinks) {
  // A thin, fast, frictionless stream down a slope that steepens from 10 to 30 degrees at x = 0
  // (the kink spread over the triangles that straddle it): downstream its 3-D speed is the
  // ballistic sqrt(u0² + 2 g drop) (the layer's pressure is a small part at Froude 20). With the
  // projection onto each new plane alone the speed at x = 6 m was 3.6 % short (measured); with
  // the scheme's turn (Solver::terrain_bed_reaction) 0.008 %.
  const double t1 = std::tan(10 * deg), t2 = std::tan(30 * deg);
  auto bed = [&](double x, double) { return x < 0 ? -t1 * x : -t2 * x; };
  const Mesh m = terrain_rectangle(-8, 10, 0, 2, 0.25, bed, {"wall", "outflow", "wall", "inflow"});
  DryModel::Parameters p;
  p.basal_friction_angle = 0.0;
  SchemeOptions o;
  o.wet_dry_reconstruction = false;
  const double c1 = std::cos(10 * deg), h_normal = 0.03, u0 = 10.0;
  std::vector<BoundaryCondition> bc;
  for (const auto& name : m.boundary_names) {
    BoundaryCondition b{name == "inflow" ? BoundaryKind::inflow : name == "outflow" ? BoundaryKind::outflow : BoundaryKind::wall, {}};
    if (name == "inflow") b.inflow = {h_normal / c1, u0 * c1, 0.0};  // plan depth and velocity
    bc.push_back(b);
  }
  Solver<DryModel> s(m, ChuteProfile(), DryModel(p), o, bc);
  while (s.time < 4.0) s.step(4.0 - s.time);
  const double g = 9.81, drop = bed(-8, 0) - bed(6, 0);
  const int c = cell_near(m, 6.0, 1.0);
  double P[3];
  s.primitive(c, P);
  EXPECT_NEAR(s.slope(c).surface_speed(P[1], P[2]) / std::sqrt(u0 * u0 + 2 * g * drop), 1.0, 0.005);
}

TEST(TerrainFlow, ALayerSlidingPastAWallIsNotPushedAlongIt) {
  // A layer slides down a 40 degree plane (Coulomb 24 degrees) past a block raised 0.2 m into the
  // DEM, its side walls one triangle wide (a slope of about 10 across, 84 degrees). The pressure
  // through an edge between the plane and a wall acts along the mean of the two cells' tangent
  // projections of its normal (Solver::add_terrain_pressure); with the projector of their mean
  // gradient and the two cells' mean c² its eigenvalue was -6.7 there, and the layer beside the
  // walls was driven along them (measured: 3.73 against 1.44 m/s away from them at 0.45 s; now
  // 1.439 against 1.441).
  const double slope = std::tan(40 * deg);
  auto bed = [&](double x, double y) {
    return -slope * x + (std::abs(y) < 0.1 && x > 0.55 && x < 0.75 ? 0.2 : 0.0);
  };
  const Mesh m = terrain_rectangle(0, 1.5, -0.4, 0.4, 0.02, bed);
  DryModel::Parameters p;
  p.basal_friction_angle = 24 * deg;
  SchemeOptions o;
  o.wet_dry_reconstruction = false;
  Solver<DryModel> s(m, ChuteProfile(), DryModel(p), o, test::walls_and_outflow(m));
  for (int c = 0; c < m.n_cells; ++c) {
    const double P[3] = {m.centroid_x[c] > 0.1 && m.centroid_x[c] < 0.45 ? 0.02 / std::cos(40 * deg) : 0.0, 0.0, 0.0};
    s.set_primitive(c, P);
  }
  while (s.time < 0.45) s.step(0.45 - s.time);
  double beside = 0.0, away = 0.0;  // the fastest plan speed of the layer there
  for (int c = 0; c < m.n_cells; ++c) {
    double P[3];
    s.primitive(c, P);
    if (P[0] < 1e-3) continue;
    const double x = m.centroid_x[c], y = std::abs(m.centroid_y[c]), speed = std::hypot(P[1], P[2]);
    if (x > 0.55 && x < 0.95 && y > 0.1 && y < 0.16) beside = std::max(beside, speed);
    if (x > 0.55 && x < 0.95 && y > 0.25 && y < 0.35) away = std::max(away, speed);
  }
  ASSERT_GT(away, 1.0);  // it slides
  EXPECT_LT(beside, 1.1 * away);
}
