// Coulomb friction as an implicit projection (Mangeney-Castelnau et al. 2003; SPEC §4): with the
// tentative momentum q* and the friction impulse P = tau mu N per unit area, q = 0 if |q*| <= P,
// else q* (1 - P/|q*|). It never reverses nor starts motion. Shared by the models.
#pragma once
#include <cmath>

namespace granfv {

inline void coulomb_projection(double& qx, double& qy, double impulse) {
  const double q = std::sqrt(qx * qx + qy * qy);
  if (q <= impulse) {
    qx = qy = 0.0;
  } else {
    const double f = 1.0 - impulse / q;
    qx *= f;
    qy *= f;
  }
}

}  // namespace granfv
