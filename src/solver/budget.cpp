// The budget of chosen cells (solver.hpp, CellBudget): each stage's parts, weighted as the SSP
// combination weights them in the step's result (solver/ssp.hpp):
//   U_k = a_k U0 + (1 - a_k) (U_{k-1} + dt L_{k-1}) + R_k,   L = -div F + S + bed,
// so U - U0 = sum_k increment_weight_k dt L_k + sum_k implicit_weight_k R_k, R_k the stage's
// change after its explicit update (implicit step, safeguards).
#include <algorithm>
#include <stdexcept>

#include "models/registry.hpp"
#include "solver/solver.hpp"
#include "solver/solver_inline.hpp"

namespace granfv {

using namespace solver_detail;

template <FlowModel Model>
void Solver<Model>::set_budget_cells(std::vector<int> cells) {
  for (int c : cells)
    if (c < 0 || c >= mesh_.n_cells) throw std::invalid_argument("set_budget_cells: no such cell");
  budget_cells_ = std::move(cells);
  budget_.assign(budget_cells_.size(), CellBudget{});
  budget_expected_.assign(budget_cells_.size() * NC, 0.0);
}

template <FlowModel Model>
void Solver<Model>::budget_explicit(int stage, double dt, const SspTableau& rk) {
  const int n = mesh_.n_cells;
  const double w = rk.increment_weight[stage] * dt, a0 = rk.start_weight[stage];
  for (std::size_t k = 0; k < budget_cells_.size(); ++k) {
    const int c = budget_cells_[k];
    CellBudget& b = budget_[k];
    if (stage == 0) b = CellBudget{};
    double* expected = &budget_expected_[k * NC];
    if (!active_.cell_in(c)) {  // not updated: its state stays
      for (int v = 0; v < NC; ++v) expected[v] = U_[static_cast<std::size_t>(v) * n + c];
      continue;
    }
    const CellFaces& faces = geo_.faces[c];
    double U[NC], Ue[NC], S[NC], divergence[NC] = {};
    load<NC>(U_.data(), c, n, U);
    for (int i = 0; i < 3; ++i) {  // the update's applied flux (explicit_stage)
      const double* H = &flux_[static_cast<std::size_t>(faces.edge[i]) * NC];
      const double f = applied_length(c, faces, i, H[0]);
      for (int v = 0; v < NC; ++v) {
        divergence[v] += f * H[v];
        b.edge_in[i][v] -= w * f * H[v];
      }
    }
    euler_increment(c, U, U, divergence, dt, Ue, S);
    for (int v = 0; v < NC; ++v) b.source[v] += w * S[v] * faces.area;
    b.bed[0] += w * bed_source_[2 * c] * faces.area;
    b.bed[1] += w * bed_source_[2 * c + 1] * faces.area;
    for (int v = 0; v < NC; ++v) expected[v] = ssp_combination(a0, U0_[static_cast<std::size_t>(v) * n + c], Ue[v]);
  }
}

template <FlowModel Model>
void Solver<Model>::budget_rest(int stage, const SspTableau& rk) {
  const int n = mesh_.n_cells;
  const double w = rk.implicit_weight[stage];
  for (std::size_t k = 0; k < budget_cells_.size(); ++k) {
    const int c = budget_cells_[k];
    for (int v = 0; v < NC; ++v)
      budget_[k].rest[v] += w * (U_[static_cast<std::size_t>(v) * n + c] - budget_expected_[k * NC + v]) * geo_.faces[c].area;
  }
}

#define GRANFV_INSTANTIATE(M) \
  template void Solver<M>::set_budget_cells(std::vector<int>); \
  template void Solver<M>::budget_explicit(int, double, const SspTableau&); \
  template void Solver<M>::budget_rest(int, const SspTableau&);
GRANFV_EACH_MODEL(GRANFV_INSTANTIATE)
#undef GRANFV_INSTANTIATE

}  // namespace granfv
