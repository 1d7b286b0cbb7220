// The active set (docs/scheme.md, "The active set"): the cells and edges a step computes. It is built once
// per step for all its stages: the cells within `rings` (the stages) neighbours of a seed — a
// cell with material that is not a frozen film, or beside a boundary bringing material in — and
// the edges with a cell within rings - 1 of one on either side. Every other cell is dry with dry
// neighbours, or a frozen film, at every stage: its update gives back its state to the bit, so
// leaving it out changes no bit of the result.
//
// The build costs what the flow covers, not the mesh: cells go in blocks of block_cells
// consecutive ones; only the blocks that the cells within the step's rings of a block with
// material lie in (the candidates) are looked at, and every mark outside them is zero. The
// model decides which cells are seeds (the solver fills seeds() over the candidates' cells);
// the set knows only the mesh.
#pragma once
#include <array>
#include <cmath>
#include <vector>

#include "mesh/mesh.hpp"

namespace granfv {

class ActiveSet {
 public:
  static constexpr int block_cells = 64;

  // rings: the stages of a step; sources: the cells beside a boundary that brings material in
  ActiveSet(const Mesh& mesh, int rings, std::vector<int> sources);

  // Every cell and edge in (the lists are full exactly when every mark is set).
  void activate_all();
  // 1-2. The candidate blocks from the cells with material (mass[c] > 0): only the last
  // candidates can hold some (no update wrote a cell outside them), unless the state was set
  // from outside. Clears the marks of blocks that are no longer candidates.
  void find_candidates(const double* mass, bool from_outside);
  const std::vector<int>& candidates() const { return candidates_; }
  std::pair<int, int> cells_of(int block) const {
    return {block * block_cells, std::min(n_, (block + 1) * block_cells)};
  }
  // 3. Per cell, written by the solver over the candidates' cells: 1 for a cell with material
  // (a frozen film not counted when freezing).
  unsigned char* seeds() { return ring_.data(); }
  // 4. The marks from the seeds: with freezing, the films whose 2 rings neighbours are films at
  // rest or dry are left out, and the shortest step their edges allow (film_dt_bound per cell)
  // is kept as frozen_dt_bound(); then the rings and the edge marks.
  void grow(const double* mass, bool freezing, const std::vector<double>& film_dt_bound);
  // 5. The lists from the marks. Before it, cells() and edges() are still the last build's: the
  // ones not marked now are leaving the set.
  void make_lists();

  // A distributed run's rank (solver/decomposition.hpp): seeds only where mask is 1 (the cells
  // its owned cells depend on), and the blocks given scanned for material at every build (the
  // received cells': their material comes from outside). Both per cell / block, kept by pointer.
  void restrict_seeds(const std::vector<unsigned char>& mask) { seedable_ = mask.data(); }
  void watch_blocks(std::vector<int> blocks);

  const std::vector<int>& cells() const { return cells_; }
  const std::vector<int>& edges() const { return edges_; }
  bool cell_in(int c) const { return cell_mark_[c] != 0; }
  bool edge_in(int e) const { return edge_mark_[e] != 0; }
  // the time step the edges of the frozen films left out allow at least (their largest wave
  // speed is bounded by their depths); a step longer than this is taken again without freezing
  double frozen_dt_bound() const { return frozen_dt_bound_; }
  void reset_frozen_bound() { frozen_dt_bound_ = INFINITY; }

 private:
  void add_reach(int block);
  void dilate(const unsigned char* from, unsigned char* to);

  const Mesh& mesh_;
  int n_, n_edges_, n_blocks_, rings_;
  std::vector<int> cells_, edges_;
  // the marks have one more entry, n, always zero: the neighbour across a boundary edge
  std::vector<unsigned char> cell_mark_, edge_mark_, ring_, ring2_;  // ring_, ring2_: inner rings
  std::vector<std::array<int, 3>> ring_neighbours_;  // cell_neighbors with n for none
  std::vector<int> block_reach_start_, block_reach_;  // per block: the blocks of the cells within `rings` neighbours of its cells
  std::vector<int> block_edges_start_, block_edges_;  // per block: the edges whose left cell is in it
  std::vector<int> sources_;            // cells beside a boundary that brings material in
  std::vector<int> candidates_;         // the candidate blocks of the last build, ascending
  std::vector<int> next_candidates_, scan_;  // the build's work lists (kept: no allocation per step)
  std::vector<unsigned char> block_material_, block_candidate_;
  std::vector<int> block_count_;        // the build's per-candidate counts of cells and edges, summed
  double frozen_dt_bound_ = INFINITY;
  const unsigned char* seedable_ = nullptr;  // null: everywhere
  std::vector<int> watched_;                 // ascending
};

}  // namespace granfv
