// The solver's parts for a plan-view terrain (docs/terrain.md, "The equations"): the pressure in
// the bed's plane, the flow's bending into a cell, and the model's implicit step with its load
// (the cells' slopes and the ghosts' bed past an outflow edge: solver/geometry.cpp).
// ghost() writes G for every boundary kind (scheme/boundaries.hpp); GCC cannot see that a kind
// is always one of the list
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "models/registry.hpp"
#include "scheme/central_upwind.hpp"
#include "scheme/wet_dry.hpp"
#include "solver/solver.hpp"
#include "solver/solver_inline.hpp"

namespace granfv {

template <FlowModel Model>
void Solver<Model>::add_terrain_pressure(const int* edges, int count) {
  // The pressure on a terrain acts in the bed's plane: the flux's pressure p n (an isotropic
  // p = g c² h²/2 in plan, compute_fluxes_at) becomes p (I - c² grad b grad b^T) n, weaker by c²
  // along the fall line (there g c⁴ h²/2: the chute's g cos h_n²/2 in the column's plan depth),
  // unchanged across it. The waves' speeds stay the isotropic ones, an upper bound.
  const bool rest_preserving = options_.rest_preserving;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < count; ++k) {
    const int e = edges[k];
    double share = 0.0;
    for (int g = 0; g < geo_.gauss_points; ++g) {
      const double* left = &pts_[((static_cast<std::size_t>(e) * 2) * geo_.gauss_points + g) * NQ];
      const double* right = &pts_[((static_cast<std::size_t>(e) * 2 + 1) * geo_.gauss_points + g) * NQ];
      double G[NP];
      if (mesh_.edge_cells[e][1] < 0) {
        ghost(left, e, G);
        right = G;
      }
      const double p = central_upwind_pressure(model_, left, right, mesh_.edge_nx[e], mesh_.edge_ny[e],
                                               geo_.gp_cos[static_cast<std::size_t>(e) * geo_.gauss_points + g], rest_preserving);
      share += (geo_.gauss_points == 1 ? 1.0 : geo_.gauss_w[g]) * p;
    }
    // the edge's direction m - n = -c² (grad b . n) grad b: the mean of its two cells' own, each
    // with its c² = 1 / (1 + |grad b|²), so a mean of two tangent projectors, whose eigenvalues
    // lie in [0, 1]. (The mean gradient's projector is the plane of neither cell: between an
    // incline and a wall it turns the pressure along the edge, and films on a dam's top beside
    // its walls reached 40 m/s; with the cells' mean c² in it, its eigenvalue along the
    // gradient fell to -20, a pressure that pulls. docs/terrain.md.)
    const int l = mesh_.edge_cells[e][0], r = mesh_.edge_cells[e][1] >= 0 ? mesh_.edge_cells[e][1] : l;
    const auto& gl = mesh_.cell_bed_gradient[l];
    const auto& gr = mesh_.cell_bed_gradient[r];
    const double nx = mesh_.edge_nx[e], ny = mesh_.edge_ny[e];
    const double turn_l = -geo_.slope[l].cos_zeta * (gl[0] * nx + gl[1] * ny);  // (cos_zeta: c² on a terrain)
    const double turn_r = -geo_.slope[r].cos_zeta * (gr[0] * nx + gr[1] * ny);
    flux_[static_cast<std::size_t>(e) * NC + Model::momentum_x] += share * 0.5 * (turn_l * gl[0] + turn_r * gr[0]);
    flux_[static_cast<std::size_t>(e) * NC + Model::momentum_y] += share * 0.5 * (turn_l * gl[1] + turn_r * gr[1]);
  }
}

template <FlowModel Model>
template <class Visit>
void Solver<Model>::for_each_inflow(int c, Visit&& visit) const {
  // what flows into cell c over the stage from a neighbour: its mass flux through the edge,
  // applied, times the edge's length, the neighbour's bed gradient and its primitives (h, u, v, ...)
  const CellFaces& faces = geo_.faces[c];
  for (int i = 0; i < 3; ++i) {
    const int nb = faces.nb[i];
    if (nb < 0) continue;
    const double mass_flux = flux_[static_cast<std::size_t>(faces.edge[i]) * NC];
    const double out = applied_length(c, faces, i, mass_flux) * mass_flux;
    if (!(out < 0.0)) continue;
    visit(-out, mesh_.cell_bed_gradient[nb], &cell_[static_cast<std::size_t>(nb) * NS]);
  }
}

