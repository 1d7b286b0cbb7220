#include "solver/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granfv {

SchemeGeometry::SchemeGeometry(const Mesh& mesh, const ChuteProfile& chute, const SchemeOptions& options,
                               int record_size, const std::vector<BoundaryCondition>& conditions)
    : gauss_points(options.edge_gauss_points) {
  // Gauss–Legendre points on [0, 1]: the midpoint, or 1/2 ± 1/(2 sqrt 3)
  if (gauss_points == 1) {
    gauss_t = {0.5, 0.0}, gauss_w = {1.0, 0.0};
  } else if (gauss_points == 2) {
    const double d = 0.5 / std::sqrt(3.0);
    gauss_t = {0.5 - d, 0.5 + d}, gauss_w = {0.5, 0.5};
  } else {
    throw std::invalid_argument("Solver: edge_gauss_points must be 1 or 2");
  }
  const int n = mesh.n_cells;
  slope.resize(n);
  sorted_bed.resize(n);
  for (int c = 0; c < n; ++c) {
    slope[c] = chute.local(mesh.centroid_x[c]);
    std::array<double, 3> b;
    for (int i = 0; i < 3; ++i) b[i] = mesh.node_b[mesh.cell_nodes[c][i]];
    std::sort(b.begin(), b.end());
    sorted_bed[c] = b;
  }
  gp_cos.resize(static_cast<std::size_t>(mesh.n_edges) * gauss_points);
  for (int e = 0; e < mesh.n_edges; ++e) {
    const int a = mesh.edge_nodes[e][0], b = mesh.edge_nodes[e][1];
    for (int g = 0; g < gauss_points; ++g) {
      const double x = mesh.node_x[a] + gauss_t[g] * (mesh.node_x[b] - mesh.node_x[a]);
      gp_cos[e * gauss_points + g] = std::cos(chute.zeta(x));
    }
  }
  edge_cfl_radius.resize(mesh.n_edges);
  for (int e = 0; e < mesh.n_edges; ++e) {
    const int l = mesh.edge_cells[e][0], r = mesh.edge_cells[e][1];
    const double radius = r >= 0 ? std::min(mesh.inradius[l], mesh.inradius[r]) : mesh.inradius[l];
    edge_cfl_radius[e] = options.cfl * radius;
  }
  set_up_cells(mesh, options, record_size);
  for (int e = 0; e < mesh.n_edges; ++e)
    if (mesh.edge_cells[e][1] < 0) boundary_edges.push_back(e);
  if (mesh.plan_view) set_up_terrain(mesh, conditions);
}

void SchemeGeometry::set_up_cells(const Mesh& mesh, const SchemeOptions& options, int record_size) {
  const int n = mesh.n_cells;
  cells.resize(n);
  bed.resize(n);
  faces.resize(n);
  planes.resize(n);  // minmod, and the partially flooded cells' surfaces
  if (options.limiter != Limiter::minmod) least_squares.resize(n);
  for (int c = 0; c < n; ++c) {
    CellGeometry& g = cells[c];
    CellFaces& f = faces[c];
    const double cx = mesh.centroid_x[c], cy = mesh.centroid_y[c];
    f.area = mesh.area[c];
    f.inv_area = 1.0 / mesh.area[c];
    g.cos_zeta = slope[c].cos_zeta;
    bed[c].bed = mesh.cell_bed[c];
    bed[c].partial_below = options.wet_dry_reconstruction ? sorted_bed[c][2] - mesh.cell_bed[c] : -INFINITY;
    for (int i = 0; i < 3; ++i) {
      const int node = mesh.cell_nodes[c][i];
      g.vx[i] = mesh.node_x[node] - cx;
      g.vy[i] = mesh.node_y[node] - cy;
      g.vb[i] = mesh.node_b[node];
    }
    // the neighbours' centroids (for the gradients' stencils)
    double dx[3], dy[3];
    for (int i = 0; i < 3; ++i) {
      const int e = mesh.cell_edges[c][i];
      f.edge[i] = e;
      g.side[i] = mesh.edge_cells[e][0] == c ? 0 : 1;
      const double sign = g.side[i] == 0 ? 1.0 : -1.0;
      const double onx = sign * mesh.edge_nx[e], ony = sign * mesh.edge_ny[e];
      const double len = mesh.edge_length[e];
      f.signed_len[i] = sign * len;
      g.lnx[i] = len * onx * f.inv_area;
      g.lny[i] = len * ony * f.inv_area;
      g.slot[i] = static_cast<int>((static_cast<std::size_t>(e) * 2 + g.side[i]) * gauss_points * record_size);
      const int nb = mesh.cell_neighbors[c][i];
      f.nb[i] = nb;
      if (nb >= 0) {
        dx[i] = mesh.centroid_x[nb] - cx;
        dy[i] = mesh.centroid_y[nb] - cy;
      } else {  // the centroid mirrored across the boundary edge
        const int j = (i + 1) % 3;
        const double d = 0.5 * ((g.vx[i] + g.vx[j]) * onx + (g.vy[i] + g.vy[j]) * ony);
        dx[i] = 2 * d * onx;
        dy[i] = 2 * d * ony;
      }
    }
    planes[c] = make_planes(dx, dy);
    if (options.limiter != Limiter::minmod) least_squares[c] = make_least_squares(dx, dy);
  }
}

