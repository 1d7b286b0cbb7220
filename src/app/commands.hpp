// The commands of granfv's command line besides run and mesh (app/main.cpp parses them): their
// work and what they print.
#pragma once
#include <string>
#include <vector>

#include "app/simulation.hpp"
#include "io/scene.hpp"

namespace granfv {

int command_info(const std::string& path);
int command_partition(const std::string& path, const std::vector<int>& counts, const std::string& cells_out);
// ns per cell-step of a model on a fully wet square of about cells_target triangles
int command_bench(const std::string& model, double cells_target, int steps, int order, const std::string& limiter_name,
                  const std::string& json);

// a verify run's overrides of the case's scheme (negative: the case's own)
struct VerifyOverrides {
  double dry_depth = -1, speed_limit_depth = -1, desingularisation_depth = -1, cfl = -1;
  int time_levels = 1;
};
int command_verify(const std::string& name, double size, const std::string& variant, const std::string& limiter,
                   const VerifyOverrides& set, bool csv, const std::string& cells_csv);
int command_consistency(const std::string& model, double size, const std::string& variant, const std::string& limiter,
                        bool csv);
int command_release(const std::string& variant, const std::string& limiter);
int command_stability(const std::string& scene_path, const std::vector<double>& depths, double slope_degrees);
int command_verify_list();
// granfv keys: every model's [model] keys and every basal law's, as they declare them, as a
// Markdown table (docs/extending.md carries it)
int command_keys();

// What granfv run prints at the end of a run (the root's).
void print_run_report(const Scene& scene, const RunSummary& s, bool gather_output);

}  // namespace granfv
