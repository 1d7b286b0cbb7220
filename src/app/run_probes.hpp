// The scene's probes ([output] probes; README "Scenes"): their cells in the whole mesh, each
// step's values there (h, u, v and the model's outputs) and their rows of OUT/<name>_probes.csv.
// In a distributed run each probe's values come from its cell's owner, packed with the step's
// records and unpacked on the root (docs/distributed.md). A part of the run that watches it:
// the run calls it at its start, after each step and when it writes its rows.
#pragma once
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "app/run_parts.hpp"
#include "common/bytes.hpp"
#include "common/error.hpp"
#include "common/files.hpp"
#include "io/scene.hpp"
#include "parallel/ranks.hpp"
#include "solver/solver.hpp"

namespace granfv::run_detail {

template <class Model>
class RunProbes {
 public:
  static constexpr int width = 3 + Model::n_outputs;  // h, u, v, the model's outputs

  RunProbes(const Scene& sc, const Model& model) : sc_(sc), model_(model) {}

  // the probes' cells in the whole mesh (the root's); a probe outside the mesh is an input error
  void find(const Mesh& whole_mesh) {
    for (const auto& p : sc_.probes) {
      const int c = locate(whole_mesh, p.x, p.y);
      if (c < 0) {
        std::ostringstream s;
        s << "probe \"" << p.name << "\" at (" << p.x << ", " << p.y << ") lies outside the mesh " << sc_.mesh_file;
        throw InputError(sc_.file, "[output] probes", s.str());
      }
      cells_.push_back(c);
    }
  }
  // Distributed: the root's cells to every rank
  void share() {
    if (!Ranks::distributed() || sc_.probes.empty()) return;
    ByteWriter out;
    out.put(cells_);
    const std::string cells = Ranks::broadcast(Ranks::root() ? out.bytes() : std::string(), 0);
    ByteReader in(cells);
    in.get(cells_);
  }
  const std::vector<int>& cells() const { return cells_; }

  // OUT/<name>_probes.csv, its header unless appended to (a restart)
  void open(const std::string& base, bool append) {
    if (sc_.probes.empty()) return;
    file_ = RowFile(base + "_probes.csv", append);
    if (append) return;
    std::string header = "t";
    for (const auto& p : sc_.probes) {
      header += "," + p.name + "_h," + p.name + "_u," + p.name + "_v";
      for (const char* f : Model::output_names) header += "," + p.name + "_" + f;
    }
    file_.write(header + "\n");
  }

  // Distributed: this rank's probes in records of 1 + width (the probe's place, its values)
  // (states: the whole mesh's cells by their local numbers)
  void pack(const Solver<Model>& solver, const CellStates<Model>& states, std::vector<double>& mine) const {
    for (std::size_t k = 0; k < cells_.size(); ++k) {
      const int c = states.local(cells_[k]);
      if (c < 0) continue;  // another rank's
      mine.push_back(static_cast<double>(k));
      double values[width];
      values_at(solver, c, values);
      mine.insert(mine.end(), values, values + width);
    }
  }
  // the root's: the records of every rank, after start_unpack
  void start_unpack() { gathered_.assign(cells_.size() * width, 0.0); }
  void unpack(const double* in, const double* end) {
    for (; in < end; in += 1 + width) std::copy_n(in + 1, width, &gathered_[static_cast<std::size_t>(in[0]) * width]);
  }
  // Distributed: the values from their owners on the root, on their own (the run's start; after
  // a step they come with the step's records)
  void gather(const Solver<Model>& solver, const CellStates<Model>& states, Ranks::Gathered& scratch) {
    if (!Ranks::distributed() || cells_.empty()) return;
    std::vector<double> mine;
    pack(solver, states, mine);
    Ranks::gather(mine, scratch);
    if (!Ranks::root()) return;
    start_unpack();
    unpack(scratch.values.data(), scratch.values.data() + scratch.values.size());
  }

  // the row of time t: the solver's values, or in a distributed run the gathered ones
  void write_row(const Solver<Model>& solver, double t) {
    if (!file_.is_open()) return;
    std::ostringstream p;
    p.precision(10);
    p << t;
    for (std::size_t k = 0; k < cells_.size(); ++k) {
      double values[width];
      if (Ranks::distributed()) std::copy_n(&gathered_[k * width], width, values);
      else values_at(solver, cells_[k], values);
      for (int j = 0; j < width; ++j) p << "," << values[j];
    }
    p << "\n";
    file_.write(p.str());
  }

 private:
  void values_at(const Solver<Model>& solver, int c, double* out) const {
    double P[Model::n_prim];
    solver.primitive(c, P);
    out[0] = P[0], out[1] = P[1], out[2] = P[2];
    if constexpr (Model::n_outputs > 0) model_.outputs(P, solver.slope(c), out + 3);
  }

  const Scene& sc_;
  const Model& model_;
  std::vector<int> cells_;       // per probe: its cell in the whole mesh
  std::vector<double> gathered_;  // the root's, distributed: per probe, width values
  RowFile file_;
};

}  // namespace granfv::run_detail
