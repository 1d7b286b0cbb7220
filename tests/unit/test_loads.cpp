// The loads on obstacles (app/loads.hpp, docs/engineering.md): the solver's budget of chosen
// cells closes each step's momentum balance to round-off; the force on a block that holds back a
// lake at rest is the hydrostatic force of the exact depth, and on a wall that stops a stream the
// exact reflected bore's.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "app/loads.hpp"
#include "mesh/gmsh_io.hpp"
#include "models/dry.hpp"
#include "scheme/wet_dry.hpp"
#include "test_support.hpp"

using namespace granfv;

namespace {

// A channel [0, 1] x [0, W] with a block across its whole width: planar ramps of footprint
// `ramp` up to a flat top of height H_block, named "obstacle_block"; every side a wall, or the
// upslope end an "inflow".
Mesh channel_with_block(double W, double block_x, double thickness, double ramp, double H_block, double size,
                        bool inflow = false) {
  const std::string dir = test::fresh_dir("loads_block");
  std::filesystem::create_directories(dir);
  const std::string geo = dir + "/block.geo";
  std::ofstream f(geo);
  const double x[6] = {0.0, block_x - ramp, block_x, block_x + thickness, block_x + thickness + ramp, 1.0};
  const double z[6] = {0.0, 0.0, H_block, H_block, 0.0, 0.0};
  f.precision(17);
  f << "lc = " << size << ";\n";
  for (int i = 0; i < 6; ++i)
    f << "Point(" << 2 * i + 1 << ") = {" << x[i] << ", 0, " << z[i] << ", lc};\n"
      << "Point(" << 2 * i + 2 << ") = {" << x[i] << ", " << W << ", " << z[i] << ", lc};\n";
  // lines: across (y) at each x, along x on both walls
  for (int i = 0; i < 6; ++i) f << "Line(" << i + 1 << ") = {" << 2 * i + 1 << ", " << 2 * i + 2 << "};\n";
  for (int i = 0; i < 5; ++i)
    f << "Line(" << 10 + i << ") = {" << 2 * i + 1 << ", " << 2 * i + 3 << "};\n"
      << "Line(" << 20 + i << ") = {" << 2 * i + 2 << ", " << 2 * i + 4 << "};\n";
  for (int i = 0; i < 5; ++i)
    f << "Curve Loop(" << i + 1 << ") = {" << 10 + i << ", " << i + 2 << ", " << -(20 + i) << ", " << -(i + 1) << "};\n"
      << "Plane Surface(" << i + 1 << ") = {" << i + 1 << "};\n";
  f << (inflow ? "Physical Curve(\"inflow\") = {1};\nPhysical Curve(\"wall\") = {6, "
                : "Physical Curve(\"wall\") = {1, 6, ")
    << "10, 11, 12, 13, 14, 20, 21, 22, 23, 24};\n"
    << "Physical Surface(\"chute\") = {1, 5};\n"
    << "Physical Surface(\"obstacle_block\") = {2, 3, 4};\n"
    << "Mesh.Algorithm = 6;\n";
  f.close();
  return build_mesh(mesh_geo(geo, {}));
}

}  // namespace

TEST(Loads, LakeAtRestAgainstABlockGivesTheHydrostaticForce) {
  // water of depth H upslope of the block, dry downslope: the force on the block is
  // rho g H² W / 2 downslope (the pressure on its upslope foot; nothing else acts at rest)
  const double W = 0.2, H = 0.05, rho = 1000.0, g = 9.81;
  const Mesh mesh = channel_with_block(W, 0.5, 0.02, 0.01, 0.08, 0.02);
  ASSERT_EQ(mesh.region_names.size(), 2u);
  for (int order : {1, 2})
    for (int gauss_points : {1, 2}) {
      DryModel::Parameters p;
      p.gravity = g, p.bulk_density = rho;
      SchemeOptions o;
      o.order = order, o.edge_gauss_points = gauss_points;
      Solver<DryModel> s(mesh, ChuteProfile({{1.0, 0.0, 0.0}}), DryModel(p), o, test::walls(mesh));
      for (int c = 0; c < mesh.n_cells; ++c) {
        const auto& t = mesh.cell_nodes[c];  // the exact volume of the flat surface H over the cell's bed
        const double lake = flooded_depth(H, mesh.node_b[t[0]], mesh.node_b[t[1]], mesh.node_b[t[2]]);
        const double P[3] = {mesh.centroid_x[c] < 0.51 ? lake : 0.0, 0.0, 0.0};
        s.set_primitive(c, P);
      }
      const ChuteProfile flat({{1.0, 0.0, 0.0}});
      run_detail::CellStates<DryModel> states(mesh, flat);
      states.attach(s, nullptr);
      run_detail::ObstacleLoads<DryModel> loads(states, flat);
      loads.attach(s, nullptr);
      ASSERT_EQ(loads.obstacles().size(), 1u);
      EXPECT_EQ(loads.obstacles()[0].label, "block");
      const double exact = rho * g * H * H * W / 2;
      for (int k = 0; k < 50; ++k) {
        const double dt = s.step(1.0);
        loads.record(dt, s.time);
        const auto& ob = loads.obstacles()[0];
        ASSERT_NEAR(ob.downslope, exact, 1e-10 * exact) << "order " << order << ", " << gauss_points << " Gauss points, step " << k;
        ASSERT_NEAR(ob.force[0], exact, 1e-10 * exact);  // level chute: the physical x is downslope
        ASSERT_EQ(ob.overflow, 0.0);
      }
    }
}

