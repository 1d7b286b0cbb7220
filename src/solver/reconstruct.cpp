// The reconstruction (docs/scheme.md steps 2-3): ghost states at boundary edges, the limited
// gradients, the edge-point states with positivity and partially flooded cells, the bed source.
#include "solver/solver.hpp"

// ghost() writes G for every boundary kind (scheme/boundaries.hpp); GCC cannot see that a kind
// is always one of the list
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/batch.hpp"
#include "common/error.hpp"
#include "models/registry.hpp"
#include "scheme/central_upwind.hpp"
#include "scheme/limiter.hpp"
#include "scheme/wet_dry.hpp"
#include "solver/solver_inline.hpp"

namespace granfv {

using namespace solver_detail;

template <FlowModel Model>
void Solver<Model>::reconstruct(const int* cells, int count) {
  // one kernel per combination of the options it branches on, chosen once per call
  if (options_.order < 2) {
    if (geo_.gauss_points == 1) reconstruct_cells<1, false, Limiter::none>(cells, count);
    else reconstruct_cells<2, false, Limiter::none>(cells, count);
    return;
  }
  switch (options_.limiter) {
    case Limiter::minmod:
      if (geo_.gauss_points == 1) reconstruct_cells<1, true, Limiter::minmod>(cells, count);
      else reconstruct_cells<2, true, Limiter::minmod>(cells, count);
      break;
    case Limiter::barth_jespersen:
      if (geo_.gauss_points == 1) reconstruct_cells<1, true, Limiter::barth_jespersen>(cells, count);
      else reconstruct_cells<2, true, Limiter::barth_jespersen>(cells, count);
      break;
    case Limiter::none:
      if (geo_.gauss_points == 1) reconstruct_cells<1, true, Limiter::none>(cells, count);
      else reconstruct_cells<2, true, Limiter::none>(cells, count);
      break;
  }
}

template <FlowModel Model>
template <int NGP, bool SECOND, Limiter LIMITER>
void Solver<Model>::reconstruct_cells(const int* cells, int count) {
  constexpr int NPTS = 3 * NGP;
  // the gradients' four lanes: entries first_lane.. of a cell's record (primitives, surface)
  constexpr int first_lane = NP - 3, surface = 3;
  static_assert(NP == 3 || NP == 4,
                "the gradients take four lanes: h, u, v and the surface (3 primitives) or u, v, the fourth primitive and "
                "the surface (4 primitives); a model with more primitives needs a wider layout here");
  using Mask = long long __attribute__((vector_size(32)));
  const Mask gradient_lanes = {first_lane == 0 ? 0 : -1, -1, -1, -1}, surface_lane = {0, 0, 0, -1};
  auto load_lanes = [](const double* from) {
    Lanes l;
    std::memcpy(&l, from, sizeof l);
    return l;
  };
  // the limiter's gradients of the four lanes from the neighbour differences d
  auto limited_gradients = [this](int c, const Lanes* d, const double* px, const double* py, Lanes& gx, Lanes& gy) {
    if constexpr (LIMITER == Limiter::minmod) {
      for (int v = 0; v < 4; ++v) {
        const double df[3] = {d[0][v], d[1][v], d[2][v]};
        minmod_gradient(geo_.planes[c], df, gx[v], gy[v]);
      }
    } else {
      least_squares_gradients(geo_.least_squares[c], d, gx, gy);
    }
    if constexpr (LIMITER != Limiter::none) clip_gradients<NPTS>(d, px, py, gx, gy);
  };
  const int na = count;
  const double gt[2] = {geo_.gauss_t[0], geo_.gauss_t[1]}, gauss_weight[2] = {geo_.gauss_w[0], geo_.gauss_w[1]};
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k) {
    const int c = cells[k];
    if constexpr (SECOND) {
      // the neighbours' primitives are the loads this loop waits for: ask for a later cell's early
      if (k + prefetch_distance < na) {
        const CellFaces& later = geo_.faces[cells[k + prefetch_distance]];
        for (int m = 0; m < 3; ++m)
          if (later.nb[m] >= 0) __builtin_prefetch(&cell_[static_cast<std::size_t>(later.nb[m]) * NS]);
      }
    }
    const CellGeometry& geo = geo_.cells[c];
    const CellFaces& faces = geo_.faces[c];
    const double* self = &cell_[static_cast<std::size_t>(c) * NS];
    double P[NP];
    for (int v = 0; v < NP; ++v) P[v] = self[v];
    const double h = P[0], wstar = self[NP];
    // edge points, in the cell's local orientation: edge i from vertex i to i+1, parameter s
    double s_of[3][NGP];
    double px[NPTS], py[NPTS];
    for (int i = 0; i < 3; ++i) {
      const int j = i == 2 ? 0 : i + 1;
      for (int g = 0; g < NGP; ++g) {
        const double s = NGP == 1 ? 0.5 : geo.side[i] == 0 ? gt[g] : 1.0 - gt[g];
        s_of[i][g] = s;
        px[i * NGP + g] = (1 - s) * geo.vx[i] + s * geo.vx[j];
        py[i * NGP + g] = (1 - s) * geo.vy[i] + s * geo.vy[j];
      }
    }
    // vertex values of h and the gradients of the other primitives
    double hv[3] = {h, h, h};
    Lanes grad_x{}, grad_y{};  // lanes as the records' from first_lane: the primitives 1.., the surface
    const Lanes mine = load_lanes(self + first_lane);
    double gwx = 0.0, gwy = 0.0;  // reconstructed surface gradient, for the bed source
    const bool wet = h > 0.0;
    const bool partial = h < geo_.bed[c].partial_below;
    // a partially flooded cell's surface: level + tilt . offset (flat: tilt 0, level w*)
    double level = wstar, tilt_x = 0.0, tilt_y = 0.0;
    // the surface w is reconstructed (order 1: constant, w = w*), so the depth at the edge points
    // follows the bed: the well-balanced first order of Kurganov & Petrova (2007) too
    if (wet) {
      double g0x = 0.0, g0y = 0.0;
      if constexpr (SECOND) {
        // neighbour minus cell, in the lanes of the cells' records from entry first_lane: the
        // primitives 1.. (primitive v in lane v - first_lane) and the surface w (lane 3); a
        // lane before primitive 1 (the dry depth's) is zero
        Lanes d[3];
        bool wet_nb[3];
        bool at_rest = P[1] == 0.0 && P[2] == 0.0;  // the cell and its wet neighbours
        for (int m = 0; m < 3; ++m) {
          const int nb = faces.nb[m];
          if (nb >= 0) {
            const double* other = &cell_[static_cast<std::size_t>(nb) * NS];
            const Lanes diff = load_lanes(other + first_lane) - mine;
            wet_nb[m] = other[0] > 0.0;
            at_rest = at_rest && (!wet_nb[m] || (other[1] == 0.0 && other[2] == 0.0));
            // beside a dry neighbour only the surface has a difference
            d[m] = (wet_nb[m] ? gradient_lanes : surface_lane) ? diff : Lanes{};
          } else {  // ghost state by the boundary kind
            double G[NP];
            ghost(P, faces.edge[m], G);
            wet_nb[m] = G[0] > 0.0;
            at_rest = at_rest && (!wet_nb[m] || (G[1] == 0.0 && G[2] == 0.0));
            d[m] = Lanes{};
            d[m][surface] = G[0] - h;
            // a terrain continues past an outflow boundary on the cell's slope (solver/geometry.cpp)
            if (!geo_.outflow_rise.empty()) d[m][surface] += geo_.outflow_rise[3 * static_cast<std::size_t>(c) + m];
            for (int v = 1; v < NP; ++v) d[m][v - first_lane] = G[v] - P[v];
          }
        }
        if (partial) {
          // Partially flooded (granfv's choice, docs/accuracy.md). At rest (the cell and its wet
          // neighbours without velocity) the surface is flat, as in Liu et al. (2018): the lake
          // at rest stays exact. In motion the velocity is constant and the surface tilted by the
          // plane through the wet neighbours (a dry neighbour's level is its bed, not a surface),
          // along the bed at most (tilt_along_bed). Kept flat in motion, the cell held its water
          // back and shorelines lagged: Thacker's relative L1 was 4x larger at 0.025 m.
          if (!at_rest) {
            const double dw[3] = {d[0][surface], d[1][surface], d[2][surface]};
            if (!gradient_from_some(geo_.planes[c], dw, wet_nb, g0x, g0y)) {  // three wet neighbours
              limited_gradients(c, d, px, py, grad_x, grad_y);
              g0x = grad_x[surface], g0y = grad_y[surface];
              grad_x = grad_y = Lanes{};
            }
            tilt_along_bed(g0x, g0y, mesh_.cell_bed_gradient[c][0], mesh_.cell_bed_gradient[c][1]);
          }
        } else {
          limited_gradients(c, d, px, py, grad_x, grad_y);
          g0x = grad_x[surface], g0y = grad_y[surface];
        }
      }
      if (partial) {
        // the tilt moves the water between the edge points; the bed source stays the flat
        // surface's (gw = 0, below)
        tilt_x = g0x, tilt_y = g0y;
        if (g0x != 0.0 || g0y != 0.0) level = tilted_level(h, geo.vb, geo.vx, geo.vy, g0x, g0y);
      } else {
        // depths at the vertices; where the surface would fall below the bed, move the plane so
        // the vertex depths stay >= 0 with the same mean (positivity, Bryson et al. 2011 sect. 2.2)
        double positive_sum = 0.0;
        bool negative = false;
        for (int i = 0; i < 3; ++i) {
          hv[i] = wstar + g0x * geo.vx[i] + g0y * geo.vy[i] - geo.vb[i];
          if (hv[i] < 0.0) negative = true;
          else positive_sum += hv[i];
        }
        if (negative) {
          const double scale = 3.0 * h / positive_sum;
          for (int i = 0; i < 3; ++i) hv[i] = hv[i] < 0.0 ? 0.0 : hv[i] * scale;
          // the surface gradient of the corrected plane: grad b + grad h, from barycentric gradients
          const double inv2a = 0.5 * faces.inv_area;
          double ghx = 0, ghy = 0;
          for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3, m = (i + 2) % 3;
            ghx += hv[i] * (geo.vy[j] - geo.vy[m]) * inv2a;
            ghy += hv[i] * (geo.vx[m] - geo.vx[j]) * inv2a;
          }
          gwx = mesh_.cell_bed_gradient[c][0] + ghx;
          gwy = mesh_.cell_bed_gradient[c][1] + ghy;
        } else {
          gwx = g0x, gwy = g0y;
        }
      }
    }
    // values at the edge points, and the well-balanced bed source
    //   -weight grad b = -weight grad w + grad(pressure)   (docs/scheme.md), cell average:
    //   (1/|T|) sum_edges l sum_g w_g p_c(h_g) n  -  weight(U_c) grad w_c
    // p_c(h_g): the pressure of the edge point's depth with the cell's other primitives and
    // cos zeta, so the source's coefficient is the cell's weight: it tends to -weight grad b.
    // With each point's own (its density, its cos zeta) it tended to that plus
    // (h²/2) grad(rho g cos zeta), which cancelled the same part of the flux divergence
    // (docs/scheme.md, "The equations discretised").
    double sbx = 0.0, sby = 0.0;
    double Pc[NP];  // the cell's primitives, the edge point's depth in Pc[0]
    for (int v = 0; v < NP; ++v) Pc[v] = P[v];
    double cell_fraction = 0.0;  // the model's fraction of the cell's primitives
    if constexpr (has_fraction) cell_fraction = model_.fraction(P);
    for (int i = 0; i < 3; ++i) {
      const int j = i == 2 ? 0 : i + 1;
      double pressure_sum = 0.0;
      double* out = &pts_[static_cast<std::size_t>(geo.slot[i])];
      for (int g = 0; g < NGP; ++g) {
        const double s = s_of[i][g];
        double Q[NP];
        double flat_depth = 0.0;  // partially flooded: the depth under the flat surface, for the bed source
        if (!wet) {
          for (int v = 0; v < NP; ++v) Q[v] = 0.0;
        } else {
          if (partial) {  // the tilted (at rest: flat) surface over the bed
            const double bed = (1 - s) * geo.vb[i] + s * geo.vb[j];
            Q[0] = std::max(0.0, level + tilt_x * px[i * NGP + g] + tilt_y * py[i * NGP + g] - bed);
            flat_depth = std::max(0.0, wstar - bed);
          } else {
            Q[0] = (1 - s) * hv[i] + s * hv[j];
          }
          const Lanes at_point = mine + grad_x * px[i * NGP + g] + grad_y * py[i * NGP + g];
          for (int v = 1; v < NP; ++v) Q[v] = at_point[v - first_lane];
          if (partial) {
            // A partially flooded cell's bed source, -weight grad b for its linear bed, does not
            // depend on where its water lies, so it is the flat surface's: the edge pressures
            // that balance the fluxes at rest. A tilted surface's own edge pressures, minus
            // weight * tilt, would be the same only if exactly integrated; with the edge rule a
            // small pool on a steep ramp (the stress block's) received a net force that grew
            // without bound around a lake at rest.
            Pc[0] = flat_depth;
            pressure_sum += gauss_weight[g] * model_.pressure(Pc, geo.cos_zeta);
          }
          if (!(Q[0] > 0.0)) {
            for (int v = 0; v < NP; ++v) Q[v] = 0.0;
          } else if (const double h2 = Q[0] * Q[0]; h2 * h2 < eps4_ && (Q[1] != 0.0 || Q[2] != 0.0)) {
            // desingularised at the point as in the cell (Kurganov & Petrova 2007, eq. 2.17, for
            // the reconstructed q = h u): a film thinner than the desingularisation depth carries
            // u sqrt(2) h² / sqrt(h^4 + eps^4), so a nanometre film does not set the time step
            const double factor = std::sqrt(2.0) * h2 / std::sqrt(h2 * h2 + eps4_);
            Q[1] *= factor;  // the primitives' velocity (u, v)
            Q[2] *= factor;
          }
          if (!partial) {
            Pc[0] = Q[0];
            pressure_sum += gauss_weight[g] * model_.pressure(Pc, geo.cos_zeta);
          }
        }
        for (int v = 0; v < NP; ++v) out[g * NQ + v] = Q[v];
        if constexpr (has_fraction) {
          // the fraction at the point, from the model (the cell's Y moved with the point's
          // reconstructed primitives); a dry point keeps the cell's
          const double Y = self[NP + 1];
          out[g * NQ + NP] = Q[0] > 0.0 ? model_.fraction_at(Y, cell_fraction, P, Q) : Y;
        }
      }
      sbx += pressure_sum * geo.lnx[i];
      sby += pressure_sum * geo.lny[i];
    }
    if (wet) {
      const double weight = model_.weight(P, geo.cos_zeta);
      bed_source_[2 * c] = sbx - weight * gwx;
      bed_source_[2 * c + 1] = sby - weight * gwy;
    } else {
      bed_source_[2 * c] = bed_source_[2 * c + 1] = 0.0;
    }
  }
}


#define GRANFV_INSTANTIATE(M) \
  template void Solver<M>::reconstruct(const int*, int);
GRANFV_EACH_MODEL(GRANFV_INSTANTIATE)
#undef GRANFV_INSTANTIATE

}  // namespace granfv
