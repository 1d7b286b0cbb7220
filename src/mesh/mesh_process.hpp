// Meshing a .geo (and reading a .msh) in a child process, with a wall-time limit, a memory limit and a limit on the
// number of triangles: an endless loop in a .geo, a mesh size far too small for the domain or a
// crash inside gmsh then ends with a clear error instead of a hang or an abort (docs/robustness.md).
// The child is granfv itself (`granfv mesh-worker`, hidden); it sends the triangulation back as
// a RawMesh file, bit for bit what in-process meshing gives.
#pragma once
#include <cstddef>
#include <string>

#include "mesh/gmsh_io.hpp"

namespace granfv {

struct MeshLimits {
  double seconds = 600.0;               // wall time of one meshing
  std::size_t max_triangles = 20000000;  // triangles of one mesh
};

// Process-wide: once set (granfv's main does), mesh_geo meshes in a child running executable;
// unset (tests, library use), it meshes in this process. The limits apply either way (the wall
// time only in the child).
void use_mesh_worker(const std::string& executable);
const std::string& mesh_worker();
void set_mesh_limits(const MeshLimits& limits);
const MeshLimits& mesh_limits();

// In the parent: runs the worker on geo with the parameters (or on a .msh, which it reads); writes
// the .msh to msh_tmp when it is not empty. Throws InputError (the child's own message, a
// timeout, a crash) or Interrupted.
RawMesh mesh_geo_in_child(const std::string& geo, const GeoParameters& parameters, const std::string& msh_tmp,
                          double msh_version);

// The RawMesh file between worker and parent.
void write_raw_mesh(const std::string& path, const RawMesh& raw);
RawMesh read_raw_mesh(const std::string& path, const std::string& source);
RawMesh parse_raw_mesh(const std::string& data, const std::string& source);

// A fresh private directory under $TMPDIR (or /tmp), removed with everything in it at the end;
// the ones that killed granfv processes left are removed when the next is made.
class TempDirectory {
 public:
  TempDirectory();
  ~TempDirectory();
  TempDirectory(const TempDirectory&) = delete;
  TempDirectory& operator=(const TempDirectory&) = delete;
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace granfv
