// Peak-field rasters compared along an avalanche path, as AvaFrame's AIMEC does (Fischer 2013,
// NHESS 13:1655–1667; docs/terrain.md gives the definitions and where they differ from AvaFrame's
// code). The rasters are resampled onto a grid that follows the path line (the thalweg): sections
// across the path every cell or less, each `domain_width` wide. Along it: the runout point (the
// last section whose largest ppr exceeds the threshold), the largest and mean value of each field,
// and, from the start of the runout area on, the true-positive, false-positive and false-negative
// areas of ppr > threshold against the reference's.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "terrain/raster.hpp"
#include "terrain/vector_file.hpp"

namespace granfv {

struct AimecOptions {
  double domain_width = 600.0;        // width of the grid across the path [m] (AIMEC's domainWidth)
  double cell_size = 0.0;             // spacing of sections and columns [m]; 0: the reference raster's
  double threshold = 1.0;             // on the runout field, ppr [kPa] (thresholdValue)
  double runout_area_angle = 10.0;    // the runout area starts where the path's slope falls to this [deg]
  double runout_area_min_length = 30.0;  // ... and stays at or below it for this length [m] (dsMin)
};

// The grid along the path: point (section i, column j) at x[i * columns + j].
struct PathGrid {
  int sections = 0, columns = 0;
  std::vector<double> s;     // distance along the path's centre line, per section [m]
  std::vector<double> x, y;  // map coordinates of each point
  std::vector<double> area;  // true (inclined) area of each point's cell [m²]
  std::vector<double> z;     // the DEM along the centre line, per section [m]
  int start_of_runout_area = 0;   // first section of the runout area (0 without a split point)
  double start_of_runout_area_angle = 0.0;  // the path's slope there [deg] (NaN without a split point)

  std::size_t at(int section, int column) const { return static_cast<std::size_t>(section) * columns + column; }
};

// Builds the grid from the DEM and the path line (oriented downhill: reversed when it ends higher
// than it starts). With a split point, the runout area starts at the first section past the split
// point's nearest section where the slope between sections is at most runout_area_angle over
// runout_area_min_length; throws InputError (naming `path_file`) when there is none.
PathGrid make_path_grid(const Raster& dem, std::vector<MapPoint> path, const std::optional<MapPoint>& split,
                        const AimecOptions& options, double cell_size, const std::string& path_file);

// A raster's values at the grid's points (bilinear; 0 outside the raster or at its nodata cells).
std::vector<double> along_path(const Raster& field, const PathGrid& grid);

struct FieldAlongPath {
  std::vector<double> cross_max;   // the largest value of each section
  std::vector<double> cross_mean;  // each section's area-weighted mean over its points with a value > 0
  double max = 0.0;                // the largest value on the grid
  double mean = 0.0;               // the area-weighted mean over the grid's points with a value > 0
};
FieldAlongPath analyse_field(const std::vector<double>& values, const PathGrid& grid);

struct Runout {
  bool found = false;
  double s = 0.0, x = 0.0, y = 0.0;  // the runout point: the largest value of the last section above the threshold
  double angle = 0.0;                // atan(drop / distance) from the first to the last section above it [deg]
  double s_top = 0.0;                // the first section above the threshold
};
Runout find_runout(const std::vector<double>& ppr, const FieldAlongPath& ppr_along, const PathGrid& grid,
                   double threshold);

struct AreaComparison {  // areas of the runout area [m²]
  double true_positive = 0.0, false_positive = 0.0, false_negative = 0.0, true_negative = 0.0;
  double reference() const { return true_positive + false_negative; }  // the reference's affected area
};
AreaComparison compare_areas(const std::vector<double>& reference, const std::vector<double>& simulation,
                             const PathGrid& grid, double threshold);

}  // namespace granfv
