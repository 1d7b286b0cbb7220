#include "solver/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "common/batch.hpp"
#include "common/error.hpp"
#include "models/registry.hpp"
#include "scheme/central_upwind.hpp"
#include "scheme/limiter.hpp"
#include "scheme/wet_dry.hpp"
#include "solver/solver_inline.hpp"
#include "solver/ssp.hpp"

namespace granfv {

using namespace solver_detail;

double PhaseTimes::total() const {
  double t = 0;
  for (double s : seconds) t += s;
  return t;
}


namespace {

// The solver's inputs, checked before anything is built from them.
const std::vector<BoundaryCondition>& checked(const Mesh& mesh, const SchemeOptions& options,
                                              const std::vector<BoundaryCondition>& conditions) {
  if (conditions.size() != mesh.boundary_names.size())
    throw std::invalid_argument("Solver: one boundary condition per mesh boundary name expected");
  if (options.time_levels < 1 || options.time_levels > SchemeOptions::max_time_levels)
    throw std::invalid_argument("Solver: time_levels must be 1 to " + std::to_string(SchemeOptions::max_time_levels));
  if (options.time_levels > 1 && options.time_integrator != TimeIntegrator::ssp_rk2)
    throw std::invalid_argument("Solver: local time steps need the ssp_rk2 integrator");
  if (options.time_levels > 1 && mesh.plan_view)
    throw std::invalid_argument("Solver: local time steps do not run on a plan-view terrain");
  return conditions;
}

}  // namespace

template <FlowModel Model>
Solver<Model>::Solver(const Mesh& mesh, const ChuteProfile& chute, const Model& model, const SchemeOptions& options,
                      std::vector<BoundaryCondition> conditions)
    : mesh_(mesh), chute_(chute), model_(model), options_(options),
      conditions_(checked(mesh, options, conditions)),
      // (local time steps: a macro step too changes cells within the stages' rings of a seed,
      // solver/local_steps.cpp)
      active_(mesh, tableau_of(options.time_integrator).stages, source_cells(mesh, conditions_)),
      geo_(mesh, chute_, options, NQ, conditions_) {
  if (mesh_.plan_view && !Model::runs_on_terrain)
    throw std::invalid_argument(std::string("Solver: the ") + Model::name + " model does not run on a plan-view terrain");
  for (const auto& bc : conditions_) prescribes_fraction_.push_back(boundary_kinds()[static_cast<int>(bc.kind)].prescribes_fraction);
  eps4_ = std::pow(options_.desingularisation_depth, 4);
  const int n = mesh_.n_cells;
  if constexpr (has_viscosity) set_up_viscosity();  // solver/fluxes.cpp
  U_.assign(static_cast<std::size_t>(NC) * n, 0.0);
  U0_ = U_;
  if (options_.time_levels > 1) {  // solver/local_steps.cpp
    if (!takes_local_time_steps<Model>)
      throw std::invalid_argument("Solver: local time steps are built for the dry model only");
    edge_dt_.assign(mesh_.n_edges, INFINITY);
    edge_applied_.assign(static_cast<std::size_t>(mesh_.n_edges) * 2 * NC, 0.0);
    Usub_ = U_;
    cell_level_.assign(n, 0);
    edge_level_.assign(mesh_.n_edges, 0);
    level_scratch_.assign(n, 0);
    lump_.assign(n + 1, 0);
    mixed_.assign(n, 0);
    edge_lumped_.assign(2 * static_cast<std::size_t>(mesh_.n_edges), 0);
  }
  cell_.assign(static_cast<std::size_t>(NS) * n, 0.0);
  next_ = cell_;
  pts_.assign(static_cast<std::size_t>(mesh_.n_edges) * 2 * geo_.gauss_points * NQ, 0.0);
  bed_source_.assign(2 * static_cast<std::size_t>(n), 0.0);
  flux_.assign(static_cast<std::size_t>(mesh_.n_edges) * NC, 0.0);
  drain_.assign(n + 1, 1.0);  // drain_[n]: the outside of a boundary edge, never drained
  // per cell, the shortest step the edges of a film at rest there allow: their largest wave speed
  // is the celerity at the edge points, whose depth is below 3 dry_depth (a plane with vertex
  // depths >= 0 and mean h < dry_depth) or, partially flooded, the flat level of dry_depth above
  // the lowest vertex
  film_dt_bound_.assign(n, INFINITY);
  for (int c = 0; c < n; ++c) {
    const auto& b = geo_.sorted_bed[c];
    double P[NP] = {};
    P[0] = std::max(3.0 * options_.dry_depth, flat_level(options_.dry_depth, b[0], b[1], b[2]) - b[0]);
    for (int i = 0; i < 3; ++i) {
      const int e = geo_.faces[c].edge[i];
      for (int g = 0; g < geo_.gauss_points; ++g)
        film_dt_bound_[c] = std::min(film_dt_bound_[c], geo_.edge_cfl_radius[e] / model_.celerity(P, geo_.gp_cos[e * geo_.gauss_points + g]));
    }
  }
}

template <FlowModel Model>
std::vector<int> Solver<Model>::source_cells(const Mesh& mesh, const std::vector<BoundaryCondition>& conditions) {
  // material comes in through an inflow boundary with depth and through a fixed depth > 0 (its
  // ghost): the cells beside them count as holding material, so a dry chute fills
  std::vector<int> cells;
  for (int e = 0; e < mesh.n_edges; ++e) {
    if (mesh.edge_cells[e][1] >= 0) continue;
    const BoundaryCondition& bc = conditions[mesh.edge_boundary[e]];
    if (brings_material(bc)) cells.push_back(mesh.edge_cells[e][0]);
  }
  return cells;
}

template <FlowModel Model>
void Solver<Model>::build_active_set(const double* U, bool from_outside, bool freeze) {
  // the set (solver/active_set.hpp) from the seeds the model decides: cells with material, less
  // the films at rest when freezing
  const int n = mesh_.n_cells;
  active_.reset_frozen_bound();
  if (!options_.active_set) return active_.activate_all();
  active_.find_candidates(U, from_outside);
  const std::vector<int>& candidates = active_.candidates();
  const int nc = static_cast<int>(candidates.size());
  unsigned char* seeds = active_.seeds();
  const bool freezing = freeze && Model::rest_is_steady && options_.rest_preserving && options_.dry_depth > 0.0;
  int live = 0;  // cells with material (not frozen films when freezing)
  int live_seedable = 0;  // distributed: of them, the cells that may seed (Decomposition::seedable)
  const unsigned char* seedable = decomposition_ ? decomposition_->seedable.data() : nullptr;
  const double* qx = U + static_cast<std::size_t>(Model::momentum_x) * n;
  const double* qy = U + static_cast<std::size_t>(Model::momentum_y) * n;
#pragma omp parallel for schedule(static) reduction(+ : live, live_seedable)
  for (int k = 0; k < nc; ++k) {
    const auto [first, last] = active_.cells_of(candidates[k]);
    for (int c = first; c < last; ++c) {
      bool in = U[c] > 0.0;
      if (freezing && in) {  // not a film at rest
        double Uc[NC];
        load<NC>(U, c, n, Uc);
        in = !(model_.depth(Uc) < options_.dry_depth && qx[c] == 0.0 && qy[c] == 0.0);
      }
      live += seeds[c] = in;
      if (seedable) live_seedable += in && seedable[c];
    }
  }
  if (live == n) return active_.activate_all();  // every cell holds material (a fully wet mesh)
  // distributed: where every cell that may seed holds live material, the set is the region's
  // cells within the rings of them, the same at every such build: the last one's stays
  const bool all_seedable_live = seedable && freeze && !from_outside && live_seedable == seedable_cells_;
  if (all_seedable_live && all_seedable_live_) return;
  all_seedable_live_ = all_seedable_live;
  active_.grow(U, freezing, film_dt_bound_);
  // a cell leaving the set is dry or a frozen film and stays so until it comes back: its entry in
  // the buffer the coming updates would not write is made the one it has in cell_
  const std::vector<int>& cells = active_.cells();
  const std::vector<int>& edges = active_.edges();
  const int na = static_cast<int>(cells.size()), nae = static_cast<int>(edges.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k)
    if (const int c = cells[k]; !active_.cell_in(c))
      std::copy_n(&cell_[static_cast<std::size_t>(c) * NS], NS, &next_[static_cast<std::size_t>(c) * NS]);
  // an edge leaving the set has dry cells or frozen films on both sides: its flux is made zero
  // (the draining and the update of a cell still in the set read it: a dry cell or a frozen film,
  // whose mass flux is zero and whose momentum is zeroed)
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nae; ++k)
    if (const int e = edges[k]; !active_.edge_in(e)) std::fill_n(&flux_[static_cast<std::size_t>(e) * NC], NC, 0.0);
  active_.make_lists();
}


