#include "app/commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "common/error.hpp"
#include "common/files.hpp"
#include "mesh/gmsh_io.hpp"
#include "mesh/mesh.hpp"
#include "mesh/partition.hpp"
#include "models/basal_laws.hpp"
#include "models/registry.hpp"
#include "parallel/ranks.hpp"
#include "solver/solver.hpp"
#include "verification/cases.hpp"
#include "verification/consistency.hpp"
#include "verification/stability.hpp"

namespace granfv {
namespace {

// The process's peak resident set (VmHWM in /proc/self/status), in bytes; 0 if unknown.
double peak_resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0.0;
  char line[256];
  double kb = 0.0;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "VmHWM: %lf kB", &kb) == 1) break;
  std::fclose(f);
  return kb * 1024.0;
}

template <class Model>
int bench_model(const Mesh& mesh, int steps, int order, Limiter limiter, const std::string& json) {
  // A fully wet square with a smooth surface perturbation: every cell does the full work.
  SchemeOptions opt;
  opt.order = order;
  opt.limiter = limiter;
  const ChuteProfile chute({ChuteSegment{1.0, 30.0 * M_PI / 180, 30.0 * M_PI / 180}});
  Solver<Model> solver(mesh, chute, Model(Model::bench_parameters()), opt, {BoundaryCondition{BoundaryKind::wall, {}}});
  for (int c = 0; c < mesh.n_cells; ++c) {
    const double x = mesh.centroid_x[c], y = mesh.centroid_y[c];
    const double P[4] = {0.1 + 0.02 * std::sin(6 * x) * std::cos(5 * y), 0.5, 0.1, 0.6};
    solver.set_primitive(c, P);
  }
  solver.step(1e9);  // warm-up
  solver.times = PhaseTimes{};
  const long cs0 = solver.cell_steps;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) solver.step(1e9);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cs = static_cast<double>(solver.cell_steps - cs0);
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  std::printf("bench %s model, order %d, %s, ssp_rk2, %d cells, %d steps, %d thread(s)\n", Model::name, order,
              to_string(limiter), mesh.n_cells, steps, threads);
  std::printf("  wall %.3f s, %.1f ns per cell-step, %.3g cell-steps per second\n", wall, 1e9 * wall / cs, cs / wall);
  for (int i = 0; i < PhaseTimes::n; ++i)
    std::printf("  %-12s %7.1f ns per cell-step\n", PhaseTimes::names[i], 1e9 * solver.times.seconds[i] / cs);
  const double peak = peak_resident_bytes();
  std::printf("  peak resident memory %.1f MB, %.0f bytes per cell (the whole process: gmsh and VTK included)\n",
              peak / 1e6, peak / mesh.n_cells);
  if (!json.empty()) {
    FILE* f = std::fopen(json.c_str(), "w");
    if (!f) throw InputError(json, "", "cannot write the benchmark file");
    std::fprintf(f, "{\"model\": \"%s\", \"order\": %d, \"limiter\": \"%s\", \"cells\": %d, \"steps\": %d, \"threads\": %d, \"wall_s\": %.6f, "
                    "\"ns_per_cell_step\": %.3f", Model::name, order, to_string(limiter), mesh.n_cells, steps, threads, wall, 1e9 * wall / cs);
    for (int i = 0; i < PhaseTimes::n; ++i)
      std::fprintf(f, ", \"%s_ns\": %.3f", PhaseTimes::names[i], 1e9 * solver.times.seconds[i] / cs);
    std::fprintf(f, ", \"peak_bytes_per_cell\": %.0f}\n", peak / mesh.n_cells);
    std::fclose(f);
  }
  return 0;
}

// the variant by name, with another limiter where one is given
verification::Variant variant_with(const std::string& variant, const std::string& limiter) {
  verification::Variant v = verification::find_variant(variant);
  if (!limiter.empty()) {
    v.options.limiter = limiter_named(limiter);
    v.name += "+limiter-" + limiter;
  }
  return v;
}

}  // namespace

