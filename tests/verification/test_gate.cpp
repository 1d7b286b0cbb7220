// Gates (Solver::set_gate, docs/scheme.md "Gates"): a line of interior edges that is a wall at
// t = 0 and opens linearly over its opening time. A dam break of water behind a gate at x = 0 on
// a structured strip (geo/flume_strip.geo).
#include <gtest/gtest.h>

#include <cmath>

#include "mesh/gmsh_io.hpp"
#include "models/dry.hpp"
#include "solver/solver.hpp"
#include "../unit/test_support.hpp"

using namespace granfv;

namespace {

Mesh strip() {
  return build_mesh(mesh_geo(test::source_path("geo/flume_strip.geo"),
                             {{"x_min", -2.0}, {"x_max", 2.0}, {"width", 1.0}, {"cell_length", 0.05}, {"rows", 4}}));
}

std::vector<int> gate_edges(const Mesh& m) {
  std::vector<int> edges;
  for (int e = 0; e < m.n_edges; ++e)
    if (!m.is_boundary(e) && std::abs(m.node_x[m.edge_nodes[e][0]]) < 1e-9 && std::abs(m.node_x[m.edge_nodes[e][1]]) < 1e-9)
      edges.push_back(e);
  return edges;
}

// water (no friction) 0.5 m deep behind x = 0, dry beyond; walls all round
Solver<DryModel> reservoir(const Mesh& m) {
  std::vector<BoundaryCondition> bcs(m.boundary_names.size(), BoundaryCondition{BoundaryKind::wall, {}});
  Solver<DryModel> s(m, ChuteProfile(), DryModel(DryModel::Parameters{}), SchemeOptions{}, bcs);
  for (int c = 0; c < m.n_cells; ++c) s.mutable_cons(0)[c] = m.centroid_x[c] < 0 ? 0.5 : 0.0;
  return s;
}

double mass_beyond(const Mesh& m, const Solver<DryModel>& s) {
  double total = 0;
  for (int c = 0; c < m.n_cells; ++c)
    if (m.centroid_x[c] > 0) total += s.cons(0)[c] * m.area[c];
  return total;
}

double mass(const Mesh& m, const Solver<DryModel>& s) {
  double total = 0;
  for (int c = 0; c < m.n_cells; ++c) total += s.cons(0)[c] * m.area[c];
  return total;
}

}  // namespace

TEST(Gate, TheStripHasOneLineOfGateEdges) {
  const Mesh m = strip();
  EXPECT_EQ(gate_edges(m).size(), 4u);  // one per row
}

TEST(Gate, ALakeAtRestAcrossAnOpeningGateStaysExact) {
  // the same level on both sides while the gate opens: nothing moves, to round-off
  const Mesh m = strip();
  std::vector<BoundaryCondition> bcs(m.boundary_names.size(), BoundaryCondition{BoundaryKind::wall, {}});
  Solver<DryModel> s(m, ChuteProfile(), DryModel(DryModel::Parameters{}), SchemeOptions{}, bcs);
  for (int c = 0; c < m.n_cells; ++c) s.mutable_cons(0)[c] = 0.5;
  s.set_gate(gate_edges(m), 2.0);
  for (int k = 0; k < 300; ++k) s.step(1e-2);
  double dh = 0, q = 0;
  for (int c = 0; c < m.n_cells; ++c) {
    dh = std::max(dh, std::abs(s.cons(0)[c] - 0.5));
    q = std::max(q, std::abs(s.cons(1)[c]) + std::abs(s.cons(2)[c]));
  }
  EXPECT_GT(s.time, 1.0);
  EXPECT_LT(dh, 1e-13);
  EXPECT_LT(q, 1e-13);
}

TEST(Gate, AlmostClosedItHoldsTheReservoir) {
  // opening over 1e9 s: after 0.3 s the gate is open by 3e-10 of its width, and about that share
  // of what the open dam break passes has passed; the reservoir stays at rest but for it
  const Mesh m = strip();
  Solver<DryModel> gated = reservoir(m), free = reservoir(m);
  gated.set_gate(gate_edges(m), 1e9);
  for (Solver<DryModel>* s : {&gated, &free})
    while (s->time < 0.3 * (1 - 1e-14)) s->step(0.3 - s->time);
  EXPECT_GT(mass_beyond(m, gated), 0.0);
  EXPECT_LT(mass_beyond(m, gated), 1e-9 * mass_beyond(m, free));
  double q = 0;
  for (int c = 0; c < m.n_cells; ++c) q = std::max(q, std::abs(gated.cons(1)[c]) + std::abs(gated.cons(2)[c]));
  EXPECT_LT(q, 1e-8);
}

TEST(Gate, OpenFromTheStartIsTheSameBitsAsNoGate) {
  const Mesh m = strip();
  Solver<DryModel> gated = reservoir(m), free = reservoir(m);
  gated.set_gate(gate_edges(m), 0.0);
  for (int k = 0; k < 100; ++k) gated.step(1.0), free.step(1.0);
  for (int v = 0; v < 3; ++v)
    for (int c = 0; c < m.n_cells; ++c) ASSERT_EQ(gated.cons(v)[c], free.cons(v)[c]);
}

TEST(Gate, OpeningItPassesLessAndKeepsTheMass) {
  // opening over 0.5 s: at 0.25 s it has passed less than the open dam break, the mass is kept;
  // from 0.5 s on it is open
  const Mesh m = strip();
  Solver<DryModel> gated = reservoir(m), free = reservoir(m);
  gated.set_gate(gate_edges(m), 0.5);
  const double total = mass(m, gated);
  for (Solver<DryModel>* s : {&gated, &free})
    while (s->time < 0.25 * (1 - 1e-14)) s->step(0.25 - s->time);
  const double passed = mass_beyond(m, gated), open = mass_beyond(m, free);
  EXPECT_GT(passed, 0.0);
  EXPECT_LT(passed, 0.8 * open);
  EXPECT_LT(std::abs(mass(m, gated) / total - 1), 1e-13);
  double hmin = INFINITY;
  for (int c = 0; c < m.n_cells; ++c) hmin = std::min(hmin, gated.cons(0)[c]);
  EXPECT_GE(hmin, 0.0);
}
