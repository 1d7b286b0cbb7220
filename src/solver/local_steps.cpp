// Local time steps (numerics.time_levels = L > 1; docs/scheme.md, "Local time steps"): each
// cell steps with its own power of two of the finest step, each edge's flux is computed with its
// own, conservative and positive as the global step is.
//
// A macro step is K = 2^(L - 1) finest steps dt0, the global step's dt. At its start every cell
// gets a level m < L, the largest with 2^m dt0 within the bound of each of its edges (their
// own cfl * inradius / speed), smoothed and graded; an edge takes the finer level of its cells,
// and then a cell the finest level of its edges. Substep k = 0 .. K - 1 computes the fluxes of
// the edges whose level m has k a multiple of 2^m (all at k = 0) and updates the cells whose
// level does: an SSP-RK2 step of the cell's own step, with every one of its edges, the ones
// computed now and the ones computed earlier in the macro step alike: an edge's two stages'
// fluxes stay stored until it is computed again, and each of its cells applies them over its
// own steps until the edge's step ends. Both sides thus receive the same flux over the edge's
// step, and a uniform flow stays uniform across levels. The draining factor of a due cell sets
// aside what it still owes its edges computed earlier and bounds what its edges computed now
// take out over their whole steps; where a cell owes more than it holds, or a due edge's bound
// has shrunk below its step, the macro step is taken again as one global step.
#include <algorithm>
#include <bit>
#include <cmath>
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
// taken again as one global step otherwise (with 1.1, 151 of the dam chute's 2171 macro steps
// of 2 levels were, with 1.5 25, before the fluxes were stored).
constexpr double bound_growth_allowed = 1.5;
// Levels are smoothed over this many rings (assign_levels): with 3 levels the granular dam
// break's relative L1 at 0.1 m is 1.61e-3 unsmoothed and 1.33e-3 over two rings (global steps
// 1.32e-3), the dam chute's cell updates 0.42 and 0.45 of the global steps' (docs/scheme.md)
constexpr int smoothing_rings = 2;
// A donor whose outflow over its edges' steps takes more than this share of its content pays an
// edge computed now at once, not over its own steps until the edge's step ends (the SSP
// average of the stages can leave a cell paying out over its own steps short of a debt that
// its first stage could cover)
constexpr double lump_share = 0.5;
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
      if (const int e = geo_.faces[c].edge[i]; active_.edge_in(e)) bound = std::min(bound, edge_dt_[e]);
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
  // one Jacobi pass: a cell with material at most `above` levels above each neighbour
  auto limit_by_neighbours = [&](int above) {
#pragma omp parallel for schedule(static)
    for (int k = 0; k < na; ++k) {
      const int c = cells[k];
      int m = cell_level_[c];
      if (mass[c] > 0.0)
        for (int i = 0; i < 3; ++i)
          if (const int nb = geo_.faces[c].nb[i]; nb >= 0 && active_.cell_in(nb)) m = std::min(m, cell_level_[nb] + above);
      level_scratch_[c] = static_cast<unsigned char>(m);
    }
#pragma omp parallel for schedule(static)
    for (int k = 0; k < na; ++k) cell_level_[cells[k]] = level_scratch_[cells[k]];
  };
  for (int pass = 0; pass < smoothing_rings; ++pass) limit_by_neighbours(0);
  // graded: levels - 2 passes reach it (the cells of an active edge are both active)
  for (int pass = 0; pass + 2 < levels; ++pass) limit_by_neighbours(1);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nae; ++k) {
    const int e = edges[k];
    const int l = mesh_.edge_cells[e][0], r = mesh_.edge_cells[e][1];
    edge_level_[e] = r < 0 ? cell_level_[l] : std::min(cell_level_[l], cell_level_[r]);
  }
  // From here a cell's level is its finest edge's: its step is within every edge's bound, and
  // it takes every flux, source and its friction with the one step.
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k) {
    const int c = cells[k];
    int touch = cell_level_[c], coarsest = 0;
    for (int i = 0; i < 3; ++i)
      if (const int e = geo_.faces[c].edge[i]; active_.edge_in(e)) {
        touch = std::min(touch, static_cast<int>(edge_level_[e]));
        coarsest = std::max(coarsest, static_cast<int>(edge_level_[e]));
      }
    level_scratch_[c] = static_cast<unsigned char>(touch);
    mixed_[c] = coarsest > touch;
  }
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k) cell_level_[cells[k]] = level_scratch_[cells[k]];
  // the substeps' lists: a prefix of the cells sorted by level, of the edges sorted by level
  // (stable counting sorts: the active lists' order within a level)
  auto sort_by_level = [levels](const std::vector<int>& items, const std::vector<unsigned char>& level,
                                std::vector<int>& sorted, std::array<int, 8>& ends) {
    std::array<int, SchemeOptions::max_time_levels + 1> count{};
    for (const int x : items) ++count[level[x] + 1];
    for (int m = 0; m < levels; ++m) count[m + 1] += count[m];
    for (int m = 0; m < levels; ++m) ends[m] = count[m + 1];
    sorted.resize(items.size());
    for (const int x : items) sorted[count[level[x]]++] = x;
  };
  sort_by_level(cells, cell_level_, local_cells_, local_cell_end_);
  sort_by_level(edges, edge_level_, local_edges_, local_edge_end_);
}