TEST(Loads, MomentumBudgetOfAControlVolumeAroundAWedgeCloses) {
  // a stream deflected by a tetrahedral wedge (geo/stress_obstacle.geo, obstacle_kind 1) with
  // Coulomb friction: over a box around the wedge, each step's change of the conserved totals
  // equals what came in through the box's boundary edges plus the bed source, the explicit
  // source and the implicit rest (friction), to round-off
  const Mesh mesh = build_mesh(mesh_geo(test::source_path("geo/stress_obstacle.geo"),
                                        {{"obstacle_kind", 1}, {"size_far", 0.03}, {"size_near", 0.01}}));
  std::vector<BoundaryCondition> bc;
  for (const auto& name : mesh.boundary_names) {
    BoundaryCondition b;
    b.kind = name == "inflow" ? BoundaryKind::inflow : name == "outflow" ? BoundaryKind::outflow : BoundaryKind::wall;
    if (name == "inflow") b.inflow = {0.04, 1.5, 0.0};
    bc.push_back(b);
  }
  DryModel::Parameters p;
  p.basal_friction_angle = 20.0 * M_PI / 180, p.bulk_density = 1500;
  Solver<DryModel> s(mesh, ChuteProfile({{1.0, 25.0 * M_PI / 180, 25.0 * M_PI / 180}}), DryModel(p), SchemeOptions{}, bc);
  for (int c = 0; c < mesh.n_cells; ++c) {
    const double P[3] = {mesh.centroid_x[c] < 0.45 ? 0.04 : 0.0, mesh.centroid_x[c] < 0.45 ? 1.5 : 0.0, 0.0};
    s.set_primitive(c, P);
  }
  std::vector<int> box;
  std::vector<char> in_box(mesh.n_cells, 0);
  for (int c = 0; c < mesh.n_cells; ++c)
    if (mesh.centroid_x[c] > 0.4 && mesh.centroid_x[c] < 0.8 && std::abs(mesh.centroid_y[c]) < 0.15) box.push_back(c), in_box[c] = 1;
  s.set_budget_cells(box);
  double largest_inflow = 0.0;
  for (int step = 0; step < 300; ++step) {
    std::vector<double> before(3, 0.0);
    for (int c : box)
      for (int v = 0; v < 3; ++v) before[v] += s.cons(v)[c] * mesh.area[c];
    s.step(1.0);
    for (int v = 0; v < 3; ++v) {
      double after = 0.0, through_boundary = 0.0, sources = 0.0, scale = 0.0;
      for (std::size_t k = 0; k < box.size(); ++k) {
        const int c = box[k];
        const auto& b = s.budget()[k];
        after += s.cons(v)[c] * mesh.area[c];
        for (int i = 0; i < 3; ++i) {
          const int nb = mesh.cell_neighbors[c][i];
          if (nb < 0 || !in_box[nb]) through_boundary += b.edge_in[i][v];
          scale += std::abs(b.edge_in[i][v]);
        }
        const double bed = v == 1 ? b.bed[0] : v == 2 ? b.bed[1] : 0.0;
        sources += b.source[v] + b.rest[v] + bed;
        scale += std::abs(b.source[v]) + std::abs(b.rest[v]) + std::abs(bed);
      }
      const double balance = (after - before[v]) - (through_boundary + sources);
      ASSERT_LE(std::abs(balance), 1e-10 * std::max(scale, 1e-300)) << "component " << v << ", step " << step;
      if (v == 0) largest_inflow = std::max(largest_inflow, through_boundary);
    }
  }
  EXPECT_GT(largest_inflow, 0.0);  // the stream reached the box
  // and the wedge deflected it: the box's cells on the wedge took a bed force
  double bed_on_wedge = 0.0;
  for (std::size_t k = 0; k < box.size(); ++k)
    if (mesh.cell_region[box[k]] >= 0 && is_obstacle_name(mesh.region_names[mesh.cell_region[box[k]]]))
      bed_on_wedge += std::abs(s.budget()[k].bed[1]);
  EXPECT_GT(bed_on_wedge, 0.0);
}

