// The time integrators (SchemeOptions::time_integrator) as one table of SSP Runge–Kutta tableaus.
#pragma once
#include "scheme/options.hpp"

namespace granfv {

// An SSP Runge–Kutta method as convex combinations of Euler steps E of one size (Shu–Osher form):
// stage k gives U_k = a_k U0 + (1 - a_k) E(U_{k-1}), and the step is `length` Euler steps long.
//   RK2:  U1 = E(U0), U = (U0 + E(U1))/2;  RK3: U1 = E(U0), U2 = 3/4 U0 + 1/4 E(U1), U = 1/3 U0 + 2/3 E(U2)
//   RK32: U1 = E(U0), U2 = E(U1), U = 1/3 U0 + 2/3 E(U2), two Euler steps long (Ketcheson 2008)
//   RK42: U1..U3 = E(U0..U2), U = 1/4 U0 + 3/4 E(U3), three Euler steps long
struct SspTableau {
  int stages;
  double length;               // the step in Euler steps: the SSP coefficient
  double start_weight[4];      // a_k, the step start's weight in stage k
  double increment_weight[4];  // stage k's Euler increment's weight in the final state, per Euler step
  double implicit_weight[4];   // the share of stage k's implicit change that the final state keeps
  double stage_time[4];        // stage k's time after the step's start, in Euler steps
};
inline constexpr SspTableau tableaus[] = {
    {1, 1, {0}, {1}, {1}, {0}},
    {2, 1, {0, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}},
    {3, 1, {0, 0.75, 1.0 / 3}, {1.0 / 6, 1.0 / 6, 2.0 / 3}, {1.0 / 6, 2.0 / 3, 1}, {0, 1, 0.5}},
    {3, 2, {0, 0, 1.0 / 3}, {2.0 / 3, 2.0 / 3, 2.0 / 3}, {2.0 / 3, 2.0 / 3, 1}, {0, 1, 2}},
    {4, 3, {0, 0, 0, 0.25}, {0.75, 0.75, 0.75, 0.75}, {0.75, 0.75, 0.75, 1}, {0, 1, 2, 3}},
};
inline const SspTableau& tableau_of(TimeIntegrator t) { return tableaus[static_cast<int>(t)]; }

}  // namespace granfv