int command_info(const std::string& path) {
  const RawMesh raw = load_mesh(path);
  const MeshCheck check = check_mesh(raw);
  std::printf("mesh        %s\n", path.c_str());
  std::printf("nodes       %zu\ntriangles   %zu\nboundary    %zu edges\n", raw.nodes.size(), raw.triangles.size(),
              raw.boundary_edges.size());
  if (check.ok()) {
    const Mesh m = build_mesh(raw);
    double lmin = INFINITY, lmax = 0, rmin = INFINITY, bmin = INFINITY, bmax = -INFINITY;
    for (int e = 0; e < m.n_edges; ++e) lmin = std::min(lmin, m.edge_length[e]), lmax = std::max(lmax, m.edge_length[e]);
    for (int c = 0; c < m.n_cells; ++c) rmin = std::min(rmin, m.inradius[c]);
    for (double b : m.node_b) bmin = std::min(bmin, b), bmax = std::max(bmax, b);
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (std::size_t i = 0; i < m.node_x.size(); ++i) {
      x0 = std::min(x0, m.node_x[i]), x1 = std::max(x1, m.node_x[i]);
      y0 = std::min(y0, m.node_y[i]), y1 = std::max(y1, m.node_y[i]);
    }
    double volume = 0;
    for (int c = 0; c < m.n_cells; ++c) volume += m.area[c] * m.cell_bed[c];
    std::printf("extent      x [%g, %g], y [%g, %g] m\n", x0, x1, y0, y1);
    std::printf("area        %.6g m^2\n", m.total_area());
    std::printf("edge length %.4g to %.4g m; smallest inradius %.4g m\n", lmin, lmax, rmin);
    std::printf("bed         %.4g to %.4g m; obstacle volume %.6g m^3\n", bmin, bmax, volume);
    std::map<std::string, int> count;
    for (int e = 0; e < m.n_edges; ++e)
      if (m.edge_boundary[e] >= 0) count[m.boundary_names[m.edge_boundary[e]]]++;
    for (const auto& [name, k] : count) {
      const bool known = name == "wall" || name == "outflow" || name == "inflow";
      std::printf("boundary    %-12s %6d edges%s\n", name.c_str(), k, known ? "" : "  (a scene must map this name)");
    }
    std::vector<int> cells(m.region_names.size(), 0);
    for (int r : m.cell_region)
      if (r >= 0) ++cells[r];
    for (std::size_t r = 0; r < m.region_names.size(); ++r)
      std::printf("surface     %-12s %6d cells%s\n", m.region_names[r].c_str(), cells[r],
                  is_obstacle_name(m.region_names[r]) ? "  (an obstacle: its loads are reported)" : "");
    std::printf("verdict     valid\n");
    return 0;
  }
  std::printf("verdict     INVALID\n");
  for (const auto& p : check.problems) std::printf("  - %s\n", p.c_str());
  return 2;
}

// granfv partition: one row per part count, from METIS's partition of the dual graph.
int command_partition(const std::string& path, const std::vector<int>& counts, const std::string& cells_out) {
  const Mesh m = build_mesh(load_mesh(path));
  std::printf("%s: %d cells, %d interior edges\n", path.c_str(), m.n_cells, m.n_edges - static_cast<int>(std::count_if(
      m.edge_cells.begin(), m.edge_cells.end(), [](const auto& e) { return e[1] < 0; })));
  std::printf("parts,edge_cut,cut_share,halo_depth1,halo_depth1_share,halo_depth2,halo_depth2_share,most_neighbours,imbalance,seconds\n");
  Partition last;
  for (int n : counts) {
    if (n > m.n_cells) throw InputError("command line", "partition -n", "more parts (" + std::to_string(n) + ") than cells");
    const auto t0 = std::chrono::steady_clock::now();
    last = partition_mesh(m, n);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%d,%ld,%.4g,%ld,%.4g,%ld,%.4g,%d,%.4f,%.2f\n", n, last.edge_cut,
                static_cast<double>(last.edge_cut) / std::max(1L, last.interior_edges), last.halo_cells_depth1,
                static_cast<double>(last.halo_cells_depth1) / m.n_cells, last.halo_cells_depth2,
                static_cast<double>(last.halo_cells_depth2) / m.n_cells, last.neighbours_max, last.imbalance, seconds);
  }
  if (!cells_out.empty()) {
    std::string text = "cell,x,y,part\n";
    char row[96];
    for (int c = 0; c < m.n_cells; ++c) {
      std::snprintf(row, sizeof row, "%d,%.9g,%.9g,%d\n", c, m.centroid_x[c], m.centroid_y[c], last.part[c]);
      text += row;
    }
    write_file_atomically(cells_out, text);
  }
  return 0;
}

