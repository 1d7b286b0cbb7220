// The decomposition of a distributed run (solver/decomposition.hpp): whole blocks per rank,
// every cell owned once, the region is the owned cells and halo_depth rings of ghosts, and what
// one rank sends another is what that one receives from it.
#include <gtest/gtest.h>

#include <algorithm>

#include "solver/active_set.hpp"
#include "solver/decomposition.hpp"
#include "test_support.hpp"

using namespace granfv;

TEST(Decomposition, RanksOwnWholeBlocksAndExchangeWhatTheOthersNeed) {
  const Mesh m = test::rectangle(0, 2, 0, 1, 0.03);
  constexpr int B = ActiveSet::block_cells;
  for (int ranks : {1, 2, 3, 5}) {
    std::vector<Decomposition> d;
    for (int r = 0; r < ranks; ++r) d.push_back(decompose(m, ranks, r, 2));
    std::vector<int> owners(m.n_cells, 0);
    for (int r = 0; r < ranks; ++r) {
      EXPECT_EQ(d[r].block_owner, d[0].block_owner) << "every rank sees the same partition";
      EXPECT_EQ(d[r].halo_depth, halo_depth_for(2));
      EXPECT_FALSE(d[r].owned_cells.empty()) << ranks << " ranks, rank " << r;
      for (int c = 0; c < m.n_cells; ++c) {
        owners[c] += d[r].owned[c];
        EXPECT_EQ(d[r].owned[c] != 0, d[r].block_owner[c / B] == r);
        if (d[r].owned[c]) EXPECT_TRUE(d[r].region[c] && d[r].seedable[c]);
        if (d[r].seedable[c]) EXPECT_TRUE(d[r].region[c]);
      }
      // the region is closed under halo_depth rings: a cell's neighbour at ring k < depth is in
      std::vector<int> ring(m.n_cells, -1), frontier;
      for (int c : d[r].owned_cells) ring[c] = 0, frontier.push_back(c);
      for (int k = 1; k <= d[r].halo_depth; ++k) {
        std::vector<int> next;
        for (int c : frontier)
          for (int nb : m.cell_neighbors[c])
            if (nb >= 0 && ring[nb] < 0) ring[nb] = k, next.push_back(nb);
        frontier.swap(next);
      }
      for (int c = 0; c < m.n_cells; ++c) {
        EXPECT_EQ(d[r].region[c] != 0, ring[c] >= 0) << "cell " << c;
        EXPECT_EQ(d[r].seedable[c] != 0, ring[c] >= 0 && ring[c] <= seed_depth_for(2)) << "cell " << c;
      }
    }
    for (int c = 0; c < m.n_cells; ++c) ASSERT_EQ(owners[c], 1) << "cell " << c << " owned once";
    // what r sends q is what q receives from r; received cells are the region's ghosts
    for (int r = 0; r < ranks; ++r)
      for (const auto& peer : d[r].peers) {
        const auto& other = d[peer.rank];
        auto back = std::find_if(other.peers.begin(), other.peers.end(), [&](const auto& p) { return p.rank == r; });
        ASSERT_NE(back, other.peers.end());
        EXPECT_EQ(peer.send, back->recv);
        EXPECT_EQ(peer.recv, back->send);
        for (int c : peer.recv) EXPECT_TRUE(d[r].region[c] && !d[r].owned[c] && other.owned[c]);
      }
    // every ghost is received from its owner, and marked so
    for (int r = 0; r < ranks; ++r) {
      std::vector<char> received(m.n_cells, 0);
      for (const auto& peer : d[r].peers)
        for (int c : peer.recv) received[c] = 1;
      for (int c = 0; c < m.n_cells; ++c) {
        if (d[r].region[c] && !d[r].owned[c]) EXPECT_TRUE(received[c]) << "ghost " << c << " of rank " << r;
        // the per-cell mark the halo's overlap reads: the received cells, and those beside one
        bool beside = received[c];
        for (const int nb : m.cell_neighbors[c]) beside = beside || (nb >= 0 && received[nb]);
        EXPECT_EQ(d[r].beside_received[c], beside) << "cell " << c << " of rank " << r;
      }
    }
  }
}

TEST(Decomposition, MoreRanksThanBlocksIsRefused) {
  const Mesh m = test::rectangle(0, 1, 0, 1, 0.2);
  const int blocks = (m.n_cells + ActiveSet::block_cells - 1) / ActiveSet::block_cells;
  EXPECT_THROW(decompose(m, blocks + 1, 0, 2), std::invalid_argument);
}

