#include "mesh/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "common/error.hpp"

namespace granfv {
namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (hi << 32) | lo;
}

double signed_area(const RawMesh& m, const std::array<int, 3>& t) {
  const auto& p = m.nodes[t[0]];
  const auto& q = m.nodes[t[1]];
  const auto& r = m.nodes[t[2]];
  return 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1]));
}

std::string point(const RawMesh& m, int n) {
  std::ostringstream s;
  s << "(" << m.nodes[n][0] << ", " << m.nodes[n][1] << ")";
  return s.str();
}

// Hilbert-curve key of a point in the bounding box, 16 bits per axis: cells sorted by it are
// neighbours in memory as in space (gmsh's order is poor for caches; measured in
// docs/performance.md). The classic xy -> d map (Hilbert 1891; Warren, Hacker's Delight 16).
std::uint64_t hilbert(double x, double y, double x0, double y0, double scale) {
  constexpr std::uint32_t n = 1u << 16;
  auto X = static_cast<std::uint32_t>(std::clamp((x - x0) * scale, 0.0, n - 1.0));
  auto Y = static_cast<std::uint32_t>(std::clamp((y - y0) * scale, 0.0, n - 1.0));
  std::uint64_t d = 0;
  for (std::uint32_t s = n / 2; s > 0; s /= 2) {
    const std::uint32_t rx = (X & s) > 0, ry = (Y & s) > 0;
    d += static_cast<std::uint64_t>(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) X = n - 1 - X, Y = n - 1 - Y;
      std::swap(X, Y);
    }
  }
  return d;
}

// The triangles, each taken counter-clockwise in (x, y).
std::vector<std::array<int, 3>> counter_clockwise(const RawMesh& raw) {
  std::vector<std::array<int, 3>> tris = raw.triangles;
  for (auto& t : tris)
    if (signed_area(raw, t) < 0) std::swap(t[1], t[2]);
  return tris;
}

}  // namespace

double Mesh::total_area() const { return std::accumulate(area.begin(), area.end(), 0.0); }

namespace {

// The first node, triangle, boundary edge or surface group of the raw mesh that is not a finite
// number or refers to something that does not exist (empty: none)
std::string broken_reference(const RawMesh& raw) {
  for (std::size_t i = 0; i < raw.nodes.size(); ++i) {
    const auto& n = raw.nodes[i];
    if (!(std::isfinite(n[0]) && std::isfinite(n[1]) && std::isfinite(n[2]))) {
      std::ostringstream s;
      s << "node " << i << " has a coordinate or bed elevation that is not a finite number: (" << n[0] << ", " << n[1] << ", " << n[2] << ")";
      return s.str();
    }
  }
  for (const auto& t : raw.triangles)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= raw.nodes.size())
        return "a triangle refers to the node " + std::to_string(v) + ", which does not exist";
  for (const auto& be : raw.boundary_edges)
    if (be.a < 0 || be.b < 0 || static_cast<std::size_t>(be.a) >= raw.nodes.size() ||
        static_cast<std::size_t>(be.b) >= raw.nodes.size() || be.name < 0 ||
        static_cast<std::size_t>(be.name) >= raw.boundary_names.size())
      return "a boundary edge refers to a node or a boundary name that does not exist";
  if (!raw.triangle_region.empty() && raw.triangle_region.size() != raw.triangles.size())
    return "the surface groups do not cover the triangles one to one";
  for (int r : raw.triangle_region)
    if (r < -1 || (r >= 0 && static_cast<std::size_t>(r) >= raw.region_names.size()))
      return "a triangle refers to a surface group that does not exist";
  return "";
}

// Where the projection onto (x, y) covers a point other than once: the boundary's winding number
// around up to 64 sample centroids (empty: once at each)
std::string covered_twice(const RawMesh& raw, const std::vector<std::array<int, 2>>& boundary) {
  const int nt = static_cast<int>(raw.triangles.size());
  const int samples = std::min(nt, 64);
  for (int s = 0; s < samples; ++s) {
    const auto& tri = raw.triangles[static_cast<long>(s) * nt / samples];
    double cx = 0, cy = 0;
    for (int i = 0; i < 3; ++i) cx += raw.nodes[tri[i]][0] / 3, cy += raw.nodes[tri[i]][1] / 3;
    double winding = 0;
    for (const auto& e : boundary) {
      const double ax = raw.nodes[e[0]][0] - cx, ay = raw.nodes[e[0]][1] - cy;
      const double bx = raw.nodes[e[1]][0] - cx, by = raw.nodes[e[1]][1] - cy;
      winding += std::atan2(ax * by - ay * bx, ax * bx + ay * by);
    }
    winding /= 2 * M_PI;
    if (std::abs(winding - 1.0) > 1e-6) {
      std::ostringstream m;
      m << "the projection onto (x, y) covers the point (" << cx << ", " << cy << ") "
        << std::lround(winding) << " times (expected once: overlapping surfaces)";
      return m.str();
    }
  }
  return "";
}

}  // namespace

