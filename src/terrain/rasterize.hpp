// Cell fields of a plan-view mesh onto a raster grid, for maps a GIS opens (docs/terrain.md):
// each raster cell takes the value of the triangle that holds its centre, NaN (written as
// nodata) where no triangle does.
#pragma once
#include <vector>

#include "mesh/mesh.hpp"
#include "terrain/raster.hpp"

namespace granfv {

Raster rasterize_cells(const Mesh& mesh, const std::vector<double>& cell_values, const RasterGrid& grid);

}  // namespace granfv