template <FlowModel Model>
int Solver<Model>::stages() const {
  return tableau_of(options_.time_integrator).stages;
}

template <FlowModel Model>
double Solver<Model>::stage_outflow(double dt) const {
  double out = 0.0;
  for (int e : geo_.boundary_edges) {
    if (!active_.edge_in(e)) continue;  // not computed this stage: no material beside it
    const double H = flux_[static_cast<std::size_t>(e) * NC];
    const double f = options_.draining && H > 0.0 ? drain_[mesh_.edge_cells[e][0]] : 1.0;
    out = std::fma(dt * mesh_.edge_length[e] * f, H, out);  // fused: the distributed sum repeats it
  }
  return out;
}

template <FlowModel Model>
void Solver<Model>::set_primitive(int c, const double* P) {
  double U[NC];
  model_.conserved(P, U);
  for (int v = 0; v < NC; ++v) mutable_cons(v)[c] = U[v];
}

template <FlowModel Model>
double Solver<Model>::depth(int c) const {
  double local[NC];
  load<NC>(U_.data(), c, mesh_.n_cells, local);
  return model_.depth(local);
}

template <FlowModel Model>
void Solver<Model>::stale_primitive(int c, double* P) const {
  double local[NC], S[NS];
  load<NC>(U_.data(), c, mesh_.n_cells, local);
  cell_primitives(c, local, S);
  for (int v = 0; v < NP; ++v) P[v] = S[v];
}

