// granfv: the command-line front (the README's "Commands").
//   granfv mesh GEO [-o MSH] [-setnumber NAME VALUE]... [MESHING]
//   granfv info MSH [MESHING]
//   granfv run SCENE.toml [--out DIR] [--threads N] [--restart CKPT] [--quiet] [-setnumber NAME VALUE]... [--all-cells]
//              [--repartition X] [--gather-output] [MESHING]
//   MESHING: [--trust-geo] [--mesh-time-limit S] [--max-triangles N] (mesh/geo_guard.hpp, mesh/mesh_process.hpp)
//   granfv bench [--model dry|mixture] [--cells N] [--steps N] [--threads N] [--order 1|2] [--limiter L] [--json FILE]
//   granfv verify [CASE] [--size H] [--variant NAME] [--limiter L] [--dry-depth D] [--speed-limit-depth D]
//                 [--desingularisation-depth D] [--cfl C] [--time-levels L] [--threads N] [--csv]
//                 [--cells-out CSV] [--list]
//   granfv verify consistency [--model dry|mixture] [--size H] [--variant NAME] [--limiter L] [--csv]
//   granfv verify release [--variant NAME] [--limiter L]
//   granfv stability SCENE.toml --depth H [--depth H2 ...] --slope DEG
//   granfv keys   (every model's and basal law's [model] keys)
// Exit codes: 0 success, 2 bad input, 3 the run broke down, 130 interrupted (SIGINT, SIGTERM, SIGUSR1).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "app/aimec_command.hpp"
#include "app/commands.hpp"
#include "app/terrain_command.hpp"
#include "app/simulation.hpp"
#include "app/sweep.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "io/scene.hpp"
#include "mesh/geo_guard.hpp"
#include "mesh/gmsh_io.hpp"
#include "mesh/mesh_process.hpp"
#include "mesh/mesh.hpp"
#include "parallel/ranks.hpp"
#include "models/registry.hpp"
#include "verification/cases.hpp"

using namespace granfv;

namespace {

// This program's own file, for the mesh worker (/proc/self/exe, resolved).
std::string self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

// -setnumber NAME VALUE: sets (or adds) a gmsh parameter
void set_parameter(GeoParameters& params, const std::string& name, const std::string& text) {
  double value;
  try {
    std::size_t used = 0;
    value = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw InputError("command line", "-setnumber " + name, "expected a number, found \"" + text + "\"");
  }
  if (!std::isfinite(value)) throw InputError("command line", "-setnumber " + name, "expected a finite number, found " + text);
  for (auto& [key, v] : params)
    if (key == name) {
      v = value;
      return;
    }
  params.emplace_back(name, value);
}

// -setnumber's NAME VALUE words, pair by pair (main checks that they pair up)
void set_parameters(GeoParameters& params, const std::vector<std::string>& words) {
  for (std::size_t i = 0; i + 1 < words.size(); i += 2) set_parameter(params, words[i], words[i + 1]);
}

}  // namespace

int run_command(int argc, char** argv);

int main(int argc, char** argv) {
  // `granfv run` under mpirun: one rank of a distributed run (docs/distributed.md); the root
  // alone prints. Every other command (and the mesh worker a run starts) stays one process.
  // The stop signals are blocked before MPI_Init starts Open MPI's threads (common/interrupt.hpp).
  if (argc > 1 && std::string(argv[1]) == "run") {
    install_stop_handlers();
    Ranks::start(argc, argv);
  }
  const int code = run_command(argc, argv);
  Ranks::stop();
  return code;
}

