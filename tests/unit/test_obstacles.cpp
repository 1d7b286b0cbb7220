// The obstacle library (geo/lib/obstacles.geo) and every shipped .geo: they mesh and validate,
// the bed read from the mesh is the obstacle's analytic height, its volume the analytic volume,
// and a vertical face or an overhang is rejected with a message that says so.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "common/error.hpp"
#include "mesh/geo_guard.hpp"
#include "mesh/gmsh_io.hpp"
#include "mesh/mesh.hpp"
#include "test_support.hpp"

using namespace granfv;

namespace {
using Polygon = std::vector<std::array<double, 2>>;

// Height of a convex frustum: top polygon (counter-clockwise) at H, planar ramps of footprint w:
// the lower envelope of the ramp planes H (1 - s_i / w), s_i the distance outside edge i.
double frustum_height(const Polygon& top, double H, double w, double x, double y) {
  double z = H;
  for (std::size_t i = 0; i < top.size(); ++i) {
    const auto& a = top[i];
    const auto& b = top[(i + 1) % top.size()];
    const double ex = b[0] - a[0], ey = b[1] - a[1], l = std::hypot(ex, ey);
    const double s = ((x - a[0]) * ey - (y - a[1]) * ex) / l;  // outward normal (ey, -ex)/l
    z = std::min(z, H * (1 - s / w));
  }
  return std::clamp(z, 0.0, H);
}

// The mitred outward offset of a polygon by d (as the library builds footprints).
Polygon offset(const Polygon& p, double d) {
  const std::size_t n = p.size();
  std::vector<std::array<double, 2>> normal(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % n];
    const double l = std::hypot(b[0] - a[0], b[1] - a[1]);
    normal[i] = {(b[1] - a[1]) / l, -(b[0] - a[0]) / l};
  }
  Polygon out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& m = normal[(i + n - 1) % n];
    const auto& k = normal[i];
    const double dot = m[0] * k[0] + m[1] * k[1];
    out[i] = {p[i][0] + d * (m[0] + k[0]) / (1 + dot), p[i][1] + d * (m[1] + k[1]) / (1 + dot)};
  }
  return out;
}

double area(const Polygon& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    a += p[i][0] * p[(i + 1) % p.size()][1] - p[(i + 1) % p.size()][0] * p[i][1];
  return 0.5 * a;
}

// Prismatoid: the cross-section area is quadratic in height, so Simpson's rule is exact.
double frustum_volume(const Polygon& top, double H, double w) {
  return H / 6 * (area(top) + 4 * area(offset(top, w / 2)) + area(offset(top, w)));
}

Polygon square(double cx, double cy, double half) {
  return {{cx - half, cy - half}, {cx + half, cy - half}, {cx + half, cy + half}, {cx - half, cy + half}};
}

// The bed of the mesh at (x, y): the linear interpolation in the triangle holding the point.
double mesh_bed(const Mesh& m, double x, double y) {
  for (int c = 0; c < m.n_cells; ++c) {
    const auto& t = m.cell_nodes[c];
    const double x0 = m.node_x[t[0]], y0 = m.node_y[t[0]];
    const double det = (m.node_x[t[1]] - x0) * (m.node_y[t[2]] - y0) - (m.node_x[t[2]] - x0) * (m.node_y[t[1]] - y0);
    const double l1 = ((x - x0) * (m.node_y[t[2]] - y0) - (m.node_x[t[2]] - x0) * (y - y0)) / det;
    const double l2 = ((m.node_x[t[1]] - x0) * (y - y0) - (x - x0) * (m.node_y[t[1]] - y0)) / det;
    if (l1 >= -1e-12 && l2 >= -1e-12 && l1 + l2 <= 1 + 1e-12)
      return (1 - l1 - l2) * m.node_b[t[0]] + l1 * m.node_b[t[1]] + l2 * m.node_b[t[2]];
  }
  return NAN;
}

double mesh_volume(const Mesh& m) {
  double v = 0;
  for (int c = 0; c < m.n_cells; ++c) v += m.area[c] * m.cell_bed[c];
  return v;
}

const GeoParameters coarse = {{"size_far", 0.05}, {"size_near", 0.01}};
}  // namespace

TEST(Obstacles, EveryShippedGeoMeshesAndValidates) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("geo"))) {
    if (entry.path().extension() != ".geo") continue;
    // the coarse sizes where the file has them (the flume strip is sized by cell_length)
    const auto declared = check_geo_script(entry.path().string()).parameters;
    GeoParameters sizes;
    for (const auto& p : coarse)
      if (declared.count(p.first)) sizes.push_back(p);
    const Mesh m = build_mesh(mesh_geo(entry.path().string(), sizes));  // throws if invalid
    EXPECT_GT(m.n_cells, 100) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 7);
}