TEST(Decomposition, WeightedBlocksBalanceTheirWeights) {
  // the blocks of the left half weigh 40 times the others' (a flow there): each of two ranks
  // gets about half the weight, not half the blocks
  const Mesh m = test::rectangle(0, 2, 0, 1, 0.02);
  const int blocks = (m.n_cells + ActiveSet::block_cells - 1) / ActiveSet::block_cells;
  std::vector<int> weights(blocks);
  for (int b = 0; b < blocks; ++b) weights[b] = m.centroid_x[b * ActiveSet::block_cells] < 1.0 ? 40 : 1;
  const std::vector<int> owner = partition_blocks(m, 2, weights);
  long load[2] = {0, 0}, count[2] = {0, 0};
  for (int b = 0; b < blocks; ++b) load[owner[b]] += weights[b], ++count[owner[b]];
  EXPECT_NEAR(static_cast<double>(load[0]) / load[1], 1.0, 0.1);
  EXPECT_GT(std::max(count[0], count[1]), 1.5 * std::min(count[0], count[1])) << "the light blocks go to one rank";
  EXPECT_THROW(partition_blocks(m, 2, std::vector<int>(blocks - 1, 1)), std::invalid_argument);
}

TEST(Decomposition, ARepartitionKeepsThePreviousOwnersBlocks) {
  // relabel_parts: a renumbering of the parts that keeps each rank's blocks where it can
  const std::vector<int> previous = {0, 0, 1, 1, 2, 2, 3, 3};
  EXPECT_EQ(relabel_parts({2, 2, 3, 3, 0, 0, 1, 1}, previous, 4), previous);  // the same parts, other labels
  const std::vector<int> shifted = relabel_parts({1, 1, 1, 0, 0, 2, 3, 3}, previous, 4);
  EXPECT_EQ(shifted, (std::vector<int>{0, 0, 0, 1, 1, 2, 3, 3}));
  // a flow that moves: METIS's parts for new weights, numbered anew, against the same parts
  // relabelled; every rank's count of parts the same, and the blocks that change owner fewer
  const Mesh m = test::rectangle(0, 2, 0, 1, 0.02);
  const int blocks = (m.n_cells + ActiveSet::block_cells - 1) / ActiveSet::block_cells;
  std::vector<int> before(blocks), after(blocks);
  for (int b = 0; b < blocks; ++b) {
    const double x = m.centroid_x[b * ActiveSet::block_cells];
    before[b] = x < 0.6 ? 40 : 1, after[b] = x > 0.3 && x < 0.9 ? 40 : 1;
  }
  int total_kept = 0, total_fresh = 0;  // 27 + 45 + 51 against 27 + 145 + 63 blocks when written
  for (const int ranks : {2, 3, 4}) {
    const std::vector<int> old_owner = partition_blocks(m, ranks, before), fresh = partition_blocks(m, ranks, after);
    const std::vector<int> kept = relabel_parts(fresh, old_owner, ranks);
    std::vector<int> fresh_count(ranks), kept_count(ranks);
    int moved_fresh = 0, moved_kept = 0;
    for (int b = 0; b < blocks; ++b) {
      ++fresh_count[fresh[b]], ++kept_count[kept[b]];
      moved_fresh += fresh[b] != old_owner[b], moved_kept += kept[b] != old_owner[b];
    }
    std::sort(fresh_count.begin(), fresh_count.end());
    std::sort(kept_count.begin(), kept_count.end());
    EXPECT_EQ(kept_count, fresh_count) << ranks << " ranks: a renumbering, the same parts";
    EXPECT_LE(moved_kept, moved_fresh) << ranks << " ranks";
    total_kept += moved_kept, total_fresh += moved_fresh;
    const Decomposition d = decompose(m, ranks, 0, 2, after, old_owner);
    EXPECT_EQ(d.block_owner, kept);
  }
  EXPECT_LT(total_kept, 0.7 * total_fresh);
}

