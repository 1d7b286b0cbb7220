#include "terrain/gdal_session.hpp"

#include <cpl_error.h>
#include <gdal.h>
#include <cpl_conv.h>
#include <ogr_api.h>
#include <ogr_spatialref.h>

#include <mutex>

namespace granfv {

namespace {
std::once_flag registered;
}

GdalSession::GdalSession() {
  std::call_once(registered, [] { GDALAllRegister(); });
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
}

GdalSession::~GdalSession() { CPLPopErrorHandler(); }

std::string GdalSession::last_error() const {
  const char* message = CPLGetLastErrorMsg();
  return message && *message ? message : "no reason given by GDAL";
}

bool GdalSession::failed() const { return CPLGetLastErrorType() >= CE_Failure; }

void GdalSession::clear() { CPLErrorReset(); }

std::string crs_wkt_of(const OGRSpatialReference* srs) {
  if (!srs) return "";
  char* wkt = nullptr;
  std::string out = srs->exportToWkt(&wkt) == OGRERR_NONE && wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

}  // namespace granfv
