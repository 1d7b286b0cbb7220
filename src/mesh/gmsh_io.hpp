// Reading and generating meshes through the gmsh C++ API (.msh 4.1 and 2.2, .geo).
#pragma once
#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh.hpp"

namespace granfv {

using GeoParameters = std::vector<std::pair<std::string, double>>;  // gmsh -setnumber NAME VALUE

// Reads the 3-node triangles, the nodes (z = bed elevation) and the named boundary lines of a
// .msh file. Throws InputError for unreadable files or element types other than 3-node triangles.
RawMesh read_msh(const std::string& path);

// Meshes a .geo file in 2-D with the given parameters (DefineConstant overrides) and returns
// the triangulation; writes it to msh_out when that is not empty and the mesh is valid (in the
// given .msh format version, 4.1 or 2.2; written to a temporary name, then renamed). The .geo is
// checked first (mesh/geo_guard.hpp: no commands that run programs or touch files; every
// parameter a DefineConstant of the file); meshing runs in a child process once
// use_mesh_worker is set (mesh/mesh_process.hpp), within the limits of set_mesh_limits.
RawMesh mesh_geo(const std::string& geo_path, const GeoParameters& parameters, const std::string& msh_out = "",
                 double msh_version = 4.1);

// gmsh's error lines to stderr (the mesh worker turns it on: its parent reports them).
void show_gmsh_errors(bool on);

// The meshing itself, in this process, with no checks of the .geo: for the mesh worker.
RawMesh mesh_geo_in_process(const std::string& geo_path, const GeoParameters& parameters, const std::string& msh_tmp,
                            double msh_version);

// Meshes the plane region inside `outline` (a closed ring of (x, y) points; its last point may
// repeat its first) with triangles of about size(x, y) [m]: the outline is one boundary named
// boundary_name, the surface the region "domain", and each node's third coordinate is bed(x, y).
// Writes the mesh (.msh 4.1, the bed as z) to msh_out through a temporary name when it is not
// empty. Refuses (InputError naming source) a mesh over the --max-triangles limit, or a node
// where bed is not finite (a DEM without data there).
RawMesh mesh_outline(const std::vector<std::array<double, 2>>& outline, const std::function<double(double, double)>& size,
                     const std::function<double(double, double)>& bed, const std::string& boundary_name,
                     const std::string& source, const std::string& msh_out = "");

// Either of the above, by the file's extension.
RawMesh load_mesh(const std::string& path, const GeoParameters& parameters = {});

}  // namespace granfv

namespace granfv {

// An unstructured (frontal-Delaunay) triangulation of the rectangle [x0, x1] x [y0, y1] with
// target size h, made with the gmsh API: for tests and benchmarks. Boundary names, in the order
// bottom (y = y0), right (x = x1), top (y = y1), left (x = x0). With bed, node z = bed(x, y).
RawMesh mesh_rectangle(double x0, double x1, double y0, double y1, double size,
                       const std::array<std::string, 4>& names = {"wall", "wall", "wall", "wall"},
                       const std::function<double(double, double)>& bed = nullptr);

}  // namespace granfv
