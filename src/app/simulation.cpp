#include "app/simulation.hpp"
#include "app/terrain_maps.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <memory>
#include <unistd.h>

#include "common/bytes.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "io/checkpoint.hpp"
#include "common/files.hpp"
#include "io/vtu.hpp"
#include "models/registry.hpp"
#include "app/loads.hpp"
#include "app/run_parts.hpp"
#include "app/run_probes.hpp"
#include "parallel/ranks.hpp"

namespace granfv {

namespace {

using namespace run_detail;

// f's exception as a kind (0 none, 1 InputError, 2 RunFailure, 3 any other) and its text
template <class F>
int run_caught(F&& f, std::string& what) {
  try {
    f();
  } catch (const InputError& e) {
    return what = e.what(), 1;
  } catch (const RunFailure& e) {
    return what = e.what(), 2;
  } catch (const std::exception& e) {
    return what = e.what(), 3;
  }
  return 0;
}
// throws again what run_caught caught, sent as its kind's digit and its text
[[noreturn]] void rethrow(const std::string& sent) {
  if (sent[0] == '1') throw InputError(sent.substr(1));
  if (sent[0] == '2') throw RunFailure(sent.substr(1));
  throw std::runtime_error(sent.substr(1));
}

// Distributed (docs/distributed.md): the scene's mesh read (or meshed) by the root, which sends
// each rank its region later; every other rank holds its outline (counts and names). hash: the
// root's scene_hash. What the root's reading throws, every rank throws.
Mesh shared_mesh(const Scene& sc, std::uint64_t& hash) {
  Mesh mesh;
  std::string what, outline;
  if (Ranks::root()) {
    const int kind = run_caught([&] { mesh = load_scene_mesh(sc); }, what);
    if (kind == 0) {
      hash = scene_hash(sc, mesh);
      ByteWriter out;
      out.put(mesh.n_cells), out.put(mesh.n_edges), out.put(hash), out.put(mesh.source);
      out.put(mesh.boundary_names), out.put(mesh.region_names);
      outline = "0" + out.bytes();
    } else {
      outline = std::to_string(kind) + what;
    }
  }
  outline = Ranks::broadcast(outline, 0);
  if (outline[0] != '0') rethrow(outline);
  if (Ranks::root()) return mesh;
  const std::string bytes = outline.substr(1);
  ByteReader in(bytes);
  in.get(mesh.n_cells), in.get(mesh.n_edges), in.get(hash), in.get(mesh.source);
  in.get(mesh.boundary_names), in.get(mesh.region_names);
  mesh.outline_only = true;
  return mesh;
}

template <class Model>
class Run {
 public:
  // mesh: the whole mesh (distributed: its outline but on the root); hash: scene_hash's
  Run(const Scene& sc, const RunOptions& opt, const Mesh& mesh, std::uint64_t hash, const Model& model,
      std::vector<BoundaryCondition> bcs)
      : sc_(sc), opt_(opt), mesh_(mesh), chute_(sc.chute, sc.chute_x_start), model_(model), conditions_(std::move(bcs)),
        states_(mesh, chute_), loads_(states_, chute_), recorder_(states_, chute_, sc),
        schedule_(output_schedule(sc)), hash_(hash), probes_(sc, model_) {}

