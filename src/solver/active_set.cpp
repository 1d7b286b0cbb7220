#include "solver/active_set.hpp"

#include <algorithm>
#include <iterator>
#include <numeric>

namespace granfv {

ActiveSet::ActiveSet(const Mesh& mesh, int rings, std::vector<int> sources)
    : mesh_(mesh), n_(mesh.n_cells), n_edges_(mesh.n_edges), rings_(rings), sources_(std::move(sources)) {
  const int n = n_;
  cell_mark_.assign(n + 1, 0);
  ring_.assign(n + 1, 0);
  ring2_.assign(n + 1, 0);
  ring_neighbours_.resize(n);
  for (int c = 0; c < n; ++c)
    for (int i = 0; i < 3; ++i) ring_neighbours_[c][i] = mesh_.cell_neighbors[c][i] >= 0 ? mesh_.cell_neighbors[c][i] : n;
  edge_mark_.assign(n_edges_, 0);
  // which blocks the cells within one neighbour per stage of each block's cells lie in
  n_blocks_ = (n + block_cells - 1) / block_cells;
  block_reach_start_.assign(1, 0);
  {
    std::vector<int> seen(n, -1), frontier, further, near;
    for (int b = 0; b < n_blocks_; ++b) {
      frontier.clear();
      near.assign(1, b);
      for (int c = b * block_cells; c < std::min(n, (b + 1) * block_cells); ++c) seen[c] = b, frontier.push_back(c);
      for (int r = 0; r < rings_; ++r) {
        further.clear();
        for (int c : frontier)
          for (int nb : mesh_.cell_neighbors[c])
            if (nb >= 0 && seen[nb] != b) seen[nb] = b, further.push_back(nb), near.push_back(nb / block_cells);
        frontier.swap(further);
      }
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
      block_reach_.insert(block_reach_.end(), near.begin(), near.end());
      block_reach_start_.push_back(static_cast<int>(block_reach_.size()));
    }
  }
  block_edges_start_.assign(n_blocks_ + 1, 0);
  for (int e = 0; e < n_edges_; ++e) ++block_edges_start_[mesh_.edge_cells[e][0] / block_cells + 1];
  for (int b = 0; b < n_blocks_; ++b) block_edges_start_[b + 1] += block_edges_start_[b];
  block_edges_.resize(n_edges_);
  {
    std::vector<int> fill(block_edges_start_.begin(), block_edges_start_.end() - 1);
    for (int e = 0; e < n_edges_; ++e) block_edges_[fill[mesh_.edge_cells[e][0] / block_cells]++] = e;
  }
  std::sort(sources_.begin(), sources_.end());
  sources_.erase(std::unique(sources_.begin(), sources_.end()), sources_.end());
  block_material_.assign(n_blocks_, 0);
  block_candidate_.assign(n_blocks_, 0);
  block_count_.assign(2 * static_cast<std::size_t>(n_blocks_) + 2, 0);
}

void ActiveSet::watch_blocks(std::vector<int> blocks) {
  std::sort(blocks.begin(), blocks.end());
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  watched_ = std::move(blocks);
}

void ActiveSet::activate_all() {
  if (static_cast<int>(cells_.size()) == n_ && static_cast<int>(edges_.size()) == n_edges_) return;
  candidates_.resize(n_blocks_);
  std::iota(candidates_.begin(), candidates_.end(), 0);
  cells_.resize(n_);
  edges_.resize(n_edges_);
  std::iota(cells_.begin(), cells_.end(), 0);
  std::iota(edges_.begin(), edges_.end(), 0);
  std::fill(cell_mark_.begin(), cell_mark_.end() - 1, 1);  // the last: the outside, never in
  std::fill(edge_mark_.begin(), edge_mark_.end(), 1);
}

void ActiveSet::add_reach(int b) {
  for (int j = block_reach_start_[b]; j < block_reach_start_[b + 1]; ++j)
    if (const int near = block_reach_[j]; !block_candidate_[near]) block_candidate_[near] = 1, next_candidates_.push_back(near);
}

void ActiveSet::find_candidates(const double* mass, bool from_outside) {
  // 1. the blocks holding material
  scan_.clear();
  if (from_outside)
    for (int b = 0; b < n_blocks_; ++b) scan_.push_back(b);
  else if (watched_.empty())
    scan_ = candidates_;
  else
    std::set_union(candidates_.begin(), candidates_.end(), watched_.begin(), watched_.end(), std::back_inserter(scan_));
  const int ns = static_cast<int>(scan_.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < ns; ++k) {
    const auto [first, last] = cells_of(scan_[k]);
    bool any = false;
    for (int c = first; c < last; ++c) any |= mass[c] > 0.0;
    block_material_[scan_[k]] = any;
  }
  // 2. the candidates: the blocks that cells within `rings` neighbours of a block with material
  // lie in
  for (int b : candidates_) block_candidate_[b] = 0;
  next_candidates_.clear();
  for (int b : scan_)
    if (block_material_[b]) add_reach(b), block_material_[b] = 0;
  for (int c : sources_) add_reach(c / block_cells);
  std::sort(next_candidates_.begin(), next_candidates_.end());
  // the marks of blocks no longer candidates are cleared: every mark outside the candidates is zero
  for (int b : candidates_) {
    if (block_candidate_[b]) continue;
    const auto [first, last] = cells_of(b);
    for (unsigned char* mark : {ring_.data(), ring2_.data(), cell_mark_.data()}) std::fill(mark + first, mark + last, 0);
    for (int j = block_edges_start_[b]; j < block_edges_start_[b + 1]; ++j) edge_mark_[block_edges_[j]] = 0;
  }
  candidates_.swap(next_candidates_);
}

void ActiveSet::dilate(const unsigned char* from, unsigned char* to) {
  const int nc = static_cast<int>(candidates_.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nc; ++k) {
    const auto [first, last] = cells_of(candidates_[k]);
    // a block all in stays all in (most blocks inside the flow)
    if (std::all_of(from + first, from + last, [](unsigned char m) { return m != 0; })) {
      std::fill(to + first, to + last, 1);
      continue;
    }
    for (int c = first; c < last; ++c) {
      const auto& nb = ring_neighbours_[c];
      to[c] = from[c] | from[nb[0]] | from[nb[1]] | from[nb[2]];
    }
  }
}

void ActiveSet::grow(const double* mass, bool freezing, const std::vector<double>& film_dt_bound) {
  // Freezing: a film (thinner than the dry depth) at rest keeps its state in a stage if its edges
  // pass no mass, which the rest-preserving flux gives where the edge points on both sides are at
  // rest, so wherever the cells within two neighbours are films at rest or dry. Over a step of S
  // stages then, the films whose 2 S neighbours are all films at rest or dry (frozen) do not
  // change, and the seeds are the material within 2 S neighbours of a live cell (material that
  // is not a film at rest). Every ring is built by gathers from the one before, over the
  // candidates' cells (a path of 2 S neighbours between two cells with material stays within S
  // of one of them, so inside the candidates): every mark is written by one thread.
  const int nc = static_cast<int>(candidates_.size());
  unsigned char* inner = ring_.data();
  unsigned char* other = ring2_.data();
  if (freezing) {
    for (int c : sources_) inner[c] = 1;
    for (int r = 0; r < 2 * rings_; ++r) {
      dilate(inner, other);
      std::swap(inner, other);
    }
    // the seeds; and the shortest step the frozen films' edges allow
    double bound = INFINITY;
#pragma omp parallel for schedule(static) reduction(min : bound)
    for (int k = 0; k < nc; ++k) {
      const auto [first, last] = cells_of(candidates_[k]);
      for (int c = first; c < last; ++c) {
        const bool material = mass[c] > 0.0;
        other[c] = inner[c] & material & (!seedable_ || seedable_[c]);
        if (material && !inner[c]) bound = std::min(bound, film_dt_bound[c]);
      }
    }
    frozen_dt_bound_ = bound;
    std::swap(inner, other);
  } else if (seedable_) {
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nc; ++k) {
      const auto [first, last] = cells_of(candidates_[k]);
      for (int c = first; c < last; ++c) inner[c] &= seedable_[c];
    }
  }
  for (int c : sources_)
    if (!seedable_ || seedable_[c]) inner[c] = 1;
  // the rings around the seeds; the edges from the ring inside the last
  for (int r = 1; r <= rings_; ++r) {
    unsigned char* next = r == rings_ ? cell_mark_.data() : other;
    if (r == rings_) {
#pragma omp parallel for schedule(static)
      for (int k = 0; k < nc; ++k) {
        const int b = candidates_[k];
        for (int j = block_edges_start_[b]; j < block_edges_start_[b + 1]; ++j) {
          const int e = block_edges_[j], right = mesh_.edge_cells[e][1];
          edge_mark_[e] = inner[mesh_.edge_cells[e][0]] | (right >= 0 && inner[right]);
        }
      }
    }
    dilate(inner, next);
    other = inner;
    inner = next;
  }
}