// The command line's options, one subcommand per function (CLI11 writes into the members).
struct CommandLine {
  CLI::App app{"granfv: granular avalanches and debris flows past obstacles (central-upwind FV on triangles)"};
  // shared by the commands that mesh a .geo
  bool trust_geo = false;
  MeshLimits limits;
  int threads = 0;
  CLI::App *mesh = nullptr, *worker = nullptr, *partition = nullptr, *stability = nullptr, *info = nullptr, *run = nullptr,
           *sweep = nullptr, *bench = nullptr, *aimec = nullptr, *terrain = nullptr, *verify = nullptr, *keys = nullptr;
  // mesh
  std::string geo, msh;
  std::vector<std::string> setnumber;
  // mesh-worker
  std::string worker_geo, worker_result, worker_msh;
  double worker_msh_version = 4.1;
  std::vector<std::string> worker_setnumber;
  // partition
  std::string partition_path, partition_cells;
  std::vector<int> partition_parts;
  // stability
  std::string stability_scene;
  std::vector<double> stability_depths;
  double stability_slope = 0;
  // info
  std::string info_path;
  // run
  std::string scene_path, out_dir, restart;
  bool quiet = false, gather_output = false, all_cells = false;
  double repartition = RunOptions{}.repartition_imbalance;
  std::vector<std::string> run_sets, run_setnumber;
  // sweep
  SweepOptions sweep_options;
  // bench
  double bench_cells = 200000;
  std::string bench_model_name{DryModel::name};
  int bench_steps = 20, bench_order = 2;
  std::string bench_json, bench_limiter = to_string(SchemeOptions{}.limiter);
  // aimec, mesh-terrain
  AimecCommand aimec_command;
  TerrainMeshCommand terrain_command;
  // verify
  std::string verify_case, verify_variant = verification::variants().front().name;
  double verify_size = 0;
  VerifyOverrides verify_set;
  bool verify_csv = false, verify_list = false;
  std::string verify_cells, verify_model{MixtureModel::name}, verify_limiter;