  RunSummary execute() {
    const auto wall_start = std::chrono::steady_clock::now();
    if (Ranks::size() > 1 && sc_.numerics.time_levels > 1)
      throw InputError(sc_.file, "numerics.time_levels",
                       "local time steps run on one rank (expected 1 for a run on " + std::to_string(Ranks::size()) + " ranks)");
    if (sc_.site && !(model_.force_density() > 0.0))
      throw InputError(sc_.file, "[model] bulk_density",
                       "missing: a terrain run's peak pressure map (ppr, rho |u|^2) needs the flow's density (expected kg/m^3, e.g. 200 for snow)");
    if (sc_.gate) on_root([&] { check_gate(sc_, mesh_); });
    on_root([&] { probes_.find(mesh_); });
    probes_.share();
    loads_.share_outline();
    dir_ = opt_.output_directory.empty() ? sc_.output_directory : opt_.output_directory;
    base_ = (std::filesystem::path(dir_) / sc_.name).string();
    Checkpoint restart;  // its counters (the root's reader_ holds its cells and output list)
    const bool resumed = !opt_.restart.empty();
    if (resumed) read_restart(restart);
    // the solver: on the whole mesh, or distributed on this rank's region (docs/distributed.md).
    // Repartitioning, the blocks are weighed by the material in them at the start, and later
    // partitions follow the flow; static, by their cells (the whole run's best guess: the
    // starting material's weights leave one rank the chute the flow runs onto)
    if (!dist_) {
      build_solver(mesh_, std::move(conditions_));
      stop_if_requested("setting up the solver");  // one rank: no other to agree with
    }
    else if (root_ && opt_.repartition_imbalance > 0.0) partition(resumed ? restart_weights_ : material_weights());
    else partition({});  // (the weights are the root's)
    set_initial_state(*solver_, sc_.initial);
    const double mass0 = initial_mass();
    if (!(mass0 > 0.0))
      throw InputError(sc_.file, "[initial]", "the initial state puts no material on the mesh " + sc_.mesh_file +
                                                 " (is the release outside the chute?)");
    if (!loads_.empty() && !(model_.force_density() > 0.0))
      throw InputError(sc_.file, "[model] bulk_density",
                       "missing: the mesh " + sc_.mesh_file + " has obstacles (" + loads_.names() +
                           ") whose loads in newtons need the flow's bulk density (expected kg/m^3, e.g. 639 for Vestolen)");
    check_output_targets();
    if (Ranks::max(stop_requested()) != 0) throw Interrupted("interrupted before the run started; nothing written");
    // all input valid: now, and only now, write (the root alone, in a distributed run)
    on_root([&] { prepare_output(resumed, restart.time); });
    sum_.mass_initial = mass0;
    sum_.pvd = base_ + ".pvd";
    sum_.diagnostics = base_ + "_diagnostics.csv";
    std::size_t next = 0;
    if (resumed) {
      restore();
      solver_->time = restart.time;
      solver_->steps = restart.steps;
      solver_->cell_steps = restart.cell_steps;
      solver_->boundary_outflow = restart.boundary_outflow;
      if (pvd_) pvd_->restore(restart.pvd);
      reader_.reset();
      sum_.outputs_written = static_cast<int>(restart.outputs_written);
      // the first output time after the checkpoint's (the schedule may extend past the old end)
      while (next < schedule_.size() && schedule_[next] <= restart.time + 1e-12 * std::max(1.0, sc_.end_time)) ++next;
    }
    start_cell_steps_ = solver_->cell_steps, start_steps_ = solver_->steps;
    if (!resumed) {
      full_stats();
      probes_.gather(*solver_, states_, gathered_small_);
      on_root([&] { write_diagnostics(0.0); });
      recorder_.track(0.0, dist_ ? region_->decomposition.owned.data() : nullptr);
      write_output();
      next = 1;
    }
    Progress progress(opt_.quiet || !root_, sc_.end_time);
    progress.start(solver_->time, solver_->steps);
    const long steps_at_start = solver_->steps;
    const long active_at_start = solver_->active_cell_steps;
    std::string failure;
    try {
      while (next < schedule_.size()) {
        // a stop on any rank stops every rank at the same step (distributed: as the last step's
        // checks agreed, or agreed now)
        bool stop = stop_requested();
        if (dist_) stop = step_stop_ >= 0 ? step_stop_ > 0 : Ranks::max(static_cast<int>(stop)) != 0;
        step_stop_ = -1;
        if (stop ||
            (opt_.stop_after_steps >= 0 && solver_->steps - steps_at_start >= opt_.stop_after_steps)) {
          sum_.interrupted = true;
          const std::vector<CellField>& state = whole_fields();
          on_root([&] { whole_vtu().write(base_ + "_interrupted.vtu", state); });
          write_checkpoint_file(next);
          break;
        }
        if (solver_->steps >= sc_.max_steps)
          throw RunFailure("reached max_steps = " + std::to_string(sc_.max_steps) + " at t = " + std::to_string(solver_->time) + " s");
        const double dt = solver_->step(schedule_[next] - solver_->time);
        auto t0 = std::chrono::steady_clock::now();
        check_step(dt, schedule_[next]);
        auto t1 = std::chrono::steady_clock::now();
        if (schedule_[next] - solver_->time <= 1e-12 * std::max(1.0, sc_.end_time)) {
          solver_->time = schedule_[next];
          write_output();
          ++next;
          if (sc_.checkpoint_interval > 0 && (sum_.outputs_written % sc_.checkpoint_interval == 0 || next == schedule_.size()))
            write_checkpoint_file(next);
        }
        auto t2 = std::chrono::steady_clock::now();
        if (!loads_.empty()) loads_.record_step(dt, solver_->time);
        on_root([&] { write_diagnostics(dt); });
        auto t3 = std::chrono::steady_clock::now();
        sum_.check_seconds += std::chrono::duration<double>((t1 - t0) + (t3 - t2)).count();
        sum_.output_seconds += std::chrono::duration<double>(t2 - t1).count();
        // after the step's outputs and loads (which read the budgets of the old owners' cells)
        // (and once the imbalance has cost, since the last partition, what a repartition costs)
        if (dist_ && opt_.repartition_imbalance > 0.0 && imbalance_ > opt_.repartition_imbalance &&
            solver_->steps - last_repartition_ >= opt_.repartition_steps &&
            imbalance_cost_ >= repartition_cell_steps * mesh_.n_cells) {
          const auto r0 = std::chrono::steady_clock::now();
          repartition(flow_weights());
          last_repartition_ = solver_->steps;
          ++sum_.repartitions;
          sum_.repartition_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
          imbalance_cost_ = 0.0;
        }
        progress.update(solver_->time, solver_->steps, next == schedule_.size());
        if (kinetic_energy_stops(next > 0 && solver_->time == schedule_[next - 1])) break;
      }
    } catch (const RunFailure& e) {
      failure = e.what();
    } catch (const std::exception& e) {
      failure = std::string("unexpected error: ") + e.what();
    }
    if (!failure.empty()) {
      progress.finish();
      // the last good state, each file on its own: a full disk may refuse them too. After a
      // failed write the previous checkpoint stays: it and the outputs it lists are complete.
      // (every rank takes part; the root writes and tells)
      std::string lost;
      const bool was_writing = dist_ ? Ranks::max(static_cast<int>(writing_)) != 0 : writing_;
      try {
        const std::vector<CellField>& state = whole_fields();
        on_root([&] { whole_vtu().write(base_ + "_last_good.vtu", state); });
      } catch (const std::exception& e) {
        lost += "; the last good state was not written (" + std::string(e.what()) + ")";
      }
      if (was_writing) {
        lost += "; the last complete checkpoint is kept";
      } else {
        try {
          write_checkpoint_file(next);
        } catch (const std::exception& e) {
          lost += "; no new checkpoint (" + std::string(e.what()) + "), the previous one is kept";
        }
      }
      if (!root_) throw RunFailure(failure);
      throw RunFailure(failure + lost);
    }
    progress.finish();
    const Totals end = totals(!loads_.empty() && !sum_.interrupted);
    if (!sum_.interrupted) {
      const std::vector<CellField> maps = whole_maps();
      on_root([&] { write_run_end(end, maps); });
    }
    sum_.steps = solver_->steps;
    sum_.cell_steps = solver_->steps - steps_at_start > 0 ? (solver_->steps - steps_at_start) * mesh_.n_cells : 0;
    sum_.active_cell_steps = solver_->active_cell_steps - active_at_start;
    sum_.local_retakes = solver_->local_retakes;
    sum_.solver_seconds = solver_->times.total();
    if (dist_) {
      sum_.load_imbalance = busiest_active_steps_ * Ranks::size() / std::max(1.0, owned_active_steps_);
      // every rank's computed cells (ghosts counted where two compute them); the slowest's time
      sum_.active_cell_steps = Ranks::sum(sum_.active_cell_steps);
      sum_.solver_seconds = Ranks::max(sum_.solver_seconds);
    }
    sum_.phases = solver_->times;
    sum_.mass_final = end.mass;  // (distributed: the root's)
    sum_.mass_outflow = solver_->boundary_outflow;
    sum_.relative_mass_error = (sum_.mass_final + sum_.mass_outflow - sum_.mass_initial) / sum_.mass_initial;
    sum_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return sum_;
  }

 private:
  // The output directory, its lock, the .pvd and the series files (the root's, distributed).
  void prepare_output(bool resumed, double restart_time) {
    std::error_code made;
    std::filesystem::create_directories(dir_, made);
    if (made || !std::filesystem::is_directory(dir_))
      throw InputError(dir_, "", "cannot create the output directory" + (made ? " (" + made.message() + ")" : std::string()));
    lock_ = OutputLock(dir_, sc_.name);
    // temporaries (*.part) that a killed run of this scene left: exactly this scene's names
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      const std::string f = entry.path().filename().string();
      if (is_output_temporary(f) && !entry.is_directory())
        std::filesystem::remove(entry.path());
    }
    pvd_ = std::make_unique<PvdWriter>(base_ + ".pvd");
    if (resumed) {  // rows a killed run wrote after its checkpoint go: each row once
      keep_rows_until(base_ + "_diagnostics.csv", restart_time);
      if (!sc_.probes.empty()) keep_rows_until(base_ + "_probes.csv", restart_time);
      if (!loads_.empty()) {
        keep_rows_until(base_ + "_loads.csv", restart_time);
        loads_.restore(base_ + "_loads.csv");
      }
    }
    open_series(resumed);
  }

  // f on the root only (it writes the files); what it throws, every rank throws, so that no
  // rank waits for another. Serial: f.
  template <class F>
  void on_root(F&& f) {
    if (!dist_) return f();
    std::string what;
    const int kind = root_ ? run_caught(f, what) : 0;
    // nothing thrown: an empty text, one message
    const std::string sent = Ranks::broadcast(kind != 0 ? std::to_string(kind) + what : std::string(), 0);
    if (!sent.empty()) rethrow(sent);
  }
  // f on every rank; what one throws (the lowest such rank's), every rank throws. Serial: f.
  template <class F>
  void on_every_rank(F&& f) {
    if (!dist_) return f();
    std::string what;
    const int kind = run_caught(f, what);
    const long first = Ranks::min(kind != 0 ? static_cast<long>(Ranks::rank()) : static_cast<long>(Ranks::size()));
    if (first < Ranks::size()) rethrow(Ranks::broadcast(std::to_string(kind) + what, static_cast<int>(first)));
  }

