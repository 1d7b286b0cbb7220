#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "mesh/gmsh_io.hpp"
#include "mesh/mesh.hpp"
#include "scheme/wet_dry.hpp"
#include "test_support.hpp"

using namespace granfv;

TEST(Mesh, InvariantsOfAnUnstructuredRectangle) {
  const Mesh m = test::rectangle(0, 2, -0.5, 0.5, 0.05);
  ASSERT_GT(m.n_cells, 1000);
  EXPECT_NEAR(m.total_area(), 2.0, 1e-12);
  for (int c = 0; c < m.n_cells; ++c) {
    EXPECT_GT(m.area[c], 0.0);
    // sum of l n over a closed triangle vanishes
    double sx = 0, sy = 0;
    for (int i = 0; i < 3; ++i) {
      const int e = m.cell_edges[c][i];
      const double s = m.edge_cells[e][0] == c ? 1.0 : -1.0;
      sx += s * m.edge_length[e] * m.edge_nx[e];
      sy += s * m.edge_length[e] * m.edge_ny[e];
      // neighbours are symmetric and the normal points out of the left cell
      const int nb = m.cell_neighbors[c][i];
      if (nb >= 0) {
        bool back = false;
        for (int j = 0; j < 3; ++j) back = back || m.cell_neighbors[nb][j] == c;
        EXPECT_TRUE(back);
      }
      const int l = m.edge_cells[e][0];
      const int a = m.edge_nodes[e][0];
      const double mx = 0.5 * (m.node_x[a] + m.node_x[m.edge_nodes[e][1]]);
      const double my = 0.5 * (m.node_y[a] + m.node_y[m.edge_nodes[e][1]]);
      EXPECT_GT((mx - m.centroid_x[l]) * m.edge_nx[e] + (my - m.centroid_y[l]) * m.edge_ny[e], 0.0);
    }
    EXPECT_NEAR(sx, 0.0, 1e-14);
    EXPECT_NEAR(sy, 0.0, 1e-14);
  }
  int boundary = 0;
  double perimeter = 0;
  for (int e = 0; e < m.n_edges; ++e)
    if (m.is_boundary(e)) ++boundary, perimeter += m.edge_length[e];
  EXPECT_GT(boundary, 0);
  EXPECT_NEAR(perimeter, 6.0, 1e-12);
  EXPECT_EQ(m.n_edges, (3 * m.n_cells + boundary) / 2);
}

TEST(Mesh, RejectsDegenerateInvertedOverlappingAndUnnamed) {
  RawMesh raw;
  raw.source = "test.msh";
  raw.nodes = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  raw.boundary_names = {"wall"};
  raw.triangles = {{0, 1, 2}, {0, 2, 3}};
  for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {2, 3}, {3, 0}}) raw.boundary_edges.push_back({a, b, 0});
  EXPECT_TRUE(check_mesh(raw).ok());

  RawMesh unnamed = raw;
  unnamed.boundary_edges.pop_back();
  auto check = check_mesh(unnamed);
  ASSERT_FALSE(check.ok());
  EXPECT_NE(check.problems[0].find("without a physical name"), std::string::npos);

  RawMesh vertical = raw;  // a vertical face: two nodes at the same (x, y), different z
  vertical.nodes.push_back({1, 1, 0.5});
  vertical.triangles.push_back({2, 1, 4});
  check = check_mesh(vertical);
  ASSERT_FALSE(check.ok());
  EXPECT_NE(check.problems[0].find("degenerate"), std::string::npos);

  RawMesh folded = raw;  // an overhang: a triangle folded back over its neighbour
  folded.nodes.push_back({0.5, 0.8, 0.1});
  folded.triangles.push_back({0, 2, 4});
  check = check_mesh(folded);
  ASSERT_FALSE(check.ok());
  try {
    build_mesh(folded);
    FAIL() << "a folded mesh was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.msh"), std::string::npos);
  }

  RawMesh empty;
  empty.source = "empty.msh";
  EXPECT_FALSE(check_mesh(empty).ok());
}

