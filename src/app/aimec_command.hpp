// `granfv aimec`: two runs' peak-field rasters compared along the avalanche path
// (terrain/aimec.hpp; docs/terrain.md).
#pragma once
#include <string>

#include "terrain/aimec.hpp"

namespace granfv {

struct AimecCommand {
  std::string dem, path, split;       // the DEM, the path line, the split point (optional)
  std::string reference, simulation;  // result prefixes: PREFIX_ppr.tif or .asc, and _pft, _pfv if present
  std::string sections_csv;           // per-section values (optional)
  std::string summary_csv;            // the figures as key,reference,simulation rows (optional)
  AimecOptions options;
};

// Prints the comparison table; returns the exit code (InputError is thrown for bad input).
int command_aimec(const AimecCommand& command);

}  // namespace granfv