template <FlowModel Model>
[[gnu::noinline]] void Solver<Model>::cell_primitives(int c, const double* Uc, double* out) const {
  // the cell in lane 0 of the model's batch: the bits of the batched callers
  CellLanes Ub[NC] = {}, Pb[NP], Yb{};
  for (int v = 0; v < NC; ++v) lanes::set(Ub[v], 0, Uc[v]);
  lane_primitives(Ub, Pb, Yb);
  double P[NP];
  for (int k = 0; k < NP; ++k) P[k] = lanes::get(Pb[k], 0);
  store_primitives(c, P, lanes::get(Yb, 0), out);
}

template <FlowModel Model>
void Solver<Model>::compute_primitives(const double* U) {
  const int n = mesh_.n_cells;
  constexpr int W = Model::implicit_step_lanes;
  const int n_batches = (n + W - 1) / W;
#pragma omp parallel for schedule(static)
  for (int j = 0; j < n_batches; ++j) {
    const int first = j * W, count = std::min(W, n - first);
    CellLanes Ub[NC] = {}, Pb[NP], Yb{};
    for (int l = 0; l < count; ++l)
      for (int v = 0; v < NC; ++v) lanes::set(Ub[v], l, U[static_cast<std::size_t>(v) * n + first + l]);
    lane_primitives(Ub, Pb, Yb);
    for (int l = 0; l < count; ++l) {
      const int c = first + l;
      double P[NP];
      for (int k = 0; k < NP; ++k) P[k] = lanes::get(Pb[k], l);
      double* out = &cell_[static_cast<std::size_t>(c) * NS];
      store_primitives(c, P, lanes::get(Yb, l), out);
      std::copy_n(out, NS, &next_[static_cast<std::size_t>(c) * NS]);
    }
  }
  primitives_current_ = true;
}

template <FlowModel Model>
std::string Solver<Model>::failure_message(int c, const std::string& what) const {
  std::ostringstream s;
  // (a region's solver names the cell by its number in the whole mesh)
  s << "step " << steps + 1 << " at t = " << time << " s: cell " << (decomposition_ ? decomposition_->global_cell[c] : c)
    << " at (x, y) = (" << mesh_.centroid_x[c] << ", " << mesh_.centroid_y[c] << "): " << what
    << "; state restored to the last good step";
  return s.str();
}

template <FlowModel Model>
void Solver<Model>::fail(int c, const std::string& what) {
  const std::string message = failure_message(c, what);
  U_ = U0_;
  primitives_current_ = false;
  throw RunFailure(message);
}

template <FlowModel Model>
void Solver<Model>::start_stage(int stage, bool from_outside) {
  PhaseClock clock(times.seconds[0]);
  // the primitives come from the last update; after a change from outside, from U_
  if (!primitives_current_) compute_primitives(U_.data());
  if (stage > 0) return;
  // the step's start, to combine with and to restore: only the cells the last step updated
  // changed since it was taken
  if (from_outside || !options_.active_set || last_active_ == mesh_.n_cells) {
    U0_ = U_;
  } else {
    const int n = mesh_.n_cells, na = static_cast<int>(active_.cells().size());
    const int* cells = active_.cells().data();
#pragma omp parallel for schedule(static)
    for (int k = 0; k < na; ++k)
      for (int v = 0; v < NC; ++v) U0_[static_cast<std::size_t>(v) * n + cells[k]] = U_[static_cast<std::size_t>(v) * n + cells[k]];
  }
  build_active_set(U_.data(), from_outside, true);
}

