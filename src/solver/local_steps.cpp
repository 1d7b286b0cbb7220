// Local time steps (numerics.time_levels = L > 1; docs/scheme.md, "Local time steps"): edge-based
// substeps (Osher & Sanders 1983), each an SSP-RK2 step of its own length, conservative and
// positive as the global step is.
//
// A macro step is K = 2^(L - 1) finest steps dt0, the global step's dt. At its start every cell
// gets a level m < L, the largest with 2^m dt0 within the bound of each of its edges (their
// own cfl * inradius / speed), neighbours differing by one level at most; an edge takes the
// finer level of its cells (a boundary edge level 0: boundary data keep their times), and then
// a cell its finest edge's. Substep k = 0 .. K - 1 moves the edges and cells whose level m has k
// a multiple of 2^m: all at k = 0, then the finer ones. In it each such edge applies its flux
// with its own step 2^m dt0 to both its cells, each such cell its sources (gravity, friction,
// the bed source's cell part) with its own.
// The draining factor of each cell bounds the outflow over the substep's per-edge steps by its
// content, so every stage is positive and every edge's mass leaves one cell and enters the other.
// The bed source goes by parts: each edge's pressure with its edge's step (at rest it balances
// that edge's flux), -weight grad w with the cell's (zero at rest): a lake at rest stays.
#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/error.hpp"
#include "models/registry.hpp"
#include "solver/solver.hpp"
#include "solver/solver_inline.hpp"

namespace granfv {

using namespace solver_detail;

namespace {
// A due edge's bound may shrink during the macro step (its speeds grow); the macro step goes on
// while every due edge's step stays within this factor of its bound at the substep's first
// stage (cfl 0.45 becomes at most 0.675 there: the global step too lets its second stage's
// speeds exceed the bound unchecked; positivity holds at any step, by the draining), and is
// taken again as one global step otherwise. With 1.1 the dam chute took 151 of its 2171 macro
// steps (2 levels) again, with 1.5 25.
constexpr double bound_growth_allowed = 1.5;
// Levels are smoothed over this many rings (assign_levels): the granular dam break's relative L1
// at 0.1 m with 3 levels is 5.6e-3 unsmoothed, 4.3e-3 over one ring, 3.2e-3 over two, 1.7e-3
// over four (global steps: 1.3e-3), the dam chute's cell updates 0.46 of the global steps' over
// two rings and 0.50 over four (docs/scheme.md)
constexpr int smoothing_rings = 2;
}  // namespace

template <FlowModel Model>
void Solver<Model>::assign_levels(double finest) {
  const int levels = options_.time_levels;
  for (int m = 0; m < levels; ++m) level_step_[m] = std::ldexp(finest, m);
  const std::vector<int>& cells = active_.cells();
  const std::vector<int>& edges = active_.edges();
  const int na = static_cast<int>(cells.size()), nae = static_cast<int>(edges.size());
  // a cell's level: the largest m whose step is within the bound of each of its active edges
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k) {
    const int c = cells[k];
    double bound = INFINITY;
    for (int i = 0; i < 3; ++i)
      if (const int e = faces_[c].edge[i]; active_.edge_in(e)) bound = std::min(bound, edge_dt_[e]);
    int m = 0;
    while (m + 1 < levels && level_step_[m + 1] <= bound) ++m;
    cell_level_[c] = static_cast<unsigned char>(m);
  }
  // Smoothed, for the cells with material: the finest level within smoothing_rings neighbours
  // (a level set by a bound near a threshold would otherwise flicker from cell to cell of a
  // jittered mesh, and every cell whose edges differ in level is a first-order seam in time),
  // then graded. A dry cell keeps its bound's level: only a dry cell beside material has a
  // finite one, so the edges below the coarsest level, due after substep 0, lie within one
  // ring of the material, and material moves at most the stages' rings in a macro step (the
  // active set's).
  const double* mass = U_.data();
  for (int pass = 0; pass < smoothing_rings; ++pass) {
#pragma omp parallel for schedule(static)
    for (int k = 0; k < na; ++k) {
      const int c = cells[k];
      int m = cell_level_[c];
      if (!(mass[c] > 0.0)) {
        level_scratch_[c] = static_cast<unsigned char>(m);
        continue;
      }
      for (int i = 0; i < 3; ++i)
        if (const int nb = faces_[c].nb[i]; nb >= 0 && active_.cell_in(nb)) m = std::min(m, static_cast<int>(cell_level_[nb]));
      level_scratch_[c] = static_cast<unsigned char>(m);
    }
#pragma omp parallel for schedule(static)
    for (int k = 0; k < na; ++k) cell_level_[cells[k]] = level_scratch_[cells[k]];
  }
  // graded: a cell at most one level above each neighbour (levels - 2 Jacobi passes reach it;
  // the cells of an active edge are both active)
  for (int pass = 0; pass + 2 < levels; ++pass) {
#pragma omp parallel for schedule(static)
    for (int k = 0; k < na; ++k) {
      const int c = cells[k];
      int m = cell_level_[c];
      if (!(mass[c] > 0.0)) {
        level_scratch_[c] = static_cast<unsigned char>(m);
        continue;
      }
      for (int i = 0; i < 3; ++i)
        if (const int nb = faces_[c].nb[i]; nb >= 0 && active_.cell_in(nb)) m = std::min(m, cell_level_[nb] + 1);
      level_scratch_[c] = static_cast<unsigned char>(m);
    }
#pragma omp parallel for schedule(static)
    for (int k = 0; k < na; ++k) cell_level_[cells[k]] = level_scratch_[cells[k]];
  }
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nae; ++k) {
    const int e = edges[k];
    const int l = mesh_.edge_cells[e][0], r = mesh_.edge_cells[e][1];
    edge_level_[e] = r < 0 ? cell_level_[l] : std::min(cell_level_[l], cell_level_[r]);
  }
  // From here a cell's level is its finest edge's: it takes its sources and friction at every
  // substep an edge moves it, so the forces on a cell at rest beside finer cells (pressure,
  // gravity, friction) act together.
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k) {
    const int c = cells[k];
    int touch = cell_level_[c];
    for (int i = 0; i < 3; ++i)
      if (const int e = faces_[c].edge[i]; active_.edge_in(e)) touch = std::min(touch, static_cast<int>(edge_level_[e]));
    level_scratch_[c] = static_cast<unsigned char>(touch);
  }
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k) cell_level_[cells[k]] = level_scratch_[cells[k]];
  // the substeps' lists: a prefix of the cells sorted by level, of the edges sorted by level
  // (stable counting sorts: the active lists' order within a level)
  std::array<int, SchemeOptions::max_time_levels + 1> count{};
  for (int k = 0; k < na; ++k) ++count[cell_level_[cells[k]] + 1];
  for (int m = 0; m < levels; ++m) count[m + 1] += count[m];
  for (int m = 0; m < levels; ++m) local_cell_end_[m] = count[m + 1];
  local_cells_.resize(na);
  for (int k = 0; k < na; ++k) local_cells_[count[cell_level_[cells[k]]]++] = cells[k];
  count.fill(0);
  for (int k = 0; k < nae; ++k) ++count[edge_level_[edges[k]] + 1];
  for (int m = 0; m < levels; ++m) count[m + 1] += count[m];
  for (int m = 0; m < levels; ++m) local_edge_end_[m] = count[m + 1];
  local_edges_.resize(nae);
  for (int k = 0; k < nae; ++k) local_edges_[count[edge_level_[edges[k]]]++] = edges[k];
}