  // a cell's record (each_cell, repartition): the state, the primitives, the peaks
  static constexpr int cell_width = Model::n_cons + Model::n_prim + FieldRecorder<Model>::n_peaks;
  // owned cell c's record of cell_width
  void pack_cell(int c, double* at) const {
    const int l = states_.local(c);
    for (int v = 0; v < Model::n_cons; ++v) at[v] = solver_->cons(v)[l];
    solver_->primitive(l, at + Model::n_cons);
    recorder_.peaks(l, at + Model::n_cons + Model::n_prim);
  }
  // f(c, record) for every cell c of the whole mesh in its order, with the cell's record (pack_cell):
  // from the solver, or distributed on the root from the owners, window_cells cells at a time (no
  // copy of the whole state on the root; every rank calls it).
  static constexpr int window_cells = 1 << 16;
  template <class F>
  void each_cell(F&& f) {
    const int n = mesh_.n_cells;
    double record[cell_width];
    if (!dist_) {
      for (int c = 0; c < n; ++c) pack_cell(c, record), f(c, static_cast<const double*>(record));
      return;
    }
    const int ranks = Ranks::size();
    const std::vector<int>& mine = decomposition_.owned_cells;
    std::size_t sent = 0;
    std::vector<std::size_t> first(root_ ? ranks : 0, 0);  // the root's: per rank, the window's first owned cell
    std::vector<int> counts(ranks, 0);
    std::vector<const double*> at(ranks);
    for (int c0 = 0; c0 < n; c0 += window_cells) {
      const int c1 = std::min(n, c0 + window_cells);
      gather_send_.clear();
      for (; sent < mine.size() && mine[sent] < c1; ++sent) {
        gather_send_.resize(gather_send_.size() + cell_width);
        pack_cell(mine[sent], &gather_send_[gather_send_.size() - cell_width]);
      }
      if (root_)
        for (int r = 0; r < ranks; ++r) {
          const std::vector<int>& cells = owned_by_[r];
          const std::size_t last = std::lower_bound(cells.begin() + first[r], cells.end(), c1) - cells.begin();
          counts[r] = static_cast<int>((last - first[r]) * cell_width);
          first[r] = last;
        }
      Ranks::gather(gather_send_, gathered_cells_, counts);
      if (!root_) continue;
      for (int r = 0; r < ranks; ++r) at[r] = gathered_cells_.begin(r);
      for (int c = c0; c < c1; ++c) {
        const double*& in = at[decomposition_.owner_of_cell(c)];
        f(c, in);
        in += cell_width;
      }
    }
  }

  // A checkpoint must be this scene's, hold finite values, lie before the end and list outputs
  // of this scene that are in the output directory.
  void check_restart(const Checkpoint& ck) const {
    const std::string& f = opt_.restart;
    if (ck.scene_hash != hash_ || ck.n_cells != static_cast<std::uint64_t>(mesh_.n_cells) ||
        ck.n_cons != static_cast<std::uint64_t>(Model::n_cons))
      throw InputError(f, "", "this checkpoint belongs to another scene or mesh than " + sc_.file + " (its scene hash differs)");
    if (!(std::isfinite(ck.time) && ck.time >= 0 && std::isfinite(ck.boundary_outflow) && ck.steps >= 0 && ck.cell_steps >= 0 &&
          ck.outputs_written >= 0 && ck.outputs_written == static_cast<std::int64_t>(ck.pvd.size())))
      throw InputError(f, "", "corrupt checkpoint: its time, counters or output list are out of range");
    if (ck.n_peaks != static_cast<std::uint64_t>(FieldRecorder<Model>::n_peaks))
      throw InputError(f, "", "this checkpoint belongs to another scene or mesh than " + sc_.file + " (its hazard maps differ in number)");
    if (ck.time >= sc_.end_time * (1 - 1e-12)) {
      std::ostringstream s;
      s << "the checkpoint is at t = " << ck.time << " s, at or past [time] end = " << sc_.end_time << " s of " << sc_.file
        << ": nothing to continue (raise end to run further)";
      throw InputError(f, "", s.str());
    }
    for (const auto& [t, name] : ck.pvd) {
      if (!(std::isfinite(t) && t >= 0) || !is_output_name(name) || !(name.ends_with(".vtu") || name.ends_with(".pvtu")))
        throw InputError(f, "", "corrupt checkpoint: it lists an output \"" + name + "\" that is not one of scene " + sc_.name + "'s");
      if (sc_.write_fields && !std::filesystem::is_regular_file(std::filesystem::path(dir_) / name))
        throw InputError(f, "", "the checkpoint's output " + name + " is not in the output directory " + dir_ +
                                    "; restart with --out set to the directory of the checkpoint's run");
    }
  }

  // Names this run writes (a directory in the way would make the run fail later).
  bool is_output_name(const std::string& f) const { return is_scene_output(f, sc_.name); }
  // NAME.part of such a name: a temporary of this run's writes
  bool is_output_temporary(const std::string& f) const {
    return f.size() > 5 && f.ends_with(".part") && is_output_name(f.substr(0, f.size() - 5));
  }
  void check_output_targets() const {
    std::error_code ec;
    if (!std::filesystem::exists(dir_, ec)) return;
    if (!std::filesystem::is_directory(dir_, ec)) throw InputError(dir_, "", "the output directory is a file");
    for (const auto& entry : std::filesystem::directory_iterator(dir_, ec)) {
      const std::string f = entry.path().filename().string();
      const bool temporary = is_output_temporary(f);
      if (entry.is_directory(ec) && (is_output_name(f) || temporary || f == sc_.name + ".lock"))
        throw InputError(entry.path().string(), "", std::string("is a directory where the run writes ") +
                                                        (temporary ? "a temporary file" : "a file") + " of scene " + sc_.name);
    }
  }

  // The solver on `mesh` (the whole mesh, or a rank's region: take_region), and what reads it:
  // the cells' states, the loads' budgets, the gate (its edges in the solver's mesh: a region's
  // are the whole mesh's inside it, in their order).
  void build_solver(const Mesh& mesh, std::vector<BoundaryCondition> conditions) {
    solver_ = std::make_unique<Solver<Model>>(mesh, chute_, model_, sc_.numerics, std::move(conditions));
    const LocalRegion* region = dist_ ? region_.get() : nullptr;
    states_.attach(*solver_, region);
    loads_.attach(*solver_, region);
    recorder_.attach(solver_->n_cells());
    if (sc_.gate) solver_->set_gate(gate_edges(sc_, mesh), sc_.gate_opening_time);
  }

