// The consistency check of the semi-discrete operator (docs/scheme.md, "The equations
// discretised"): smooth prescribed fields h, u, v (and the mixture's phi) on a curved chute
// with a smooth bed bump, the scheme's right-hand side of one stage (Solver::semi_discrete_rhs:
// fluxes, the well-balanced bed source, gravity along the slope) against the right-hand side of
// the model's equations evaluated from the same fields,
//   R = -d/dx F_x(P, cos zeta) - d/dy F_y(P, cos zeta) + S(U, zeta) - weight(P, cos zeta) grad b,
// F, S and the weight being the model's own functions (models/), averaged over each cell.
#pragma once
#include <string>
#include <vector>

#include "scheme/options.hpp"

namespace granfv::verification {

struct ConsistencyResult {
  std::string model;
  double size = 0;
  int cells = 0;
  int interior_cells = 0;  // the cells measured: two stencils away from the walls
  // Per conserved component: the weak error, max over smooth test functions psi vanishing near
  // the walls of |sum_c (R_c - R_exact,c) psi(x_c) A_c| / sum_c |R_exact,c psi(x_c)| A_c, and the
  // cell-wise relative L1 error over the interior cells.
  std::vector<double> weak, pointwise;
  std::vector<std::string> components;
};

// model: the dry model's or the mixture's name; the fields vary in phi (mixture) and the chute in zeta.
ConsistencyResult consistency(const std::string& model, double size, const SchemeOptions& options);

// A moving case with a varying fraction: a smooth cap of mixture (phi 0.50 to 0.60 along the
// slope, no dilatancy) released on an arc from 35 to 15 degrees, delta = 25 degrees, to 0.4 s.
// The final depth and solid mass per unit area, averaged onto square bins of 0.1 m, for
// comparing runs on different meshes.
struct ReleaseResult {
  double size = 0;
  int cells = 0;
  long steps = 0;
  std::vector<double> depth, solid;  // per bin: the mean h and m_s
};
ReleaseResult mixture_release(double size, const SchemeOptions& options);
// relative L1 distance of two runs' binned fields (sum |a - b| / sum |b|)
double release_distance(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace granfv::verification