MeshCheck check_mesh(const RawMesh& raw) {
  MeshCheck check;
  auto& problems = check.problems;
  if (raw.triangles.empty()) {
    problems.push_back("no triangles (expected a 2-D mesh of 3-node triangles)");
    return check;
  }
  if (const std::string broken = broken_reference(raw); !broken.empty()) {
    problems.push_back(broken);
    return check;
  }
  const int nt = static_cast<int>(raw.triangles.size());
  // 1. degenerate triangles (zero projected area). Each surface of a .geo may be oriented either
  //    way, so each triangle is taken counter-clockwise; a fold then shows in step 2.
  const auto tris = counter_clockwise(raw);
  int degenerate = 0;
  std::string first_degenerate;
  for (int t = 0; t < nt; ++t) {
    const auto& tri = tris[t];
    double lmax = 0;
    for (int i = 0; i < 3; ++i) {
      const auto& p = raw.nodes[tri[i]];
      const auto& q = raw.nodes[tri[(i + 1) % 3]];
      lmax = std::max(lmax, std::hypot(q[0] - p[0], q[1] - p[1]));
    }
    if (std::abs(signed_area(raw, tri)) <= 1e-10 * lmax * lmax && degenerate++ == 0) first_degenerate = point(raw, tri[0]);
  }
  if (degenerate)
    problems.push_back(std::to_string(degenerate) +
                       " degenerate triangle(s) with zero projected area, first at " + first_degenerate +
                       " (a vertical face or overhang? author vertical faces as steep ramps)");
  // 2. every edge in one or two triangles, traversed in opposite directions: two triangles on
  //    the same side of their shared edge fold over (an overhang); three on one edge overlap
  std::unordered_map<std::uint64_t, std::array<int, 3>> edges;  // key -> (count, a, b) of first use
  edges.reserve(3 * nt);
  int folded = 0, overlapping = 0;
  std::string first_fold, first_overlap;
  for (int t = 0; t < nt; ++t) {
    const auto& tri = tris[t];
    for (int i = 0; i < 3; ++i) {
      const int p = tri[i], q = tri[(i + 1) % 3];
      auto [it, fresh] = edges.try_emplace(edge_key(p, q), std::array<int, 3>{1, p, q});
      if (fresh) continue;
      auto& e = it->second;
      if (++e[0] > 2) {
        if (overlapping++ == 0) first_overlap = point(raw, p) + "-" + point(raw, q);
      } else if (e[1] == p) {
        if (folded++ == 0) first_fold = point(raw, p) + "-" + point(raw, q);
      }
    }
  }
  if (folded)
    problems.push_back(std::to_string(folded) + " edge(s) where the surface folds over in projection (an overhang?), first " +
                       first_fold);
  if (overlapping)
    problems.push_back(std::to_string(overlapping) + " edge(s) shared by more than two triangles (overlapping surfaces), first " +
                       first_overlap);
  // 3. every boundary edge has a physical name
  std::unordered_map<std::uint64_t, int> named;
  for (const auto& be : raw.boundary_edges) named[edge_key(be.a, be.b)] = be.name;
  int unnamed = 0;
  std::string first_unnamed;
  std::vector<std::array<int, 2>> boundary;
  for (const auto& [key, e] : edges) {
    if (e[0] != 1) continue;
    boundary.push_back({e[1], e[2]});
    if (!named.count(key) && unnamed++ == 0) first_unnamed = point(raw, e[1]) + "-" + point(raw, e[2]);
  }
  if (unnamed)
    problems.push_back(std::to_string(unnamed) +
                       " boundary edge(s) without a physical name (add them to a Physical Curve such as "
                       "\"wall\" or \"outflow\"), first " + first_unnamed);
  // 4. the projection covers each point once: the boundary winds once around sample centroids
  if (problems.empty())
    if (const std::string twice = covered_twice(raw, boundary); !twice.empty()) problems.push_back(twice);
  return check;
}

void require_valid_mesh(const RawMesh& raw) {
  const MeshCheck check = check_mesh(raw);
  if (!check.ok()) {
    std::string all = "invalid mesh:";
    for (const auto& p : check.problems) all += "\n  - " + p;
    throw InputError(raw.source, "", all);
  }
}