  CommandLine() {
    app.require_subcommand(1);
    add_mesh();
    add_partition();
    add_stability();
    add_run();
    add_bench();
    add_aimec();
    add_terrain();
    add_verify();
    keys = app.add_subcommand("keys", "every model's [model] keys and every basal law's, as a Markdown table");
  }
  void add_meshing_options(CLI::App* sub) {
    sub->add_flag("--trust-geo", trust_geo, "let the .geo run commands and read or write any file (off: refused)");
    sub->add_option("--mesh-time-limit", limits.seconds, "wall-time limit of meshing a .geo [s]")->check(CLI::Range(0.1, 1e6));
    sub->add_option("--max-triangles", limits.max_triangles, "the most triangles a mesh may have")->check(CLI::Range(1, 2000000000));
  }
  void add_mesh() {
    mesh = app.add_subcommand("mesh", "mesh a .geo file to .msh");
    mesh->add_option("geo", geo, "the .geo file")->required();
    mesh->add_option("-o,--output", msh, "the .msh to write (default: meshes/<name>.msh)");
    mesh->add_option("--setnumber", setnumber, "NAME VALUE: override a DefineConstant")->expected(2)->take_all()->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

    add_meshing_options(mesh);
    // the child that meshes a .geo (mesh/mesh_process.hpp); not for users
    worker = app.add_subcommand("mesh-worker", "")->group("");
    worker->add_option("mesh", worker_geo)->required();  // a .geo to mesh or a .msh to read
    worker->add_option("result", worker_result)->required();
    worker->add_option("--msh", worker_msh);
    worker->add_option("--msh-version", worker_msh_version);
    worker->add_option("--setnumber", worker_setnumber)->expected(2)->take_all()->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    worker->add_option("--max-triangles", limits.max_triangles);
    worker->add_flag("--trust-geo", trust_geo);
  }
  void add_partition() {
    partition = app.add_subcommand("partition", "METIS k-way partitions of a mesh: edge cut, halo, balance (docs/distributed.md)");
    partition->add_option("mesh", partition_path, "a .msh (or .geo) file")->required();
    partition->add_option("-n,--parts", partition_parts, "part counts (several: one row each)")->required()->check(CLI::Range(1, 1 << 20));
    partition->add_option("--cells-out", partition_cells, "write each cell's part (CSV: cell, x, y, part) for the last count");
    add_meshing_options(partition);
  }
  void add_stability() {
    stability = app.add_subcommand("stability", "linear stability of a mixture scene's uniform flow (docs/mixture.md)");
    stability->add_option("scene", stability_scene, "a mixture scene (its material)")->required();
    stability->add_option("--depth", stability_depths, "layer depths [m] (several: one block each)")
        ->required()->check(CLI::Range(1e-6, 100.0));
    stability->add_option("--slope", stability_slope, "the plane's inclination [degrees]")->required()->check(CLI::Range(0.0, 89.0));

    info = app.add_subcommand("info", "counts, sizes, bed range, boundary names and the validation verdict");
    info->add_option("mesh", info_path, "a .msh (or .geo) file")->required();
    add_meshing_options(info);
  }
  void add_run() {
    run = app.add_subcommand("run", "run a scene");
    run->add_option("scene", scene_path, "the scene .toml")->required();
    run->add_option("--out", out_dir, "output directory (overrides [output] directory)");
    run->add_option("--restart", restart, "continue from this checkpoint (OUT/<scene>.ckpt)");
    run->add_option("--repartition", repartition,
                    "distributed: partition again by the active cells when the busiest rank owns more than this times the mean "
                    "(0: never; docs/distributed.md)")
        ->check(CLI::Range(0.0, 1e9));
    run->add_flag("--gather-output", gather_output,
                  "distributed: write each output as one VTU gathered on the root, not a .pvtu of the ranks' pieces");
    run->add_option("--threads", threads, "OpenMP threads (0: OpenMP's default)")->check(CLI::Range(0, 4096));
    run->add_flag("--quiet", quiet, "no progress lines");
    run->add_option("--set", run_sets, "KEY=VALUE: set a scene key, e.g. model.basal_friction_angle=22 (repeatable)")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    run->add_option("--setnumber", run_setnumber, "NAME VALUE: override a [mesh.parameters] value of the scene")
        ->expected(2)->take_all()->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    run->add_flag("--all-cells", all_cells, "compute every cell every step ([numerics] active_set = false)");
    add_meshing_options(run);
    sweep = app.add_subcommand("sweep", "runs of a scene over the product of parameter values, a summary table and chart");
    sweep->add_option("scene", sweep_options.scene, "the scene .toml")->required();
    sweep->add_option("--set", sweep_options.sets, "KEY=V1,V2,...: the values of a scene key (repeatable; the runs are the product)")
        ->required()
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    sweep->add_option("--out", sweep_options.output_directory, "the sweep's directory (default: OUT/<scene>_sweep)");
    sweep->add_option("--jobs", sweep_options.jobs, "runs at once")->check(CLI::Range(1, 1024));
    sweep->add_option("--threads", sweep_options.threads, "OpenMP threads of each run")->check(CLI::Range(1, 4096));
  }
  void add_bench() {
    bench = app.add_subcommand("bench", "ns per cell-step of the dry model on a fully wet square");
    bench->add_option("--model", bench_model_name, "a model of models/registry.hpp: " + model_names())
        ->check(CLI::IsMember(model_name_list()));
    bench->add_option("--cells", bench_cells, "target number of triangles")->check(CLI::Range(100.0, 1e8));
    bench->add_option("--steps", bench_steps, "time steps measured")->check(CLI::Range(1, 1000000000));
    bench->add_option("--order", bench_order, "1 or 2")->check(CLI::IsMember({1, 2}));
    bench->add_option("--limiter", bench_limiter, "barth_jespersen (default) or minmod")
        ->check(CLI::IsMember({"minmod", "barth_jespersen"}));
    bench->add_option("--threads", threads, "OpenMP threads (0: OpenMP's default)")->check(CLI::Range(0, 4096));
    bench->add_option("--json", bench_json, "also write the result as JSON");
  }
  void add_aimec() {
    aimec = app.add_subcommand("aimec", "two runs' peak rasters compared along the avalanche path (docs/terrain.md)");
    aimec->add_option("--dem", aimec_command.dem, "the DEM (any raster GDAL reads)")->required();
    aimec->add_option("--path", aimec_command.path, "the path line (shapefile, GeoJSON, ...)")->required();
    aimec->add_option("--split", aimec_command.split, "the split point: the runout area starts past it");
    aimec->add_option("--reference", aimec_command.reference, "the reference's files: PREFIX_ppr.tif or .asc (and _pft, _pfv)")
        ->required();
    aimec->add_option("--simulation", aimec_command.simulation, "the compared run's files, the same way")->required();
    aimec->add_option("--width", aimec_command.options.domain_width, "the grid's width across the path [m]")
        ->check(CLI::Range(1.0, 1e6));
    aimec->add_option("--cell-size", aimec_command.options.cell_size, "the grid's spacing [m] (default: the reference's cells)")
        ->check(CLI::Range(0.01, 1e4));
    aimec->add_option("--threshold", aimec_command.options.threshold, "the affected area's ppr [kPa]")->check(CLI::Range(0.0, 1e6));
    aimec->add_option("--runout-angle", aimec_command.options.runout_area_angle, "the runout area's slope [deg] (with --split)")
        ->check(CLI::Range(0.0, 90.0));
    aimec->add_option("--sections-csv", aimec_command.sections_csv, "write each section's values");
    aimec->add_option("--summary-csv", aimec_command.summary_csv, "write the table as key,reference,simulation");
  }
  void add_terrain() {
    terrain = app.add_subcommand("mesh-terrain", "mesh a real site: a DEM, its domain and releases (docs/terrain.md)");
    SiteSpec& site = terrain_command.site;
    terrain->add_option("--dem", site.dem, "the DEM (any raster GDAL reads)")->required();
    terrain->add_option("--domain", site.domain, "the domain polygon (default: all of the DEM's data)");
    terrain->add_option("--corridor", site.corridor, "a path line: the domain is the DEM's data along it");
    terrain->add_option("--corridor-width", site.corridor_width, "the corridor's width [m]")->check(CLI::Range(1.0, 1e6));
    terrain->add_option("--release", site.release, "the release polygons (shapefile, GeoJSON, GeoPackage, ...)");
    terrain->add_option("--structures", site.structures, "dams, walls, deflectors: lines with a crest (3-D, or crest_height) and slope");
    terrain->add_option("--release-thickness-raster", site.release_thickness_raster,
                        "a raster of the thickness [m] normal to the slope within the releases");
    terrain->add_option("--release-thickness", site.release_thickness, "[m], normal to the slope (default: each feature's thickness)")
        ->check(CLI::Range(1e-6, 1e3));
    terrain->add_option("--size", site.size, "triangle size [m]")->required()->check(CLI::Range(0.01, 1e5));
    terrain->add_option("--release-size", site.release_size, "triangle size on the releases [m] (default: --size)")
        ->check(CLI::Range(0.01, 1e5));
    terrain->add_option("-o,--output", terrain_command.msh_out, "the .msh to write (the bed as z)")->required();
    terrain->add_option("--release-tif", terrain_command.release_tif, "also write the release thickness as a GeoTIFF on the DEM's grid");
    terrain->add_option("--max-triangles", limits.max_triangles, "the most triangles a mesh may have")->check(CLI::Range(1, 2000000000));
  }
  void add_verify() {
    verify = app.add_subcommand("verify", "run a verification case against its exact solution (docs/accuracy.md)");
    verify->add_option("case", verify_case, "the case (--list names them)");
    verify->add_option("--model", verify_model, "the consistency check's model: dry or mixture (default)");
    verify->add_option("--limiter", verify_limiter, "the variant with this limiter instead")
        ->check(CLI::IsMember({"minmod", "barth_jespersen", "none"}));
    verify->add_option("--size", verify_size, "triangle size [m] (default: the case's)")->check(CLI::Range(1e-4, 10.0));
    verify->add_option("--variant", verify_variant, "scheme variant (--list names them)");
    verify->add_option("--dry-depth", verify_set.dry_depth, "[numerics] dry_depth [m] for this run (default: the case's film depth, or the scheme's)");
    verify->add_option("--speed-limit-depth", verify_set.speed_limit_depth, "[numerics] speed_limit_depth [m] for this run (0: off)");
    verify->add_option("--desingularisation-depth", verify_set.desingularisation_depth,
                       "[numerics] desingularisation_depth [m] for this run (0: u = q/h wherever h > 0)");
    verify->add_option("--cfl", verify_set.cfl, "[numerics] cfl for this run (default: the variant's)")->check(CLI::Range(1e-3, 1.0));
    verify->add_option("--time-levels", verify_set.time_levels, "[numerics] time_levels for this run (local time steps; 1: off)")
        ->check(CLI::Range(1, SchemeOptions::max_time_levels));
    verify->add_option("--threads", threads, "OpenMP threads (0: OpenMP's default)")->check(CLI::Range(0, 4096));
    verify->add_flag("--csv", verify_csv, "print a CSV header and row");
    verify->add_option("--cells-out", verify_cells, "write each cell's depth, velocity and the exact values (CSV)");
    verify->add_flag("--list", verify_list, "list the cases and variants");
  }

