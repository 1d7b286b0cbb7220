// Helpers shared by the tests: unstructured gmsh meshes of rectangles with a bed, and runs.
#pragma once
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "mesh/gmsh_io.hpp"
#include "mesh/mesh.hpp"
#include "solver/solver.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granfv::test {

inline constexpr double deg = M_PI / 180;  // degrees to radians

// The paper's Darmstadt chute: a 40 degree incline of 0.9335 m, an arc of 0.1465 m to the
// horizontal, a flat runout of 0.835 m (docs/scheme.md, "Geometry").
inline ChuteProfile darmstadt_chute() {
  return ChuteProfile({{0.9335, 40 * deg, 40 * deg}, {0.1465, 40 * deg, 0.0}, {0.835, 0.0, 0.0}});
}

// OpenMP's thread count for the parallel regions that follow (a build without OpenMP runs one).
inline void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

inline Mesh rectangle(double x0, double x1, double y0, double y1, double size,
                      std::function<double(double, double)> bed = nullptr,
                      std::array<std::string, 4> names = {"wall", "wall", "wall", "wall"}) {
  return build_mesh(mesh_rectangle(x0, x1, y0, y1, size, names, bed));
}

// A wall for every mesh boundary name.
inline std::vector<BoundaryCondition> walls(const Mesh& m) {
  return std::vector<BoundaryCondition>(m.boundary_names.size(), BoundaryCondition{BoundaryKind::wall, {}});
}

// The first conserved quantity over the mesh (the dry model's volume, the mixture's mass).
template <class Solver>
double total_mass(const Solver& s) {
  double m = 0;
  for (int c = 0; c < s.n_cells(); ++c) m += s.cons(0)[c] * s.mesh().area[c];
  return m;
}

// An emerged bump (a dry island) in the unit square: b = 0.3 - 2 r^2 around (0.5, 0.5), cut at 0.
inline double island_bump(double x, double y) {
  return std::max(0.0, 0.3 - 2.0 * ((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)));
}

// One condition per mesh boundary name: "outflow" is transmissive, every other name a wall.
inline std::vector<BoundaryCondition> walls_and_outflow(const Mesh& m) {
  std::vector<BoundaryCondition> bc;
  for (const auto& name : m.boundary_names) bc.push_back({name == "outflow" ? BoundaryKind::outflow : BoundaryKind::wall, {}});
  return bc;
}

inline std::string source_path(const std::string& rel) { return std::string(GRANFV_SOURCE_DIR) + "/" + rel; }

// The dam chute's mesh, coarse: wet/dry fronts, the obstacle, partially flooded cells.
inline Mesh dam_mesh() {
  return build_mesh(mesh_geo(source_path("geo/chute_dam.geo"), {{"size_far", 0.03}, {"size_near", 0.008}}));
}

// An empty directory under the system's temporary directory.
inline std::string fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("granfv_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

}  // namespace granfv::test