template <FlowModel Model>
void Solver<Model>::drain_local(const double* U, const int* cells, int count, int due_level) {
  // compute_drain_factors with each due edge's own step: the outflow over the substep's stage
#pragma omp parallel for schedule(static)
  for (int k = 0; k < count; ++k) {
    const int c = cells[k];
    const CellFaces& faces = faces_[c];
    double out = 0.0;
    for (int i = 0; i < 3; ++i) {
      const int e = faces.edge[i];
      const double part = edge_step(e, due_level) * faces.signed_len[i] * flux_[static_cast<std::size_t>(e) * NC];
      if (part > 0.0) out += part;
    }
    const double content = U[c] * faces.area;
    drain_[c] = out > content ? content / out : 1.0;
  }
}

template <FlowModel Model>
void Solver<Model>::update_local(const double* U0, int stage, const int* cells, int count, int due_level) {
  // the update (update.cpp) with each due edge's and the cell's own step; SSP-RK2's stages
  if constexpr (Model::implicit_step_lanes == 1 && !has_fraction) {
    const int n = mesh_.n_cells;
    const double a0 = stage == 0 ? 0.0 : 0.5;
    bool bad = false;
#pragma omp parallel for schedule(static) reduction(|| : bad)
    for (int k = 0; k < count; ++k) {
      const int c = cells[k];
      const CellFaces& faces = faces_[c];
      const CellGeometry& geo = geometry_[c];
      double acc[NC] = {}, bed_x = 0.0, bed_y = 0.0;
      for (int i = 0; i < 3; ++i) {
        const int e = faces.edge[i];
        const double step = edge_step(e, due_level);
        if (step == 0.0) continue;
        const double* H = &flux_[static_cast<std::size_t>(e) * NC];
        const double f = step * applied_length(c, faces, i, H[0]);
        for (int v = 0; v < NC; ++v) acc[v] += f * H[v];
        const double pressure = step * edge_pressure_[3 * static_cast<std::size_t>(c) + i];
        bed_x += pressure * geo.lnx[i];
        bed_y += pressure * geo.lny[i];
      }
      const double dt = level_step_[cell_level_[c]];  // the cells of the list are due
      double Ue[NC], S[NC];
      load<NC>(U_.data(), c, n, Ue);
      model_.explicit_source(Ue, slope_[c], S);
      for (int v = 0; v < NC; ++v) Ue[v] += dt * S[v];
      const double* part = &cell_bed_[3 * static_cast<std::size_t>(c)];  // -weight grad w
      bed_x -= dt * part[0] * part[1];
      bed_y -= dt * part[0] * part[2];
      for (int v = 0; v < NC; ++v) Ue[v] -= acc[v] * faces.inv_area;
      Ue[Model::momentum_x] += bed_x;
      Ue[Model::momentum_y] += bed_y;
      if (Ue[0] < 0.0 && Ue[0] > -1e-13) Ue[0] = 0.0;  // round-off (explicit_stage)
      double Uc[NC];
      for (int v = 0; v < NC; ++v) Uc[v] = stage == 0 ? Ue[v] : a0 * U0[static_cast<std::size_t>(v) * n + c] + (1.0 - a0) * Ue[v];
      double u, h;
      settle_thin(Uc, u, h);
      model_.implicit_step(Uc, u, slope_[c].cos_zeta, slope_[c].kappa, (1.0 - a0) * dt);
      if (speed_limited(h)) limit_thin_speed(c, Uc);
      if (!store_state(c, Uc, U_.data())) bad = true;
      cell_primitives(c, Uc, &next_[static_cast<std::size_t>(c) * NS]);
    }
    // the records of the cells updated: the other cells' stay in cell_
#pragma omp parallel for schedule(static)
    for (int k = 0; k < count; ++k)
      std::copy_n(&next_[static_cast<std::size_t>(cells[k]) * NS], NS, &cell_[static_cast<std::size_t>(cells[k]) * NS]);
    if (bad) {
      int first = n;
      for (int k = 0; k < count; ++k) {
        const int c = cells[k];
        bool cell_bad = U_[c] < 0.0;
        for (int v = 0; v < NC; ++v) cell_bad = cell_bad || !std::isfinite(U_[static_cast<std::size_t>(v) * n + c]);
        if (cell_bad) first = std::min(first, c);
      }
      std::ostringstream s;
      s << "state (";
      for (int v = 0; v < NC; ++v) s << (v ? ", " : "") << U_[static_cast<std::size_t>(v) * n + first];
      s << ") is " << (U_[first] < 0.0 ? "negative in depth" : "not finite") << " (local time steps)";
      fail(first, s.str());
    }
  } else {
    (void)U0, (void)stage, (void)cells, (void)count, (void)due_level;
    throw std::logic_error("local time steps are built for the dry model only");
  }
}

