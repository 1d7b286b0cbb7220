// Limited gradients on a triangle from its three neighbours' values (ghosts at boundaries).
//  minmod: of the three planes through the cell and two neighbours, the one with the smallest
//          gradient (a minmod choice on triangles, Bryson et al. 2011 sect. 2.2), then clipped so
//          the edge-point values stay within the neighbours' range (local maximum principle);
//  barth_jespersen: the least-squares gradient clipped the same way (Barth & Jespersen 1989):
//          less diffusive;
//  none: the least-squares gradient unclipped (for convergence studies of smooth solutions).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

#include "scheme/options.hpp"

namespace granfv {

// The geometric part of the gradients, precomputed once per cell from the neighbour offsets
// dx[k], dy[k] (neighbour centroid minus cell centroid, ghosts mirrored across boundary edges).
struct GradientStencil {
  double dx[3], dy[3];
  double inv_det[3];  // minmod: 1 / det of the plane through the cell and neighbours k, k+1 (0: skip)
  double lsq[3];      // least squares: the inverse normal matrix (xx, xy, yy)
};

inline GradientStencil make_stencil(const double* dx, const double* dy) {
  GradientStencil st{};
  double sxx = 0, sxy = 0, syy = 0;
  for (int k = 0; k < 3; ++k) {
    st.dx[k] = dx[k], st.dy[k] = dy[k];
    const int a = k, b = (k + 1) % 3;
    const double det = dx[a] * dy[b] - dx[b] * dy[a];
    const bool degenerate = std::abs(det) <= 1e-12 * (dx[a] * dx[a] + dy[a] * dy[a] + dx[b] * dx[b] + dy[b] * dy[b]);
    st.inv_det[k] = degenerate ? 0.0 : 1.0 / det;
    sxx += dx[k] * dx[k], sxy += dx[k] * dy[k], syy += dy[k] * dy[k];
  }
  const double det = sxx * syy - sxy * sxy;
  if (det > 0) st.lsq[0] = syy / det, st.lsq[1] = -sxy / det, st.lsq[2] = sxx / det;
  return st;
}

// df[k]: neighbour value minus cell value; px[m], py[m]: offsets of the NP evaluation points
// (edge quadrature points) from the centroid.
template <int NP>
inline void limited_gradient(Limiter limiter, const GradientStencil& st, const double* df, const double* px,
                             const double* py, double& gx, double& gy) {
  gx = gy = 0.0;
  if (limiter == Limiter::minmod) {
    double best = INFINITY;
    for (int k = 0; k < 3; ++k) {
      const int a = k, b = k == 2 ? 0 : k + 1;
      if (st.inv_det[k] == 0.0) continue;
      const double cx = (df[a] * st.dy[b] - df[b] * st.dy[a]) * st.inv_det[k];
      const double cy = (st.dx[a] * df[b] - st.dx[b] * df[a]) * st.inv_det[k];
      const double norm = cx * cx + cy * cy;
      if (norm < best) best = norm, gx = cx, gy = cy;
    }
  } else {
    double sxf = 0, syf = 0;
    for (int k = 0; k < 3; ++k) sxf += st.dx[k] * df[k], syf += st.dy[k] * df[k];
    gx = st.lsq[0] * sxf + st.lsq[1] * syf;
    gy = st.lsq[1] * sxf + st.lsq[2] * syf;
    if (limiter == Limiter::none) return;
  }
  if (gx == 0.0 && gy == 0.0) return;
  // clip: values at the evaluation points within [min, max] of the cell and its neighbours
  const double fmax = std::max(std::max(0.0, df[0]), std::max(df[1], df[2]));
  const double fmin = std::min(std::min(0.0, df[0]), std::min(df[1], df[2]));
  double dmax = 0.0, dmin = 0.0;
  for (int m = 0; m < NP; ++m) {
    const double d = gx * px[m] + gy * py[m];
    dmax = std::max(dmax, d);
    dmin = std::min(dmin, d);
  }
  double phi = 1.0;
  if (dmax > fmax) phi = fmax / dmax;
  if (dmin < fmin) phi = std::min(phi, fmin / dmin);
  gx *= phi;
  gy *= phi;
}

}  // namespace granfv
