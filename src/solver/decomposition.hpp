// The decomposition of a mesh for a distributed run (docs/distributed.md): which rank owns each
// block of ActiveSet::block_cells consecutive cells (METIS's k-way partition of the blocks'
// graph, weighted by their cells), each rank's region (its cells and the rings of ghosts a stage
// reads) and the cells it sends to and receives from each other rank per stage.
//
// Whole blocks per rank: every reduction the serial run makes block by block (the diagnostics'
// sums) is then one rank's, with the serial bits, and summed over the blocks in their order.
#pragma once
#include <string>
#include <vector>

#include "mesh/mesh.hpp"
#include "solver/active_set.hpp"

namespace granfv {

struct Decomposition {
  int rank = 0, ranks = 1;
  int halo_depth = 0;                   // rings of ghosts around the owned cells
  std::vector<int> block_owner;         // per block of ActiveSet::block_cells cells: its rank
  std::vector<unsigned char> owned;     // per cell: 1 where this rank owns it
  std::vector<unsigned char> region;    // per cell: owned or within halo_depth rings of one
  std::vector<unsigned char> seedable;  // per cell: within seed_depth rings (material there may seed the active set)
  // per cell: a ghost (received from its owner: in the region, not owned), or beside one (its
  // reconstruction reads a received state)
  std::vector<unsigned char> beside_received;
  // per other rank that this one exchanges with: this rank's owned cells in its region (sent)
  // and its owned cells in this region (received), ascending
  struct Peer {
    int rank;
    std::vector<int> send, recv;
  };
  std::vector<Peer> peers;
  std::vector<int> owned_cells;         // ascending
  // A decomposition in a region's own numbers (local_region; the region may be empty): per cell
  // its index in the whole mesh; per boundary edge of the region's mesh (in edge order) its place
  // among the whole mesh's boundary edges (-1: a cut edge), and how many the whole mesh has.
  bool region_numbers = false;
  std::vector<int> global_cell, boundary_slot;
  int whole_boundary_edges = 0;
  bool distributed() const { return ranks > 1; }
  int owner_of_cell(int c) const;
};

// The rings a stage's update of an owned cell depends on, for a step of `stages` stages: the
// cell's reconstruction, its edges' fluxes and its neighbours' draining factors read three
// rings; whether a cell within those is in the active set depends on the seeds within `stages`
// rings of it, and a seed (material not frozen) on the state within 2 stages rings of it.
inline int halo_depth_for(int stages) { return 3 + 3 * stages; }
inline int seed_depth_for(int stages) { return 3 + stages; }

// Rank `rank` of `ranks`. Deterministic for a mesh, rank count and weights (METIS seeded).
// block_weights: per block, its expected cost (empty: its cells). previous_owner (a
// repartition's; empty: none): the parts are numbered so that each keeps as many of its rank's
// blocks as it can (relabel_parts), which keeps the cells that change owner few.
Decomposition decompose(const Mesh& mesh, int ranks, int rank, int stages, const std::vector<int>& block_weights = {},
                        const std::vector<int>& previous_owner = {});

// Rank `rank`'s part of the partition block_owner (decompose's second part).
Decomposition decomposition_of(const Mesh& mesh, std::vector<int> block_owner, int ranks, int rank, int stages);

// The parts of owner renumbered to overlap previous most: the pairs (new part, old rank) by
// the blocks they share, most first, each part and rank matched once (greedy); a part without
// a match takes the lowest rank left. The same on every rank.
std::vector<int> relabel_parts(const std::vector<int>& owner, const std::vector<int>& previous, int ranks);

// This rank's region as a mesh of its own, and its decomposition in that mesh's numbers: what
// the rank's solver computes on (docs/distributed.md). The region's cells keep their order
// (sub_mesh), its cut edges are a boundary named region_rim (a wall for the solver: no owned cell
// reads across it), every mark and peer list is in local numbers.
inline constexpr const char* region_rim = "granfv:region_rim";
struct LocalRegion {
  SubMesh part;
  Decomposition decomposition;
  // per block of the whole mesh: where this rank owns it, the local index of its first cell (its
  // cells follow in order: the region keeps the whole mesh's order), else -1
  std::vector<int> owned_block_first;
  // whole-mesh cell c's local index where this rank owns it, else -1
  int owned_local(int c) const {
    const int first = owned_block_first[c / ActiveSet::block_cells];
    return first < 0 ? -1 : first + c % ActiveSet::block_cells;
  }
};
LocalRegion local_region(const Mesh& mesh, const Decomposition& whole);
// A region as one message (into bytes, its memory kept), and back (a distributed run's root
// sends each rank its own)
void region_bytes(const LocalRegion& region, std::string& bytes);
LocalRegion region_from_bytes(const std::string& bytes);

// The owner of every block (the first part of decompose(): the same on every rank).
std::vector<int> partition_blocks(const Mesh& mesh, int ranks, const std::vector<int>& block_weights = {});

}  // namespace granfv
