// What the solver asks of a model (docs/extending.md), as a C++20 concept: the counts and
// layout, the conversions, the flux, pressure, wave speed and bed-source weight, the sources and
// the outputs, and the optional hooks (a viscous stress, a transported fraction). DryModel and MixtureModel satisfy it; Solver<Model> requires it, so a model that
// lacks a piece fails to compile with the piece named. The property tests over every model are
// tests/unit/test_model_properties.cpp.
#pragma once
#include <concepts>

#include "chute/profile.hpp"
#include "models/scene_keys.hpp"

namespace granfv {

// The optional hooks, each with its default: without them a model has no viscous stress and no
// transported fraction.
// A viscous stress div(mu h grad u) (the solver's viscous fluxes, solver/fluxes.cpp): the
// viscosity mu [Pa s] and the least density of the flow [kg/m³], which bounds its time step.
template <class M>
concept ViscousModel = requires(const M model) {
  { model.viscosity() } -> std::convertible_to<double>;
  { model.least_density() } -> std::convertible_to<double>;
};
// A transported fraction (fraction_component >= 0; the mixture's m_s / m): the fraction of a
// primitive state, and its value at a reconstructed point of a cell whose own is Y
// (solver/reconstruct.cpp).
template <class M>
concept FractionModel = M::fraction_component >= 0 && requires(const M model, const double* P, double Y) {
  { model.fraction(P) } -> std::convertible_to<double>;
  { model.fraction_at(Y, Y, P, P) } -> std::convertible_to<double>;
};

// The models the solver's local time steps are built for (solver/local_steps.cpp): an implicit step
// one cell at a time, no transported fraction. The solver and the scene parser both ask this.
template <class M>
constexpr bool takes_local_time_steps = M::implicit_step_lanes == 1 && !FractionModel<M>;

template <class M>
concept FlowModel = requires(const M model, const double* P, const double* Uc, double* U, double* F, double x,
                             const SlopeGeometry& slope) {
  requires M::n_cons >= 3 && M::n_prim >= 3 && M::n_prim <= 8;  // h (or mass), two momenta; the records hold 8
  requires M::fraction_component < M::n_cons && M::momentum_x < M::n_cons && M::momentum_y < M::n_cons;
  requires M::n_outputs >= 0 && M::implicit_step_lanes >= 1;
  { M::name } -> std::convertible_to<const char*>;  // the scene's [model] kind (models/registry.hpp)
  { M::bench_parameters() } -> std::convertible_to<typename M::Parameters>;  // granfv bench's material
  { M::rest_is_steady } -> std::convertible_to<bool>;
  { M::runs_on_terrain } -> std::convertible_to<bool>;  // its equations on a plan-view terrain are built
  // its [model] keys, the other models' keys it refuses with a reason, and the check of their
  // values together (models/scene_keys.hpp)
  { M::scene_keys[0] } -> std::convertible_to<ModelKey<typename M::Parameters>>;
  { M::refused_keys.size() } -> std::convertible_to<std::size_t>;
  { M::check(typename M::Parameters{}) } -> std::convertible_to<KeyFault>;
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
  // an optional hook, when declared, is whole
  requires M::fraction_component < 0 || FractionModel<M>;
  // the terrain's equations, when it runs on one (docs/terrain.md)
  requires !M::runs_on_terrain || requires { model.terrain_source(slope, x, F); model.terrain_implicit_step(U, Uc, *slope.terrain, x, x); };
  requires !requires { model.viscosity(); } || ViscousModel<M>;
};

}  // namespace granfv