  // The initial state's mass (distributed: the root's sum, every rank's)
  double initial_mass() {
    const double root_mass = totals().mass;
    std::vector<double> mass{root_ ? root_mass : INFINITY};
    Ranks::min(mass);
    return mass[0];
  }
  // The checkpoint to continue: the root opens and checks it (its header, output list, sum),
  // then reads its cells a window at a time: every value finite, and the first partition's
  // weights (material_weights) of the checkpoint's state. Distributed: every rank gets the
  // counters; the cells come after the partition (restore).
  void read_restart(Checkpoint& ck) {
    on_root([&] {
      reader_ = std::make_unique<CheckpointReader>(opt_.restart);
      ck = reader_->head();
      check_restart(ck);
      constexpr int B = Solver<Model>::block_cells;
      restart_weights_.assign((mesh_.n_cells + B - 1) / B, 1);
      each_checkpoint_cell([&](int c, const double* record) {
        for (int v = 0; v < kept_width; ++v)
          if (!std::isfinite(record[v]))
            throw InputError(opt_.restart, "", "corrupt checkpoint: it holds a value that is not a finite number");
        restart_weights_[c / B] += record[0] > 0.0;
      });
    });
    if (!dist_) return;
    ByteWriter out;
    if (root_) out.put(ck.time), out.put(ck.boundary_outflow), out.put(ck.steps), out.put(ck.cell_steps), out.put(ck.outputs_written);
    const std::string counters = Ranks::broadcast(out.bytes(), 0);
    ByteReader in(counters);
    in.get(ck.time), in.get(ck.boundary_outflow), in.get(ck.steps), in.get(ck.cell_steps), in.get(ck.outputs_written);
  }
  // a cell's state and peaks (a checkpoint's record, a repartition's kept cells)
  static constexpr int kept_width = Model::n_cons + FieldRecorder<Model>::n_peaks;
  // f(c, record) for every cell c of the restart's checkpoint in order, read window_cells at a time
  template <class F>
  void each_checkpoint_cell(F&& f) const {
    std::vector<double> window(static_cast<std::size_t>(window_cells) * kept_width);
    for (int c0 = 0; c0 < mesh_.n_cells; c0 += window_cells) {
      const int count = std::min(window_cells, mesh_.n_cells - c0);
      reader_->cells(c0, count, window.data());
      for (int k = 0; k < count; ++k) f(c0 + k, static_cast<const double*>(&window[static_cast<std::size_t>(k) * kept_width]));
    }
  }
  // The solver's cells from the checkpoint's. Distributed: the root reads each rank's owned cells
  // (ascending), a run of consecutive cells at a time, and sends them, one rank at a time (a
  // ghost's state comes with the first exchange).
  void restore() {
    auto set = [&](int l, const double* at) {  // into the solver's cell l
      for (int v = 0; v < Model::n_cons; ++v) solver_->mutable_cons(v)[l] = at[v];
      recorder_.set_peaks(l, at + Model::n_cons);
    };
    // cells' records, ascending, into out: the runs of consecutive cells read at once
    auto read = [&](const std::vector<int>& cells, double* out) {
      for (std::size_t k = 0; k < cells.size();) {
        std::size_t end = k + 1;
        while (end < cells.size() && cells[end] == cells[end - 1] + 1) ++end;
        reader_->cells(cells[k], end - k, out + k * kept_width);
        k = end;
      }
    };
    if (!dist_) return each_checkpoint_cell(set);
    std::string message;
    std::vector<double> records;  // (as doubles, not read through the message's chars)
    Ranks::distribute(
        [&](int r, std::string& bytes) {
          records.resize(owned_by_[r].size() * kept_width);
          read(owned_by_[r], records.data());
          bytes.resize(records.size() * sizeof(double));
          std::memcpy(bytes.data(), records.data(), bytes.size());
        },
        message);
    const std::vector<int>& own = decomposition_.owned_cells;
    records.resize(own.size() * kept_width);
    if (root_) read(own, records.data());
    else std::memcpy(records.data(), message.data(), records.size() * sizeof(double));
    for (std::size_t k = 0; k < own.size(); ++k) set(region_->owned_local(own[k]), &records[k * kept_width]);
  }

  // Diagnostics and probes: whole rows, one write each (a killed run or a full disk leaves whole rows).
  void open_series(bool append) {
    diag_ = RowFile(base_ + "_diagnostics.csv", append);
    if (!append) diag_.write("t,dt,mass,solid_mass,kinetic_energy,max_speed,front_x,active_cells,wall_s\n");
    if (!loads_.empty()) {
      loads_file_ = RowFile(base_ + "_loads.csv", append);
      if (!append) loads_file_.write(loads_.header());
    }
    probes_.open(base_, append);
    clock_start_ = std::chrono::steady_clock::now();
  }

  // After a step: the time-step collapse and speed checks, the running peaks and the step's
  // diagnostics, in one pass over the cells that can hold material (the active set).
  void check_step(double dt, double target) {
    if (dt < sc_.min_time_step && target - (solver_->time - dt) > sc_.min_time_step) {
      solver_->restore_previous();
      std::ostringstream s;
      s << "step " << solver_->steps + 1 << " at t = " << solver_->time << " s: time step " << dt
        << " s fell below min_time_step = " << sc_.min_time_step << " s (time-step collapse)";
      throw RunFailure(s.str());
    }
    // over the solver's blocks that may hold material (frozen films too, which the step left
    // out), block by block, summed in block order: the same bits for any thread count
    // (distributed: the whole mesh's blocks of this rank's that hold such cells, whole blocks,
    // so that each block's sums are the serial run's; then the blocks' sums in block order on
    // the root)
    constexpr int block_cells = Solver<Model>::block_cells;
    const std::vector<int>* material = &solver_->material_blocks();
    if (dist_) {
      owned_blocks_.clear();
      const std::vector<int>& global = region_->part.cell;
      const int nl = solver_->n_cells();
      for (const int b : *material)
        for (int l = b * block_cells; l < std::min(nl, (b + 1) * block_cells); ++l) {
          const int g = global[l] / block_cells;
          if (decomposition_.block_owner[g] == Ranks::rank() && (owned_blocks_.empty() || owned_blocks_.back() < g))
            owned_blocks_.push_back(g);
        }
      material = &owned_blocks_;
    }
    const std::vector<int>& blocks = *material;
    const int nb = static_cast<int>(blocks.size()), n = mesh_.n_cells;
    const LocalRegion* region = dist_ ? region_.get() : nullptr;
    const double *mass = solver_->cons(0), *solid = solver_->cons(solid_component);
    const Mesh& local_mesh = solver_->mesh();
    block_stats_.assign(nb, Stats{});
    int first_too_fast = n;
#pragma omp parallel for schedule(static) reduction(min : first_too_fast)
    for (int k = 0; k < nb; ++k) {
      Stats st;
      for (int c = blocks[k] * block_cells; c < std::min(n, (blocks[k] + 1) * block_cells); ++c) {
        const int l = region ? region->owned_local(c) : c;
        double P[Model::n_prim];
        solver_->primitive(l, P);
        const double speed = solver_->slope(l).surface_speed(P[1], P[2]);  // (a terrain's: the 3-D speed)
        add(st, local_mesh, l, mass[l], solid[l], P, speed);
        if (speed > sc_.numerics.max_speed) first_too_fast = std::min(first_too_fast, c);
      }
      block_stats_[k] = st;
    }
    if (dist_) first_too_fast = agree_on_step(dt, first_too_fast);
    if (first_too_fast < n) {
      const int c = first_too_fast, l = states_.local(c);
      double P[Model::n_prim] = {}, x = 0.0, y = 0.0, speed = 0.0;
      if (l >= 0) {  // (distributed: the owner's message is sent)
        solver_->primitive(l, P);
        x = solver_->mesh().centroid_x[l], y = solver_->mesh().centroid_y[l];
        speed = solver_->slope(l).surface_speed(P[1], P[2]);
      }
      solver_->restore_previous();
      std::ostringstream s;
      s << "step " << solver_->steps + 1 << " at t = " << solver_->time << " s: cell " << c << " at (x, y) = ("
        << x << ", " << y << ") reached the speed " << speed << " m/s (h = " << P[0]
        << " m) above numerics.max_speed = " << sc_.numerics.max_speed << " m/s; state restored to the last good step";
      throw RunFailure(dist_ ? Ranks::broadcast(s.str(), decomposition_.owner_of_cell(c)) : s.str());
    }
    if (dist_) gather_step_records();
    step_stats_ = Stats{};
    for (const Stats& st : block_stats_) step_stats_.absorb(st);  // in block order
    // the running peaks once the step has passed its checks: where the step changed the state
    // (distributed: the owner tracks)
    const std::vector<int>& cells = solver_->active_cell_list();
    const int na = static_cast<int>(cells.size());
    const unsigned char* owned = dist_ ? region_->decomposition.owned.data() : nullptr;
#pragma omp parallel for schedule(static)
    for (int k = 0; k < na; ++k) {
      const int l = cells[k];
      if (owned && !owned[l]) continue;
      double P[Model::n_prim];
      solver_->primitive(l, P);
      recorder_.track(l, P, solver_->time);
    }
  }