TEST(Decomposition, ARegionsOwnMeshCarriesItsMarksPeersAndTheWholeMeshsBoundaryPlaces) {
  // local_region: what a rank's solver computes on, in the region's numbers
  const Mesh m = test::rectangle(0, 2, 0, 1, 0.03);
  std::vector<int> whole_boundary;  // the whole mesh's boundary edges, in edge order
  for (int e = 0; e < m.n_edges; ++e)
    if (m.is_boundary(e)) whole_boundary.push_back(e);
  const int ranks = 3;
  for (int r = 0; r < ranks; ++r) {
    const Decomposition d = decompose(m, ranks, r, 2);
    const LocalRegion region = local_region(m, d);
    const Mesh& part = region.part.mesh;
    const Decomposition& local = region.decomposition;
    const std::vector<int>& global = region.part.cell;
    ASSERT_EQ(part.n_cells, std::count(d.region.begin(), d.region.end(), 1));
    EXPECT_TRUE(local.region_numbers);
    EXPECT_EQ(local.global_cell, global);
    EXPECT_TRUE(std::is_sorted(global.begin(), global.end())) << "the region's cells keep their order";
    EXPECT_EQ(local.block_owner, d.block_owner);
    for (int l = 0; l < part.n_cells; ++l) {
      EXPECT_EQ(local.owned[l], d.owned[global[l]]);
      EXPECT_EQ(local.seedable[l], d.seedable[global[l]]);
      EXPECT_EQ(local.beside_received[l], d.beside_received[global[l]]);
      EXPECT_EQ(local.region[l], 1);
    }
    ASSERT_EQ(local.owned_cells.size(), d.owned_cells.size());
    for (std::size_t k = 0; k < d.owned_cells.size(); ++k) EXPECT_EQ(global[local.owned_cells[k]], d.owned_cells[k]);
    ASSERT_EQ(local.peers.size(), d.peers.size());
    for (std::size_t p = 0; p < d.peers.size(); ++p) {
      EXPECT_EQ(local.peers[p].rank, d.peers[p].rank);
      for (const auto& [mine, whole] : {std::pair(&local.peers[p].send, &d.peers[p].send), std::pair(&local.peers[p].recv, &d.peers[p].recv)}) {
        ASSERT_EQ(mine->size(), whole->size());
        for (std::size_t k = 0; k < whole->size(); ++k) EXPECT_EQ(global[(*mine)[k]], (*whole)[k]);
      }
    }
    for (int c = 0; c < m.n_cells; ++c)
      if (d.owned[c]) EXPECT_EQ(global[region.owned_local(c)], c);
      else EXPECT_EQ(region.owned_local(c), -1);
    // each boundary edge of the region's mesh: the whole mesh's (its place there, the same edge)
    // or a cut edge, which no owned cell has
    EXPECT_EQ(local.whole_boundary_edges, static_cast<int>(whole_boundary.size()));
    std::size_t k = 0, kept = 0;
    for (int e = 0; e < part.n_edges; ++e) {
      if (!part.is_boundary(e)) continue;
      ASSERT_LT(k, local.boundary_slot.size());
      const int slot = local.boundary_slot[k++];
      if (slot < 0) {
        EXPECT_FALSE(m.is_boundary(region.part.edge[e]));
        EXPECT_FALSE(local.owned[part.edge_cells[e][0]]) << "an owned cell beside a cut edge";
      } else {
        ++kept;
        EXPECT_EQ(whole_boundary[slot], region.part.edge[e]);
      }
    }
    EXPECT_EQ(k, local.boundary_slot.size());
    std::size_t in_region = 0;
    for (const int e : whole_boundary) in_region += d.region[m.edge_cells[e][0]];
    EXPECT_EQ(kept, in_region);
  }
}

TEST(Decomposition, ARegionSentAsBytesArrivesWhole) {
  // region_bytes / region_from_bytes: what the root sends each rank of a distributed run
  const Mesh m = test::rectangle(0, 2, 0, 1, 0.05);
  const LocalRegion sent = local_region(m, decompose(m, 3, 1, 2));
  std::string bytes = "left over";
  region_bytes(sent, bytes);
  const LocalRegion got = region_from_bytes(bytes);
  const Mesh &a = sent.part.mesh, &b = got.part.mesh;
  EXPECT_EQ(b.source, a.source);
  EXPECT_EQ(b.n_cells, a.n_cells);
  EXPECT_EQ(b.n_edges, a.n_edges);
  EXPECT_EQ(b.node_x, a.node_x);
  EXPECT_EQ(b.node_b, a.node_b);
  EXPECT_EQ(b.cell_nodes, a.cell_nodes);
  EXPECT_EQ(b.cell_neighbors, a.cell_neighbors);
  EXPECT_EQ(b.cell_bed_gradient, a.cell_bed_gradient);
  EXPECT_EQ(b.inradius, a.inradius);
  EXPECT_EQ(b.edge_cells, a.edge_cells);
  EXPECT_EQ(b.edge_ny, a.edge_ny);
  EXPECT_EQ(b.edge_boundary, a.edge_boundary);
  EXPECT_EQ(b.boundary_names, a.boundary_names);
  EXPECT_EQ(b.region_names, a.region_names);
  EXPECT_EQ(b.cell_region, a.cell_region);
  EXPECT_EQ(got.part.cell, sent.part.cell);
  EXPECT_EQ(got.part.edge, sent.part.edge);
  EXPECT_EQ(got.owned_block_first, sent.owned_block_first);
  const Decomposition &d = sent.decomposition, &e = got.decomposition;
  EXPECT_EQ(e.rank, d.rank);
  EXPECT_EQ(e.ranks, d.ranks);
  EXPECT_EQ(e.halo_depth, d.halo_depth);
  EXPECT_EQ(e.block_owner, d.block_owner);
  EXPECT_EQ(e.owned, d.owned);
  EXPECT_EQ(e.seedable, d.seedable);
  EXPECT_EQ(e.beside_received, d.beside_received);
  EXPECT_EQ(e.owned_cells, d.owned_cells);
  EXPECT_TRUE(e.region_numbers);
  EXPECT_EQ(e.global_cell, d.global_cell);
  EXPECT_EQ(e.boundary_slot, d.boundary_slot);
  EXPECT_EQ(e.whole_boundary_edges, d.whole_boundary_edges);
  ASSERT_EQ(e.peers.size(), d.peers.size());
  ASSERT_FALSE(d.peers.empty());
  for (std::size_t p = 0; p < d.peers.size(); ++p) {
    EXPECT_EQ(e.peers[p].rank, d.peers[p].rank);
    EXPECT_EQ(e.peers[p].send, d.peers[p].send);
    EXPECT_EQ(e.peers[p].recv, d.peers[p].recv);
  }
}
