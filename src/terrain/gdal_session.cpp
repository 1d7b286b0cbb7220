#include "terrain/gdal_session.hpp"

#include <cpl_error.h>
#include <gdal.h>
#include <ogr_api.h>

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

}  // namespace granfv
