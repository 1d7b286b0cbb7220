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

// dx[k], dy[k]: neighbour centroid minus cell centroid; df[k]: neighbour value minus cell value;
// px[m], py[m]: offsets of the evaluation points (edge quadrature points) from the centroid.
template <int NP>
inline void limited_gradient(Limiter limiter, const double* dx, const double* dy, const double* df,
                             const double* px, const double* py, double& gx, double& gy) {
  gx = gy = 0.0;
  if (limiter == Limiter::minmod) {
    double best = INFINITY;
    for (int k = 0; k < 3; ++k) {
      const int a = k, b = (k + 1) % 3;
      const double det = dx[a] * dy[b] - dx[b] * dy[a];
      if (std::abs(det) <= 1e-12 * (dx[a] * dx[a] + dy[a] * dy[a] + dx[b] * dx[b] + dy[b] * dy[b])) continue;
      const double cx = (df[a] * dy[b] - df[b] * dy[a]) / det;
      const double cy = (dx[a] * df[b] - dx[b] * df[a]) / det;
      const double norm = cx * cx + cy * cy;
      if (norm < best) best = norm, gx = cx, gy = cy;
    }
  } else {
    double sxx = 0, sxy = 0, syy = 0, sxf = 0, syf = 0;
    for (int k = 0; k < 3; ++k) {
      sxx += dx[k] * dx[k], sxy += dx[k] * dy[k], syy += dy[k] * dy[k];
      sxf += dx[k] * df[k], syf += dy[k] * df[k];
    }
    const double det = sxx * syy - sxy * sxy;
    if (det > 0) gx = (syy * sxf - sxy * syf) / det, gy = (sxx * syf - sxy * sxf) / det;
    if (limiter == Limiter::none) return;
  }
  // clip: values at the evaluation points within [min, max] of the cell and its neighbours
  const double fmax = std::max({0.0, df[0], df[1], df[2]});
  const double fmin = std::min({0.0, df[0], df[1], df[2]});
  double phi = 1.0;
  for (int m = 0; m < NP; ++m) {
    const double d = gx * px[m] + gy * py[m];
    if (d > 0) phi = std::min(phi, fmax / d);
    else if (d < 0) phi = std::min(phi, fmin / d);
  }
  gx *= phi;
  gy *= phi;
}

}  // namespace granfv
