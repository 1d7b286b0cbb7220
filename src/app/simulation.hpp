// A scene run from file to outputs: scene -> mesh -> solver -> VTU/PVD, diagnostics, probes.
// The composition layer over io/ and solver/; the granfv command is a thin front over it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/scene.hpp"
#include "mesh/mesh.hpp"
#include "solver/solver.hpp"

namespace granfv {

struct RunOptions {
  std::string output_directory;  // overrides the scene's when not empty
  std::string restart;           // a checkpoint to continue from
  int threads = 0;               // 0: OpenMP's default
  bool quiet = false;
  long stop_after_steps = -1;    // for tests: behave as if interrupted after this many steps
  // distributed: partition the blocks again by the active cells when the busiest rank owns more
  // than this many times the mean of them (0: never), at most every repartition_steps steps
  double repartition_imbalance = 1.1;
  long repartition_steps = 50;
  // distributed: each output one VTU gathered on the root, not a .pvtu of the ranks' pieces
  bool gather_output = false;
};

struct RunSummary {
  std::string pvd, diagnostics;
  std::string maps, obstacles;   // the hazard maps and the obstacles' summary (empty: none)
  std::vector<std::string> rasters;  // a terrain run's peak maps as GeoTIFFs (docs/terrain.md)
  double kinetic_energy_stop_time = -1.0;  // when [time] kinetic_energy_stop ended the run (-1: it did not)
  long steps = 0;
  long cell_steps = 0;           // steps times all cells
  long active_cell_steps = 0;    // cells computed (the active set), summed over steps
  long local_retakes = 0;        // local time steps: macro steps taken again as global steps
  double wall_seconds = 0, solver_seconds = 0;
  double output_seconds = 0;  // VTU fields, the .pvd and checkpoints
  double check_seconds = 0;   // per-step checks, peaks and the diagnostics CSV
  double mass_initial = 0, mass_final = 0, mass_outflow = 0;
  double relative_mass_error = 0;  // (final + outflow - initial) / initial
  int outputs_written = 0;
  int repartitions = 0;          // distributed: how often the blocks were partitioned again
  double repartition_seconds = 0;
  // distributed: the busiest rank's owned active cells over the mean, summed over the steps
  // (1: balanced; what the slowest rank's share of the work costs the run)
  double load_imbalance = 1.0;
  bool interrupted = false;      // SIGINT or SIGTERM: checkpoint written, exit code 130
  std::string checkpoint;        // the last checkpoint written
  PhaseTimes phases;
};

// The hash of everything in a scene that decides its state at a given time (mesh, chute, model,
// initial state, boundaries, numerics, output schedule; not the end time): a checkpoint is only
// taken by a scene with the same hash.
std::uint64_t scene_hash(const Scene& scene, const Mesh& mesh);

// Validates the scene, the mesh and the boundary mapping, then runs. Throws InputError before
// anything is written; RunFailure (after writing the last good state) if the run breaks down.
RunSummary run_scene(const Scene& scene, const RunOptions& options);

// A terrain scene's site (its DEM, releases, structures) read and checked into scene.site and its
// release (scene.initial.site); InputError naming the scene, [terrain] and the file. A chute
// scene, or one already read, is left as it is.
void read_scene_site(Scene& scene);
// The mesh of a scene, validated (used by run_scene and by tests); a terrain scene's site must
// have been read (read_scene_site).
Mesh load_scene_mesh(const Scene& scene);
// The scene's boundary condition for each of the mesh's boundary names (InputError if unmapped).
std::vector<BoundaryCondition> boundary_conditions(const Scene& scene, const Mesh& mesh);
// [gate]: the interior edges of the mesh on the line x = gate_x (Solver::set_gate); check_gate
// throws an InputError naming [gate] x where there are none
std::vector<int> gate_edges(const Scene& scene, const Mesh& mesh);
void check_gate(const Scene& scene, const Mesh& mesh);

// Cell average of f(x, y) over cell c by the midpoint rule on a 4x4 subdivision (16 points).
template <class F>
double cell_average(const Mesh& m, int c, F&& f) {
  const auto& t = m.cell_nodes[c];
  const double x0 = m.node_x[t[0]], y0 = m.node_y[t[0]];
  const double ax = m.node_x[t[1]] - x0, ay = m.node_y[t[1]] - y0;
  const double bx = m.node_x[t[2]] - x0, by = m.node_y[t[2]] - y0;
  constexpr int n = 4;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      // upward sub-triangle centroid
      double s = (i + 1.0 / 3.0) / n, r = (j + 1.0 / 3.0) / n;
      sum += f(x0 + s * ax + r * bx, y0 + s * ay + r * by);
      if (i + j < n - 1) {  // downward sub-triangle
        s = (i + 2.0 / 3.0) / n, r = (j + 2.0 / 3.0) / n;
        sum += f(x0 + s * ax + r * bx, y0 + s * ay + r * by);
      }
    }
  return sum / (n * n);
}

// The scene's initial depth in cell c (its cell average).
double initial_depth(const Mesh& m, int c, const InitialCondition& ic);
// Sets the scene's initial state on a solver.
template <class Model>
void set_initial_state(Solver<Model>& solver, const InitialCondition& ic);

}  // namespace granfv
