// GDAL for one reading or writing (terrain/): its drivers registered once, and its messages
// caught instead of printed, so that granfv reports them in its own words (the file, the fault).
#pragma once
#include <string>

class OGRSpatialReference;

namespace granfv {

// A CRS as WKT; "" for none (or one GDAL cannot write out).
std::string crs_wkt_of(const OGRSpatialReference* srs);

class GdalSession {
 public:
  GdalSession();   // registers the drivers (once per process) and installs the catching handler
  ~GdalSession();  // restores the previous handler
  GdalSession(const GdalSession&) = delete;
  GdalSession& operator=(const GdalSession&) = delete;

  std::string last_error() const;  // GDAL's last failure or error message, "" if none
  bool failed() const;             // whether a failure or error was reported since clear()
  void clear();
};

}  // namespace granfv