  // The chosen subcommand's work; its exit code.
  int execute();
  int execute_run();
};

int CommandLine::execute() {
  if (*worker) {  // mesh in this process, send the triangulation back (the .geo is checked by the parent)
    show_gmsh_errors(true);
    GeoParameters params;
    set_parameters(params, worker_setnumber);
    write_raw_mesh(worker_result, std::filesystem::path(worker_geo).extension() == ".msh"
                                      ? read_msh(worker_geo)
                                      : mesh_geo_in_process(worker_geo, params, worker_msh, worker_msh_version));
    return 0;
  }
  if (*mesh) {
    GeoParameters params;
    set_parameters(params, setnumber);
    if (msh.empty()) msh = "meshes/" + std::filesystem::path(geo).stem().string() + ".msh";
    if (std::filesystem::path(geo).extension() != ".geo")
      throw InputError(geo, "", "expected a .geo file to mesh (found the extension '" + std::filesystem::path(geo).extension().string() + "')");
    const RawMesh raw = mesh_geo(geo, params, msh);  // writes only a valid mesh
    const Mesh m = build_mesh(raw);
    std::printf("%s: %d triangles, %zu nodes -> %s\n", geo.c_str(), m.n_cells, m.node_x.size(), msh.c_str());
    return 0;
  }
  if (*info) return command_info(info_path);
  if (*aimec) return command_aimec(aimec_command);
  if (*terrain) return command_mesh_terrain(terrain_command);
  if (*partition) return command_partition(partition_path, partition_parts, partition_cells);
  if (*stability) return command_stability(stability_scene, stability_depths, stability_slope);
  if (*sweep) {
    sweep_options.executable = self_executable();
    return run_sweep(sweep_options);
  }
  if (*verify) {
    if (verify_list) return command_verify_list();
    if (verify_case.empty()) throw InputError("command line", "verify", "give a case (granfv verify --list names them)");
    if (verify_case == "release") return command_release(verify_variant, verify_limiter);
    if (verify_case == "consistency")
      return command_consistency(verify_model, verify_size > 0 ? verify_size : 0.05, verify_variant, verify_limiter,
                                 verify_csv);
    return command_verify(verify_case, verify_size, verify_variant, verify_limiter, verify_set, verify_csv,
                          verify_cells);
  }
  if (*bench) return command_bench(bench_model_name, bench_cells, bench_steps, bench_order, bench_limiter, bench_json);
  if (*keys) return command_keys();
  if (*run) return execute_run();
  return 0;
}

