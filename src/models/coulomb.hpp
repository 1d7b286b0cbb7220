// Coulomb friction as an implicit projection (Mangeney-Castelnau et al. 2003; docs/scheme.md): with the
// tentative momentum q* and the friction impulse P = tau mu N per unit area, q = 0 if |q*| <= P,
// else q* (1 - P/|q*|). It never reverses nor starts motion. Shared by the models; T is double or
// a Batch of cells (common/batch.hpp).
#pragma once
#include "common/batch.hpp"

namespace granfv {

// q: |(qx, qy)|, where the caller has it
template <class T>
inline void coulomb_projection(T& qx, T& qy, T q, T impulse) {
  const auto stops = q <= impulse;
  const T f = 1.0 - impulse / q;
  qx = stops ? 0.0 : qx * f;
  qy = stops ? 0.0 : qy * f;
}

template <class T>
inline void coulomb_projection(T& qx, T& qy, T impulse) {
  coulomb_projection(qx, qy, lanes::sqrt(qx * qx + qy * qy), impulse);
}

}  // namespace granfv
