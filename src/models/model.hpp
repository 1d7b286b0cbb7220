// What the solver asks of a model (docs/extending.md), as a C++20 concept: the counts and
// layout, the conversions, the flux, pressure, wave speed and bed-source weight, the sources and
// the outputs. DryModel and MixtureModel satisfy it; Solver<Model> requires it, so a model that
// lacks a piece fails to compile with the piece named. The property tests over every model are
// tests/unit/test_model_properties.cpp.
#pragma once
#include <concepts>

#include "chute/profile.hpp"

namespace granfv {

template <class M>
concept FlowModel = requires(const M model, const double* P, const double* Uc, double* U, double* F, double x,
                             const SlopeGeometry& slope) {
  requires M::n_cons >= 3 && M::n_prim >= 3 && M::n_prim <= 8;  // h (or mass), two momenta; the records hold 8
  requires M::fraction_component < M::n_cons && M::momentum_x < M::n_cons && M::momentum_y < M::n_cons;
  requires M::n_outputs >= 0 && M::implicit_step_lanes >= 1;
  { M::name } -> std::convertible_to<const char*>;  // the scene's [model] kind (models/registry.hpp)
  { M::bench_parameters() } -> std::convertible_to<typename M::Parameters>;  // granfv bench's material
  { M::rest_is_steady } -> std::convertible_to<bool>;
  model.conserved(P, U);                                // primitive -> conserved
  model.primitive(Uc, x, x, U);                         // conserved -> primitive, with the velocities
  { model.depth(Uc) } -> std::convertible_to<double>;
  { M::inertial_mass(Uc) } -> std::convertible_to<double>;  // the momenta are inertial_mass * velocity
  { model.mass_of_prim(P) } -> std::convertible_to<double>;
  model.flux(P, x, x, x, F);                            // the physical flux normal to (nx, ny)
  { model.pressure(P, x) } -> std::convertible_to<double>;
  { model.celerity(P, x) } -> std::convertible_to<double>;  // the waves are u_n and u_n +- celerity
  { model.weight(P, x) } -> std::convertible_to<double>;    // the coefficient of -grad b
  { model.bulk_density(P) } -> std::convertible_to<double>;  // kg/m³, for loads and pressures
  { model.force_density() } -> std::convertible_to<double>;  // momentum terms times area -> newtons
  model.explicit_source(Uc, slope, F);                  // momentum sources but the bed's
  model.implicit_step(U, Uc, slope, x);                 // friction, closures over a step (Uc: the stage's input)
  model.outputs(P, slope, F);
};

}  // namespace granfv