int command_bench(const std::string& model, double cells_target, int steps, int order, const std::string& limiter_name,
                  const std::string& json) {
  const Limiter limiter = limiter_named(limiter_name);
  const double size = std::sqrt(1.0 / (cells_target * std::sqrt(3.0) / 4.0));
  const Mesh mesh = build_mesh(mesh_rectangle(0, 1, 0, 1, size));
  int code = 2;
  if (!with_model(model, [&]<class Model>() { code = bench_model<Model>(mesh, steps, order, limiter, json); }))
    throw InputError("command line", "bench --model", "unknown model \"" + model + "\" (expected one of " + model_names() + ")");
  return code;
}

int command_verify(const std::string& name, double size, const std::string& variant, const std::string& limiter,
                   const VerifyOverrides& set, bool csv, const std::string& cells_csv) {
  using namespace verification;
  const CaseInfo& info = find_case(name);
  Variant v = variant_with(variant, limiter);
  v.options = case_options(name, v.options);
  if (set.dry_depth >= 0) v.options.dry_depth = set.dry_depth;
  if (set.speed_limit_depth >= 0) v.options.speed_limit_depth = set.speed_limit_depth;
  if (set.desingularisation_depth >= 0) v.options.desingularisation_depth = set.desingularisation_depth;
  if (set.cfl > 0) v.options.cfl = set.cfl;
  if (set.time_levels > 1 && v.options.time_integrator != TimeIntegrator::ssp_rk2)
    throw InputError("command line", "verify --time-levels", "local time steps need a variant with the ssp_rk2 integrator (" + v.name + " has " +
                                          to_string(v.options.time_integrator) + ")");
  v.options.time_levels = set.time_levels;
  const CaseResult r = run_case(name, size > 0 ? size : info.default_size, v.options, cells_csv);
  if (csv) {
    std::printf("case,variant,size,cells,steps,simulated_time,wall_s,l1,linf,front_error,front_cells,min_depth,mass_change,l2\n");
    std::printf("%s,%s,%g,%d,%ld,%.9g,%.6f,%.9e,%.9e,%.6e,%.4f,%.6e,%.3e,%.9e\n", r.name.c_str(), v.name.c_str(), r.size, r.cells,
                r.steps, r.simulated_time, r.wall_seconds, r.l1, r.linf, r.front_error, r.front_cells, r.min_depth,
                r.mass_change, r.l2);
    return 0;
  }
  std::printf("%s (%s), variant %s, size %g m: %d triangles, %ld steps to t = %.6g s, %.3f s wall\n", r.name.c_str(),
              info.description.c_str(), v.name.c_str(), r.size, r.cells, r.steps, r.simulated_time, r.wall_seconds);
  std::printf("  relative L1(h) %.4e, relative L2(h) %.4e, relative Linf(h) %.4e, smallest depth %.3e, mass change %.2e\n",
              r.l1, r.l2, r.linf, r.min_depth, r.mass_change);
  if (r.front_error >= 0)
    std::printf("  %s: off by %.4g m (%.2f mean edge lengths)\n", info.front.c_str(), r.front_error, r.front_cells);
  return 0;
}

// granfv verify consistency: the semi-discrete operator against the equations (docs/scheme.md)
int command_consistency(const std::string& model, double size, const std::string& variant, const std::string& limiter,
                        bool csv) {
  using namespace verification;
  const Variant v = variant_with(variant, limiter);
  const ConsistencyResult r = consistency(model, size, v.options);
  if (csv) {
    std::printf("model,variant,size,cells,interior_cells");
    for (const auto& c : r.components) std::printf(",weak_%s", c.c_str());
    for (const auto& c : r.components) std::printf(",pointwise_%s", c.c_str());
    std::printf("\n%s,%s,%g,%d,%d", r.model.c_str(), v.name.c_str(), r.size, r.cells, r.interior_cells);
    for (double e : r.weak) std::printf(",%.6e", e);
    for (double e : r.pointwise) std::printf(",%.6e", e);
    std::printf("\n");
    return 0;
  }
  std::printf("consistency of the %s model's semi-discrete operator, variant %s, size %g m: %d triangles (%d measured)\n",
              r.model.c_str(), v.name.c_str(), r.size, r.cells, r.interior_cells);
  for (std::size_t k = 0; k < r.components.size(); ++k)
    std::printf("  %-4s weak %.4e  cell-wise L1 %.4e\n", r.components[k].c_str(), r.weak[k], r.pointwise[k]);
  return 0;
}

