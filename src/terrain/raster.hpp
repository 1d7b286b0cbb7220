// Rasters of real terrain (docs/terrain.md): a DEM in, peak-field maps out, through GDAL. A raster
// is a north-up grid of square or rectangular cells in map coordinates (metres of its CRS), its
// rows from the north as GDAL stores them, with the CRS carried as WKT (empty when the file has
// none, as an ESRI ASCII grid without its .prj).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace granfv {

struct RasterGrid {
  int columns = 0, rows = 0;
  double west = 0.0, north = 0.0;      // the outer corner of the first cell [m]
  double cell_x = 0.0, cell_y = 0.0;   // cell sizes, both positive [m]
  std::string crs_wkt;                 // the CRS as WKT, "" when the file names none

  std::size_t cells() const { return static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows); }
  double centre_x(int column) const { return west + (column + 0.5) * cell_x; }
  double centre_y(int row) const { return north - (row + 0.5) * cell_y; }
  double east() const { return west + columns * cell_x; }
  double south() const { return north - rows * cell_y; }
  bool same_cells(const RasterGrid& o) const;  // the same columns, rows, corner and sizes
};

struct Raster {
  RasterGrid grid;
  std::vector<double> values;  // rows from the north, columns from the west; nodata cells are NaN

  double at(int column, int row) const { return values[static_cast<std::size_t>(row) * grid.columns + column]; }
  double& at(int column, int row) { return values[static_cast<std::size_t>(row) * grid.columns + column]; }
  // Bilinear interpolation between the four cell centres around (x, y); NaN outside the centres'
  // hull or next to a nodata cell.
  double bilinear(double x, double y) const;
};

// The largest raster granfv reads: 2^28 cells (2 GiB of doubles). A header that claims more is
// refused before a value is read.
inline constexpr std::size_t max_raster_cells = std::size_t{1} << 28;

// Reads band 1 of any raster GDAL reads (GeoTIFF, ESRI ASCII grid, ...). Throws InputError naming
// path and `what` (the scene key or the role of the file) when the file is missing, is not a
// raster, is rotated or sheared, has more than max_raster_cells cells or cannot be read. Nodata
// cells become NaN.
Raster read_raster(const std::string& path, const std::string& what);

// Writes the raster as a GeoTIFF (Float64, DEFLATE) with its CRS, through path.part and a rename;
// NaN cells are written as the nodata value -9999. Throws RunFailure when it cannot.
void write_geotiff(const std::string& path, const Raster& raster);

// Whether two CRSs (WKT) name the same reference system; an empty one agrees with any.
bool same_crs(const std::string& a_wkt, const std::string& b_wkt);

}  // namespace granfv
