#include "terrain/rasterize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granfv {

Raster rasterize_cells(const Mesh& mesh, const std::vector<double>& cell_values, const RasterGrid& grid) {
  Raster r;
  r.grid = grid;
  r.values.assign(grid.cells(), std::numeric_limits<double>::quiet_NaN());
  for (int c = 0; c < mesh.n_cells; ++c) {
    const auto& n = mesh.cell_nodes[c];
    const double x[3] = {mesh.node_x[n[0]], mesh.node_x[n[1]], mesh.node_x[n[2]]};
    const double y[3] = {mesh.node_y[n[0]], mesh.node_y[n[1]], mesh.node_y[n[2]]};
    // the columns and rows whose centres lie in the triangle's bounding box
    const auto column_of = [&](double v) { return (v - grid.west) / grid.cell_x - 0.5; };
    const auto row_of = [&](double v) { return (grid.north - v) / grid.cell_y - 0.5; };
    const int c0 = std::max(0, static_cast<int>(std::ceil(column_of(std::min({x[0], x[1], x[2]})))));
    const int c1 = std::min(grid.columns - 1, static_cast<int>(std::floor(column_of(std::max({x[0], x[1], x[2]})))));
    const int r0 = std::max(0, static_cast<int>(std::ceil(row_of(std::max({y[0], y[1], y[2]})))));
    const int r1 = std::min(grid.rows - 1, static_cast<int>(std::floor(row_of(std::min({y[0], y[1], y[2]})))));
    // inside: the three edge functions of the counter-clockwise triangle >= 0 (a centre on a
    // shared edge goes to the first triangle that claims it)
    const double twice_area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    const double tol = -1e-12 * std::abs(twice_area);
    for (int row = r0; row <= r1; ++row)
      for (int col = c0; col <= c1; ++col) {
        const double px = grid.centre_x(col), py = grid.centre_y(row);
        bool inside = true;
        for (int e = 0; e < 3 && inside; ++e) {
          const int a = e, b = (e + 1) % 3;
          inside = (x[b] - x[a]) * (py - y[a]) - (y[b] - y[a]) * (px - x[a]) >= tol;
        }
        if (inside && std::isnan(r.at(col, row))) r.at(col, row) = cell_values[c];
      }
  }
  return r;
}

}  // namespace granfv
