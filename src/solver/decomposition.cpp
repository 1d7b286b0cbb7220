#include "solver/decomposition.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "common/bytes.hpp"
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

std::vector<int> relabel_parts(const std::vector<int>& owner, const std::vector<int>& previous, int ranks) {
  std::map<std::pair<int, int>, int> shared;  // (part, old rank): blocks
  for (std::size_t b = 0; b < owner.size(); ++b) ++shared[{owner[b], previous[b]}];
  std::vector<std::pair<int, std::pair<int, int>>> pairs;
  for (const auto& [key, count] : shared) pairs.push_back({count, key});
  std::stable_sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<int> label(ranks, -1), taken(ranks, 0);
  for (const auto& [count, key] : pairs)
    if (label[key.first] < 0 && !taken[key.second]) label[key.first] = key.second, taken[key.second] = 1;
  int next = 0;
  for (int p = 0; p < ranks; ++p) {
    if (label[p] >= 0) continue;
    while (taken[next]) ++next;
    label[p] = next, taken[next] = 1;
  }
  std::vector<int> relabelled(owner.size());
  for (std::size_t b = 0; b < owner.size(); ++b) relabelled[b] = label[owner[b]];
  return relabelled;
}

namespace {

// ring[c] for the cells within depth rings of the seeds (ring 0), by paths through cells where
// within is set (null: any); ring holds -1 elsewhere on entry. Returns the cells reached.
std::vector<int> rings_from(const Mesh& mesh, const std::vector<int>& seeds, int depth, const unsigned char* within,
                            std::vector<int>& ring) {
  std::vector<int> reached(seeds), frontier(seeds), further;
  for (int c : seeds) ring[c] = 0;
  for (int r = 1; r <= depth; ++r) {
    further.clear();
    for (int c : frontier)
      for (int nb : mesh.cell_neighbors[c])
        if (nb >= 0 && ring[nb] < 0 && (!within || within[nb])) ring[nb] = r, further.push_back(nb);
    reached.insert(reached.end(), further.begin(), further.end());
    frontier.swap(further);
  }
  return reached;
}

}  // namespace

Decomposition decompose(const Mesh& mesh, int ranks, int rank, int stages, const std::vector<int>& block_weights,
                        const std::vector<int>& previous_owner) {
  std::vector<int> owner = partition_blocks(mesh, ranks, block_weights);
  if (!previous_owner.empty()) owner = relabel_parts(owner, previous_owner, ranks);
  return decomposition_of(mesh, std::move(owner), ranks, rank, stages);
}

Decomposition decomposition_of(const Mesh& mesh, std::vector<int> block_owner, int ranks, int rank, int stages) {
  Decomposition d;
  d.rank = rank;
  d.ranks = ranks;
  d.halo_depth = halo_depth_for(stages);
  d.block_owner = std::move(block_owner);
  const int n = mesh.n_cells;
  std::vector<int> ring(n, -1);
  for (int c = 0; c < n; ++c)
    if (d.owner_of_cell(c) == rank) d.owned_cells.push_back(c);
  rings_from(mesh, d.owned_cells, d.halo_depth, nullptr, ring);
  d.owned.assign(n, 0);
  d.region.assign(n, 0);
  d.seedable.assign(n, 0);
  std::map<int, std::vector<int>> received;  // per other rank: its cells in this region, ascending
  for (int c = 0; c < n; ++c) {
    d.owned[c] = ring[c] == 0;
    d.region[c] = ring[c] >= 0;
    d.seedable[c] = ring[c] >= 0 && ring[c] <= seed_depth_for(stages);
    if (ring[c] > 0) received[d.owner_of_cell(c)].push_back(c);
  }
  d.beside_received.assign(n, 0);
  for (int c = 0; c < n; ++c)
    if (ring[c] > 0) {
      d.beside_received[c] = 1;
      for (const int nb : mesh.cell_neighbors[c])
        if (nb >= 0) d.beside_received[nb] = 1;
    }
  // what this rank sends another: its cells within halo_depth rings of that rank's, found from
  // the other's cells in this region by paths inside it (a path of at most halo_depth rings to an
  // owned cell lies within halo_depth of that cell); a rank with no cell here gets none
  std::vector<int> theirs(n, -1);
  for (auto& [q, recv] : received) {
    Decomposition::Peer peer{q, {}, std::move(recv)};
    for (int c : rings_from(mesh, peer.recv, d.halo_depth, d.region.data(), theirs)) {
      if (d.owned[c]) peer.send.push_back(c);
      theirs[c] = -1;
    }
    std::sort(peer.send.begin(), peer.send.end());
    d.peers.push_back(std::move(peer));
  }
  return d;
}

