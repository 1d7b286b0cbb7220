// The solver's parts (solver.cpp: set-up, primitives, active set, step control; reconstruct.cpp;
// fluxes.cpp; update.cpp) share these: the phase clock, loads, and the member definitions that
// more than one part inlines (the same definition everywhere gives every caller the same bits).
// Private to src/solver/.
#pragma once
#include <chrono>

#include "common/batch.hpp"
#include "scheme/wet_dry.hpp"
#include "solver/solver.hpp"

namespace granfv {
namespace solver_detail {

class PhaseClock {
 public:
  explicit PhaseClock(double& sink) : sink_(sink), start_(std::chrono::steady_clock::now()) {}
  ~PhaseClock() { sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  double& sink_;
  std::chrono::steady_clock::time_point start_;
};

template <int NC>
inline void load(const double* U, int c, int n, double* local) {
  for (int v = 0; v < NC; ++v) local[v] = U[static_cast<std::size_t>(v) * n + c];
}

// Gathers from neighbours are the loads the cell loops wait for: they are requested this many
// cells ahead (4, 8 and 16 measured alike).
constexpr int prefetch_distance = 8;

}  // namespace solver_detail

template <FlowModel Model>
template <class T>
T Solver<Model>::velocity_factor(T h, T M) const {
  // u = q * factor: 1/M where h^4 >= eps^4, else sqrt(2) h (h/M) / sqrt(h^4 + eps^4)
  const T h4 = h * h * h * h;
  return h4 >= eps4_ ? 1.0 / M : std::sqrt(2.0) * h * (h / M) / lanes::sqrt(h4 + eps4_);
}

template <FlowModel Model>
template <class T>
inline void Solver<Model>::lane_primitives(const T* U, T* P, T& Y) const {
  // Desingularised velocity (Kurganov & Petrova 2007, eq. 2.17): u = sqrt(2) h q / sqrt(h^4 +
  // max(h^4, eps^4)), written for q = M u with the inertial mass M (h dry, rho h mixture).
  const T h = model_.depth(U), M = model_.inertial_mass(U);
  const T qx = U[Model::momentum_x], qy = U[Model::momentum_y];
  const auto moving = (h > 0.0) & (M > 0.0) & ((qx != 0.0) | (qy != 0.0));
  const T f = moving ? velocity_factor(h, M) : 0.0;  // (a double at rest: no division)
  model_.primitive(U, moving ? qx * f : 0.0, moving ? qy * f : 0.0, P);
  const auto wet = P[0] > 0.0;
  for (int k = 0; k < NP; ++k) P[k] = wet ? P[k] : 0.0;
  if constexpr (has_fraction) Y = U[0] > 0.0 ? U[Model::fraction_component] / U[0] : 0.0;
}

template <FlowModel Model>
inline void Solver<Model>::store_primitives(int c, const double* P, double Y, double* out) const {
  for (int k = 0; k < NP; ++k) out[k] = P[k];
  const double depth = P[0];
  const CellBed& bed = geo_.bed[c];
  if (depth < bed.partial_below) {
    const auto& b = geo_.sorted_bed[c];
    out[NP] = depth > 0.0 ? flat_level(depth, b[0], b[1], b[2]) : bed.bed;
  } else {
    out[NP] = bed.bed + depth;
  }
  if constexpr (has_fraction) out[NP + 1] = Y;
}

template <FlowModel Model>
inline double Solver<Model>::settle_thin(double* Uc) const {
  // a film thinner than the dry depth does not move; a thin layer's momentum is its desingularised
  // velocity's; returns the depth
  const double h = model_.depth(Uc);
  const double M = model_.inertial_mass(Uc);
  if (h > 0.0 && M > 0.0) {
    if (h < options_.dry_depth) {
      Uc[Model::momentum_x] = Uc[Model::momentum_y] = 0.0;
    } else if (h * h * h * h < eps4_) {
      const double factor = velocity_factor(h, M);
      Uc[Model::momentum_y] *= factor * M;
      Uc[Model::momentum_x] = M * (Uc[Model::momentum_x] * factor);
    }
  }
  return h;
}

template <FlowModel Model>
inline void Solver<Model>::euler_increment(int c, const double* U, const double* base, const double* acc, double dt,
                                           double* Ue, double* S) const {
  // The stage formula, written once (docs/scheme.md, "Time"): with S the model's explicit source
  // at the stage's state U and acc the sum over the cell's edges of the applied flux times the
  // signed length,  Ue = base + dt (S - acc / |T|),  then the momenta + dt (the bed source).
  // base is U for a stage's Euler step, zero for the semi-discrete operator itself (dt = 1).
  model_.explicit_source(U, geo_.slope[c], S);
  const double inv_area = geo_.faces[c].inv_area;
  for (int v = 0; v < NC; ++v) Ue[v] = base[v] + dt * (S[v] - acc[v] * inv_area);
  Ue[Model::momentum_x] += dt * bed_source_[2 * c];
  Ue[Model::momentum_y] += dt * bed_source_[2 * c + 1];
  if constexpr (Model::runs_on_terrain) {
    if (geo_.slope[c].terrain) {  // a plan-view terrain's bed reaction to the flow's bending
      double T[2];
      terrain_bed_reaction(c, T);
      Ue[Model::momentum_x] += dt * T[0];
      Ue[Model::momentum_y] += dt * T[1];
    }
  }
}

// The stage's output, a convex combination with the step's start (SSP): a0 U0 + (1 - a0) Ue;
// the first stage's (a0 = 0) is Ue itself (not 0 U0 + Ue, which differs in the sign of a zero).
inline double ssp_combination(double a0, double start, double euler) {
  return a0 == 0.0 ? euler : a0 * start + (1.0 - a0) * euler;
}

template <FlowModel Model>
inline double Solver<Model>::stage_output(int c, const double* acc, const double* Ustage, const double* U0, double a0,
                                          double dt, double* Uc, double* Us) const {
  const int n = mesh_.n_cells;
  double Ue[NC], S[NC];
  solver_detail::load<NC>(Ustage, c, n, Us);
  euler_increment(c, Us, Us, acc, dt, Ue, S);
  // round-off below zero (the draining factor bounds outflow by the content exactly up to it)
  if (Ue[0] < 0.0 && Ue[0] > -1e-13) Ue[0] = 0.0;
  for (int v = 0; v < NC; ++v) Uc[v] = ssp_combination(a0, U0[static_cast<std::size_t>(v) * n + c], Ue[v]);
  return settle_thin(Uc);
}

template <FlowModel Model>
inline bool Solver<Model>::store_state(int c, const double* Uc, double* Uout) const {
  const int n = mesh_.n_cells;
  bool good = Uc[0] >= 0.0;
  for (int v = 0; v < NC; ++v) {
    Uout[static_cast<std::size_t>(v) * n + c] = Uc[v];
    good = good && std::isfinite(Uc[v]);
  }
  return good;
}

template <FlowModel Model>
inline double Solver<Model>::applied_length(int c, const CellFaces& faces, int i, double mass_flux) const {
  // the edge's signed length, times the donor's draining factor (the donor: the cell the mass
  // flux leaves; selected, not branched on)
  double f = faces.signed_len[i];
  if (options_.draining) {
    const int outside = faces.nb[i] >= 0 ? faces.nb[i] : mesh_.n_cells;
    f *= drain_[(mass_flux > 0.0) == (f > 0.0) ? c : outside];
  }
  return f;
}

template <FlowModel Model>
inline void Solver<Model>::ghost(const double* P, int e, double* G) const {
  // the ghost state at a boundary edge point, by the boundary's kind (scheme/boundaries.hpp)
  const auto& bc = conditions_[mesh_.edge_boundary[e]];
  const double nx = mesh_.edge_nx[e], ny = mesh_.edge_ny[e];
  const GhostContext at{stage_time_, options_.dry_depth};
  with_boundary_kind(bc.kind, [&](auto kind) { decltype(kind)::template ghost<NP>(bc, P, nx, ny, at, G); });
}

}  // namespace granfv