template <FlowModel Model>
double Solver<Model>::stage_fluxes() {
  { PhaseClock clock(times.seconds[1]); reconstruct_stage(); }
  PhaseClock clock(times.seconds[2]);
  const double dt = compute_fluxes(active_.edges().data(), static_cast<int>(active_.edges().size()));
  if constexpr (Model::runs_on_terrain)  // the pressure in the bed's plane (solver/terrain.cpp)
    if (!geo_.terrain.empty()) add_terrain_pressure(active_.edges().data(), static_cast<int>(active_.edges().size()));
  if (!gate_edges_.empty()) apply_gate();
  return dt;
}

template <FlowModel Model>
void Solver<Model>::set_gate(std::vector<int> edges, double opening_time) {
  for (int e : edges)
    if (e < 0 || e >= mesh_.n_edges || mesh_.is_boundary(e)) throw std::invalid_argument("set_gate: not an interior edge");
  if (options_.time_levels > 1 && !edges.empty()) throw std::invalid_argument("set_gate: local time steps take no gate");
  gate_edges_ = std::move(edges);
  gate_opening_ = opening_time;
}

template <FlowModel Model>
void Solver<Model>::apply_gate() {
  // The open share f of the gate at the stage's time: each side's cell sees f H + (1 - f) W
  // through the edge, H the edge's flux and W the central-upwind flux against the cell's mirror
  // image (a wall's: no mass, the pressure and the reflection's momentum). The mass is f H:
  // the edge's flux, scaled, conservative. The momentum is H (the edge's, unscaled) plus
  // (1 - f) (W - H) as each side's momentum source, so where W = H (a lake at rest across the
  // gate) nothing changes, to the bit. Closed (f = 0) the edge is a wall on both sides.
  const double open = gate_opening_ > 0.0 ? std::clamp(stage_time_ / gate_opening_, 0.0, 1.0) : 1.0;
  if (open >= 1.0) return;
  for (const int e : gate_edges_) {
    if (!active_.edge_in(e)) continue;
    double* H = &flux_[static_cast<std::size_t>(e) * NC];
    const double momentum[2] = {H[Model::momentum_x], H[Model::momentum_y]};
    for (int v = 0; v < NC; ++v)
      if (v != Model::momentum_x && v != Model::momentum_y) H[v] *= open;
    for (int side = 0; side < 2; ++side) {
      const int c = mesh_.edge_cells[e][side];
      const double sign = side == 0 ? 1.0 : -1.0;  // the cell's outward normal
      const double nx = sign * mesh_.edge_nx[e], ny = sign * mesh_.edge_ny[e];
      double wall[NC] = {};
      for (int g = 0; g < geo_.gauss_points; ++g) {
        const double* P = &pts_[((static_cast<std::size_t>(e) * 2 + side) * geo_.gauss_points + g) * NQ];
        if (!(P[0] > 0.0)) continue;
        double G[NP];
        for (int v = 0; v < NP; ++v) G[v] = P[v];
        const double un = P[1] * nx + P[2] * ny;
        G[1] = P[1] - 2.0 * un * nx;
        G[2] = P[2] - 2.0 * un * ny;
        double W[NC];
        central_upwind_flux(model_, P, G, nx, ny, geo_.gp_cos[e * geo_.gauss_points + g], options_.rest_preserving, W);
        const double weight = geo_.gauss_points == 1 ? 1.0 : geo_.gauss_w[g];
        for (int v = 0; v < NC; ++v) wall[v] += weight * W[v];
      }
      // along the edge's normal (the update applies it with the cell's sign): only momentum
      const double scale = (1.0 - open) * mesh_.edge_length[e] * geo_.faces[c].inv_area;
      bed_source_[2 * c] -= scale * (sign * wall[Model::momentum_x] - momentum[0]) * sign;
      bed_source_[2 * c + 1] -= scale * (sign * wall[Model::momentum_y] - momentum[1]) * sign;
    }
  }
}

template <FlowModel Model>
double Solver<Model>::first_step(double dt_cfl, double dt_max, double length, bool& to_dt_max) {
  double frozen_bound = active_.frozen_dt_bound();
  if (exchange_) {  // the step and the frozen films' bound over every rank's edges
    double both[2] = {dt_cfl, frozen_bound};
    exchange_->min(both, 2);
    dt_cfl = both[0], frozen_bound = both[1];
  }
  if (std::min(dt_cfl, dt_max / length) > frozen_bound) {
    // an edge of a frozen film left out might have set a shorter step (a flow almost at rest):
    // the first stage again with every film in
    { PhaseClock clock(times.seconds[0]); build_active_set(U_.data(), false, false); }
    dt_cfl = stage_fluxes();
    if (exchange_) exchange_->min(&dt_cfl, 1);
  }
  last_active_ = static_cast<long>(active_.cells().size());
  last_updates_ = last_active_;
  active_cell_steps += last_active_;
  to_dt_max = dt_cfl * length >= dt_max;
  const double dt = to_dt_max ? dt_max / length : dt_cfl;
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream s;
    s << "step " << steps + 1 << " at t = " << time << " s: time step " << dt << " s is not positive";
    throw RunFailure(s.str());
  }
  return dt;
}