void SchemeGeometry::set_up_terrain(const Mesh& mesh, const std::vector<BoundaryCondition>& conditions) {
  // a plan-view terrain (docs/terrain.md): no reference surface, the bed is the slope. Each
  // cell's gravity factor is c² = 1 / (1 + |grad b|²) where the chute has cos zeta (the pressure,
  // the weight, the waves); an edge point's is the mean of its two cells' (a boundary edge: its
  // cell's).
  terrain.resize(mesh.n_cells);
  for (int c = 0; c < mesh.n_cells; ++c) {
    TerrainSlope& t = terrain[c];
    t.bed_gx = mesh.cell_bed_gradient[c][0];
    t.bed_gy = mesh.cell_bed_gradient[c][1];
    t.normal_z = 1.0 / std::sqrt(1.0 + t.bed_gx * t.bed_gx + t.bed_gy * t.bed_gy);
    slope[c] = SlopeGeometry{0.0, t.normal_z * t.normal_z, 0.0, &t};
    cells[c].cos_zeta = slope[c].cos_zeta;
  }
  for (int e = 0; e < mesh.n_edges; ++e) {
    const int l = mesh.edge_cells[e][0], r = mesh.edge_cells[e][1];
    const double factor = r >= 0 ? 0.5 * (slope[l].cos_zeta + slope[r].cos_zeta) : slope[l].cos_zeta;
    for (int g = 0; g < gauss_points; ++g) gp_cos[e * gauss_points + g] = factor;
  }
  // the terrain goes on past an outflow edge: the ghost's surface, for the gradients, stands on
  // the cell's linear bed extended to the mirrored centroid (a wall's ghost is the mirror image,
  // on the same bed)
  outflow_rise.assign(3 * static_cast<std::size_t>(mesh.n_cells), 0.0);
  for (int c = 0; c < mesh.n_cells; ++c)
    for (int i = 0; i < 3; ++i) {
      const int e = mesh.cell_edges[c][i];
      if (mesh.cell_neighbors[c][i] >= 0 || conditions[mesh.edge_boundary[e]].kind != BoundaryKind::outflow) continue;
      const int a = mesh.edge_nodes[e][0], b = mesh.edge_nodes[e][1];
      const double mx = 0.5 * (mesh.node_x[a] + mesh.node_x[b]) - mesh.centroid_x[c];
      const double my = 0.5 * (mesh.node_y[a] + mesh.node_y[b]) - mesh.centroid_y[c];
      const double d = mx * mesh.edge_nx[e] + my * mesh.edge_ny[e];  // to the edge, along its normal
      const auto& g = mesh.cell_bed_gradient[c];
      outflow_rise[3 * static_cast<std::size_t>(c) + i] = 2.0 * d * (g[0] * mesh.edge_nx[e] + g[1] * mesh.edge_ny[e]);
    }
}

}  // namespace granfv
