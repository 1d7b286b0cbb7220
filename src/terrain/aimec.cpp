#include "terrain/aimec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.hpp"

namespace granfv {

namespace {

constexpr double rad_to_deg = 180.0 / M_PI;

double distance(MapPoint a, MapPoint b) { return std::hypot(b.x - a.x, b.y - a.y); }

// Ratio of the DEM's true surface to its plan area at (x, y), sqrt(1 + |grad z|²), from central
// differences of the bilinear surface over one cell; 1 where the DEM does not reach.
double slope_area_factor(const Raster& dem, double x, double y) {
  const double hx = dem.grid.cell_x, hy = dem.grid.cell_y;
  const double zx = (dem.bilinear(x + hx, y) - dem.bilinear(x - hx, y)) / (2 * hx);
  const double zy = (dem.bilinear(x, y + hy) - dem.bilinear(x, y - hy)) / (2 * hy);
  const double f = std::sqrt(1.0 + zx * zx + zy * zy);
  return std::isfinite(f) ? f : 1.0;
}

// The section where the runout area starts: the first past the split point's nearest whose slope
// (from the section before) is at most `angle` over at least `min_length` of consecutive sections.
int start_of_runout_area(const PathGrid& g, MapPoint split, double angle, double min_length, double& found_angle,
                         const std::string& path_file) {
  const int centre = g.columns / 2;
  int split_section = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < g.sections; ++i) {
    const double d = std::hypot(g.x[g.at(i, centre)] - split.x, g.y[g.at(i, centre)] - split.y);
    if (d < best) best = d, split_section = i;
  }
  std::vector<double> slope(static_cast<std::size_t>(g.sections), 0.0);
  for (int i = 1; i < g.sections; ++i)
    slope[static_cast<std::size_t>(i)] = std::atan2(g.z[i - 1] - g.z[i], g.s[i] - g.s[i - 1]) * rad_to_deg;
  if (g.sections > 1) slope[0] = slope[1];
  const auto below = [&](int i) { return slope[static_cast<std::size_t>(i)] <= angle && g.s[i] > g.s[split_section]; };
  for (int i = 0; i < g.sections; ++i) {
    if (!below(i)) continue;
    double length = 0.0;
    int j = i;
    while (j + 1 < g.sections && below(j + 1) && length < min_length) length += g.s[j + 1] - g.s[j], ++j;
    if (length >= min_length) {
      found_angle = slope[static_cast<std::size_t>(i)];
      return i;
    }
    i = j;
  }
  throw InputError(path_file, "",
                   "no part of the path past the split point is at most " + std::to_string(angle) + " degrees steep over " +
                       std::to_string(min_length) + " m: the runout area cannot be found");
}

}  // namespace

PathGrid make_path_grid(const Raster& dem, std::vector<MapPoint> path, const std::optional<MapPoint>& split,
                        const AimecOptions& options, double cell_size, const std::string& path_file) {
  path.erase(std::unique(path.begin(), path.end(), [](MapPoint a, MapPoint b) { return a.x == b.x && a.y == b.y; }),
             path.end());
  if (path.size() < 2) throw InputError(path_file, "", "the path has fewer than two distinct points");
  if (!(cell_size > 0.0) || !(options.domain_width > 2 * cell_size))
    throw InputError(path_file, "", "the domain width must exceed two cells of the (s, l) grid");
  const double z_first = dem.bilinear(path.front().x, path.front().y);
  const double z_last = dem.bilinear(path.back().x, path.back().y);
  if (std::isnan(z_first) || std::isnan(z_last)) throw InputError(path_file, "", "the path's ends lie outside the DEM");
  if (z_last > z_first) std::reverse(path.begin(), path.end());

  // the normal at each vertex bisects the path's turn there (central differences of its neighbours)
  const std::size_t n = path.size();
  const double half = 0.5 * options.domain_width;
  std::vector<MapPoint> left(n), right(n);
  for (std::size_t i = 0; i < n; ++i) {
    const MapPoint a = path[i == 0 ? 0 : i - 1], b = path[i + 1 == n ? n - 1 : i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    const double nx = -dy / len, ny = dx / len;
    left[i] = {path[i].x + half * nx, path[i].y + half * ny};
    right[i] = {path[i].x - half * nx, path[i].y - half * ny};
  }
  PathGrid g;
  g.columns = static_cast<int>(std::ceil(options.domain_width / cell_size));
  if (g.columns % 2 == 0) ++g.columns;  // odd, so that the centre line is a column
  const auto add_section = [&](MapPoint l_point, MapPoint r_point) {
    for (int j = 0; j < g.columns; ++j) {
      const double t = static_cast<double>(j) / (g.columns - 1);
      g.x.push_back(l_point.x + t * (r_point.x - l_point.x));
      g.y.push_back(l_point.y + t * (r_point.y - l_point.y));
    }
    ++g.sections;
  };
  // each segment cut so that neither edge of the grid steps more than one cell
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double longest = std::max(distance(left[i], left[i + 1]), distance(right[i], right[i + 1]));
    const int m = static_cast<int>(std::ceil(longest / cell_size)) + 1;
    for (int k = 0; k + 1 < m; ++k) {
      const double t = static_cast<double>(k) / (m - 1);
      add_section({left[i].x + t * (left[i + 1].x - left[i].x), left[i].y + t * (left[i + 1].y - left[i].y)},
                  {right[i].x + t * (right[i + 1].x - right[i].x), right[i].y + t * (right[i + 1].y - right[i].y)});
    }
  }
  add_section(left[n - 1], right[n - 1]);

  const int centre = g.columns / 2;
  g.s.assign(static_cast<std::size_t>(g.sections), 0.0);
  g.z.assign(static_cast<std::size_t>(g.sections), std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < g.sections; ++i) {
    if (i > 0)
      g.s[i] = g.s[i - 1] + std::hypot(g.x[g.at(i, centre)] - g.x[g.at(i - 1, centre)],
                                       g.y[g.at(i, centre)] - g.y[g.at(i - 1, centre)]);
    g.z[i] = dem.bilinear(g.x[g.at(i, centre)], g.y[g.at(i, centre)]);
  }
  // each point's cell: the quadrilateral to its next section and column (the last section and
  // column mirror their previous), times the slope's area factor
  g.area.assign(g.x.size(), 0.0);
  for (int i = 0; i < g.sections; ++i)
    for (int j = 0; j < g.columns; ++j) {
      const int i0 = i + 1 < g.sections ? i : i - 1, j0 = j + 1 < g.columns ? j : j - 1;
      const std::size_t p[4] = {g.at(i0, j0), g.at(i0 + 1, j0), g.at(i0 + 1, j0 + 1), g.at(i0, j0 + 1)};
      double twice = 0.0;
      for (int k = 0; k < 4; ++k) twice += g.x[p[k]] * g.y[p[(k + 1) % 4]] - g.x[p[(k + 1) % 4]] * g.y[p[k]];
      const std::size_t at = g.at(i, j);
      g.area[at] = 0.5 * std::abs(twice) * slope_area_factor(dem, g.x[at], g.y[at]);
    }
  g.start_of_runout_area_angle = std::numeric_limits<double>::quiet_NaN();
  if (split)
    g.start_of_runout_area = start_of_runout_area(g, *split, options.runout_area_angle, options.runout_area_min_length,
                                                  g.start_of_runout_area_angle, path_file);
  return g;
}