TEST(Loads, StreamStoppedByAWallLoadsItWithTheReflectedBore) {
  // A uniform stream (h0, u0, Froude number 2) on a level, frictionless channel runs into a wall
  // across it (a 0.3 m block, faces as 2 cm ramps). The exact solution of the model: a bore
  // travels upstream at s, behind it the flow is at rest at depth h1 (mass h1 s = h0 (u0 + s);
  // momentum h0 (u0 + s)² + g h0²/2 = h1 s² + g h1²/2), and the wall carries rho g h1² w / 2.
  // That is 1.36 times the hydrodynamic estimate rho h0 u0² w + rho g h0² w / 2 (Hungr et al.
  // 1984; docs/engineering.md): stopping a stream loads a wall more than its momentum flux.
  const double W = 0.1, h0 = 0.02, g = 9.81, rho = 1000.0, u0 = 2.0 * std::sqrt(g * h0);
  double lo = h0 * (1 + 1e-9), hi = 100 * h0;  // h1 by bisection of the bore relations
  auto residual = [&](double h1) {
    const double s = h0 * u0 / (h1 - h0);
    return h0 * (u0 + s) * (u0 + s) + g * h0 * h0 / 2 - (h1 * s * s + g * h1 * h1 / 2);
  };
  for (int k = 0; k < 200; ++k) (residual(lo) * residual(0.5 * (lo + hi)) <= 0 ? hi : lo) = 0.5 * (lo + hi);
  const double h1 = 0.5 * (lo + hi), bore_speed = h0 * u0 / (h1 - h0);
  const double ramp = 0.02;
  const Mesh mesh = channel_with_block(W, 0.8, 0.02, ramp, 0.3, 0.01, true);
  DryModel::Parameters p;
  p.gravity = g, p.bulk_density = rho;
  std::vector<BoundaryCondition> bc;
  for (const auto& name : mesh.boundary_names) {
    BoundaryCondition b;
    b.kind = name == "inflow" ? BoundaryKind::inflow : BoundaryKind::wall;
    if (name == "inflow") b.inflow = {h0, u0, 0.0};
    bc.push_back(b);
  }
  const ChuteProfile level({{1.0, 0.0, 0.0}});
  Solver<DryModel> s(mesh, level, DryModel(p), SchemeOptions{}, bc);
  for (int c = 0; c < mesh.n_cells; ++c) {
    const bool stream = mesh.centroid_x[c] < 0.8 - ramp;
    const double P[3] = {stream ? h0 : 0.0, stream ? u0 : 0.0, 0.0};
    s.set_primitive(c, P);
  }
  run_detail::CellStates<DryModel> states(mesh, level);
  states.attach(s, nullptr);
  run_detail::ObstacleLoads<DryModel> loads(states, level);
  loads.attach(s, nullptr);
  while (s.time < 1.0) loads.record(s.step(1.0 - s.time), s.time);
  const double wall = rho * g * h1 * h1 * W / 2;
  const double hydrodynamic = rho * h0 * u0 * u0 * W + rho * g * h0 * h0 * W / 2;
  const double load = loads.obstacles()[0].downslope;
  // the bore has left the wall by 0.8 - ramp - 1.0 * bore_speed = 0.42 m: the depth at rest there
  double depth = 0.0, area = 0.0;
  for (int c = 0; c < mesh.n_cells; ++c)
    if (mesh.centroid_x[c] > 0.55 && mesh.centroid_x[c] < 0.75) depth += s.depth(c) * mesh.area[c], area += mesh.area[c];
  std::printf("h1 %.5g m (computed %.5g), bore at %.3g m; load %.5g N, exact %.5g N, hydrodynamic estimate %.5g N\n", h1,
              depth / area, 0.8 - ramp - bore_speed, load, wall, hydrodynamic);
  EXPECT_NEAR(depth / area, h1, 0.005 * h1);
  EXPECT_NEAR(load, wall, 0.01 * wall);
  EXPECT_GT(load, 1.3 * hydrodynamic);
}
