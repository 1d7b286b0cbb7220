// Partitions of the mesh for distributed runs (docs/distributed.md): METIS's k-way partition of
// the cells' dual graph (cells adjacent across an edge), weighted by each cell's expected cost,
// and the quality figures a distributed step depends on.
#pragma once
#include <vector>

#include "mesh/mesh.hpp"

namespace granfv {

struct Partition {
  int parts = 1;
  std::vector<int> part;        // per cell: its part, 0..parts-1
  long edge_cut = 0;            // interior edges whose cells lie in different parts (METIS's objective)
  long interior_edges = 0;
  // the halo: per part, the cells of other parts within `depth` neighbours of its own (the ghosts
  // a part needs for a stencil that deep), summed over the parts
  long halo_cells_depth1 = 0, halo_cells_depth2 = 0;
  int neighbours_max = 0;       // the most parts one part exchanges with (messages per exchange)
  double imbalance = 1.0;       // the largest part's weight over the mean
};

// METIS_PartGraphKway (seeded) of a graph in CSR form (a vertex's neighbours are
// adjacency[offsets[v] .. offsets[v + 1])), the vertices and edges weighted (empty: all 1):
// each vertex's part.
std::vector<int> partition_graph(const std::vector<int>& offsets, const std::vector<int>& adjacency,
                                 const std::vector<int>& vertex_weights, const std::vector<int>& edge_weights, int parts);

// METIS_PartGraphKway of the dual graph into `parts` (1: every cell in part 0); weights per cell
// (empty: all 1). Deterministic for a mesh, weights and part count (METIS seeded).
Partition partition_mesh(const Mesh& mesh, int parts, const std::vector<int>& weights = {});

}  // namespace granfv
