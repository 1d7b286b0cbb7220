// The central-upwind numerical flux (Kurganov, Noelle & Petrova 2001; on triangles Bryson,
// Epshteyn, Kurganov & Petrova 2011, eq. 2.4) through a point of an edge with unit normal n:
//   H = (a_out F(U-)·n + a_in F(U+)·n) / (a_out + a_in) - a_out a_in / (a_out + a_in) (U+ - U-),
// with the one-sided local speeds a_out = max(u-_n + c-, u+_n + c+, 0) and
// a_in = -min(u-_n - c-, u+_n - c+, 0). Generic over the model: it needs flux, conserved and
// celerity. U- is the inside (left) state, U+ the outside (right) one.
// rest_preserving: across a point where both sides are exactly at rest (zero velocity) the
// diffusion term is dropped (the physical mass flux is zero there) and the pressure part of the
// momentum flux is the geometric mean sqrt(p- p+) (= g cos(zeta) h- h+ / 2 for the dry model).
// Then each side feels a share of the pressure jump proportional to its own depth, so a deposit
// held by Coulomb friction neither creeps by numerical diffusion nor is pushed out at its thin
// margins (granfv's choice, docs/scheme.md). A lake at rest is unaffected: both sides are equal.
#pragma once
#include <algorithm>
#include <cmath>

namespace granfv {

template <class Model>
inline double central_upwind_flux(const Model& model, const double* PL, const double* PR, double nx, double ny,
                                  double cos_zeta, bool rest_preserving, double* H) {
  constexpr int NC = Model::n_cons;
  const double unL = PL[1] * nx + PL[2] * ny, unR = PR[1] * nx + PR[2] * ny;
  const double cL = model.celerity(PL, cos_zeta), cR = model.celerity(PR, cos_zeta);
  const double a_out = std::max({unL + cL, unR + cR, 0.0});
  const double a_in = std::max({cL - unL, cR - unR, 0.0});
  const double sum = a_out + a_in;
  if (sum <= 1e-300) {
    for (int v = 0; v < NC; ++v) H[v] = 0.0;
    return 0.0;
  }
  if (rest_preserving && PL[1] == 0.0 && PL[2] == 0.0 && PR[1] == 0.0 && PR[2] == 0.0) {
    const double p = std::sqrt(model.pressure(PL, cos_zeta) * model.pressure(PR, cos_zeta));
    for (int v = 0; v < NC; ++v) H[v] = 0.0;
    H[Model::momentum_x] = p * nx;
    H[Model::momentum_y] = p * ny;
    return std::max(a_out, a_in);
  }
  double FL[NC], FR[NC], UL[NC], UR[NC];
  model.flux(PL, nx, ny, cos_zeta, FL);
  model.flux(PR, nx, ny, cos_zeta, FR);
  model.conserved(PL, UL);
  model.conserved(PR, UR);
  const double inv = 1.0 / sum, diffusion = a_out * a_in * inv;
  for (int v = 0; v < NC; ++v) H[v] = (a_out * FL[v] + a_in * FR[v]) * inv - diffusion * (UR[v] - UL[v]);
  return std::max(a_out, a_in);
}

}  // namespace granfv
