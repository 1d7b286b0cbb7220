// The fluxes (docs/scheme.md step 4): the central-upwind flux at every edge point of the active
// edges, the step the edges allow, and the draining factors.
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
double Solver<Model>::compute_fluxes(const int* edges, int count) {
  if (viscosity_ > 0.0) compute_velocity_gradients();  // the active cells': both of an active edge's
  return geo_.gauss_points == 1 ? compute_fluxes_at<1>(edges, count) : compute_fluxes_at<2>(edges, count);
}

template <FlowModel Model>
template <int NGP>
double Solver<Model>::compute_fluxes_at(const int* edges, int count) {
  // The edges go in batches of batch_width, in the active list's order: their edge points are
  // gathered lane by lane (ghost states at boundaries), the central-upwind flux (two square
  // roots and a division) is computed for the whole batch, and the fluxes are stored edge by
  // edge. Lanes past the list's end hold dry states and are dropped.
  constexpr int W = batch_width;
  double dt = INFINITY;
  const int na = count;
  const int n_batches = (na + W - 1) / W;
  const bool rest_preserving = options_.rest_preserving;
#pragma omp parallel for schedule(static) reduction(min : dt)
  for (int j = 0; j < n_batches; ++j) {
    const int first = j * W, count = std::min(W, na - first);
    Batch nx = {}, ny = {}, radius = {};
    for (int l = 0; l < count; ++l) {
      const int e = edges[first + l];
      nx[l] = mesh_.edge_nx[e], ny[l] = mesh_.edge_ny[e], radius[l] = geo_.edge_cfl_radius[e];
    }
    Batch H[NC] = {}, speed = {};
    for (int g = 0; g < NGP; ++g) {
      Batch PL[NP] = {}, PR[NP] = {}, cos_zeta = {};
      for (int l = 0; l < count; ++l) {
        const int e = edges[first + l];
        const double* left = &pts_[((static_cast<std::size_t>(e) * 2) * NGP + g) * NQ];
        const double* right = &pts_[((static_cast<std::size_t>(e) * 2 + 1) * NGP + g) * NQ];
        double G[NP];
        if (mesh_.edge_cells[e][1] < 0) {
          ghost(left, e, G);
          right = G;
        }
        for (int v = 0; v < NP; ++v) PL[v][l] = left[v], PR[v][l] = right[v];
        cos_zeta[l] = geo_.gp_cos[e * NGP + g];
      }
      Batch Hg[NC];
      speed = lanes::max(speed, central_upwind_flux(model_, PL, PR, nx, ny, cos_zeta, rest_preserving, Hg));
      if constexpr (NGP == 1) {
        for (int v = 0; v < NC; ++v) H[v] = Hg[v];
      } else {
        for (int v = 0; v < NC; ++v) H[v] += geo_.gauss_w[g] * Hg[v];
      }
    }
    if constexpr (has_fraction) {
      // a transported mass fraction Y = U[f]/U[0] goes with the mass flux at the donor side's
      // value at the edge (Larrouturou 1991 upwinding, with the reconstructed Y: second order;
      // the update pulls it toward the donor cell's where a species would run out,
      // limit_fraction). The donor's Y from its side's records (the mean of the
      // Gauss points': the midpoint's); through a wall, outflow or fixed-depth boundary the
      // ghost carries the inside cell's fraction, through an inflow or a discharge the prescribed one.
      auto side_fraction = [](const double* points) {
        return NGP == 1 ? points[NP] : 0.5 * (points[NP] + points[NQ + NP]);
      };
      Batch from_left = {}, from_right = {}, left_always = {};
      for (int l = 0; l < count; ++l) {
        const int e = edges[first + l];
        const double* left = &pts_[static_cast<std::size_t>(e) * 2 * NGP * NQ];
        from_left[l] = side_fraction(left);
        if (mesh_.edge_cells[e][1] >= 0) {
          from_right[l] = side_fraction(left + NGP * NQ);
        } else if (const auto& bc = conditions_[mesh_.edge_boundary[e]]; prescribes_fraction_[mesh_.edge_boundary[e]]) {
          double Ug[NC];
          model_.conserved(bc.inflow.data(), Ug);
          from_right[l] = Ug[0] > 0.0 ? Ug[Model::fraction_component] / Ug[0] : 0.0;
        } else {
          left_always[l] = 1.0;
        }
      }
      const Batch Y = (H[0] >= 0.0) | (left_always > 0.0) ? from_left : from_right;
      H[Model::fraction_component] = H[0] * Y;
    }
    if constexpr (has_viscosity)
      if (viscosity_ > 0.0) dt = std::min(dt, add_viscous_fluxes(edges + first, count, radius, H));
    const Batch edge_dt = speed > 0.0 ? radius / speed : INFINITY;
    for (int l = 0; l < count; ++l) {
      const int e = edges[first + l];
      for (int v = 0; v < NC; ++v) flux_[static_cast<std::size_t>(e) * NC + v] = H[v][l];
      dt = std::min(dt, edge_dt[l]);
    }
    if (!edge_dt_.empty())  // local time steps: each edge's own (solver/local_steps.cpp)
      for (int l = 0; l < count; ++l) edge_dt_[edges[first + l]] = edge_dt[l];
  }
  return dt;
}