  // [time] kinetic_energy_stop (AvaFrame's rule): once the kinetic energy falls below the
  // fraction of its peak so far, the run ends here, with an output of this state (unless the
  // step just wrote one) and a checkpoint. True: it ends.
  // (Distributed: the root's step statistics are the whole mesh's; it decides, every rank follows.)
  bool kinetic_energy_stops(bool just_written) {
    if (!(sc_.kinetic_energy_stop > 0.0)) return false;
    peak_kinetic_energy_ = std::max(peak_kinetic_energy_, step_stats_.ke);
    const bool below = root_ && step_stats_.ke < sc_.kinetic_energy_stop * peak_kinetic_energy_;
    if (!(dist_ ? Ranks::max(static_cast<int>(below)) != 0 : below)) return false;
    if (!just_written) write_output();
    write_checkpoint_file(schedule_.size());
    sum_.kinetic_energy_stop_time = solver_->time;
    return true;
  }

  // Distributed: what a step's checks agree on, in one reduction over the ranks (a minimum of
  // one entry per question, and of one slot per rank where each rank's own number is needed):
  // a stop requested on any rank (for the next step), the lowest cell too fast (returned), each
  // rank's owned active cells (the load balance) and the size of its step records
  // (pack_step_records), which the root then gathers without asking for it.
  int agree_on_step(double dt, int first_too_fast) {
    const int ranks = Ranks::size(), me = Ranks::rank();
    const std::vector<int>& active = solver_->active_cell_list();
    const int na = static_cast<int>(active.size());
    long owned_active = 0;
    const unsigned char* owned = region_->decomposition.owned.data();
#pragma omp parallel for schedule(static) reduction(+ : owned_active)
    for (int k = 0; k < na; ++k) owned_active += owned[active[k]];
    pack_step_records(dt);
    agreed_.assign(2 + 2 * static_cast<std::size_t>(ranks), INFINITY);
    agreed_[0] = stop_requested() ? -1.0 : 0.0;
    agreed_[1] = first_too_fast;
    agreed_[2 + me] = static_cast<double>(owned_active);
    agreed_[2 + ranks + me] = static_cast<double>(gather_send_.size());
    Ranks::min(agreed_);
    step_stop_ = agreed_[0] < 0.0;
    record_counts_.resize(ranks);
    double busiest = 0.0, total = 0.0;  // counts: exact in doubles, summed in rank order
    for (int r = 0; r < ranks; ++r) {
      busiest = std::max(busiest, agreed_[2 + r]);
      total += agreed_[2 + r];
      record_counts_[r] = static_cast<int>(agreed_[2 + ranks + r]);
    }
    active_total_ = static_cast<long>(total);
    imbalance_ = busiest * ranks / std::max(1.0, total);
    imbalance_cost_ += busiest - total / ranks;  // the busiest rank's cells past a balanced share
    busiest_active_steps_ += busiest;
    owned_active_steps_ += total;
    return static_cast<int>(agreed_[1]);
  }

  // Distributed: this rank's records of a step for the root, in gather_send_: the counts of its
  // three parts, then its owned blocks' sums (the diagnostics), its owned probes' values and its
  // owned budgeted cells' load terms and crest exits (ObstacleLoads::pack_terms).
  void pack_step_records(double dt) {
    std::vector<double>& mine = gather_send_;
    mine.assign(3, 0.0);
    for (std::size_t k = 0; k < owned_blocks_.size(); ++k) {
      const Stats& st = block_stats_[k];
      mine.insert(mine.end(), {static_cast<double>(owned_blocks_[k]), st.mass, st.solid, st.ke, st.vmax, st.front});
    }
    mine[0] = static_cast<double>(owned_blocks_.size());
    probes_.pack(*solver_, states_, mine);
    mine[1] = static_cast<double>(mine.size());
    if (!loads_.empty()) loads_.pack_terms(dt, mine);
    mine[2] = static_cast<double>(mine.size());
  }

  // The root's: every rank's step records (agree_on_step's counts), into the blocks' sums in
  // block order (the serial run's order: blocks that another rank's serial list has and this
  // one's lacks add zeros), the probes and the loads' terms.
  void gather_step_records() {
    Ranks::gather(gather_send_, gathered_small_, record_counts_);
    block_stats_.clear();
    if (!root_) return;
    std::vector<std::pair<int, Stats>> merged;
    probes_.start_unpack();
    loads_.start_unpack();
    for (int r = 0; r < Ranks::size(); ++r) {
      const double* part = gathered_small_.begin(r);
      const double* blocks_end = part + 3 + 6 * static_cast<std::size_t>(part[0]);
      for (const double* in = part + 3; in < blocks_end; in += 6)
        merged.push_back({static_cast<int>(in[0]), Stats{in[1], in[2], in[3], in[4], in[5]}});
      probes_.unpack(blocks_end, part + static_cast<std::size_t>(part[1]));
      if (!loads_.empty()) loads_.unpack_terms(part + static_cast<std::size_t>(part[1]), part + static_cast<std::size_t>(part[2]));
    }
    std::sort(merged.begin(), merged.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [block, st] : merged) block_stats_.push_back(st);
  }

