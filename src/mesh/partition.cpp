#include "mesh/partition.hpp"

#include <metis.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

namespace granfv {

std::vector<int> partition_graph(const std::vector<int>& offsets, const std::vector<int>& adjacency,
                                 const std::vector<int>& vertex_weights, const std::vector<int>& edge_weights, int parts) {
  const int n = static_cast<int>(offsets.size()) - 1;
  std::vector<int> part(n, 0);
  if (parts <= 1) return part;
  std::vector<idx_t> xadj(offsets.begin(), offsets.end()), adjncy(adjacency.begin(), adjacency.end());
  std::vector<idx_t> vwgt(vertex_weights.begin(), vertex_weights.end()), adjwgt(edge_weights.begin(), edge_weights.end());
  idx_t nv = n, ncon = 1, np = parts, objval = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 1;
  options[METIS_OPTION_NUMBERING] = 0;
  std::vector<idx_t> result(n);
  const int status = METIS_PartGraphKway(&nv, &ncon, xadj.data(), adjncy.data(), vwgt.empty() ? nullptr : vwgt.data(), nullptr,
                                         adjwgt.empty() ? nullptr : adjwgt.data(), &np, nullptr, nullptr, options, &objval,
                                         result.data());
  if (status != METIS_OK) throw std::runtime_error("METIS_PartGraphKway failed (status " + std::to_string(status) + ")");
  for (int v = 0; v < n; ++v) part[v] = static_cast<int>(result[v]);
  return part;
}

Partition partition_mesh(const Mesh& mesh, int parts, const std::vector<int>& weights) {
  const int n = mesh.n_cells;
  if (parts < 1 || parts > n) throw std::invalid_argument("partition_mesh: parts must lie in [1, cells]");
  Partition p;
  p.parts = parts;
  // the dual graph in CSR: a cell's neighbours across its edges
  std::vector<int> xadj(n + 1, 0), adjncy;
  adjncy.reserve(3 * static_cast<std::size_t>(n));
  for (int c = 0; c < n; ++c) {
    for (int nb : mesh.cell_neighbors[c])
      if (nb >= 0) adjncy.push_back(nb);
    xadj[c + 1] = static_cast<int>(adjncy.size());
  }
  p.part = partition_graph(xadj, adjncy, weights, {}, parts);
  // the quality figures
  std::vector<double> load(parts, 0.0);
  for (int c = 0; c < n; ++c) load[p.part[c]] += weights.empty() ? 1.0 : weights[c];
  double total = 0.0, largest = 0.0;
  for (double l : load) total += l, largest = std::max(largest, l);
  p.imbalance = largest / (total / parts);
  for (int e = 0; e < mesh.n_edges; ++e) {
    const int a = mesh.edge_cells[e][0], b = mesh.edge_cells[e][1];
    if (b < 0) continue;
    ++p.interior_edges;
    if (p.part[a] != p.part[b]) ++p.edge_cut;
  }
  // ghosts: cells of another part within 1 and 2 neighbours of a part's cells, counted per part
  std::vector<int> seen1(n, -1), seen2(n, -1);
  std::vector<std::vector<int>> cells_of(parts);
  for (int c = 0; c < n; ++c) cells_of[p.part[c]].push_back(c);
  for (int q = 0; q < parts; ++q) {
    std::vector<int> ring1;
    std::set<int> partners;
    for (int c : cells_of[q])
      for (int nb : mesh.cell_neighbors[c])
        if (nb >= 0 && p.part[nb] != q && seen1[nb] != q) seen1[nb] = q, ring1.push_back(nb), partners.insert(p.part[nb]);
    p.halo_cells_depth1 += static_cast<long>(ring1.size());
    long ring2 = 0;
    for (int c : ring1) seen2[c] = q;
    for (int c : ring1)
      for (int nb : mesh.cell_neighbors[c])
        if (nb >= 0 && p.part[nb] != q && seen1[nb] != q && seen2[nb] != q) seen2[nb] = q, ++ring2, partners.insert(p.part[nb]);
    p.halo_cells_depth2 += static_cast<long>(ring1.size()) + ring2;
    p.neighbours_max = std::max(p.neighbours_max, static_cast<int>(partners.size()));
  }
  return p;
}

}  // namespace granfv