template <FlowModel Model>
void Solver<Model>::set_up_viscosity() {
  // the viscous flux of an interior edge changes a cell's velocity by at most dt len_e mu_m /
  // (A d_e rho_min) of the difference along the centroids' line (h_e <= h_c, m_c >= rho_min h_c,
  // d_e the normal distance): with this step (times the cfl) each of its three edges moves it by
  // at most a third, so a stage's velocity stays within its neighbours' (monotone)
  if constexpr (has_viscosity) {
    viscosity_ = model_.viscosity();
    if (!(viscosity_ > 0.0)) return;
    const int n = mesh_.n_cells;
    edge_centroid_line_.assign(mesh_.n_edges, {0.0, 0.0, 0.0});
    edge_viscous_dt_.assign(mesh_.n_edges, INFINITY);
    velocity_gradient_.assign(n, {0.0, 0.0, 0.0, 0.0});
    for (int e = 0; e < mesh_.n_edges; ++e) {
      const int l = mesh_.edge_cells[e][0], r = mesh_.edge_cells[e][1];
      if (r < 0) continue;  // a wall, an inflow or an outflow: no viscous stress through it
      const double rx = mesh_.centroid_x[r] - mesh_.centroid_x[l], ry = mesh_.centroid_y[r] - mesh_.centroid_y[l];
      const double length = std::hypot(rx, ry);
      edge_centroid_line_[e] = {rx / length, ry / length, 1.0 / length};
      const double d = std::abs(rx * mesh_.edge_nx[e] + ry * mesh_.edge_ny[e]);
      edge_viscous_dt_[e] = options_.cfl * model_.least_density() * std::min(mesh_.area[l], mesh_.area[r]) * d /
                            (3.0 * viscosity_ * mesh_.edge_length[e]);
    }
  }
}

template <FlowModel Model>
void Solver<Model>::compute_velocity_gradients() {
  // Each active cell's velocity gradient, by least squares over its neighbours deeper than the
  // dry depth (unlimited: exact for a linear field); none with fewer than two such neighbours
  // (docs/mixture.md, "A short-wave cutoff")
  const int na = static_cast<int>(active_.cells().size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k) {
    const int c = active_.cells()[k];
    const double* self = &cell_[static_cast<std::size_t>(c) * NS];
    // the offsets and differences of the wet neighbours; zeros for the others, which then add
    // nothing to the normal matrix (make_least_squares, scheme/limiter.hpp)
    double dx[3] = {}, dy[3] = {}, du[3] = {}, dv[3] = {};
    int wet = 0;
    for (int m = 0; m < 3; ++m) {
      const int nb = geo_.faces[c].nb[m];
      if (nb < 0) continue;
      const double* other = &cell_[static_cast<std::size_t>(nb) * NS];
      if (!(other[0] >= options_.dry_depth)) continue;
      dx[m] = mesh_.centroid_x[nb] - mesh_.centroid_x[c], dy[m] = mesh_.centroid_y[nb] - mesh_.centroid_y[c];
      du[m] = other[1] - self[1], dv[m] = other[2] - self[2];
      ++wet;
    }
    auto& g = velocity_gradient_[c];
    g = {0.0, 0.0, 0.0, 0.0};
    if (wet < 2) continue;
    const LeastSquaresStencil st = make_least_squares(dx, dy);
    for (int m = 0; m < 3; ++m) {
      g[0] += st.wx[m] * du[m], g[1] += st.wy[m] * du[m];
      g[2] += st.wx[m] * dv[m], g[3] += st.wy[m] * dv[m];
    }
  }
}

template <FlowModel Model>
double Solver<Model>::add_viscous_fluxes(const int* edges, int count, const Batch& radius, Batch* H) const {
  // The model's depth-averaged viscous stress mu h grad u (docs/mixture.md, "A short-wave
  // cutoff") through each interior edge of the batch: -mu h_e (grad u)_e . n per unit length in
  // each momentum, h_e the smaller depth of the two cells, where both are deeper than the dry
  // depth (a film does not move: no stress on it, so a frozen film stays frozen). The edge's
  // gradient is the cells' mean with its part along the line of the centroids replaced by their
  // difference, g_e = g + ((u_R - u_L) / |r| - g . r^) r^ (consistent on skewed triangles; exact
  // for a linear field). Returns the step these edges allow (an edge another rank owns: none).
  double dt = INFINITY;
  for (int l = 0; l < count; ++l) {
    const int e = edges[l];
    const int left = mesh_.edge_cells[e][0], right = mesh_.edge_cells[e][1];
    if (right < 0) continue;
    const double* a = &cell_[static_cast<std::size_t>(left) * NS];
    const double* b = &cell_[static_cast<std::size_t>(right) * NS];
    const double h = std::min(a[0], b[0]);
    if (!(h >= options_.dry_depth)) continue;
    const auto& [rx, ry, inverse_length] = edge_centroid_line_[e];
    const auto& gl = velocity_gradient_[left];
    const auto& gr = velocity_gradient_[right];
    const double nx = mesh_.edge_nx[e], ny = mesh_.edge_ny[e], along_normal = rx * nx + ry * ny;
    const double k = viscosity_ * h;
    for (int q = 0; q < 2; ++q) {  // u, then v
      const double gx = 0.5 * (gl[2 * q] + gr[2 * q]), gy = 0.5 * (gl[2 * q + 1] + gr[2 * q + 1]);
      const double along = (b[1 + q] - a[1 + q]) * inverse_length - (gx * rx + gy * ry);
      const double normal_derivative = gx * nx + gy * ny + along * along_normal;
      H[q == 0 ? Model::momentum_x : Model::momentum_y][l] -= k * normal_derivative;
    }
    if (radius[l] < INFINITY) dt = std::min(dt, edge_viscous_dt_[e]);
  }
  return dt;
}