  // Distributed: the root partitions the blocks (by these weights, empty: by their cells; with
  // previous_owner, a repartition's, the parts keep as many of their ranks' blocks as they can)
  // and sends each rank its region (local_region), one at a time; this rank's region.
  std::unique_ptr<LocalRegion> distribute(const std::vector<int>& block_weights, const std::vector<int>& previous_owner) {
    const int ranks = Ranks::size(), stages = tableau_of(sc_.numerics.time_integrator).stages;
    std::vector<int> owner;
    on_root([&] {
      owner = partition_blocks(mesh_, ranks, block_weights);
      if (!previous_owner.empty()) owner = relabel_parts(owner, previous_owner, ranks);
    });
    auto region_of = [&](int r) { return local_region(mesh_, decomposition_of(mesh_, owner, ranks, r, stages)); };
    std::string message;  // (not kept: a rank's memory is what a run's size is limited by)
    Ranks::distribute([&](int r, std::string& bytes) { region_bytes(region_of(r), bytes); }, message);
    return std::make_unique<LocalRegion>(root_ ? region_of(0) : region_from_bytes(message));
  }
  // The first partition (the weights: the root's)
  void partition(const std::vector<int>& block_weights) { take_region(distribute(block_weights, {})); }
  // This rank's region, and its solver on it: what the run keeps of the decomposition (the
  // blocks' owners, the owned cells in the whole mesh's numbers), the exchanges, the cells the
  // root gathers from each rank
  void take_region(std::unique_ptr<LocalRegion> region) {
    piece_vtu_.reset();  // its cells were the last partition's
    region_ = std::move(region);
    const Decomposition& local = region_->decomposition;
    decomposition_ = Decomposition{};
    decomposition_.rank = local.rank, decomposition_.ranks = local.ranks, decomposition_.halo_depth = local.halo_depth;
    decomposition_.block_owner = local.block_owner;
    for (const int l : local.owned_cells) decomposition_.owned_cells.push_back(local.global_cell[l]);
    std::vector<BoundaryCondition> conditions = conditions_;
    conditions.push_back(BoundaryCondition{});  // the cut edges: walls (no owned cell reads across them)
    build_solver(region_->part.mesh, std::move(conditions));
    exchange_ = Ranks::exchange(local);
    solver_->set_decomposition(local, *exchange_);
    owned_by_.assign(root_ ? Ranks::size() : 0, {});
    if (root_)
      for (int c = 0; c < mesh_.n_cells; ++c) owned_by_[decomposition_.owner_of_cell(c)].push_back(c);
  }

  // The first partition's weights: 1 + per block its cells with material (what the first step
  // computes, but for the active set's rings around it), of the starting state (the root's, from
  // the scene; a checkpoint's: read_restart)
  std::vector<int> material_weights() const {
    constexpr int B = Solver<Model>::block_cells;
    const int n = mesh_.n_cells;
    std::vector<int> weights((n + B - 1) / B, 1);
    for (int c = 0; c < n; ++c) weights[c / B] += initial_depth(mesh_, c, sc_.initial) > 0.0;
    return weights;
  }
  // A repartition's weights: 1 + per block the cells the last step computed (summed over the
  // blocks' owners)
  std::vector<int> flow_weights() const {
    constexpr int B = Solver<Model>::block_cells;
    std::vector<unsigned char> active(solver_->n_cells(), 0);
    for (const int l : solver_->active_cell_list()) active[l] = 1;
    std::vector<int> weights((mesh_.n_cells + B - 1) / B, 0);
    for (const int c : decomposition_.owned_cells) weights[c / B] += active[region_->owned_local(c)];
    Ranks::sum(weights);
    for (int& w : weights) ++w;
    return weights;
  }

  // Distributed: the blocks partitioned again by these weights (the parts keeping as many of
  // their ranks' blocks as they can), then each rank's solver built on its new region and filled
  // from the old owners (their cells are current after a step), with the peaks of the cells
  // that change hands. The old solver goes before the new one is built: a rank holds one.
  // The results do not depend on the partition: the same bits.
  void repartition(const std::vector<int>& weights) {
    const int ranks = Ranks::size(), me = Ranks::rank();
    std::unique_ptr<LocalRegion> next = distribute(weights, decomposition_.block_owner);
    // the new region's cells: this rank's own, their states kept; the others asked of their old
    // owners, and the answers (each with its index in the new region)
    std::vector<std::vector<double>> wanted(ranks), asked, answers(ranks), answered;
    std::vector<std::vector<int>> wanted_at(ranks);
    std::vector<int> own_at;
    std::vector<double> kept;
    for (int l = 0; l < next->part.mesh.n_cells; ++l) {
      const int c = next->part.cell[l], q = decomposition_.owner_of_cell(c);
      if (q == me) {
        own_at.push_back(l);
        kept.resize(kept.size() + kept_width);
        const int old = region_->owned_local(c);
        double* at = &kept[kept.size() - kept_width];
        for (int v = 0; v < Model::n_cons; ++v) at[v] = solver_->cons(v)[old];
        recorder_.peaks(old, at + Model::n_cons);
      } else {
        wanted[q].push_back(c);
        wanted_at[q].push_back(l);
      }
    }
    Ranks::all_to_all(wanted, asked);
    for (int r = 0; r < ranks; ++r) {
      answers[r].resize(asked[r].size() * cell_width);
      double* at = answers[r].data();
      for (const double cell : asked[r]) {
        const int c = static_cast<int>(cell);
        pack_cell(c, at);
        at += cell_width;
      }
    }
    Ranks::all_to_all(answers, answered);
    asked.clear(), answers.clear();
    // the counters go on
    Solver<Model>& old = *solver_;
    const double time = old.time, boundary_outflow = old.boundary_outflow, fraction_source = old.fraction_source;
    const double last_dt = old.last_dt, last_outflow = old.last_outflow, last_source = old.last_source;
    const long steps = old.steps, cell_steps = old.cell_steps, active_cell_steps = old.active_cell_steps,
               local_retakes = old.local_retakes;
    const PhaseTimes times = old.times;
    solver_.reset();
    exchange_.reset();
    region_.reset();
    take_region(std::move(next));
    Solver<Model>& now = *solver_;
    now.time = time, now.steps = steps, now.cell_steps = cell_steps;
    now.boundary_outflow = boundary_outflow, now.fraction_source = fraction_source;
    now.last_dt = last_dt, now.last_outflow = last_outflow, now.last_source = last_source;
    now.active_cell_steps = active_cell_steps, now.local_retakes = local_retakes;
    now.times = times;
    for (std::size_t k = 0; k < own_at.size(); ++k) {
      const double* at = &kept[k * kept_width];
      for (int v = 0; v < Model::n_cons; ++v) now.mutable_cons(v)[own_at[k]] = at[v];
      recorder_.set_peaks(own_at[k], at + Model::n_cons);
    }
    for (int q = 0; q < ranks; ++q) {
      const double* in = answered[q].data();
      for (std::size_t k = 0; k < wanted[q].size(); ++k, in += cell_width) {
        for (int v = 0; v < Model::n_cons; ++v) now.mutable_cons(v)[wanted_at[q][k]] = in[v];
        recorder_.set_peaks(wanted_at[q][k], in + Model::n_cons + Model::n_prim);
      }
    }
  }
  struct Stats {
    double mass = 0, solid = 0, ke = 0, vmax = 0, front = -INFINITY;
    // another block's sums after this one's
    void absorb(const Stats& o) {
      mass += o.mass, solid += o.solid, ke += o.ke;
      vmax = std::max(vmax, o.vmax), front = std::max(front, o.front);
    }
  };
  std::vector<Stats> block_stats_;
  // cell l of mesh m with its first conserved quantity, its transported one (or the first) and primitives
  void add(Stats& st, const Mesh& m, int l, double mass, double solid, const double* P, double speed) const {
    const double a = m.area[l];
    st.mass += mass * a;
    st.solid += solid * a;
    st.ke += 0.5 * model_.mass_of_prim(P) * speed * speed * a;
    if (P[0] > 0) st.vmax = std::max(st.vmax, speed);
    if (P[0] > sc_.front_depth) st.front = std::max(st.front, m.centroid_x[l]);
  }
  static constexpr int solid_component = Model::fraction_component >= 0 ? Model::fraction_component : 0;
  // every cell's, in the whole mesh's order (distributed: the root's; every rank calls it)
  void full_stats() {
    step_stats_ = Stats{};
    each_cell([&](int c, const double* record) {
      const double* P = record + Model::n_cons;
      add(step_stats_, mesh_, c, record[0], record[solid_component], P, speed_of(P));
    });
  }
  // What the end of a run reports of every cell, in the whole mesh's order (distributed: the
  // root's; every rank calls it): the mass; the deposit's runout (the largest x with h >
  // front_depth), area (h > at_rest_depth) and volume; the largest speed; per probe its cell's
  // largest depth and speed; with `settle`, every cell's depth and whether it is at rest (the
  // obstacles' held and passed volumes: ObstacleLoads::settle_volumes).
  struct Totals {
    double mass = 0, runout = -INFINITY, area = 0, volume = 0, speed = 0;
    std::vector<double> probe_peaks;  // h_max, speed_max per probe
    std::vector<double> depth;
    std::vector<char> resting;
  };
  Totals totals(bool settle = false) {
    Totals t;
    const std::vector<int>& probe_cells = probes_.cells();
    t.probe_peaks.resize(2 * probe_cells.size());
    std::vector<std::pair<int, int>> probes;  // (cell, probe), by cell
    for (std::size_t p = 0; p < probe_cells.size(); ++p) probes.push_back({probe_cells[p], static_cast<int>(p)});
    std::sort(probes.begin(), probes.end());
    auto probe = probes.begin();
    if (settle && (!dist_ || root_)) t.depth.resize(mesh_.n_cells), t.resting.resize(mesh_.n_cells);
    each_cell([&](int c, const double* record) {
      const double* peaks = record + Model::n_cons + Model::n_prim;
      for (; probe != probes.end() && probe->first == c; ++probe)
        t.probe_peaks[2 * probe->second] = peaks[0], t.probe_peaks[2 * probe->second + 1] = peaks[1];
      const double h = model_.depth(record), a = mesh_.area[c];
      t.mass += record[0] * a;
      if (h > sc_.front_depth) t.runout = std::max(t.runout, mesh_.centroid_x[c]);
      if (h > sc_.at_rest_depth) t.area += a;
      t.volume += h * a;
      t.speed = std::max(t.speed, peaks[1]);
      if (!t.depth.empty()) {
        const double* P = record + Model::n_cons;
        t.depth[c] = P[0];
        t.resting[c] = P[0] > sc_.at_rest_depth && std::hypot(P[1], P[2]) < sc_.at_rest_speed;
      }
    });
    return t;
  }

