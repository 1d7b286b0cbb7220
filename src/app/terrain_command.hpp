// `granfv mesh-terrain`: a real site's DEM, domain and releases read, checked and meshed in plan
// view (terrain/site.hpp), with the release thickness as a GeoTIFF on the DEM's grid
// (docs/terrain.md).
#pragma once
#include <string>

#include "terrain/site.hpp"

namespace granfv {

struct TerrainMeshCommand {
  SiteSpec site;
  std::string msh_out;      // the mesh (.msh 4.1, the bed as z)
  std::string release_tif;  // the release thickness on the DEM's grid (optional)
};

int command_mesh_terrain(const TerrainMeshCommand& command);

}  // namespace granfv
