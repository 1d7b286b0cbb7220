// A distributed run's parts of the solver (docs/distributed.md): the rank's region set up, the
// ghosts' states from their owners at every stage (and at a later stage the reconstruction of
// the active cells that do not wait for them while the messages travel), and each stage's one
// reduction over the ranks: the outflow's parts and any rank's failure.
#include "solver/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "common/error.hpp"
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

template <FlowModel Model>
void Solver<Model>::set_decomposition(const Decomposition& decomposition, RankExchange& exchange) {
  if (static_cast<int>(decomposition.owned.size()) != mesh_.n_cells)
    throw std::invalid_argument("set_decomposition: a decomposition of another mesh");
  if (!decomposition.region_numbers)
    throw std::invalid_argument("set_decomposition: a region's decomposition expected (local_region)");
  if (decomposition_) throw std::invalid_argument("set_decomposition: once per solver (a repartition builds a new one)");
  if (options_.time_levels > 1) throw std::invalid_argument("set_decomposition: local time steps run on one rank");
  decomposition_ = &decomposition;
  exchange_ = &exchange;
  const auto& owned = decomposition.owned;
  // the step: from the edges of owned cells only (every edge is some rank's); the frozen films'
  // bound: from owned cells only
  for (int e = 0; e < mesh_.n_edges; ++e) {
    const int l = mesh_.edge_cells[e][0], r = mesh_.edge_cells[e][1];
    if (!owned[l] && !(r >= 0 && owned[r])) geo_.edge_cfl_radius[e] = INFINITY;
  }
  for (int c = 0; c < mesh_.n_cells; ++c)
    if (!owned[c]) film_dt_bound_[c] = INFINITY;
  active_.restrict_seeds(decomposition.seedable);
  seedable_cells_ = static_cast<int>(std::count(decomposition.seedable.begin(), decomposition.seedable.end(), 1));
  all_seedable_live_ = false;
  std::vector<int> watched;  // the received cells' blocks: material may arrive there
  for (const auto& peer : decomposition.peers)
    for (int c : peer.recv) watched.push_back(c / block_cells);
  active_.watch_blocks(std::move(watched));
  primitives_current_ = false;
}

template <FlowModel Model>
void Solver<Model>::owned_outflow_parts(double dt) {
  // each boundary edge's two factors from its cell's owner, in the whole mesh's list of boundary
  // edges; +inf on every other rank
  const std::size_t nb = geo_.boundary_edges.size();
  const std::vector<int>& slot = decomposition_->boundary_slot;
  outflow_parts_.assign(2 * static_cast<std::size_t>(decomposition_->whole_boundary_edges), INFINITY);
  for (std::size_t k = 0; k < nb; ++k) {
    const int e = geo_.boundary_edges[k];
    const int c = mesh_.edge_cells[e][0];
    if (!decomposition_->owned[c]) continue;  // (a cut edge's cell is never owned)
    const std::size_t at = static_cast<std::size_t>(slot[k]);
    const bool in = active_.edge_in(e);
    const double H = in ? flux_[static_cast<std::size_t>(e) * NC] : 0.0;
    const double f = options_.draining && H > 0.0 ? drain_[c] : 1.0;
    outflow_parts_[2 * at] = in ? dt * mesh_.edge_length[e] * f : 0.0;
    outflow_parts_[2 * at + 1] = H;
  }
}

template <FlowModel Model>
double Solver<Model>::finish_distributed_stage() {
  // one reduction: the outflow's parts from their owners, and a failure on any rank, which ends
  // the step on every rank
  const std::string failure =
      exchange_->finish_stage(outflow_parts_.data(), static_cast<int>(outflow_parts_.size()), bad_cell_, bad_message_);
  bad_cell_ = -1;
  if (!failure.empty()) {
    U_ = U0_;
    primitives_current_ = false;
    throw RunFailure(failure);
  }
  // summed as stage_outflow sums; the edges out of the serial run's active set add zeros: no
  // bit changes (the sum is never -0)
  double out = 0.0;
  for (std::size_t k = 0; k < outflow_parts_.size(); k += 2) out = std::fma(outflow_parts_[k], outflow_parts_[k + 1], out);
  return out;
}

#define GRANFV_INSTANTIATE(M)                \
  template void Solver<M>::receive_halo(int); \
  template void Solver<M>::reconstruct_stage(); \
  template void Solver<M>::set_decomposition(const Decomposition&, RankExchange&); \
  template void Solver<M>::owned_outflow_parts(double); \
  template double Solver<M>::finish_distributed_stage();
GRANFV_EACH_MODEL(GRANFV_INSTANTIATE)
#undef GRANFV_INSTANTIATE

}  // namespace granfv
