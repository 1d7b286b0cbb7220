// The mesh as the scheme reads it (docs/scheme.md): the per-cell records the reconstruction, the
// fluxes and the update read, the edges' quadrature and step radii, and the slope at every cell
// and edge point, on the chute or on a plan-view terrain. Built once per solver from the mesh, the
// chute and the scheme's options; nothing in it depends on the flow or on the model, but for the
// size of an edge point's record, which places the points' slots.
#pragma once
#include <array>
#include <vector>

#include "chute/profile.hpp"
#include "mesh/mesh.hpp"
#include "scheme/boundaries.hpp"
#include "scheme/limiter.hpp"
#include "scheme/options.hpp"

namespace granfv {

// What the reconstruction reads of a cell.
struct CellGeometry {
  double vx[3], vy[3], vb[3];     // vertex offsets from the centroid, vertex beds
  double lnx[3], lny[3];          // outward normal times length / area of local edge i (vertices i, i+1)
  double cos_zeta;                // the gravity factor (a terrain's c²)
  int slot[3];                    // this side's first point in the edge points' records
  unsigned char side[3];          // 0: the cell is the edge's left cell
};
// What the draining and the update read of a cell (one cache line).
struct alignas(64) CellFaces {
  double signed_len[3];           // length of local edge i; negative where the cell is its right cell
  double area, inv_area;
  int edge[3], nb[3];             // edge id; neighbour (-1: boundary)
};
// What a cell's surface level needs (the update's primitives read it: kept apart from the larger
// records).
struct CellBed {
  double bed;                     // the bed at the centroid
  double partial_below;           // a cell thinner than this is partially flooded (-inf: never)
};

struct SchemeGeometry {
  // record_size: the doubles of an edge point's record (the model's primitives and fraction).
  // conditions: one per mesh boundary name (a terrain's ghosts past an outflow edge).
  SchemeGeometry(const Mesh& mesh, const ChuteProfile& chute, const SchemeOptions& options, int record_size,
                 const std::vector<BoundaryCondition>& conditions);
  // slope points into terrain: moved (a vector's move keeps its buffer), not copied
  SchemeGeometry(SchemeGeometry&&) = default;
  SchemeGeometry(const SchemeGeometry&) = delete;
  SchemeGeometry& operator=(const SchemeGeometry&) = delete;

  int gauss_points;                              // per edge: 1 or 2
  std::array<double, 2> gauss_t{}, gauss_w{};    // their places along the edge, weights
  std::vector<CellGeometry> cells;
  std::vector<CellBed> bed;
  std::vector<CellFaces> faces;
  std::vector<LeastSquaresStencil> least_squares;  // per cell (Barth–Jespersen, none)
  std::vector<PlaneStencil> planes;                // per cell (minmod, the partially flooded cells)
  std::vector<SlopeGeometry> slope;                // per cell at the centroid
  std::vector<double> gp_cos;                      // per edge and Gauss point: the gravity factor
  std::vector<double> edge_cfl_radius;             // per edge: cfl * the smaller inradius of its cells
  std::vector<std::array<double, 3>> sorted_bed;   // per cell: vertex beds sorted
  std::vector<int> boundary_edges;
  std::vector<TerrainSlope> terrain;               // per cell; empty on the chute
  // per cell and local edge: the bed's rise from the cell to its centroid mirrored across an
  // outflow edge, on the cell's linear bed (0 elsewhere); empty on the chute, whose ghosts across
  // any boundary stand on the cell's own bed
  std::vector<double> outflow_rise;

 private:
  void set_up_cells(const Mesh& mesh, const SchemeOptions& options, int record_size);
  void set_up_terrain(const Mesh& mesh, const std::vector<BoundaryCondition>& conditions);
};

}  // namespace granfv
