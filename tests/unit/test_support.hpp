// Helpers shared by the tests: unstructured gmsh meshes of rectangles with a bed, and runs.
#pragma once
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "mesh/gmsh_io.hpp"
#include "mesh/mesh.hpp"
#include "solver/solver.hpp"

namespace granfv::test {

inline Mesh rectangle(double x0, double x1, double y0, double y1, double size,
                      std::function<double(double, double)> bed = nullptr,
                      std::array<std::string, 4> names = {"wall", "wall", "wall", "wall"}) {
  return build_mesh(mesh_rectangle(x0, x1, y0, y1, size, names, bed));
}

// One condition per mesh boundary name: "outflow" is transmissive, every other name a wall.
inline std::vector<BoundaryCondition> walls_and_outflow(const Mesh& m) {
  std::vector<BoundaryCondition> bc;
  for (const auto& name : m.boundary_names) bc.push_back({name == "outflow" ? BoundaryKind::outflow : BoundaryKind::wall, {}});
  return bc;
}

inline std::string source_path(const std::string& rel) { return std::string(GRANFV_SOURCE_DIR) + "/" + rel; }

// An empty directory under the system's temporary directory.
inline std::string fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("granfv_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

}  // namespace granfv::test