template <FlowModel Model>
double Solver<Model>::applied_share(int c, int i, int stage, int due_level) const {
  // what cell c applies of its local edge i's stored flux per unit of its own step: all of it,
  // but where c is the donor of a lumped flux: the edge's whole step when it is computed, none
  // after
  if (!mixed_[c]) return 1.0;  // every edge at the cell's level
  const int e = geo_.faces[c].edge[i];
  const std::size_t at = static_cast<std::size_t>(e) * 2 + stage;
  if (!edge_lumped_[at] || !(geo_.faces[c].signed_len[i] * edge_applied_[at * NC] > 0.0)) return 1.0;
  return edge_level_[e] <= due_level ? static_cast<double>(1 << (edge_level_[e] - cell_level_[c])) : 0.0;
}

template <FlowModel Model>
bool Solver<Model>::drain_local(int substep, int stage, const int* cells, int count, int due_level) {
  // compute_drain_factors over a due cell's debts: an edge computed now (level <= due) takes
  // its flux out over its own step; an edge computed earlier in the macro step takes its stored
  // flux out over the cell's step now and on until the edge's step ends. What is owed now must
  // be in the cell; what the edges computed now take is bounded by what is left once all that
  // is owed is set aside.
  const double finest = level_step_[0];
  bool short_of_content = false;
#pragma omp parallel for schedule(static) reduction(|| : short_of_content)
  for (int k = 0; k < count; ++k) {
    const int c = cells[k];
    const CellFaces& faces = geo_.faces[c];
    const double content = U_[c] * faces.area;
    if (!mixed_[c]) {  // every edge at the cell's level: compute_drain_factors with its step
      Lanes part = {0.0, 0.0, 0.0, 0.0};
      for (int i = 0; i < 3; ++i) part[i] = faces.signed_len[i] * flux_[static_cast<std::size_t>(faces.edge[i]) * NC];
      part = part > 0.0 ? part : 0.0;
      const double out = (part[0] + part[1] + part[2]) * level_step_[cell_level_[c]];
      drain_[c] = out > content ? content / out : 1.0;
      continue;
    }
    const int cell_steps_left = 1 << cell_level_[c];  // the cell's step in finest steps
    double fresh = 0.0, owed = 0.0, owed_now = 0.0;
    for (int i = 0; i < 3; ++i) {
      const int e = faces.edge[i];
      if (!active_.edge_in(e)) continue;
      const int m = edge_level_[e];
      if (m <= due_level) {
        const double part = level_step_[m] * faces.signed_len[i] * flux_[static_cast<std::size_t>(e) * NC];
        if (part > 0.0) fresh += part;
      } else {
        const std::size_t at = static_cast<std::size_t>(e) * 2 + stage;
        const double rate = faces.signed_len[i] * edge_applied_[at * NC];
        if (rate > 0.0 && !edge_lumped_[at]) {  // (a lumped outflow was paid when computed)
          const int left = (((substep >> m) + 1) << m) - substep;  // finest steps to the edge's step's end
          owed += left * finest * rate;
          owed_now += cell_steps_left * finest * rate;
        }
      }
    }
    if (owed_now > content * (1.0 + 1e-12)) short_of_content = true;
    const double room = std::max(0.0, content - owed);
    drain_[c] = fresh > room ? room / fresh : 1.0;
    lump_[c] = fresh + owed > lump_share * content;  // (read only beside a coarser edge)
  }
  return !short_of_content;
}

template <FlowModel Model>
void Solver<Model>::apply_local(int stage, const int* edges, int count) {
  // the flux each cell of a due edge applies per unit length at this stage, until the edge is
  // computed again: the donor's draining factor times the edge's flux
#pragma omp parallel for schedule(static)
  for (int k = 0; k < count; ++k) {
    const int e = edges[k];
    const double* H = &flux_[static_cast<std::size_t>(e) * NC];
    const int side = H[0] > 0.0 ? mesh_.edge_cells[e][0] : mesh_.edge_cells[e][1];
    const int donor = side >= 0 ? side : mesh_.n_cells;
    const double f = options_.draining ? drain_[donor] : 1.0;
    const std::size_t at = static_cast<std::size_t>(e) * 2 + stage;
    double* out = &edge_applied_[at * NC];
    for (int v = 0; v < NC; ++v) out[v] = f * H[v];
    edge_lumped_[at] = lump_[donor];
  }
}