template <FlowModel Model>
double Solver<Model>::inflow_bending(int c) const {
  // The flow's bending on a plan-view terrain (docs/terrain.md), h V^T Hess(b) V of the cell on
  // the piecewise linear bed: what flows in over the stage from a cell of another slope, per unit
  // area, times the jump of its rise, (grad b_c - grad b_upwind) . V_upwind. It loads the bed,
  // and its reaction projects the inflow's 3-D velocity onto the cell's plane
  // (terrain_bed_reaction). A boundary edge's outside continues the cell's slope.
  const auto& gc = mesh_.cell_bed_gradient[c];
  double bending = 0.0;
  for_each_inflow(c, [&](double inflow, const std::array<double, 2>& gn, const double* upwind) {
    bending += inflow * ((gc[0] - gn[0]) * upwind[1] + (gc[1] - gn[1]) * upwind[2]);
  });
  return bending * geo_.faces[c].inv_area;
}

template <FlowModel Model>
void Solver<Model>::terrain_bed_reaction(int c, double* T) const {
  // The model's reaction to the bending (DryModel::terrain_source), -c² B grad b_c, projects the
  // inflow's 3-D velocity onto the cell's plane, its part normal to the plane lost; and the
  // projection's turn: a kink of the piecewise linear bed stands for a curved bed, on which the
  // flow turns without losing speed (the normal force does no work), so the projected inflow is
  // brought back to its 3-D speed along its new direction (for turns up to kink_turn_limit; a
  // sharper kink, a wall, gives back what a turn of that limit would). docs/terrain.md.
  if constexpr (Model::runs_on_terrain) {
    constexpr double kink_turn_limit = 30.0 * M_PI / 180.0;
    const double least_cos2 = std::cos(kink_turn_limit) * std::cos(kink_turn_limit);
    const auto& gc = mesh_.cell_bed_gradient[c];
    const double c2 = geo_.slope[c].cos_zeta;  // c² on a terrain
    double bending = 0.0, tx = 0.0, ty = 0.0;
    for_each_inflow(c, [&](double inflow, const std::array<double, 2>& gn, const double* upwind) {
      const double vx = upwind[1], vy = upwind[2];
      const double jump = (gc[0] - gn[0]) * vx + (gc[1] - gn[1]) * vy;  // -(u3 . n_c) / c
      bending += inflow * jump;
      const double rise = gn[0] * vx + gn[1] * vy;
      const double speed2 = vx * vx + vy * vy + rise * rise;  // |u3|² of the inflow
      const double kept2 = std::max(speed2 - c2 * jump * jump, least_cos2 * speed2);  // after the projection
      if (!(kept2 > 0.0)) return;
      const double factor = std::sqrt(speed2 / kept2) - 1.0;
      tx += inflow * factor * (vx - c2 * jump * gc[0]);  // the projected velocity's plan part
      ty += inflow * factor * (vy - c2 * jump * gc[1]);
    });
    const double inv_area = geo_.faces[c].inv_area;
    model_.terrain_source(geo_.slope[c], bending * inv_area, T);
    T[0] += tx * inv_area;
    T[1] += ty * inv_area;
  }
}

template <FlowModel Model>
void Solver<Model>::terrain_implicit_step(int c, double* Uc, const double* Us, double tau) const {
  // the model's step with the bed's load of the flow's bending (docs/terrain.md)
  if constexpr (Model::runs_on_terrain) model_.terrain_implicit_step(Uc, Us, *geo_.slope[c].terrain, inflow_bending(c), tau);
}

#define GRANFV_INSTANTIATE(M) \
  template void Solver<M>::add_terrain_pressure(const int*, int); \
  template double Solver<M>::inflow_bending(int) const; \
  template void Solver<M>::terrain_bed_reaction(int, double*) const; \
  template void Solver<M>::terrain_implicit_step(int, double*, const double*, double) const;
GRANFV_EACH_MODEL(GRANFV_INSTANTIATE)
#undef GRANFV_INSTANTIATE

}  // namespace granfv
