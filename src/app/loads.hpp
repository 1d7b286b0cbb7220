// The loads on each obstacle and what it holds back (docs/engineering.md). An obstacle is a 2-D
// physical group of the mesh named "obstacle" or "obstacle_<label>" (mesh/mesh.hpp). Private to
// src/app/.
//
// The force of the flow on an obstacle is minus the force of the obstacle on the flow over its
// cells, taken from the solver's budget of those cells (Solver::CellBudget), so the momentum
// budget closes to round-off:
//   tangential (chute frame): F = -rho_F (sum_cells bed impulse + rest impulse) / dt
//     (the well-balanced bed source -weight grad b; the rest is the implicit step's basal shear)
//   normal (into the bed):    N = rho_F sum_cells weight(U) |T|, at the step's end
// rho_F the model's force density (the dry model's bulk density; 1 for the mixture, whose
// momenta carry their mass). Physical: F_x e_downslope(x_c) + F_y e_y - N e_normal(x_c) per cell.
#pragma once
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/run_parts.hpp"
#include "common/bytes.hpp"
#include "parallel/ranks.hpp"
#include "solver/solver.hpp"

namespace granfv {
namespace run_detail {

template <class Model>
class ObstacleLoads {
 public:
  struct Obstacle {
    std::string label;
    int region = -1;                         // in mesh.region_names
    std::size_t first = 0, count = 0;        // its cells in the solver's budget list
    double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY, height = 0.0;
    std::vector<std::pair<std::size_t, int>> crest_exits;  // (budget position, local edge): leave the crest downslope
    // the last step's loads [N] and the running totals
    double force[3] = {};                    // physical frame X, Y, Z
    double downslope = 0.0, cross = 0.0, normal = 0.0, shear_downslope = 0.0;
    double overflow = 0.0;                   // volume over the crest so far [m³]
    double held = 0.0, passed = 0.0;         // at the end (settle_volumes) [m³]
    double peak_horizontal = 0.0, peak_horizontal_time = 0.0, peak_downslope = 0.0, peak_downslope_time = 0.0;
  };

  // the obstacles of the states' (whole) mesh; attach() gives a solver their cells to budget
  ObstacleLoads(const CellStates<Model>& s, const ChuteProfile& chute) : s_(s) {
    const Mesh& m = s.mesh();
    if (m.outline_only) return;  // a distributed rank's: the root's outline follows (set_outline)
    std::vector<int>& budget = cells_;
    std::vector<std::vector<int>> cells_of(m.region_names.size());  // one pass over the cells
    for (int c = 0; c < m.n_cells; ++c)
      if (m.cell_region[c] >= 0) cells_of[m.cell_region[c]].push_back(c);
    for (std::size_t r = 0; r < m.region_names.size(); ++r) {
      if (!is_obstacle_name(m.region_names[r])) continue;
      Obstacle ob;
      ob.label = obstacle_label(m.region_names[r]);
      ob.region = static_cast<int>(r);
      ob.first = budget.size();
      budget.insert(budget.end(), cells_of[r].begin(), cells_of[r].end());
      ob.count = budget.size() - ob.first;
      if (ob.count == 0) continue;
      double top = -INFINITY;
      for (std::size_t k = ob.first; k < budget.size(); ++k) {
        const int c = budget[k];
        top = std::max(top, m.cell_bed[c]);
        for (int node : m.cell_nodes[c]) {
          ob.x_min = std::min(ob.x_min, m.node_x[node]), ob.x_max = std::max(ob.x_max, m.node_x[node]);
          ob.y_min = std::min(ob.y_min, m.node_y[node]), ob.y_max = std::max(ob.y_max, m.node_y[node]);
          ob.height = std::max(ob.height, m.node_b[node]);
        }
      }
      // the crest: its cells within 10 % of the highest cell's bed; an exit is an edge of one
      // facing downslope to a cell off the crest
      auto on_crest = [&](int c) { return c >= 0 && m.cell_region[c] == static_cast<int>(r) && m.cell_bed[c] >= 0.9 * top; };
      for (std::size_t k = ob.first; k < budget.size(); ++k) {
        const int c = budget[k];
        if (!on_crest(c)) continue;
        for (int i = 0; i < 3; ++i) {
          const int e = m.cell_edges[c][i];
          const double outward_x = m.edge_cells[e][0] == c ? m.edge_nx[e] : -m.edge_nx[e];
          if (outward_x > 0.0 && !on_crest(m.cell_neighbors[c][i])) ob.crest_exits.emplace_back(k, i);
        }
      }
      obstacles_.push_back(ob);
    }
    downslope_.resize(budget.size());
    for (std::size_t k = 0; k < budget.size(); ++k) {
      const auto d = chute.downslope(m.centroid_x[budget[k]]);
      downslope_[k] = {d[0], d[2]};
    }
  }