template <FlowModel Model>
void Solver<Model>::budget_local(int stage, int due_level) {
  // budget_explicit (budget.cpp) with the substep's steps: both SSP-RK2 stages weigh their
  // increments 1/2, the rest 1/2 and 1 (budget_rest)
  const int n = mesh_.n_cells;
  const double w = 0.5, a0 = stage == 0 ? 0.0 : 0.5;
  for (std::size_t k = 0; k < budget_cells_.size(); ++k) {
    const int c = budget_cells_[k];
    CellBudget& b = budget_[k];
    double* expected = &budget_expected_[k * NC];
    const CellFaces& faces = faces_[c];
    const CellGeometry& geo = geometry_[c];
    const double dt = active_.cell_in(c) ? cell_step(c, due_level) : 0.0;
    if (dt == 0.0) {  // not updated: its state stays
      for (int v = 0; v < NC; ++v) expected[v] = U_[static_cast<std::size_t>(v) * n + c];
      continue;
    }
    double Ue[NC], acc[NC] = {}, bed_x = 0.0, bed_y = 0.0;
    load<NC>(U_.data(), c, n, Ue);
    for (int i = 0; i < 3; ++i) {  // update_local's terms in its order
      const int e = faces.edge[i];
      const double step = edge_step(e, due_level);
      if (step == 0.0) continue;
      const double* H = &flux_[static_cast<std::size_t>(e) * NC];
      const double f = step * applied_length(c, faces, i, H[0]);
      for (int v = 0; v < NC; ++v) {
        acc[v] += f * H[v];
        b.edge_in[i][v] -= w * f * H[v];
      }
      const double pressure = step * edge_pressure_[3 * static_cast<std::size_t>(c) + i];
      bed_x += pressure * geo.lnx[i];
      bed_y += pressure * geo.lny[i];
    }
    double S[NC];
    model_.explicit_source(Ue, slope_[c], S);
    for (int v = 0; v < NC; ++v) {
      Ue[v] += dt * S[v];
      b.source[v] += w * dt * S[v] * faces.area;
    }
    const double* part = &cell_bed_[3 * static_cast<std::size_t>(c)];
    bed_x -= dt * part[0] * part[1];
    bed_y -= dt * part[0] * part[2];
    for (int v = 0; v < NC; ++v) Ue[v] -= acc[v] * faces.inv_area;
    Ue[Model::momentum_x] += bed_x;
    Ue[Model::momentum_y] += bed_y;
    b.bed[0] += w * bed_x * faces.area;
    b.bed[1] += w * bed_y * faces.area;
    for (int v = 0; v < NC; ++v)
      expected[v] = stage == 0 ? Ue[v] : a0 * Usub_[static_cast<std::size_t>(v) * n + c] + (1.0 - a0) * Ue[v];
  }
}