  void write_output() {
    if (!sc_.write_fields) return;
    if (dist_ && !opt_.gather_output) return write_pieces();
    const std::vector<CellField>& fields = whole_fields();
    on_root([&] {
      writing_ = true;  // stays true when a write throws
      char name[64];
      std::snprintf(name, sizeof name, "_%04d.vtu", sum_.outputs_written);
      const std::string file = sc_.name + name;
      whole_vtu().write((std::filesystem::path(dir_) / file).string(), fields);
      pvd_->add(solver_->time, file);
      writing_ = false;
    });
    ++sum_.outputs_written;
  }

  // Every cell's output fields, or its hazard maps, in the whole mesh's order (distributed: the
  // root's, from the owners a window at a time; every rank calls them)
  const std::vector<CellField>& whole_fields() {
    if (!dist_) return recorder_.fields();
    return recorder_.fields(root_ ? mesh_.n_cells : 0, [&](auto&& put) {
      each_cell([&](int c, const double* record) { put(c, record + Model::n_cons, record + Model::n_cons + Model::n_prim); });
    });
  }
  std::vector<CellField> whole_maps() {
    if (!dist_) return recorder_.map_fields();
    return recorder_.map_fields(root_ ? mesh_.n_cells : 0, [&](auto&& put) {
      each_cell([&](int c, const double* record) { put(c, record + Model::n_cons + Model::n_prim, model_.depth(record)); });
    });
  }

  // The writer of outputs of the whole mesh (made at the first: distributed, the root alone writes them)
  VtuWriter& whole_vtu() {
    if (!vtu_) vtu_ = std::make_unique<VtuWriter>(mesh_, chute_, sc_.physical_frame);
    return *vtu_;
  }

  // Distributed: the output as one piece per rank, its owned cells (NAME_NNNN_pR.vtu), and on
  // the root the .pvtu that lists them, once every piece is complete.
  void write_pieces() {
    char stem[64];
    std::snprintf(stem, sizeof stem, "_%04d", sum_.outputs_written);
    const std::string name = sc_.name + stem;
    const std::filesystem::path dir(dir_);
    auto piece_name = [&](int r) { return name + "_p" + std::to_string(r) + ".vtu"; };
    const std::vector<CellField>* fields = nullptr;
    on_every_rank([&] {
      writing_ = true;  // stays true when a write throws
      if (!piece_vtu_)
        piece_vtu_ = std::make_unique<VtuWriter>(region_->part.mesh, chute_, sc_.physical_frame,
                                                 &region_->decomposition.owned_cells, &decomposition_.owned_cells);
      fields = &recorder_.fields(&decomposition_.owned_cells);
      piece_vtu_->write((dir / piece_name(Ranks::rank())).string(), *fields);
    });
    on_root([&] {
      std::vector<std::string> pieces;
      for (int r = 0; r < Ranks::size(); ++r) pieces.push_back(piece_name(r));
      write_pvtu((dir / (name + ".pvtu")).string(), *fields, pieces);
      pvd_->add(solver_->time, name + ".pvtu");
    });
    writing_ = false;
    ++sum_.outputs_written;
  }

  // At the end: the hazard maps (docs/engineering.md) and the obstacles' summary.
  void write_run_end(const Totals& end, std::vector<CellField> maps) {
    writing_ = true;
    if (!(model_.force_density() > 0.0))  // the dry model without bulk_density: no pressures
      std::erase_if(maps, [](const CellField& f) { return f.name.find("pressure") != std::string::npos || f.name.starts_with("momentum"); });
    whole_vtu().write(base_ + "_maps.vtu", maps);
    sum_.maps = base_ + "_maps.vtu";
    if (sc_.site) sum_.rasters = write_peak_rasters(*sc_.site, mesh_, maps, base_);
    if (!loads_.empty()) {
      loads_.settle_volumes(end.depth, end.resting);
      sum_.obstacles = base_ + "_obstacles.csv";
      write_file_atomically(sum_.obstacles, loads_.summary());
    }
    write_file_atomically(base_ + "_summary.csv", run_summary_row(end));
    writing_ = false;
  }