// granfv verify release: the varying-fraction release at orders 1 and 2, three sizes, against a
// finer second-order run (docs/scheme.md)
int command_release(const std::string& variant, const std::string& limiter) {
  using namespace verification;
  const Variant second = variant_with(variant, limiter), first = variant_with("o1-euler", "");
  const double reference_size = 0.0125;
  const ReleaseResult ref = mixture_release(reference_size, second.options);
  std::printf("mixture release, reference: %s at %g m (%d triangles, %ld steps)\n", second.name.c_str(), reference_size,
              ref.cells, ref.steps);
  std::printf("size,cells,h_first_vs_second,h_second_vs_reference,h_first_vs_reference,ms_first_vs_second,"
              "ms_second_vs_reference,ms_first_vs_reference\n");
  for (double size : {0.1, 0.05, 0.025}) {
    const ReleaseResult a = mixture_release(size, first.options), b = mixture_release(size, second.options);
    std::printf("%g,%d,%.4e,%.4e,%.4e,%.4e,%.4e,%.4e\n", size, a.cells, release_distance(a.depth, b.depth),
                release_distance(b.depth, ref.depth), release_distance(a.depth, ref.depth),
                release_distance(a.solid, b.solid), release_distance(b.solid, ref.solid),
                release_distance(a.solid, ref.solid));
  }
  return 0;
}

// granfv stability: the uniform layer and the growth of its perturbations per wavelength
int command_stability(const std::string& scene_path, const std::vector<double>& depths, double slope_degrees) {
  const Scene sc = read_scene(scene_path);
  if (sc.model != MixtureModel::name)
    throw InputError(scene_path, "[model] kind", "stability needs a mixture scene, found \"" + sc.model + "\"");
  const MixtureModel model = sc.model_of<MixtureModel>();
  const std::vector<double> wavelengths = {0.001, 0.005, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100};
  for (double h : depths) {
    const auto r =
        verification::uniform_flow_stability(model, h, slope_degrees * M_PI / 180, wavelengths, sc.initial.solid_fraction);
    if (!r.flow.exists) {
      std::printf("depth %g m on %g degrees: no steady uniform flow (gravity does not meet friction and drag)\n", h,
                  slope_degrees);
      continue;
    }
    std::printf("depth %g m on %g degrees: uniform speed %.4g m/s, phi %.4f, Froude %.3g, lambda %.3f\n", h, slope_degrees,
                r.flow.speed, r.flow.solid_fraction, r.flow.froude, r.flow.pore_pressure_ratio);
    std::printf("  source relaxation rates [1/s]:");
    for (double rate : r.relaxation) std::printf(" %.4g", rate);
    std::printf("\n  wavelength_m,growth_per_s,phase_speed_m_s\n");
    for (const auto& g : r.rates) std::printf("  %g,%.5g,%.5g\n", g.wavelength, g.growth, g.phase_speed);
  }
  return 0;
}

int command_verify_list() {
  std::printf("cases (default triangle size; chart sizes):\n");
  for (const auto& c : verification::cases()) {
    std::printf("  %-20s %s (%g m;", c.name.c_str(), c.description.c_str(), c.default_size);
    for (double h : c.sizes) std::printf(" %g", h);
    std::printf(")\n");
  }
  std::printf("variants (the first is the default scheme):\n");
  for (const auto& v : verification::variants())
    std::printf("  %-20s order %d, %s, %s, %d Gauss point(s) per edge\n", v.name.c_str(), v.options.order,
                to_string(v.options.limiter), to_string(v.options.time_integrator), v.options.edge_gauss_points);
  std::printf("checks:\n  %-20s %s\n", "consistency",
              "the semi-discrete operator against the equations, weak norm (--model dry|mixture, size 0.05 m)");
  std::printf("  %-20s %s\n", "release",
              "a mixture release with varying phi on an arc: orders 1 and 2 at 0.1, 0.05, 0.025 m against 0.0125 m");
  return 0;
}