LocalRegion local_region(const Mesh& mesh, const Decomposition& whole) {
  LocalRegion r;
  r.part = sub_mesh(mesh, whole.region, region_rim);
  const Mesh& m = r.part.mesh;
  const std::vector<int>& global = r.part.cell;
  std::vector<int> local(mesh.n_cells, -1);
  for (int l = 0; l < m.n_cells; ++l) local[global[l]] = l;
  Decomposition& d = r.decomposition;
  d.rank = whole.rank;
  d.ranks = whole.ranks;
  d.halo_depth = whole.halo_depth;
  d.block_owner = whole.block_owner;
  d.region_numbers = true;
  d.global_cell = global;
  d.owned.resize(m.n_cells);
  d.region.assign(m.n_cells, 1);
  d.seedable.resize(m.n_cells);
  d.beside_received.resize(m.n_cells);
  for (int l = 0; l < m.n_cells; ++l) {
    const int c = global[l];
    d.owned[l] = whole.owned[c];
    d.seedable[l] = whole.seedable[c];
    d.beside_received[l] = whole.beside_received[c];
  }
  for (const int c : whole.owned_cells) d.owned_cells.push_back(local[c]);
  for (const auto& peer : whole.peers) {
    Decomposition::Peer p{peer.rank, {}, {}};
    for (const int c : peer.send) p.send.push_back(local[c]);
    for (const int c : peer.recv) p.recv.push_back(local[c]);
    d.peers.push_back(std::move(p));
  }
  // the boundary edges' places in the whole mesh's list (the solver's order: by edge)
  std::vector<int> slot(mesh.n_edges, -1);
  for (int e = 0; e < mesh.n_edges; ++e)
    if (mesh.is_boundary(e)) slot[e] = d.whole_boundary_edges++;
  for (int e = 0; e < m.n_edges; ++e)
    if (m.is_boundary(e)) d.boundary_slot.push_back(slot[r.part.edge[e]]);  // -1: a cut edge (interior in the whole mesh)
  r.owned_block_first.assign(whole.block_owner.size(), -1);
  for (const int c : whole.owned_cells)
    if (c % B == 0) r.owned_block_first[c / B] = local[c];
  return r;
}

namespace {

// a mesh's, a decomposition's and a region's fields, in one order for both directions (const
// to write, not to read)
template <class Io, class M>
void mesh_fields(Io& io, M& m) {
  io(m.source), io(m.node_x), io(m.node_y), io(m.node_b), io(m.n_cells), io(m.cell_nodes), io(m.cell_edges);
  io(m.cell_neighbors), io(m.area), io(m.centroid_x), io(m.centroid_y), io(m.inradius), io(m.cell_bed);
  io(m.cell_bed_gradient), io(m.n_edges), io(m.edge_cells), io(m.edge_nodes), io(m.edge_length), io(m.edge_nx);
  io(m.edge_ny), io(m.edge_boundary), io(m.boundary_names), io(m.cell_region), io(m.region_names), io(m.plan_view);
}
template <class Io, class R>
void region_fields(Io& io, R& r) {
  mesh_fields(io, r.part.mesh);
  io(r.part.cell), io(r.part.edge), io(r.owned_block_first);
  auto& d = r.decomposition;
  io(d.rank), io(d.ranks), io(d.halo_depth), io(d.block_owner), io(d.owned), io(d.region), io(d.seedable);
  io(d.beside_received), io(d.owned_cells), io(d.region_numbers), io(d.global_cell), io(d.boundary_slot);
  io(d.whole_boundary_edges);
  std::uint64_t peers = d.peers.size();
  io(peers);
  if constexpr (!std::is_const_v<R>) d.peers.resize(peers);
  for (auto& p : d.peers) io(p.rank), io(p.send), io(p.recv);
}

}  // namespace

void region_bytes(const LocalRegion& region, std::string& bytes) {
  ByteWriter count(ByteWriter::Counting{});
  auto counted = [&](const auto& x) { count.put(x); };
  region_fields(counted, region);
  ByteWriter out(bytes);
  bytes.reserve(count.length());
  auto put = [&](const auto& x) { out.put(x); };
  region_fields(put, region);
}

LocalRegion region_from_bytes(const std::string& bytes) {
  ByteReader in(bytes);
  LocalRegion region;
  auto get = [&](auto& x) { in.get(x); };
  region_fields(get, region);
  return region;
}

}  // namespace granfv
