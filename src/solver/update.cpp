// The update (docs/scheme.md step 5-6): a stage's explicit part, the model's implicit friction and
// closure step, the SSP combination, the thin-layer speed limit, and the next stage's primitives.
#include "solver/solver.hpp"

// ghost() writes G for every boundary kind (scheme/boundaries.hpp); GCC cannot see that a kind
// is always one of the list
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/batch.hpp"
#include "common/error.hpp"
#include "models/registry.hpp"
#include "scheme/central_upwind.hpp"
#include "scheme/limiter.hpp"
#include "scheme/wet_dry.hpp"
#include "solver/solver_inline.hpp"

namespace granfv {

using namespace solver_detail;

template <FlowModel Model>
void Solver<Model>::limit_thin_speed(int c, double* Uc) const {
  // A thin cell may not outrun its neighbourhood: |u| <= max over the cell and its neighbours
  // (ghost states across boundary edges: an inflow's prescribed state), at the stage's start, of
  // |u| + 2 c, the largest speed a Riemann problem between those states reaches (the front of a
  // rarefaction into a dry bed, Ritter). Momentum, not mass, is clipped.
  auto bound = [&](const double* P, int k) {
    return P[0] > 0.0 ? std::sqrt(P[1] * P[1] + P[2] * P[2]) + 2.0 * model_.celerity(P, geo_.slope[k].cos_zeta) : 0.0;
  };
  const double* self = &cell_[static_cast<std::size_t>(c) * NS];
  const CellFaces& faces = geo_.faces[c];
  double limit = bound(self, c);
  for (int k = 0; k < 3; ++k) {
    const int nb = faces.nb[k];
    if (nb >= 0) {
      limit = std::max(limit, bound(&cell_[static_cast<std::size_t>(nb) * NS], nb));
    } else {
      double G[NP];
      ghost(self, faces.edge[k], G);
      limit = std::max(limit, bound(G, c));
    }
  }
  const double M = model_.inertial_mass(Uc);
  const double qx = Uc[Model::momentum_x], qy = Uc[Model::momentum_y];
  const double q = std::sqrt(qx * qx + qy * qy);
  if (q > limit * M) {
    const double scale = limit * M / q;
    Uc[Model::momentum_x] = qx * scale;
    Uc[Model::momentum_y] = qy * scale;
  }
}

template <FlowModel Model>
inline double Solver<Model>::explicit_stage(int k, const double* Ustage, const double* U0, double a0, double dt,
                                            double* Uc, double* Us) const {
  const int c = active_.cells()[k];
  const int na = static_cast<int>(active_.cells().size());
  const bool draining = options_.draining;
  if (draining && k + prefetch_distance < na) {  // the neighbours' draining factors, early
    const CellFaces& later = geo_.faces[active_.cells()[k + prefetch_distance]];
    for (int m = 0; m < 3; ++m)
      if (later.nb[m] >= 0) __builtin_prefetch(&drain_[later.nb[m]]);
  }
  const CellFaces& faces = geo_.faces[c];
  double acc[NC] = {};
  for (int i = 0; i < 3; ++i) {
    const double* H = &flux_[static_cast<std::size_t>(faces.edge[i]) * NC];
    const double f = applied_length(c, faces, i, H[0]);
    for (int v = 0; v < NC; ++v) acc[v] += f * H[v];
  }
  return stage_output(c, acc, Ustage, U0, a0, dt, Uc, Us);
}

template <FlowModel Model>
void Solver<Model>::report_bad_state(const double* U) {
  // the lowest cell whose state is bad: fail() there, or distributed (only an owned cell's state
  // counts, a ghost's is received again) record it, and the step ends on every rank
  // (Solver::step)
  const int n = mesh_.n_cells;
  const unsigned char* owned = decomposition_ ? decomposition_->owned.data() : nullptr;
  for (int c = 0; c < n; ++c) {
    if (owned && !owned[c]) continue;
    bool cell_bad = U[c] < 0.0;
    for (int v = 0; v < NC; ++v) cell_bad = cell_bad || !std::isfinite(U[static_cast<std::size_t>(v) * n + c]);
    if (cell_bad) {
      std::ostringstream s;
      s << "state (";
      for (int v = 0; v < NC; ++v) s << (v ? ", " : "") << U[static_cast<std::size_t>(v) * n + c];
      s << ") is " << (U[c] < 0.0 ? "negative in depth" : "not finite");
      if (!exchange_) fail(c, s.str());
      bad_cell_ = decomposition_->global_cell[c];  // the whole mesh's number
      bad_message_ = failure_message(c, s.str());
      return;
    }
  }
}

template <FlowModel Model>
double Solver<Model>::update(const double* Ustage, const double* U0, double a0, double dt, double* Uout) {
  constexpr int frac = Model::fraction_component >= 0 ? Model::fraction_component : 0;
  bool bad = false;
  double source = 0.0;
  const int na = static_cast<int>(active_.cells().size());
  // The implicit part (friction, drag: models) acts on the stage's output, over the weight
  // tau = (1 - a0) dt this stage carries: then a state whose driving stress stays below the
  // Coulomb bound comes exactly to rest, which a projection of E(U) alone, averaged with U0,
  // never reaches. It reads the stage's input state too: the models' normal loads and closures
  // are that state's.
  const double tau = (1.0 - a0) * dt;
  constexpr int W = Model::implicit_step_lanes;
  if constexpr (W == 1) {
#pragma omp parallel for schedule(static) reduction(|| : bad) reduction(+ : source)
    for (int k = 0; k < na; ++k) {
      const int c = active_.cells()[k];
      double Uc[NC], Us[NC];
      const double h = explicit_stage(k, Ustage, U0, a0, dt, Uc, Us);
      const double before = Uc[frac];
      if (geo_.slope[c].terrain) terrain_implicit_step(c, Uc, Us, tau);  // (docs/terrain.md)
      else model_.implicit_step(Uc, Us, geo_.slope[c].cos_zeta, geo_.slope[c].kappa, tau);
      if constexpr (has_fraction) source += (Uc[frac] - before) * geo_.faces[c].area;
      if (speed_limited(h)) limit_thin_speed(c, Uc);
      if (!store_state(c, Uc, Uout)) bad = true;
      cell_primitives(c, Uc, &next_[static_cast<std::size_t>(c) * NS]);  // the next stage's
    }
  } else {
    // The cells go in batches of W, in the active list's order: the explicit stage cell by
    // cell, the implicit step for the whole batch in vector lanes, then the rest cell by cell.
    // Lanes past the list's end hold no material and are dropped.
    const int n_batches = (na + W - 1) / W;
#pragma omp parallel for schedule(static) reduction(|| : bad) reduction(+ : source)
    for (int j = 0; j < n_batches; ++j) {
      const int first = j * W, count = std::min(W, na - first);
      CellLanes Ub[NC] = {}, Usb[NC] = {}, cos_zeta = {}, kappa = {};
      double depth_before[W];
      for (int l = 0; l < count; ++l) {
        const int c = active_.cells()[first + l];
        double Uc[NC], Us[NC];
        depth_before[l] = explicit_stage(first + l, Ustage, U0, a0, dt, Uc, Us);
        for (int v = 0; v < NC; ++v) lanes::set(Ub[v], l, Uc[v]), lanes::set(Usb[v], l, Us[v]);
        lanes::set(cos_zeta, l, geo_.slope[c].cos_zeta);
        lanes::set(kappa, l, geo_.slope[c].kappa);
      }
      const CellLanes before = Ub[frac];
      model_.implicit_step(Ub, Usb, cos_zeta, kappa, tau);
      for (int l = 0; l < count; ++l) {
        const int c = active_.cells()[first + l];
        if constexpr (has_fraction) source += (lanes::get(Ub[frac], l) - lanes::get(before, l)) * geo_.faces[c].area;
        if (speed_limited(depth_before[l])) {
          double Uc[NC];
          for (int v = 0; v < NC; ++v) Uc[v] = lanes::get(Ub[v], l);
          limit_thin_speed(c, Uc);
          for (int v = 0; v < NC; ++v) lanes::set(Ub[v], l, Uc[v]);
        }
      }
      CellLanes Pb[NP], Yb{};  // the next stage's primitives
      lane_primitives(Ub, Pb, Yb);
      for (int l = 0; l < count; ++l) {
        const int c = active_.cells()[first + l];
        double Uc[NC];
        for (int v = 0; v < NC; ++v) Uc[v] = lanes::get(Ub[v], l);
        if (!store_state(c, Uc, Uout)) bad = true;
        double P[NP];
        for (int k = 0; k < NP; ++k) P[k] = lanes::get(Pb[k], l);
        store_primitives(c, P, lanes::get(Yb, l), &next_[static_cast<std::size_t>(c) * NS]);
      }
    }
  }
  cell_.swap(next_);
  if (bad) report_bad_state(Uout);
  return source;
}


#define GRANFV_INSTANTIATE(M) \
  template void Solver<M>::limit_thin_speed(int, double*) const; \
  template double Solver<M>::update(const double*, const double*, double, double, double*); \
  template void Solver<M>::report_bad_state(const double*);
GRANFV_EACH_MODEL(GRANFV_INSTANTIATE)
#undef GRANFV_INSTANTIATE

}  // namespace granfv