  // One row of what a parameter sweep compares (granfv sweep): the deposit's runout (the largest
  // x with h > front_depth) and area (h > at_rest_depth), the largest speed, per obstacle the
  // peak force and the volumes, per probe the largest depth and speed.
  std::string run_summary_row(const Totals& end) const {
    std::ostringstream head, row;
    row.precision(10);
    head << "t,steps,relative_mass_error,runout_x,deposit_area,volume_on_chute,largest_speed";
    row << solver_->time << "," << solver_->steps << "," << (end.mass + solver_->boundary_outflow - sum_.mass_initial) / sum_.mass_initial
        << "," << (std::isfinite(end.runout) ? end.runout : 0.0) << "," << end.area << "," << end.volume << "," << end.speed;
    for (const auto& ob : loads_.obstacles()) {
      const std::string& l = ob.label;
      head << "," << l << "_peak_horizontal_force_N," << l << "_peak_downslope_force_N," << l << "_held_m3," << l << "_passed_m3,"
           << l << "_overflow_m3";
      row << "," << ob.peak_horizontal << "," << ob.peak_downslope << "," << ob.held << "," << ob.passed << "," << ob.overflow;
    }
    for (std::size_t p = 0; p < sc_.probes.size(); ++p) {
      head << "," << sc_.probes[p].name << "_h_max," << sc_.probes[p].name << "_speed_max";
      row << "," << end.probe_peaks[2 * p] << "," << end.probe_peaks[2 * p + 1];
    }
    return head.str() + "\n" + row.str() + "\n";
  }

  // The checkpoint of the state after `next` outputs: the root writes every cell's, which
  // each_cell brings it in the whole mesh's order (every rank calls it).
  void write_checkpoint_file(std::size_t next) {
    sum_.checkpoint = base_ + ".ckpt";
    std::unique_ptr<CheckpointWriter> file;
    on_root([&] {
      writing_ = true;
      Checkpoint head;
      head.scene_hash = hash_;
      head.n_cells = mesh_.n_cells;
      head.n_cons = Model::n_cons;
      head.n_peaks = FieldRecorder<Model>::n_peaks;
      head.time = solver_->time;
      head.boundary_outflow = solver_->boundary_outflow;
      head.steps = solver_->steps;
      // (distributed: each rank's solver counts its region's cells)
      head.cell_steps = dist_ ? start_cell_steps_ + (solver_->steps - start_steps_) * mesh_.n_cells : solver_->cell_steps;
      head.next_output = static_cast<std::int64_t>(next);
      head.outputs_written = sum_.outputs_written;
      file = std::make_unique<CheckpointWriter>(sum_.checkpoint, head);
    });
    each_cell([&](int, const double* record) { file->cell(record, record + Model::n_cons + Model::n_prim); });
    on_root([&] {
      file->finish(pvd_->entries());
      writing_ = false;
    });
  }

  void write_diagnostics(double dt) {
    writing_ = true;
    const Stats st = step_stats_;
    const long active = dist_ ? active_total_ : solver_->active_cells();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start_).count();
    std::ostringstream line;
    line.precision(12);
    line << solver_->time << "," << dt << "," << st.mass << "," << st.solid << "," << st.ke << "," << st.vmax << ","
         << (std::isfinite(st.front) ? st.front : 0.0) << "," << active << "," << wall << "\n";
    diag_.write(line.str());
    if (loads_file_.is_open() && dt > 0.0) loads_file_.write(loads_.row(solver_->time, dt));
    probes_.write_row(*solver_, solver_->time);
    writing_ = false;
  }

  const Scene& sc_;
  const RunOptions& opt_;
  const Mesh& mesh_;
  ChuteProfile chute_;
  Model model_;
  std::vector<BoundaryCondition> conditions_;  // per boundary name of the mesh
  std::unique_ptr<LocalRegion> region_;        // distributed: this rank's region, the solver's mesh and numbers
  std::unique_ptr<Solver<Model>> solver_;      // on the whole mesh, or distributed on this rank's region
  CellStates<Model> states_;
  ObstacleLoads<Model> loads_;
  FieldRecorder<Model> recorder_;
  std::unique_ptr<VtuWriter> vtu_;  // the whole mesh's outputs (whole_vtu: the root's, made at its first)
  std::unique_ptr<VtuWriter> piece_vtu_;  // distributed: this rank's piece of each output (write_pieces)
  std::unique_ptr<CheckpointReader> reader_;  // a restart's checkpoint (the root's), until restore
  std::vector<int> restart_weights_;          // its blocks' material_weights (the root's)
  std::vector<double> schedule_;
  std::uint64_t hash_;
  RunProbes<Model> probes_;
  std::string dir_, base_;
  std::unique_ptr<PvdWriter> pvd_;
  OutputLock lock_;
  bool writing_ = false;  // a write is under way (or failed)
  RowFile diag_, loads_file_;
  std::chrono::steady_clock::time_point clock_start_;
  RunSummary sum_;
  Stats step_stats_;
  double peak_kinetic_energy_ = 0.0;  // the largest kinetic energy of a step so far ([time] kinetic_energy_stop)
  // a distributed run (docs/distributed.md)
  const bool root_ = Ranks::root(), dist_ = Ranks::distributed();
  Decomposition decomposition_;
  std::unique_ptr<RankExchange> exchange_;
  std::vector<std::vector<int>> owned_by_;  // the root's: each rank's owned cells, ascending
  long start_cell_steps_ = 0, start_steps_ = 0;  // the solver's counters at the start (or restart)
  long active_total_ = 0;                   // the step's active cells over the ranks
  double imbalance_ = 1.0;                  // the most active cells a rank owns over the mean
  long last_repartition_ = 0;               // the step of the last partition
  // what a repartition costs, in cell-steps of the busiest rank per cell of the mesh (the root
  // builds and sends every rank's region; measured: docs/distributed.md, Load balance), and the
  // cell-steps the busiest rank computed past a balanced share since the last partition
  static constexpr double repartition_cell_steps = 6.0;
  double imbalance_cost_ = 0;
  double busiest_active_steps_ = 0, owned_active_steps_ = 0;  // summed over the steps: the busiest rank's, all
  std::vector<int> owned_blocks_;
  std::vector<double> agreed_;              // agree_on_step's reduction
  std::vector<int> record_counts_;          // each rank's step records' size (agree_on_step)
  int step_stop_ = -1;                      // the last step's checks agreed to stop (1) or not (0); -1: ask
  std::vector<double> gather_send_;                      // kept: no fresh memory per gather
  Ranks::Gathered gathered_cells_, gathered_small_;
};

}  // namespace

RunSummary run_scene(const Scene& given, const RunOptions& opt) {
#ifdef _OPENMP
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
#endif
  Scene sc = given;
  read_scene_site(sc);  // a terrain scene's files (distributed: every rank reads them, as the scene)
  // the mesh (distributed: the root's, the others its outline) and the scene's hash, which
  // includes the mesh, checked against a checkpoint's on every rank
  std::uint64_t hash = 0;
  const Mesh mesh = Ranks::distributed() ? shared_mesh(sc, hash) : load_scene_mesh(sc);
  if (!Ranks::distributed()) hash = scene_hash(sc, mesh);
  std::vector<BoundaryCondition> bcs = boundary_conditions(sc, mesh);
  RunSummary summary;
  if (!with_model(sc.model, [&]<class Model>() {
        Run<Model> run(sc, opt, mesh, hash, sc.model_of<Model>(), std::move(bcs));
        summary = run.execute();
      }))
    throw InputError(sc.file, "[model] kind", "unknown model \"" + sc.model + "\" (expected one of " + model_names() + ")");
  return summary;
}

}  // namespace granfv