template <FlowModel Model>
double Solver<Model>::step(double dt_max) {
  return options_.time_levels > 1 ? local_step(dt_max) : global_step(dt_max);
}

template <FlowModel Model>
double Solver<Model>::global_step(double dt_max) {
  // SSP Runge–Kutta (solver/ssp.hpp): each stage an Euler step of the same dt from the active
  // set's cells, the step rk.length of them (docs/scheme.md, the step)
  const bool from_outside = !primitives_current_;  // the state was set or restored since the last step
  const SspTableau& rk = tableau_of(options_.time_integrator);
  double outflow = 0.0, source = 0.0;
  double dt = 0.0;          // the Euler step of every stage
  bool to_dt_max = false;   // the step ends at dt_max exactly (an output time)
  for (int stage = 0; stage < rk.stages; ++stage) {
    stage_time_ = time + rk.stage_time[stage] * dt;  // what boundary data see
    if (exchange_) {
      PhaseClock clock(times.seconds[0]);
      receive_halo(stage);
    }
    start_stage(stage, from_outside);
    const double dt_cfl = stage_fluxes();
    if (stage == 0) dt = first_step(dt_cfl, dt_max, rk.length, to_dt_max);
    PhaseClock clock(times.seconds[3]);
    if (options_.draining) compute_drain_factors(U_.data(), dt);  // and the fraction's limits
    else if constexpr (has_fraction) compute_fraction_limits(U_.data(), dt);
    if (exchange_) owned_outflow_parts(dt);
    else outflow += rk.increment_weight[stage] * stage_outflow(dt);
    if (!budget_cells_.empty()) budget_explicit(stage, dt, rk);
    source += rk.implicit_weight[stage] * update(U_.data(), U0_.data(), rk.start_weight[stage], dt, U_.data());
    if (exchange_) outflow += rk.increment_weight[stage] * finish_distributed_stage();
    if (!budget_cells_.empty()) budget_rest(stage, rk);
  }
  const double step_length = to_dt_max ? dt_max : rk.length * dt;  // (dt_max / 3) * 3 may miss it by an ulp
  boundary_outflow += outflow;
  fraction_source += source;
  last_source = source;
  last_outflow = outflow;
  last_dt = step_length;
  time += step_length;
  ++steps;
  cell_steps += mesh_.n_cells;
  return step_length;
}

template <FlowModel Model>
void Solver<Model>::restore_previous() {
  U_ = U0_;
  primitives_current_ = false;
  time -= last_dt;
  boundary_outflow -= last_outflow;
  fraction_source -= last_source;
  --steps;
  cell_steps -= mesh_.n_cells;
  active_cell_steps -= last_updates_;
}

template <FlowModel Model>
void Solver<Model>::semi_discrete_rhs(std::vector<double>& R) {
  stage_time_ = time;
  compute_primitives(U_.data());
  build_active_set(U_.data(), true, false);
  stage_fluxes();
  const int n = mesh_.n_cells;
  R.assign(static_cast<std::size_t>(NC) * n, 0.0);
  const double zero[NC] = {};
  for (const int c : active_.cells()) {
    const CellFaces& faces = geo_.faces[c];
    double Uc[NC], S[NC], acc[NC] = {}, rate[NC];
    load<NC>(U_.data(), c, n, Uc);
    for (int i = 0; i < 3; ++i) {
      const double* H = &flux_[static_cast<std::size_t>(faces.edge[i]) * NC];
      for (int v = 0; v < NC; ++v) acc[v] += faces.signed_len[i] * H[v];
    }
    euler_increment(c, Uc, zero, acc, 1.0, rate, S);  // the stage formula's rate: base 0, dt 1
    for (int v = 0; v < NC; ++v) R[static_cast<std::size_t>(v) * n + c] = rate[v];
  }
}

#define GRANFV_INSTANTIATE(M) \
  template class Solver<M>;
GRANFV_EACH_MODEL(GRANFV_INSTANTIATE)
#undef GRANFV_INSTANTIATE

}  // namespace granfv