int CommandLine::execute_run() {
  std::vector<SceneOverride> overrides;
  for (const auto& text : run_sets) overrides.push_back(parse_override(text, "--set"));
  Scene scene = read_scene(scene_path, overrides);
  if (!run_setnumber.empty() && std::filesystem::path(scene.mesh_file).extension() != ".geo")
    throw InputError("command line", "-setnumber", "the scene's mesh " + scene.mesh_file + " is not a .geo file, so it has no parameters to set");
  set_parameters(scene.geo_parameters, run_setnumber);
  if (all_cells) scene.numerics.active_set = false;
  RunOptions opt;
  opt.output_directory = out_dir;
  opt.threads = threads;
  opt.quiet = quiet;
  opt.restart = restart;
  opt.repartition_imbalance = repartition;
  opt.gather_output = gather_output;
  const RunSummary s = run_scene(scene, opt);
  if (!Ranks::root()) return s.interrupted ? 130 : 0;
  if (s.interrupted) {
    std::printf("%s: interrupted at step %ld; state in %s_interrupted.vtu, continue with --restart %s\n",
                scene.name.c_str(), s.steps, (std::filesystem::path(s.pvd).replace_extension("")).c_str(),
                s.checkpoint.c_str());
    return 130;
  }
  print_run_report(scene, s, gather_output);
  return 0;
}

