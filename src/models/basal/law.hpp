// What a basal law of the dry model is (docs/extending.md, "a rheology"): a name for the scene's
// [model] basal_law, the scene keys of its parameters, and its implicit step: over dt, the
// momentum (qx, qy) of a layer of depth h pressed onto the bed with N (per unit density,
// h (g cos zeta + kappa u²)) loses the basal shear, which never reverses motion nor starts it,
// and stops it exactly where the law allows rest. T: double or a Batch of cells.
#pragma once
#include <array>
#include <limits>

namespace granfv {

struct BasalParameter {
  const char* key;   // the [model] key
  const char* unit;  // for messages; " degrees": read in degrees, held in radians
  double low, high;  // the range the scene may give
  double default_value = std::numeric_limits<double>::quiet_NaN();  // NaN: the scene must give it
};

struct BasalContext {
  double tan_delta = 0.0;            // tan(basal_friction_angle)
  double gravity = 9.81;
  std::array<double, 4> values{};    // the law's parameters, in its table's order
};

}  // namespace granfv