  // The solver whose budgets the terms come from: the budgeted cells it owns (region: the rank's
  // region the solver is on; null: the solver is on the whole mesh and owns every cell)
  void attach(Solver<Model>& solver, const LocalRegion* region) {
    solver_ = &solver;
    std::vector<int> local;
    at_.assign(cells_.size(), -1);
    for (std::size_t k = 0; k < cells_.size(); ++k) {
      const int l = region ? region->owned_local(cells_[k]) : cells_[k];
      if (l >= 0) at_[k] = static_cast<int>(local.size()), local.push_back(l);
    }
    solver.set_budget_cells(std::move(local));
  }
  // Distributed: what a rank that does not hold the mesh needs of the obstacles, from the root:
  // their labels, their budgeted cells and crest exits (the sums and the summary stay there)
  void share_outline() {
    if (!Ranks::distributed()) return;
    const std::string bytes = Ranks::broadcast(Ranks::root() ? outline() : std::string(), 0);
    if (!Ranks::root()) set_outline(bytes);
  }

 private:
  std::string outline() const {
    ByteWriter out;
    out.put(cells_);
    out.put(static_cast<std::uint64_t>(obstacles_.size()));
    for (const Obstacle& ob : obstacles_) {
      std::vector<std::size_t> at;
      std::vector<int> edge;
      for (const auto& [k, i] : ob.crest_exits) at.push_back(k), edge.push_back(i);
      out.put(ob.label), out.put(ob.region), out.put(ob.first), out.put(ob.count), out.put(at), out.put(edge);
    }
    return std::move(out.bytes());
  }
  void set_outline(const std::string& bytes) {
    ByteReader in(bytes);
    in.get(cells_);
    std::uint64_t n = 0;
    in.get(n);
    obstacles_.assign(n, Obstacle{});
    for (Obstacle& ob : obstacles_) {
      std::vector<std::size_t> at;
      std::vector<int> edge;
      in.get(ob.label), in.get(ob.region), in.get(ob.first), in.get(ob.count), in.get(at), in.get(edge);
      for (std::size_t j = 0; j < at.size(); ++j) ob.crest_exits.emplace_back(at[j], edge[j]);
    }
  }

 public:

  // the budgeted cells, in the whole mesh's numbers; whether this rank owns cell k of them
  const std::vector<int>& cells() const { return cells_; }
  bool owns(std::size_t k) const { return at_[k] >= 0; }

  bool empty() const { return obstacles_.empty(); }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  std::string names() const {
    std::string all;
    for (const auto& ob : obstacles_) all += (all.empty() ? "" : ", ") + ob.label;
    return all;
  }

  // After an accepted step of this length, ending at `time`: each budgeted cell's terms, then
  // their sums per obstacle in the cells' order.
  void record(double step_length, double time) {
    terms_.resize(term_width * cells_.size());
    for (std::size_t k = 0; k < cells_.size(); ++k) cell_terms(k, step_length, &terms_[term_width * k]);
    exit_terms_.clear();
    for (const Obstacle& ob : obstacles_)
      for (const auto& [k, i] : ob.crest_exits) exit_terms_.push_back(exit_term(k, i));
    sum_terms(time);
  }