int run_command(int argc, char** argv) {
  // gmsh's single-dash long option, as users know it from gmsh itself
  std::vector<std::string> args(argv, argv + argc);
  for (auto& a : args)
    if (a == "-setnumber") a = "--setnumber";
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  CommandLine cl;
  CLI::App& app = cl.app;
  try {
    app.parse(static_cast<int>(cargs.size()), cargs.data());
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // more threads than 8 per core never pays, and a few hundred can exhaust a memory limit inside
  // OpenMP, which then ends the process with its own message
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  if (cl.threads > static_cast<int>(8 * cores)) {
    std::fprintf(stderr, "granfv: error: command line: --threads %d: expected at most %u (8 per core of this machine's %u)\n",
                 cl.threads, 8 * cores, cores);
    return 2;
  }
#ifdef _OPENMP
  if (cl.threads > 0) omp_set_num_threads(cl.threads);
#endif
  if (cl.setnumber.size() % 2 || cl.run_setnumber.size() % 2) {
    std::fprintf(stderr, "granfv: error: command line: -setnumber: expected NAME VALUE pairs, found an odd number of words\n");
    return 2;
  }
  set_geo_trusted(cl.trust_geo);
  set_mesh_limits(cl.limits);
  if (*cl.run || *cl.mesh || *cl.info || *cl.sweep || *cl.partition) {
    install_stop_handlers();  // a signal at any moment is seen (before any OpenMP region)
    use_mesh_worker(self_executable());
  }
  try {
    return cl.execute();
  } catch (const InputError& e) {  // these three: every rank of a distributed run has the same; the root tells
    if (Ranks::root()) std::fprintf(stderr, "granfv: error: %s\n", e.what());
    return 2;
  } catch (const RunFailure& e) {
    if (Ranks::root()) std::fprintf(stderr, "granfv: run failed: %s\n", e.what());
    return 3;
  } catch (const Interrupted& e) {
    if (Ranks::root()) std::fprintf(stderr, "granfv: %s\n", e.what());
    return 130;
  } catch (const std::bad_alloc&) {  // before the run writes (a run's own failures are RunFailure)
    std::fprintf(stderr, "granfv: error: out of memory while reading the input (a mesh or checkpoint too large?)\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granfv: error: %s\n", e.what());
    return 2;
  } catch (const std::string& e) {  // gmsh throws its messages as strings
    std::fprintf(stderr, "granfv: error: gmsh: %s\n", e.c_str());
    return 2;
  } catch (...) {
    std::fprintf(stderr, "granfv: error: an unexpected error of unknown type\n");
    return 2;
  }
  return 0;
}
