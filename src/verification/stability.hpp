// Linear stability of the mixture's uniform flow (docs/mixture.md, "The surges"): the steady
// uniform layer of depth h on a plane of inclination zeta (gravity balanced by friction on the
// effective stress and by the drag, phi at its equilibrium so that dilatancy is zero), and the
// growth rates of small perturbations exp(i k x + s t) of the 1-D model,
//   s v = (-i k A + B) v,   A = dF/dU, B = dS/dU at the uniform state,
// F the model's flux and S its sources (the explicit ones and the rate of the implicit step),
// both differentiated numerically from the model's own functions (models/mixture.hpp).
#pragma once
#include <vector>

#include "models/mixture.hpp"

namespace granfv::verification {

struct UniformFlow {
  bool exists = false;         // false: no steady uniform flow at this depth and slope
  double depth = 0, speed = 0, solid_fraction = 0, froude = 0;
  double pore_pressure_ratio = 0;  // lambda = p_bed / (rho g h cos zeta)
};
struct GrowthRate {
  double wavelength = 0;   // 2 pi / k [m]
  double growth = 0;       // the largest Re(s) [1/s]
  double phase_speed = 0;  // -Im(s) / k of that mode [m/s]
};
struct StabilityResult {
  UniformFlow flow;
  std::vector<GrowthRate> rates;     // over the wavelengths asked for
  std::vector<double> relaxation;    // -Re of the k = 0 eigenvalues [1/s], the source's rates
};

// wavelengths [m]; zeta in radians; without dilatancy (k1 = 0) any phi is steady and the layer
// takes free_fraction
StabilityResult uniform_flow_stability(const MixtureModel& model, double depth, double zeta,
                                       const std::vector<double>& wavelengths, double free_fraction);

}  // namespace granfv::verification
