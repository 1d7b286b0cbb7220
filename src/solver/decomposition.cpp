#include "solver/decomposition.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "mesh/partition.hpp"
#include "solver/active_set.hpp"

namespace granfv {

namespace {
constexpr int B = ActiveSet::block_cells;
}

int Decomposition::owner_of_cell(int c) const { return block_owner[c / B]; }

std::vector<int> partition_blocks(const Mesh& mesh, int ranks, const std::vector<int>& block_weights) {
  const int n = mesh.n_cells, n_blocks = (n + B - 1) / B;
  if (ranks < 1 || ranks > n_blocks)
    throw std::invalid_argument("more ranks (" + std::to_string(ranks) + ") than blocks of " + std::to_string(B) +
                                " cells (" + std::to_string(n_blocks) + ") in the mesh " + mesh.source);
  std::vector<int> owner(n_blocks, 0);
  if (!block_weights.empty() && static_cast<int>(block_weights.size()) != n_blocks)
    throw std::invalid_argument("partition_blocks: one weight per block expected");
  if (ranks == 1) return owner;
  // the blocks' graph: two blocks adjacent where a cell of one borders a cell of the other
  std::vector<std::vector<int>> adjacent(n_blocks);
  for (int e = 0; e < mesh.n_edges; ++e) {
    const int l = mesh.edge_cells[e][0], r = mesh.edge_cells[e][1];
    if (r < 0 || l / B == r / B) continue;
    adjacent[l / B].push_back(r / B);
    adjacent[r / B].push_back(l / B);
  }
  std::vector<int> xadj(n_blocks + 1, 0), adjncy, adjwgt, vwgt(n_blocks);
  for (int b = 0; b < n_blocks; ++b) {
    auto& a = adjacent[b];
    std::sort(a.begin(), a.end());
    for (std::size_t i = 0; i < a.size();) {  // weight: the cell edges between the two blocks
      std::size_t j = i;
      while (j < a.size() && a[j] == a[i]) ++j;
      adjncy.push_back(a[i]);
      adjwgt.push_back(static_cast<int>(j - i));
      i = j;
    }
    xadj[b + 1] = static_cast<int>(adjncy.size());
    vwgt[b] = block_weights.empty() ? std::min(n, (b + 1) * B) - b * B : block_weights[b];
  }
  owner = partition_graph(xadj, adjncy, vwgt, adjwgt, ranks);
  return owner;
}

namespace {

// ring[c]: the rings from the cells with ring 0 (-1: farther than depth)
void rings_from(const Mesh& mesh, std::vector<int>& ring, int depth) {
  std::vector<int> frontier, further;
  for (int c = 0; c < mesh.n_cells; ++c)
    if (ring[c] == 0) frontier.push_back(c);
  for (int r = 1; r <= depth; ++r) {
    further.clear();
    for (int c : frontier)
      for (int nb : mesh.cell_neighbors[c])
        if (nb >= 0 && ring[nb] < 0) ring[nb] = r, further.push_back(nb);
    frontier.swap(further);
  }
}

}  // namespace

Decomposition decompose(const Mesh& mesh, int ranks, int rank, int stages, const std::vector<int>& block_weights) {
  Decomposition d;
  d.rank = rank;
  d.ranks = ranks;
  d.halo_depth = halo_depth_for(stages);
  d.block_owner = partition_blocks(mesh, ranks, block_weights);
  const int n = mesh.n_cells;
  // per rank, its region's rings (only this rank's and, for the lists, each other rank's)
  auto region_rings = [&](int q) {
    std::vector<int> ring(n, -1);
    for (int c = 0; c < n; ++c)
      if (d.block_owner[c / B] == q) ring[c] = 0;
    rings_from(mesh, ring, d.halo_depth);
    return ring;
  };
  const std::vector<int> mine = region_rings(rank);
  d.owned.assign(n, 0);
  d.region.assign(n, 0);
  d.seedable.assign(n, 0);
  for (int c = 0; c < n; ++c) {
    d.owned[c] = mine[c] == 0;
    d.region[c] = mine[c] >= 0;
    d.seedable[c] = mine[c] >= 0 && mine[c] <= seed_depth_for(stages);
    if (d.owned[c]) d.owned_cells.push_back(c);
  }
  for (int q = 0; q < ranks; ++q) {
    if (q == rank) continue;
    Decomposition::Peer peer{q, {}, {}};
    const std::vector<int> theirs = region_rings(q);
    for (int c = 0; c < n; ++c) {
      if (d.owned[c] && theirs[c] > 0) peer.send.push_back(c);
      if (theirs[c] == 0 && mine[c] > 0) peer.recv.push_back(c);
    }
    if (!peer.send.empty() || !peer.recv.empty()) d.peers.push_back(std::move(peer));
  }
  return d;
}

}  // namespace granfv