template <FlowModel Model>
void Solver<Model>::update_local(int stage, const int* cells, int count, int due_level) {
  // the update (update.cpp) of a due cell with its own step: every edge's applied flux of the
  // stage (computed now or earlier in the macro step), its sources, friction, bed source
  if constexpr (takes_local_time_steps<Model>) {
    const double a0 = stage == 0 ? 0.0 : 0.5;  // SSP-RK2 (solver/ssp.hpp)
    bool bad = false;
#pragma omp parallel for schedule(static) reduction(|| : bad)
    for (int k = 0; k < count; ++k) {
      const int c = cells[k];
      const CellFaces& faces = geo_.faces[c];
      const double dt = level_step_[cell_level_[c]];
      double acc[NC] = {};
      for (int i = 0; i < 3; ++i) {
        const int e = faces.edge[i];
        if (!active_.edge_in(e)) continue;
        const double* F = &edge_applied_[(static_cast<std::size_t>(e) * 2 + stage) * NC];
        const double length = applied_share(c, i, stage, due_level) * faces.signed_len[i];
        for (int v = 0; v < NC; ++v) acc[v] += length * F[v];
      }
      double Uc[NC], Us[NC];
      const double h = stage_output(c, acc, U_.data(), Usub_.data(), a0, dt, Uc, Us);
      model_.implicit_step(Uc, Us, geo_.slope[c].cos_zeta, geo_.slope[c].kappa, (1.0 - a0) * dt);
      if (speed_limited(h)) limit_thin_speed(c, Uc);
      if (!store_state(c, Uc, U_.data())) bad = true;
      cell_primitives(c, Uc, &next_[static_cast<std::size_t>(c) * NS]);
    }
    // the records of the cells updated: the other cells' stay in cell_
#pragma omp parallel for schedule(static)
    for (int k = 0; k < count; ++k)
      std::copy_n(&next_[static_cast<std::size_t>(cells[k]) * NS], NS, &cell_[static_cast<std::size_t>(cells[k]) * NS]);
    if (bad) report_bad_state(U_.data());  // (the cells not updated hold their good states)
  } else {
    (void)stage, (void)cells, (void)count, (void)due_level;
    throw std::logic_error("local time steps are built for the dry model only");
  }
}

template <FlowModel Model>
void Solver<Model>::budget_local(int stage, int due_level) {
  // budget_explicit (budget.cpp) with update_local's terms: both SSP-RK2 stages weigh their
  // increments 1/2, the rest 1/2 and 1 (budget_rest)
  const int n = mesh_.n_cells;
  const double w = 0.5, a0 = stage == 0 ? 0.0 : 0.5;
  for (std::size_t k = 0; k < budget_cells_.size(); ++k) {
    const int c = budget_cells_[k];
    CellBudget& b = budget_[k];
    double* expected = &budget_expected_[k * NC];
    if (!active_.cell_in(c) || cell_level_[c] > due_level) {  // not updated: its state stays
      for (int v = 0; v < NC; ++v) expected[v] = U_[static_cast<std::size_t>(v) * n + c];
      continue;
    }
    const CellFaces& faces = geo_.faces[c];
    const double dt = level_step_[cell_level_[c]];
    double U[NC], Ue[NC], S[NC], acc[NC] = {};
    load<NC>(U_.data(), c, n, U);
    for (int i = 0; i < 3; ++i) {
      const int e = faces.edge[i];
      if (!active_.edge_in(e)) continue;
      const double* F = &edge_applied_[(static_cast<std::size_t>(e) * 2 + stage) * NC];
      const double length = applied_share(c, i, stage, due_level) * faces.signed_len[i];
      for (int v = 0; v < NC; ++v) {
        acc[v] += length * F[v];
        b.edge_in[i][v] -= w * dt * length * F[v];
      }
    }
    euler_increment(c, U, U, acc, dt, Ue, S);
    for (int v = 0; v < NC; ++v) b.source[v] += w * dt * S[v] * faces.area;
    b.bed[0] += w * dt * bed_source_[2 * c] * faces.area;
    b.bed[1] += w * dt * bed_source_[2 * c + 1] * faces.area;
    for (int v = 0; v < NC; ++v) expected[v] = ssp_combination(a0, Usub_[static_cast<std::size_t>(v) * n + c], Ue[v]);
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
  auto retake = [&] {  // the macro step again as one global step, from its start
    U_ = U0_;
    primitives_current_ = false;
    ++local_retakes;
    return global_step(dt_max);
  };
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
      stage_time_ = time + (k + stage) * finest;  // the finest cells' (no boundary kind reads it)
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
        if (outgrown) return retake();
      }
      bool drained;  // false: a cell owes more than it holds
      {
        PhaseClock clock(times.seconds[3]);
        drained = drain_local(k, stage, cells, nc, due);
      }
      if (!drained) return retake();
      PhaseClock clock(times.seconds[3]);
      apply_local(stage, edges, ne);
      for (int e : geo_.boundary_edges) {  // stage_outflow: what the due cells pay out at this stage
        const int c = mesh_.edge_cells[e][0];
        if (!active_.edge_in(e) || cell_level_[c] > due) continue;
        const int i = geo_.faces[c].edge[0] == e ? 0 : geo_.faces[c].edge[1] == e ? 1 : 2;
        outflow = std::fma(0.5 * level_step_[cell_level_[c]] * applied_share(c, i, stage, due) * mesh_.edge_length[e],
                           edge_applied_[(static_cast<std::size_t>(e) * 2 + stage) * NC], outflow);
      }
      if (!budget_cells_.empty()) budget_local(stage, due);
      update_local(stage, cells, nc, due);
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