std::vector<double> along_path(const Raster& field, const PathGrid& grid) {
  std::vector<double> v(grid.x.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double f = field.bilinear(grid.x[k], grid.y[k]);
    v[k] = std::isnan(f) ? 0.0 : f;
  }
  return v;
}

FieldAlongPath analyse_field(const std::vector<double>& values, const PathGrid& grid) {
  FieldAlongPath f;
  f.cross_max.assign(static_cast<std::size_t>(grid.sections), 0.0);
  f.cross_mean.assign(static_cast<std::size_t>(grid.sections), 0.0);
  double sum = 0.0, area = 0.0;
  for (int i = 0; i < grid.sections; ++i) {
    double s_sum = 0.0, s_area = 0.0, s_max = 0.0;
    for (int j = 0; j < grid.columns; ++j) {
      const std::size_t k = grid.at(i, j);
      s_max = std::max(s_max, values[k]);
      if (values[k] > 0.0) s_sum += values[k] * grid.area[k], s_area += grid.area[k];
    }
    f.cross_max[i] = s_max;
    f.cross_mean[i] = s_area > 0.0 ? s_sum / s_area : 0.0;
    f.max = std::max(f.max, s_max);
    sum += s_sum, area += s_area;
  }
  f.mean = area > 0.0 ? sum / area : 0.0;
  return f;
}

Runout find_runout(const std::vector<double>& ppr, const FieldAlongPath& ppr_along, const PathGrid& grid,
                   double threshold) {
  Runout r;
  int top = -1, last = -1;
  for (int i = 0; i < grid.sections; ++i)
    if (ppr_along.cross_max[i] > threshold) {
      if (top < 0) top = i;
      last = i;
    }
  if (last < 0) return r;
  r.found = true;
  r.s = grid.s[last];
  r.s_top = grid.s[top];
  int best = 0;
  for (int j = 1; j < grid.columns; ++j)
    if (ppr[grid.at(last, j)] > ppr[grid.at(last, best)]) best = j;
  r.x = grid.x[grid.at(last, best)];
  r.y = grid.y[grid.at(last, best)];
  r.angle = last > top ? std::atan((grid.z[top] - grid.z[last]) / (grid.s[last] - grid.s[top])) * rad_to_deg : 0.0;
  return r;
}

AreaComparison compare_areas(const std::vector<double>& reference, const std::vector<double>& simulation,
                             const PathGrid& grid, double threshold) {
  AreaComparison a;
  for (int i = grid.start_of_runout_area; i < grid.sections; ++i)
    for (int j = 0; j < grid.columns; ++j) {
      const std::size_t k = grid.at(i, j);
      const bool ref = reference[k] > threshold, sim = simulation[k] > threshold;
      (ref ? (sim ? a.true_positive : a.false_negative) : (sim ? a.false_positive : a.true_negative)) += grid.area[k];
    }
  return a;
}

}  // namespace granfv