  // Budgeted cell k's part of the loads over a step of this length: the bed-parallel traction
  // (x, y), the normal load and the basal shear along x [N] (a distributed run's owner computes
  // it, the root sums: sum_terms).
  static constexpr int term_width = 4;
  void cell_terms(std::size_t k, double step_length, double* out) const {
    const auto& b = solver_->budget()[at_[k]];
    const int c = cells_[k];
    const Model& model = s_.model();
    const double rho = model.force_density();
    constexpr int mx = Model::momentum_x, my = Model::momentum_y;
    double P[Model::n_prim];
    s_.primitive(c, P);
    // the flow's force on the obstacle: minus the obstacle's on the flow
    const double shear_x = -rho * b.rest[mx] / step_length, shear_y = -rho * b.rest[my] / step_length;
    out[0] = -rho * b.bed[0] / step_length + shear_x;
    out[1] = -rho * b.bed[1] / step_length + shear_y;
    out[2] = P[0] > 0.0 ? rho * model.weight(P, s_.slope(c).cos_zeta) * s_.area(c) : 0.0;
    out[3] = shear_x;
  }
  // the depth that left budgeted cell k's crest through its local edge i this step
  double exit_term(std::size_t k, int i) const { return s_.model().depth(solver_->budget()[at_[k]].edge_in[i]); }
  // After an accepted step, in a serial run or a distributed one: the root sums the terms that
  // came with the step's records (pack_terms, unpack_terms), the other ranks keep none.
  void record_step(double step_length, double time) {
    if (!Ranks::distributed()) return record(step_length, time);
    if (Ranks::root()) sum_terms(time);
  }
  // Distributed: this rank's owned budgeted cells' terms and crest exits for the root, in
  // records of 1 + term_width: the cell's position and its terms, or -1 - exit and its depth
  void pack_terms(double step_length, std::vector<double>& mine) const {
    constexpr int W = term_width;
    for (std::size_t k = 0; k < cells_.size(); ++k) {
      if (!owns(k)) continue;
      mine.push_back(static_cast<double>(k));
      mine.resize(mine.size() + W);
      cell_terms(k, step_length, &mine[mine.size() - W]);
    }
    std::size_t n_exits = 0;  // the crest exits, obstacle by obstacle (exit_terms_' order)
    for (const auto& ob : obstacles_)
      for (const auto& [k, i] : ob.crest_exits) {
        if (owns(k)) {
          mine.push_back(-1.0 - static_cast<double>(n_exits));
          mine.push_back(exit_term(k, i));
          mine.resize(mine.size() + W - 1, 0.0);
        }
        ++n_exits;
      }
  }
  // the root's: every rank's records, after start_unpack
  void start_unpack() {
    std::size_t n_exits = 0;
    for (const auto& ob : obstacles_) n_exits += ob.crest_exits.size();
    terms_.assign(term_width * cells_.size(), 0.0);
    exit_terms_.assign(n_exits, 0.0);
  }
  void unpack_terms(const double* in, const double* end) {
    constexpr int W = term_width;
    for (; in < end; in += 1 + W) {
      const long at = static_cast<long>(in[0]);
      if (at >= 0) std::copy_n(in + 1, W, &terms_[W * at]);
      else exit_terms_[-1 - at] = in[1];
    }
  }
  void sum_terms(double time) {
    std::size_t exit = 0;
    for (Obstacle& ob : obstacles_) {
      double fx = 0, fy = 0, fz = 0, along = 0, cross = 0, normal = 0, shear = 0;
      for (std::size_t k = ob.first; k < ob.first + ob.count; ++k) {
        const double tx = terms_[term_width * k], ty = terms_[term_width * k + 1], n = terms_[term_width * k + 2];
        const auto [dX, dZ] = downslope_[k];
        // e_normal = (-dZ, 0, dX): the bed normal pointing out of the bed
        fx += tx * dX + n * dZ;
        fy += ty;
        fz += tx * dZ - n * dX;
        along += tx, cross += ty, normal += n, shear += terms_[term_width * k + 3];
      }
      ob.force[0] = fx, ob.force[1] = fy, ob.force[2] = fz;
      ob.downslope = along, ob.cross = cross, ob.normal = normal, ob.shear_downslope = shear;
      for (std::size_t j = 0; j < ob.crest_exits.size(); ++j) ob.overflow -= exit_terms_[exit++];
      const double horizontal = std::hypot(fx, fy);
      if (horizontal > ob.peak_horizontal) ob.peak_horizontal = horizontal, ob.peak_horizontal_time = time;
      if (along > ob.peak_downslope) ob.peak_downslope = along, ob.peak_downslope_time = time;
    }
  }