SubMesh sub_mesh(const Mesh& mesh, const std::vector<unsigned char>& keep, const std::string& rim_name) {
  SubMesh sub;
  Mesh& m = sub.mesh;
  m.source = mesh.source;
  m.boundary_names = mesh.boundary_names;
  m.boundary_names.push_back(rim_name);
  const int rim = static_cast<int>(mesh.boundary_names.size());
  m.region_names = mesh.region_names;
  std::vector<int> local_cell(mesh.n_cells, -1), local_node(mesh.node_x.size(), -1), local_edge(mesh.n_edges, -1);
  for (int c = 0; c < mesh.n_cells; ++c)
    if (keep[c]) local_cell[c] = static_cast<int>(sub.cell.size()), sub.cell.push_back(c);
  m.n_cells = static_cast<int>(sub.cell.size());
  // the nodes in their order; the edges in theirs
  for (const int c : sub.cell)
    for (const int v : mesh.cell_nodes[c]) local_node[v] = 0;
  for (std::size_t v = 0; v < local_node.size(); ++v)
    if (local_node[v] == 0) {
      local_node[v] = static_cast<int>(m.node_x.size());
      m.node_x.push_back(mesh.node_x[v]);
      m.node_y.push_back(mesh.node_y[v]);
      m.node_b.push_back(mesh.node_b[v]);
    }
  for (int e = 0; e < mesh.n_edges; ++e) {
    const int l = mesh.edge_cells[e][0], r = mesh.edge_cells[e][1];
    const bool keep_l = keep[l], keep_r = r >= 0 && keep[r];
    if (!keep_l && !keep_r) continue;
    local_edge[e] = m.n_edges++;
    sub.edge.push_back(e);
    const double flip = keep_l ? 1.0 : -1.0;  // the kept cell left: the normal out of it
    const int a = mesh.edge_nodes[e][keep_l ? 0 : 1], b = mesh.edge_nodes[e][keep_l ? 1 : 0];
    m.edge_nodes.push_back({local_node[a], local_node[b]});
    m.edge_length.push_back(mesh.edge_length[e]);
    m.edge_nx.push_back(flip * mesh.edge_nx[e]);
    m.edge_ny.push_back(flip * mesh.edge_ny[e]);
    if (keep_l && keep_r) {
      m.edge_cells.push_back({local_cell[l], local_cell[r]});
      m.edge_boundary.push_back(-1);
    } else {
      m.edge_cells.push_back({local_cell[keep_l ? l : r], -1});
      m.edge_boundary.push_back(r < 0 ? mesh.edge_boundary[e] : rim);
    }
  }
  m.plan_view = mesh.plan_view;
  for (const int c : sub.cell) {
    std::array<int, 3> nodes, edges, neighbors;
    for (int i = 0; i < 3; ++i) {
      nodes[i] = local_node[mesh.cell_nodes[c][i]];
      edges[i] = local_edge[mesh.cell_edges[c][i]];
      const int nb = mesh.cell_neighbors[c][i];
      neighbors[i] = nb >= 0 ? local_cell[nb] : -1;
    }
    m.cell_nodes.push_back(nodes);
    m.cell_edges.push_back(edges);
    m.cell_neighbors.push_back(neighbors);
    m.area.push_back(mesh.area[c]);
    m.centroid_x.push_back(mesh.centroid_x[c]);
    m.centroid_y.push_back(mesh.centroid_y[c]);
    m.inradius.push_back(mesh.inradius[c]);
    m.cell_bed.push_back(mesh.cell_bed[c]);
    m.cell_bed_gradient.push_back(mesh.cell_bed_gradient[c]);
    m.cell_region.push_back(mesh.cell_region[c]);
  }
  return sub;
}

namespace {

std::vector<int> identity_order(int n) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  return order;
}

// the triangles in the order of their centroids along a Hilbert curve over the nodes' bounding box
std::vector<int> hilbert_order(const RawMesh& raw, const std::vector<std::array<int, 3>>& tris) {
  const int nt = static_cast<int>(tris.size());
  std::vector<int> order = identity_order(nt);
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& n : raw.nodes) {
    x0 = std::min(x0, n[0]), x1 = std::max(x1, n[0]);
    y0 = std::min(y0, n[1]), y1 = std::max(y1, n[1]);
  }
  const double scale = 65535.0 / std::max({x1 - x0, y1 - y0, 1e-300});
  std::vector<std::uint64_t> key(nt);
  for (int t = 0; t < nt; ++t) {
    double cx = 0, cy = 0;
    for (int i = 0; i < 3; ++i) cx += raw.nodes[tris[t][i]][0] / 3, cy += raw.nodes[tris[t][i]][1] / 3;
    key[t] = hilbert(cx, cy, x0, y0, scale);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  return order;
}