TEST(Obstacles, BaffleArrayBedAndVolumeAreTheAnalyticOnes) {
  const Mesh m = build_mesh(mesh_geo(test::source_path("geo/chute_baffles.geo"), coarse));
  // scene defaults: 3 rows from x = 0.6 every 0.08 m, 4 / 3 / 4 baffles 0.12 m apart, 40 mm tops,
  // 60 mm high, 2 mm ramps
  std::vector<Polygon> tops;
  for (int r = 0; r < 3; ++r) {
    const int count = 4 - r % 2;
    for (int b = 0; b < count; ++b) tops.push_back(square(0.6 + r * 0.08 + 0.02, (b - (count - 1) / 2.0) * 0.12, 0.02));
  }
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> x(0.57, 0.81), y(-0.24, 0.24);
  double worst = 0;
  int raised = 0;
  for (int k = 0; k < 3000; ++k) {
    const double px = x(rng), py = y(rng);
    double exact = 0;
    for (const auto& t : tops) exact = std::max(exact, frustum_height(t, 0.06, 0.002, px, py));
    raised += exact > 0;
    worst = std::max(worst, std::abs(mesh_bed(m, px, py) - exact));
  }
  EXPECT_GT(raised, 100);
  EXPECT_LT(worst, 1e-9);  // planar faces, conforming triangles: exact up to round-off
  double volume = 0;
  for (const auto& t : tops) volume += frustum_volume(t, 0.06, 0.002);
  EXPECT_NEAR(mesh_volume(m), volume, 0.01 * volume);
}

TEST(Obstacles, ConeWedgeAndDeflectorVolumesAreTheAnalyticOnes) {
  // chute_bump.geo defaults: a 16-facet cone frustum, top radius 10 mm, base (inscribed) 80 mm,
  // 60 mm high at (0.7, 0.15), and a wedge of 100 mm back width, 100 mm high, apex at (0.65, -0.15)
  const Mesh bump = build_mesh(mesh_geo(test::source_path("geo/chute_bump.geo"), coarse));
  Polygon cone;
  for (int i = 0; i < 16; ++i) cone.push_back({0.7 + 0.01 * std::cos(2 * M_PI * i / 16), 0.15 + 0.01 * std::sin(2 * M_PI * i / 16)});
  const double ramp = 0.07 * std::cos(M_PI / 16);
  const double wedge = 0.5 * 0.1 * (0.1 * std::sqrt(3) / 2) * 0.1 / 3;  // base area * height / 3
  const double expected = frustum_volume(cone, 0.06, ramp) + wedge;
  EXPECT_NEAR(mesh_volume(bump), expected, 0.01 * expected);
  for (double r : {0.0, 0.02, 0.04}) {  // on the cone, its height
    const double px = 0.7 + r, py = 0.15;
    EXPECT_NEAR(mesh_bed(bump, px, py), frustum_height(cone, 0.06, ramp, px, py), 1e-9) << r;
  }
  // the V deflector (non-convex): apex 0.65, arms 0.2 m at 35 degrees, 10 mm thick, 80 mm high
  const Mesh vee = build_mesh(mesh_geo(test::source_path("geo/chute_deflector.geo"), coarse));
  const double a = 35 * M_PI / 180, L = 0.2, t = 0.01, ex = std::cos(a), ey = std::sin(a), end = 0.65 + L * ex;
  const Polygon v = {{0.65, 0}, {end, -L * ey}, {end + t * ey, -L * ey + t * ex}, {0.65 + t / ey, 0},
                     {end + t * ey, L * ey - t * ex}, {end, L * ey}};
  EXPECT_NEAR(mesh_volume(vee), frustum_volume(v, 0.08, 0.002), 0.01 * frustum_volume(v, 0.08, 0.002));
}

TEST(Obstacles, VerticalFacesAndOverhangsAreRejectedByName) {
  const std::string geo = test::source_path("geo/chute_baffles.geo");
  try {
    build_mesh(mesh_geo(geo, {{"size_far", 0.05}, {"size_near", 0.01}, {"ramp_width", 0.0}}));
    FAIL() << "vertical faces accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("chute_baffles.geo"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("degenerate triangle(s) with zero projected area"), std::string::npos) << e.what();
  }
  try {  // a negative ramp: the top overhangs its footprint
    build_mesh(mesh_geo(geo, {{"size_far", 0.05}, {"size_near", 0.01}, {"ramp_width", -0.002}}));
    FAIL() << "an overhang accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("folds over in projection (an overhang?)"), std::string::npos) << e.what();
  }
}

TEST(Obstacles, ParametersOfOneMeshDoNotLeakIntoTheNext) {
  // a parameter given to one mesh (0.2 mm ramps) must not reach the next mesh of the process,
  // which takes the .geo's default (2 mm)
  auto smallest_inradius = [](const Mesh& m) { return *std::min_element(m.inradius.begin(), m.inradius.end()); };
  const std::string geo = test::source_path("geo/stress_obstacle.geo");
  const Mesh steep = build_mesh(mesh_geo(geo, {{"ramp_width", 0.0002}}));
  const Mesh authored = build_mesh(mesh_geo(geo, {}));
  EXPECT_LT(smallest_inradius(steep), 1e-4);
  EXPECT_GT(smallest_inradius(authored), 5e-4);
}
