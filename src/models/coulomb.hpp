// Coulomb friction as an implicit projection (Mangeney-Castelnau et al. 2003; SPEC §4): with the
// tentative momentum q* and the friction impulse P = tau mu N per unit area, q = 0 if |q*| <= P,
// else q* (1 - P/|q*|). It never reverses nor starts motion. Shared by the models.
#pragma once
#include <cmath>

namespace granfv {

// q: |(qx, qy)|, where the caller has it
inline void coulomb_projection(double& qx, double& qy, double q, double impulse) {
  if (q <= impulse) {
    qx = qy = 0.0;
  } else {
    const double f = 1.0 - impulse / q;
    qx *= f;
    qy *= f;
  }
}

inline void coulomb_projection(double& qx, double& qy, double impulse) {
  coulomb_projection(qx, qy, std::sqrt(qx * qx + qy * qy), impulse);
}

}  // namespace granfv