void ActiveSet::make_lists() {
  // in the candidates' order: each block's count, their running sums, then the entries
  const int nc = static_cast<int>(candidates_.size());
  int* count = block_count_.data();  // cells of candidate k at count[2 k + 2], edges at count[2 k + 3]
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nc; ++k) {
    const auto [first, last] = cells_of(candidates_[k]);
    int cells = 0, edges = 0;
    for (int c = first; c < last; ++c) cells += cell_mark_[c];
    for (int j = block_edges_start_[candidates_[k]]; j < block_edges_start_[candidates_[k] + 1]; ++j) edges += edge_mark_[block_edges_[j]];
    count[2 * k + 2] = cells, count[2 * k + 3] = edges;
  }
  for (int k = 0; k < nc; ++k) count[2 * k + 2] += count[2 * k], count[2 * k + 3] += count[2 * k + 1];
  cells_.resize(count[2 * nc]);
  edges_.resize(count[2 * nc + 1]);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nc; ++k) {
    const auto [first, last] = cells_of(candidates_[k]);
    int* cell_out = cells_.data() + count[2 * k];
    for (int c = first; c < last; ++c)
      if (cell_mark_[c]) *cell_out++ = c;
    int* edge_out = edges_.data() + count[2 * k + 1];
    for (int j = block_edges_start_[candidates_[k]]; j < block_edges_start_[candidates_[k] + 1]; ++j)
      if (edge_mark_[block_edges_[j]]) *edge_out++ = block_edges_[j];
  }
}

}  // namespace granfv
