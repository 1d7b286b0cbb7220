#include "app/terrain_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/error.hpp"
#include "mesh/gmsh_io.hpp"
#include "terrain/rasterize.hpp"

namespace granfv {

int command_mesh_terrain(const TerrainMeshCommand& c) {
  if (c.msh_out.empty() || std::filesystem::path(c.msh_out).extension() != ".msh")
    throw InputError(c.msh_out, "-o", "expected the .msh file to write");
  const Site site = read_site(c.site);
  const RawMesh raw = mesh_site(site, c.site, c.msh_out);
  const Mesh mesh = build_mesh(raw);
  const std::vector<double> depth = release_depths(site, mesh);
  const double volume = slope_normal_volume(mesh, depth);
  double release_plan = 0.0;
  for (int k = 0; k < mesh.n_cells; ++k) release_plan += depth[k] > 0 ? mesh.area[k] : 0.0;
  const auto& grid = site.dem.grid;
  std::printf("DEM %s: %d x %d cells of %.3f m%s\n", c.site.dem.c_str(), grid.columns, grid.rows, grid.cell_x,
              site.crs_wkt.empty() ? ", no CRS named" : "");
  std::printf("domain: %.2f ha in plan, an outline of %zu points\n", site.domain_area / 1e4, site.outline.size() - 1);
  std::printf("releases: %zu, %.2f ha in plan on the mesh, %.1f m3 (thickness normal to the slope)\n", site.releases.size(),
              release_plan / 1e4, volume);
  for (const auto& st : site.structures) {
    int cells = 0;
    for (int k = 0; k < mesh.n_cells; ++k)
      cells += mesh.cell_region[k] >= 0 && mesh.region_names[mesh.cell_region[k]] == st.name;
    std::printf("structure %s: up to %.2f m above the DEM, %d triangles\n", st.name.c_str(), st.height, cells);
  }
  std::printf("mesh: %d triangles (%.0f estimated), %zu nodes -> %s\n", mesh.n_cells, estimated_triangles(site, c.site),
              mesh.node_x.size(), c.msh_out.c_str());
  if (!c.release_tif.empty()) {
    Raster r = rasterize_cells(mesh, depth, grid);
    r.grid.crs_wkt = site.crs_wkt;
    write_geotiff(c.release_tif, r);
    std::printf("release thickness on the DEM's grid: %s\n", c.release_tif.c_str());
  }
  return 0;
}

}  // namespace granfv