// each cell's area, centroid, inradius, bed at the centroid and the linear bed's gradient
void set_cell_geometry(Mesh& m) {
  const int nt = m.n_cells;
  m.area.resize(nt), m.centroid_x.resize(nt), m.centroid_y.resize(nt), m.inradius.resize(nt);
  m.cell_bed.resize(nt), m.cell_bed_gradient.resize(nt);
  for (int c = 0; c < nt; ++c) {
    const auto& t = m.cell_nodes[c];
    const double x0 = m.node_x[t[0]], y0 = m.node_y[t[0]], b0 = m.node_b[t[0]];
    const double x1 = m.node_x[t[1]], y1 = m.node_y[t[1]], b1 = m.node_b[t[1]];
    const double x2 = m.node_x[t[2]], y2 = m.node_y[t[2]], b2 = m.node_b[t[2]];
    const double det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    m.area[c] = 0.5 * det;
    m.centroid_x[c] = (x0 + x1 + x2) / 3;
    m.centroid_y[c] = (y0 + y1 + y2) / 3;
    const double perimeter = std::hypot(x1 - x0, y1 - y0) + std::hypot(x2 - x1, y2 - y1) + std::hypot(x0 - x2, y0 - y2);
    m.inradius[c] = 2 * m.area[c] / perimeter;
    m.cell_bed[c] = (b0 + b1 + b2) / 3;
    m.cell_bed_gradient[c] = {((b1 - b0) * (y2 - y0) - (b2 - b0) * (y1 - y0)) / det,
                              ((b2 - b0) * (x1 - x0) - (b1 - b0) * (x2 - x0)) / det};
  }
}

}  // namespace

Mesh build_mesh(const RawMesh& raw, bool renumber) {
  require_valid_mesh(raw);
  const int nt = static_cast<int>(raw.triangles.size());
  const std::vector<std::array<int, 3>> tris = counter_clockwise(raw);
  // cell order: Hilbert curve of the centroids
  const std::vector<int> order = renumber ? hilbert_order(raw, tris) : identity_order(nt);
  // nodes in order of first use; unused nodes dropped
  std::vector<int> node_id(raw.nodes.size(), -1);
  Mesh m;
  m.source = raw.source;
  m.boundary_names = raw.boundary_names;
  m.region_names = raw.region_names;
  m.n_cells = nt;
  m.cell_region.assign(nt, -1);
  if (!raw.triangle_region.empty())
    for (int c = 0; c < nt; ++c) m.cell_region[c] = raw.triangle_region[order[c]];
  m.cell_nodes.resize(nt);
  for (int c = 0; c < nt; ++c) {
    for (int i = 0; i < 3; ++i) {
      int& id = node_id[tris[order[c]][i]];
      if (id < 0) {
        id = static_cast<int>(m.node_x.size());
        const auto& n = raw.nodes[tris[order[c]][i]];
        m.node_x.push_back(n[0]);
        m.node_y.push_back(n[1]);
        m.node_b.push_back(n[2]);
      }
      m.cell_nodes[c][i] = id;
    }
  }
  set_cell_geometry(m);
  // edges, numbered in cell order so that a cell's edges sit near it in memory
  std::unordered_map<std::uint64_t, int> named;
  for (const auto& be : raw.boundary_edges) {
    const int a = node_id[be.a], b = node_id[be.b];
    if (a >= 0 && b >= 0) named[edge_key(a, b)] = be.name;
  }
  std::unordered_map<std::uint64_t, int> edge_of;
  edge_of.reserve(3 * nt);
  m.cell_edges.resize(nt);
  m.cell_neighbors.assign(nt, {-1, -1, -1});
  for (int c = 0; c < nt; ++c) {
    for (int i = 0; i < 3; ++i) {
      const int a = m.cell_nodes[c][i], b = m.cell_nodes[c][(i + 1) % 3];
      auto [it, fresh] = edge_of.try_emplace(edge_key(a, b), m.n_edges);
      if (fresh) {
        const double dx = m.node_x[b] - m.node_x[a], dy = m.node_y[b] - m.node_y[a];
        const double len = std::hypot(dx, dy);
        m.edge_cells.push_back({c, -1});
        m.edge_nodes.push_back({a, b});
        m.edge_length.push_back(len);
        m.edge_nx.push_back(dy / len);
        m.edge_ny.push_back(-dx / len);
        m.edge_boundary.push_back(-1);
        ++m.n_edges;
      } else {
        const int e = it->second;
        m.edge_cells[e][1] = c;
        const int left = m.edge_cells[e][0];
        for (int j = 0; j < 3; ++j)
          if (m.cell_edges[left][j] == e) m.cell_neighbors[left][j] = c;
        m.cell_neighbors[c][i] = left;
      }
      m.cell_edges[c][i] = it->second;
    }
  }
  for (int e = 0; e < m.n_edges; ++e)
    if (m.edge_cells[e][1] < 0)
      m.edge_boundary[e] = named.at(edge_key(m.edge_nodes[e][0], m.edge_nodes[e][1]));
  return m;
}

}  // namespace granfv