TEST(Mesh, ReadsMsh41And22Alike) {
  const auto dir = std::filesystem::temp_directory_path() / "granfv_msh_versions";
  std::filesystem::create_directories(dir);
  const GeoParameters p = {{"size_far", 0.05}, {"size_near", 0.01}};
  const RawMesh made = mesh_geo(test::source_path("geo/chute_dam.geo"), p, (dir / "v41.msh").string(), 4.1);
  mesh_geo(test::source_path("geo/chute_dam.geo"), p, (dir / "v22.msh").string(), 2.2);
  std::ifstream f22(dir / "v22.msh");
  std::string header;
  std::getline(f22, header), std::getline(f22, header);
  EXPECT_EQ(header.substr(0, 3), "2.2");
  const Mesh a = build_mesh(read_msh((dir / "v41.msh").string()));
  const Mesh b = build_mesh(read_msh((dir / "v22.msh").string()));
  ASSERT_EQ(a.n_cells, static_cast<int>(made.triangles.size()));
  ASSERT_EQ(a.n_cells, b.n_cells);
  EXPECT_EQ(a.boundary_names.size(), b.boundary_names.size());
  EXPECT_NEAR(a.total_area(), b.total_area(), 1e-12);
  double va = 0, vb = 0;
  for (int c = 0; c < a.n_cells; ++c) va += a.area[c] * a.cell_bed[c], vb += b.area[c] * b.cell_bed[c];
  EXPECT_NEAR(va, vb, 1e-15);
  EXPECT_GT(va, 1e-4);
}

TEST(Mesh, RejectsQuadrilateralsAndEmptyMeshes) {
  // the bad-input corpus's meshes: recombined quadrilaterals, and curves with no surface
  try {
    mesh_geo(test::source_path("tests/bad_inputs/quads.geo"), {});
    FAIL() << "quadrilaterals accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 3-node triangles only"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("quads.geo"), std::string::npos) << e.what();
  }
  const RawMesh raw = mesh_geo(test::source_path("tests/bad_inputs/no_surface.geo"), {});
  const auto check = check_mesh(raw);
  ASSERT_FALSE(check.ok());
  EXPECT_NE(check.problems[0].find("no triangles"), std::string::npos);
}

TEST(Mesh, ShippedChuteGeometriesMeshAndValidate) {
  for (const char* geo : {"geo/chute_dam.geo", "geo/chute_wedge.geo"}) {
    const RawMesh raw = mesh_geo(test::source_path(geo), {{"size_far", 0.05}, {"size_near", 0.01}});
    const Mesh m = build_mesh(raw);
    EXPECT_NEAR(m.total_area(), 1.915 * 1.1, 1e-9) << geo;
    double bmax = 0;
    for (double b : m.node_b) bmax = std::max(bmax, b);
    EXPECT_NEAR(bmax, std::string(geo).find("dam") != std::string::npos ? 0.08 : 0.2, 1e-12) << geo;
    for (const auto& name : m.boundary_names) EXPECT_TRUE(name == "wall" || name == "outflow") << name;
  }
}

TEST(WetDry, FlatLevelInvertsTheFloodedDepth) {
  const double beds[][3] = {{0, 0.1, 0.3}, {0, 0, 0.2}, {0, 0.2, 0.2}, {-0.1, 0.05, 0.051}, {0, 0, 0}};
  for (const auto& b : beds) {
    for (double level = b[0] + 1e-4; level < b[2] + 0.2; level += 0.0037) {
      const double d = flooded_depth(level, b[0], b[1], b[2]);
      const double w = flat_level(d, b[0], b[1], b[2]);
      EXPECT_NEAR(w, level, 1e-12 * std::max(1.0, std::abs(level))) << b[0] << " " << b[1] << " " << b[2];
    }
  }
  // the depth is continuous and equals the plain mean depth when fully flooded
  EXPECT_NEAR(flooded_depth(0.3, 0, 0.1, 0.3), 0.3 - 0.4 / 3, 1e-15);
  EXPECT_NEAR(flooded_depth(0.1, 0, 0.1, 0.3), flooded_depth(0.1 + 1e-12, 0, 0.1, 0.3), 1e-11);
}
