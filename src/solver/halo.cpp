// A distributed run's halo exchange (docs/distributed.md): the ghosts' states from their owners
// at every stage, and at a later stage the reconstruction of the active cells that do not wait
// for them while the messages travel.
#include "solver/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "models/registry.hpp"

namespace granfv {

template <FlowModel Model>
void Solver<Model>::receive_halo(int stage) {
  const int n = mesh_.n_cells;
  if (!primitives_current_) compute_primitives(U_.data());  // the start of a run or after a change from outside
  exchange_->start(U_.data(), NC, n);
  // While the messages travel: at a later stage of the step (its active set fixed), the active
  // cells whose reconstruction reads no received cell (the cell and its neighbours; the rest
  // after the exchange: reconstruct_stage). The first stage's active set needs the received states.
  if (stage > 0) {
    const std::vector<int>& active = active_.cells();
    late_cells_.resize(active.size());
    int early = 0, late = static_cast<int>(active.size());
    const unsigned char* reads_received = decomposition_->beside_received.data();
    for (const int c : active) late_cells_[reads_received[c] ? --late : early++] = c;  // the early first, the late from the end
    // (the reconstruction's time, taken out of the exchange's phase that encloses it)
    const auto start = std::chrono::steady_clock::now();
    reconstruct(late_cells_.data(), early);
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    times.seconds[1] += spent;
    times.seconds[0] -= spent;
    late_cells_.erase(late_cells_.begin(), late_cells_.begin() + early);
    early_reconstructed_ = true;
  }
  const std::vector<double>& received = exchange_->finish();
  // the received states; at the step's start also the step's start state. A cell's record is
  // made again only where its state changed (this rank's own update of a ghost, or the last
  // exchange, may have given it these bits already: then its record is theirs)
  const double* in = received.data();
  for (const auto& peer : decomposition_->peers)
    for (const int c : peer.recv) {
      bool same = true;
      for (int v = 0; v < NC; ++v) {
        double& u = U_[static_cast<std::size_t>(v) * n + c];
        same = same && std::memcmp(&u, &in[v], sizeof(double)) == 0;
        u = in[v];
        if (stage == 0) U0_[static_cast<std::size_t>(v) * n + c] = in[v];
      }
      if (!same) {
        double* record = &cell_[static_cast<std::size_t>(c) * NS];
        cell_primitives(c, in, record);
        std::copy_n(record, NS, &next_[static_cast<std::size_t>(c) * NS]);
      }
      in += NC;
    }
}

template <FlowModel Model>
void Solver<Model>::reconstruct_stage() {
  // the stage's active cells, but those receive_halo reconstructed while it waited
  const std::vector<int>& cells = early_reconstructed_ ? late_cells_ : active_.cells();
  early_reconstructed_ = false;
  reconstruct(cells.data(), static_cast<int>(cells.size()));
}

#define GRANFV_INSTANTIATE(M)                \
  template void Solver<M>::receive_halo(int); \
  template void Solver<M>::reconstruct_stage();
GRANFV_EACH_MODEL(GRANFV_INSTANTIATE)
#undef GRANFV_INSTANTIATE

}  // namespace granfv