template <FlowModel Model>
double Solver<Model>::local_step(double dt_max) {
  const bool from_outside = !primitives_current_;
  const SspTableau& rk = tableau_of(options_.time_integrator);  // SSP-RK2 (the constructor checks)
  const int levels = options_.time_levels, substeps = 1 << (levels - 1);
  const int n = mesh_.n_cells;
  // substep 0's first stage: every active edge at the macro step's start
  stage_time_ = time;
  start_stage(0, from_outside);
  const double dt_cfl = stage_fluxes();
  bool to_dt_max = false;
  const double finest = first_step(dt_cfl, dt_max, substeps, to_dt_max);
  active_cell_steps -= last_updates_;  // counted substep by substep
  {
    PhaseClock clock(times.seconds[3]);
    assign_levels(finest);
  }
  if (!budget_cells_.empty())
    for (auto& b : budget_) b = CellBudget{};
  long updates = 0;
  double outflow = 0.0;
  for (int k = 0; k < substeps; ++k) {
    const int due = k == 0 ? levels - 1 : std::countr_zero(static_cast<unsigned>(k));
    const int nc = local_cell_end_[due], ne = local_edge_end_[due];
    const int* cells = local_cells_.data();
    const int* edges = local_edges_.data();
    updates += nc;
    {  // the substep's start: its SSP combination's U0
      PhaseClock clock(times.seconds[3]);
#pragma omp parallel for schedule(static)
      for (int j = 0; j < nc; ++j)
        for (int v = 0; v < NC; ++v) Usub_[static_cast<std::size_t>(v) * n + cells[j]] = U_[static_cast<std::size_t>(v) * n + cells[j]];
    }
    for (int stage = 0; stage < 2; ++stage) {
      stage_time_ = time + (k + stage) * finest;  // the boundary edges' (level 0)
      if (k > 0 || stage > 0) {
        { PhaseClock clock(times.seconds[1]); reconstruct(cells, nc); }
        bool outgrown = false;
        {
          PhaseClock clock(times.seconds[2]);
          compute_fluxes(edges, ne);
          if (stage == 0)
            for (int j = 0; j < ne && !outgrown; ++j)
              outgrown = edge_dt_[edges[j]] * bound_growth_allowed < level_step_[edge_level_[edges[j]]];
        }
        if (outgrown) {  // the macro step again as one global step, from its start
          U_ = U0_;
          primitives_current_ = false;
          ++local_retakes;
          return global_step(dt_max);
        }
      }
      PhaseClock clock(times.seconds[3]);
      drain_local(U_.data(), cells, nc, due);
      for (int e : boundary_edges_) {  // stage_outflow, per edge step
        const double step = edge_step(e, due);
        if (step == 0.0) continue;
        const double H = flux_[static_cast<std::size_t>(e) * NC];
        const double f = options_.draining && H > 0.0 ? drain_[mesh_.edge_cells[e][0]] : 1.0;
        outflow = std::fma(0.5 * step * mesh_.edge_length[e] * f, H, outflow);
      }
      if (!budget_cells_.empty()) budget_local(stage, due);
      update_local(Usub_.data(), stage, cells, nc, due);
      if (!budget_cells_.empty()) budget_rest(stage, rk);
    }
  }
  const double step_length = to_dt_max ? dt_max : substeps * finest;
  last_updates_ = updates;
  active_cell_steps += updates;
  boundary_outflow += outflow;
  last_outflow = outflow;
  last_source = 0.0;
  last_dt = step_length;
  time += step_length;
  ++steps;
  cell_steps += mesh_.n_cells;
  return step_length;
}

#define GRANFV_INSTANTIATE(M) \
  template double Solver<M>::local_step(double);
GRANFV_EACH_MODEL(GRANFV_INSTANTIATE)
#undef GRANFV_INSTANTIATE

}  // namespace granfv
