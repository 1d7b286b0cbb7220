#include "terrain/raster.hpp"

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "common/error.hpp"
#include "common/files.hpp"
#include "terrain/gdal_session.hpp"

namespace granfv {

bool RasterGrid::same_cells(const RasterGrid& o) const {
  const double tol = 1e-9 * std::max(cell_x, cell_y);
  return columns == o.columns && rows == o.rows && std::abs(west - o.west) <= tol * columns &&
         std::abs(north - o.north) <= tol * rows && std::abs(cell_x - o.cell_x) <= tol &&
         std::abs(cell_y - o.cell_y) <= tol;
}

double Raster::bilinear(double x, double y) const {
  // fractional column and row of (x, y) among the cell centres
  const double fc = (x - grid.west) / grid.cell_x - 0.5;
  const double fr = (grid.north - y) / grid.cell_y - 0.5;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(fc >= 0.0 && fr >= 0.0 && fc <= grid.columns - 1 && fr <= grid.rows - 1)) return nan;
  const int c0 = std::min(static_cast<int>(fc), std::max(grid.columns - 2, 0));
  const int r0 = std::min(static_cast<int>(fr), std::max(grid.rows - 2, 0));
  const int c1 = std::min(c0 + 1, grid.columns - 1), r1 = std::min(r0 + 1, grid.rows - 1);
  const double a = fc - c0, b = fr - r0;
  return (1 - a) * (1 - b) * at(c0, r0) + a * (1 - b) * at(c1, r0) + (1 - a) * b * at(c0, r1) + a * b * at(c1, r1);
}

Raster read_raster(const std::string& path, const std::string& what) {
  require_regular_file(path, std::uintmax_t{1} << 34, what);
  GdalSession gdal;
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!ds) throw InputError(path, "", "is not a raster GDAL reads (expected " + what + "): " + gdal.last_error());
  if (ds->GetRasterCount() < 1) throw InputError(path, "", "has no raster band (expected " + what + ")");
  Raster r;
  r.grid.columns = ds->GetRasterXSize();
  r.grid.rows = ds->GetRasterYSize();
  if (r.grid.columns < 2 || r.grid.rows < 2)
    throw InputError(path, "", "has " + std::to_string(r.grid.columns) + " x " + std::to_string(r.grid.rows) +
                                   " cells, expected at least 2 x 2 (" + what + ")");
  if (r.grid.cells() > max_raster_cells)
    throw InputError(path, "", "claims " + std::to_string(r.grid.columns) + " x " + std::to_string(r.grid.rows) +
                                   " cells, more than the " + std::to_string(max_raster_cells) + " granfv reads");
  double t[6];
  if (ds->GetGeoTransform(t) != CE_None)
    throw InputError(path, "", "has no georeference (origin and cell size), expected " + what);
  if (t[2] != 0.0 || t[4] != 0.0)
    throw InputError(path, "", "is rotated or sheared (geotransform terms 2 and 4 not 0); expected a north-up grid");
  if (!(t[1] > 0.0) || !(t[5] < 0.0) || !std::isfinite(t[0]) || !std::isfinite(t[3]))
    throw InputError(path, "", "has cell sizes " + std::to_string(t[1]) + ", " + std::to_string(t[5]) +
                                   ": expected a positive width and a north-up (negative) height");
  r.grid.west = t[0];
  r.grid.north = t[3];
  r.grid.cell_x = t[1];
  r.grid.cell_y = -t[5];
  r.grid.crs_wkt = crs_wkt_of(ds->GetSpatialRef());
  GDALRasterBand* band = ds->GetRasterBand(1);
  r.values.resize(r.grid.cells());
  if (band->RasterIO(GF_Read, 0, 0, r.grid.columns, r.grid.rows, r.values.data(), r.grid.columns, r.grid.rows,
                     GDT_Float64, 0, 0) != CE_None)
    throw InputError(path, "", "cannot read its values: " + gdal.last_error());
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  for (double& v : r.values)
    if ((has_nodata && (v == nodata || (std::isnan(nodata) && std::isnan(v)))) || !std::isfinite(v))
      v = std::numeric_limits<double>::quiet_NaN();
  return r;
}

void write_geotiff(const std::string& path, const Raster& raster) {
  GdalSession gdal;
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) throw RunFailure("cannot write " + path + ": GDAL has no GeoTIFF driver");
  const std::string tmp = path + ".part";
  const auto fail = [&](const std::string& why) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw RunFailure("cannot write " + path + ": " + why);
  };
  char** options = nullptr;
  options = CSLSetNameValue(options, "COMPRESS", "DEFLATE");
  options = CSLSetNameValue(options, "PREDICTOR", "3");
  GDALDataset* ds = driver->Create(tmp.c_str(), raster.grid.columns, raster.grid.rows, 1, GDT_Float64, options);
  CSLDestroy(options);
  if (!ds) fail(gdal.last_error());
  double t[6] = {raster.grid.west, raster.grid.cell_x, 0.0, raster.grid.north, 0.0, -raster.grid.cell_y};
  ds->SetGeoTransform(t);
  if (!raster.grid.crs_wkt.empty()) {
    OGRSpatialReference srs;
    if (srs.importFromWkt(raster.grid.crs_wkt.c_str()) == OGRERR_NONE) ds->SetSpatialRef(&srs);
  }
  constexpr double nodata = -9999.0;
  std::vector<double> out(raster.values);
  for (double& v : out)
    if (std::isnan(v)) v = nodata;
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(nodata);
  const bool written = band->RasterIO(GF_Write, 0, 0, raster.grid.columns, raster.grid.rows, out.data(),
                                      raster.grid.columns, raster.grid.rows, GDT_Float64, 0, 0) == CE_None;
  gdal.clear();
  GDALClose(ds);  // flushes the file: a refused write shows as an error recorded here
  if (!written || gdal.failed()) fail(gdal.last_error());
  sync_file(tmp);
  commit_file(tmp, path);
}

bool same_crs(const std::string& a_wkt, const std::string& b_wkt) {
  if (a_wkt.empty() || b_wkt.empty()) return true;
  OGRSpatialReference a, b;
  if (a.importFromWkt(a_wkt.c_str()) != OGRERR_NONE || b.importFromWkt(b_wkt.c_str()) != OGRERR_NONE) return false;
  const char* options[] = {"IGNORE_DATA_AXIS_TO_SRS_AXIS_MAPPING=YES", "CRITERION=EQUIVALENT_EXCEPT_AXIS_ORDER_GEOGCRS",
                           nullptr};
  return a.IsSame(&b, options);
}

}  // namespace granfv