  static constexpr const char* columns[] = {"Fx", "Fy", "Fz", "F_downslope", "F_cross", "F_normal", "shear_downslope",
                                            "overflow"};
  std::string header() const {
    std::string h = "t,dt";
    for (const auto& ob : obstacles_)
      for (const char* col : columns) h += "," + ob.label + "_" + col;
    return h + "\n";
  }
  std::string row(double time, double dt) const {
    std::ostringstream line;
    line.precision(12);
    line << time << "," << dt;
    for (const auto& ob : obstacles_)
      line << "," << ob.force[0] << "," << ob.force[1] << "," << ob.force[2] << "," << ob.downslope << "," << ob.cross << ","
           << ob.normal << "," << ob.shear_downslope << "," << ob.overflow;
    line << "\n";
    return line.str();
  }

  // A restarted run: the peaks and the overflow so far from the rows kept in the loads file.
  void restore(const std::string& path) {
    std::ifstream f(path);
    std::string line;
    std::getline(f, line);  // header
    const std::size_t per = std::size(columns);
    while (std::getline(f, line)) {
      std::vector<double> v;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::strtod(cell.c_str(), nullptr));
      if (v.size() != 2 + per * obstacles_.size()) continue;
      for (std::size_t o = 0; o < obstacles_.size(); ++o) {
        Obstacle& ob = obstacles_[o];
        const double* x = &v[2 + per * o];
        const double horizontal = std::hypot(x[0], x[1]);
        if (horizontal > ob.peak_horizontal) ob.peak_horizontal = horizontal, ob.peak_horizontal_time = v[0];
        if (x[3] > ob.peak_downslope) ob.peak_downslope = x[3], ob.peak_downslope_time = v[0];
        ob.overflow = x[7];
      }
    }
  }

  // At the end of a run, per obstacle: the volume held (at rest, in contact with it through
  // material at rest, upslope of its downslope end) and passed (downslope of it), from every
  // cell's depth h and whether it is at rest (the run's end totals).
  void settle_volumes(const std::vector<double>& h, const std::vector<char>& resting) {
    const Mesh& m = s_.mesh();
    const int n = m.n_cells;
    std::vector<int> seen(n, -1);  // the obstacle whose flood fill reached the cell
    for (std::size_t o = 0; o < obstacles_.size(); ++o) {
      Obstacle& ob = obstacles_[o];
      std::vector<int> stack(cells_.begin() + ob.first, cells_.begin() + ob.first + ob.count);
      ob.held = ob.passed = 0.0;
      while (!stack.empty()) {
        const int c = stack.back();
        stack.pop_back();
        if (c < 0 || seen[c] == static_cast<int>(o)) continue;
        seen[c] = static_cast<int>(o);
        const bool on_obstacle = m.cell_region[c] == ob.region;
        if (!on_obstacle && !(resting[c] && m.centroid_x[c] <= ob.x_max)) continue;
        if (resting[c]) ob.held += h[c] * m.area[c];
        if (resting[c] || on_obstacle)
          for (int nb : m.cell_neighbors[c]) stack.push_back(nb);
      }
      for (int c = 0; c < n; ++c)
        if (m.centroid_x[c] > ob.x_max) ob.passed += h[c] * m.area[c];
    }
  }

  // OUT/<scene>_obstacles.csv, after settle_volumes
  std::string summary() const {
    std::ostringstream out;
    out.precision(10);
    out << "obstacle,cells,x_min,x_max,y_min,y_max,height,peak_horizontal_force_N,peak_horizontal_time_s,"
           "peak_downslope_force_N,peak_downslope_time_s,held_m3,passed_m3,overflow_m3\n";
    for (const auto& ob : obstacles_)
      out << ob.label << "," << ob.count << "," << ob.x_min << "," << ob.x_max << "," << ob.y_min << "," << ob.y_max << ","
          << ob.height << "," << ob.peak_horizontal << "," << ob.peak_horizontal_time << "," << ob.peak_downslope << ","
          << ob.peak_downslope_time << "," << ob.held << "," << ob.passed << "," << ob.overflow << "\n";
    return out.str();
  }

 private:
  const CellStates<Model>& s_;
  Solver<Model>* solver_ = nullptr;
  std::vector<int> cells_;  // the budgeted cells, obstacle by obstacle
  std::vector<int> at_;     // per budgeted cell: its place in the solver's budget list (-1: another rank's)
  std::vector<Obstacle> obstacles_;
  std::vector<double> terms_, exit_terms_;  // record()'s, per budgeted cell and per crest exit
  std::vector<std::array<double, 2>> downslope_;  // per budget cell: e_downslope's (X, Z)
};

}  // namespace run_detail
}  // namespace granfv