int command_keys() {
  // a range in interval notation, in the unit's terms; a unit without its leading space
  auto range = [](double low, double high, bool open_high) {
    std::ostringstream r;
    r << "[" << low << ", ";
    if (std::isinf(high)) r << "inf)";
    else r << high << (open_high ? ")" : "]");
    return r.str();
  };
  auto shown = [](const std::string& unit) { return unit.empty() ? unit : unit.substr(1); };
  std::printf("| kind | key | unit | range | default | hashed |\n|---|---|---|---|---|---|\n");
  for (const auto& name : model_name_list())
    with_model(name, [&]<class Model>() {
      const typename Model::Parameters defaults{};
      for (const auto& k : Model::scene_keys) {
        std::ostringstream fallback;
        if (k.required) fallback << "required";
        else if (k.field && !(defaults.*k.field >= k.low)) fallback << "none";  // absent: not given
        else if (k.field) fallback << defaults.*k.field / held_per_given(k.unit);
        else fallback << k.low;
        std::printf("| %s | `%s` | %s | %s | %s | %s |\n", Model::name, k.key, shown(k.unit).c_str(),
                    range(k.low, k.high, k.open_high).c_str(), fallback.str().c_str(),
                    !k.field ? "no" : k.hash == KeyHash::always ? "always" : "where set");
      }
    });
  for (int i = 0; i < n_basal_laws; ++i)
    with_basal_law(i, [&]<class Law>() {
      for (const auto& p : Law::parameters) {
        std::ostringstream fallback;
        if (std::isnan(p.default_value)) fallback << "required";
        else fallback << p.default_value;
        std::printf("| basal_law = \"%s\" | `%s` | %s | %s | %s | with the law |\n", Law::name, p.key,
                    shown(p.unit).c_str(),
                    range(p.low, p.high, false).c_str(), fallback.str().c_str());
      }
    });
  return 0;
}

void print_run_report(const Scene& scene, const RunSummary& s, bool gather_output) {
  const double ns = 1e9 * s.solver_seconds / static_cast<double>(s.cell_steps);
  const double ns_active = 1e9 * s.solver_seconds / static_cast<double>(std::max(1L, s.active_cell_steps));
  std::printf("%s: %ld steps, %ld cell-steps, %.3g cell-steps/s, %.1f ns per cell-step (solver), wall %.2f s, "
              "mass error %.2e (relative, outflow %.4g of %.4g)\n",
              scene.name.c_str(), s.steps, s.cell_steps, s.cell_steps / s.solver_seconds, ns, s.wall_seconds,
              s.relative_mass_error, s.mass_outflow, s.mass_initial);
  std::printf("active set: %.1f%% of the cell-steps computed, %.1f ns per computed cell-step\n",
              100.0 * s.active_cell_steps / std::max(1L, s.cell_steps), ns_active);
  if (scene.numerics.time_levels > 1)
    std::printf("local time steps: %d levels, %ld of the %ld steps taken again as global steps\n", scene.numerics.time_levels,
                s.local_retakes, s.steps);
  std::printf("phases:");
  for (int i = 0; i < PhaseTimes::n; ++i)
    std::printf(" %s %.1f ns", PhaseTimes::names[i], 1e9 * s.phases.seconds[i] / static_cast<double>(s.cell_steps));
  std::printf("\nwall: solver %.2f s, outputs and checkpoints %.2f s, per-step checks and diagnostics %.2f s, other %.2f s\n",
              s.solver_seconds, s.output_seconds, s.check_seconds,
              s.wall_seconds - s.solver_seconds - s.output_seconds - s.check_seconds);
  if (Ranks::distributed())
    std::printf("distributed: %d ranks, the blocks partitioned again %d times (%.2f s), load imbalance %.3f (the busiest "
                "rank's active cell-steps over the mean)\n",
                Ranks::size(), s.repartitions, s.repartition_seconds, s.load_imbalance);
  if (Ranks::distributed() && !gather_output)
    std::printf("wrote %d outputs (.pvtu, a .vtu piece per rank); open in ParaView: %s\n", s.outputs_written, s.pvd.c_str());
  else
    std::printf("wrote %d VTU files; open in ParaView: %s\n", s.outputs_written, s.pvd.c_str());
  std::printf("hazard maps: %s\n", s.maps.c_str());
  if (s.kinetic_energy_stop_time >= 0)
    std::printf("stopped at t = %g s: the kinetic energy fell below [time] kinetic_energy_stop of its peak\n",
                s.kinetic_energy_stop_time);
  for (const auto& r : s.rasters) std::printf("peak map (GeoTIFF): %s\n", r.c_str());
  if (!s.obstacles.empty()) std::printf("obstacles: loads per step in %s_loads.csv, summary in %s\n",
                                        (std::filesystem::path(s.pvd).replace_extension("")).c_str(), s.obstacles.c_str());
}

}  // namespace granfv