template <FlowModel Model>
void Solver<Model>::compute_drain_factors(const double* U, double dt) {
  // Draining time step (Bollermann, Chen, Kurganov & Noelle 2013): a cell never sends out more of
  // the first conserved quantity (h or m) than it holds; its outgoing fluxes are scaled by
  // min(1, content / (dt * outflow)). A transported fraction's fluxes are limited in the same
  // pass (limit_fraction).
  const int na = static_cast<int>(active_.cells().size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k) {
    const int c = active_.cells()[k];
    const CellFaces& faces = geo_.faces[c];
    // the outgoing parts, selected lane by lane: the signs vary from edge to edge, so a branch
    // per edge is mispredicted half the time
    Lanes part = {0.0, 0.0, 0.0, 0.0};
    for (int i = 0; i < 3; ++i) part[i] = faces.signed_len[i] * flux_[static_cast<std::size_t>(faces.edge[i]) * NC];
    part = part > 0.0 ? part : 0.0;
    const double out = part[0] + part[1] + part[2];
    const double content = U[c] * faces.area;
    drain_[c] = (out * dt > content) ? content / (out * dt) : 1.0;
    if constexpr (has_fraction) limit_fraction(c, faces, drain_[c], content, dt);
  }
}

template <FlowModel Model>
inline void Solver<Model>::limit_fraction(int c, const CellFaces& faces, double drain, double content, double dt) {
  // The edge fractions Y_e differ from the donor's Y_c, so a cell could send out more of one
  // species than it holds. On its outgoing edges the fraction's flux becomes
  // H_f + (1 - theta) (H_m Y_c - H_f), theta in [0, 1] the largest that keeps both:
  //   dt (A Y_c + theta D) <= Y_c M,   dt (A (1 - Y_c) - theta D) <= (1 - Y_c) M,
  // A the applied outgoing mass flux (the draining factor `drain` included: A dt <= M, the
  // content), D the same weighted by Y_e - Y_c. An edge's fraction flux is read and written
  // only by its donor: no race.
  if constexpr (has_fraction) {
    constexpr int fr = Model::fraction_component;
    const double Yc = cell_[static_cast<std::size_t>(c) * NS + NP + 1];
    double A = 0.0, D = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double* H = &flux_[static_cast<std::size_t>(faces.edge[i]) * NC];
      const double length = drain * faces.signed_len[i];
      if (length * H[0] > 0.0) {  // leaves the cell
        A += length * H[0];
        D += length * (H[fr] - H[0] * Yc);
      }
    }
    const double room = std::max(0.0, content / dt - A);
    double theta = 1.0;
    if (D > 0.0 && D > Yc * room) theta = 0.999999 * Yc * room / D;
    if (D < 0.0 && -D > (1.0 - Yc) * room) theta = 0.999999 * (1.0 - Yc) * room / -D;
    if (theta < 1.0) {
      for (int i = 0; i < 3; ++i) {
        double* H = &flux_[static_cast<std::size_t>(faces.edge[i]) * NC];
        if (faces.signed_len[i] * H[0] > 0.0) H[fr] += (1.0 - theta) * (H[0] * Yc - H[fr]);
      }
    }
  }
}

template <FlowModel Model>
void Solver<Model>::compute_fraction_limits(const double* U, double dt) {
  // limit_fraction for every active cell, undrained (numerics.draining off; with it,
  // compute_drain_factors calls it)
  const int na = static_cast<int>(active_.cells().size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < na; ++k) {
    const int c = active_.cells()[k];
    limit_fraction(c, geo_.faces[c], 1.0, U[c] * geo_.faces[c].area, dt);
  }
}

#define GRANFV_INSTANTIATE(M) \
  template double Solver<M>::compute_fluxes(const int*, int); \
  template void Solver<M>::compute_fraction_limits(const double*, double); \
  template void Solver<M>::compute_velocity_gradients(); \
  template void Solver<M>::set_up_viscosity(); \
  template void Solver<M>::compute_drain_factors(const double*, double);
GRANFV_EACH_MODEL(GRANFV_INSTANTIATE)
#undef GRANFV_INSTANTIATE

}  // namespace granfv
