// Dry granular flow, Savage–Hutter type (paper eqs. 25–29; docs/scheme.md, "The equations discretised"). Physics only.
//   U = (h, hu, hv),  F·n = (h u_n, hu u_n + p n_x, hv u_n + p n_y),  p = g cos(zeta) h²/2.
//   Sources: s = h g sin(zeta) e_x - (u/|u|) tan(delta) N - g cos(zeta) h grad b,
//   N = max(0, h (g cos zeta + kappa u²)) (lift-off over convex bends clamps it at 0).
// The bed term is discretised by the scheme (well-balanced); the Coulomb term is applied as an
// implicit projection (Mangeney-Castelnau et al. 2003) in implicit_step. On a plan-view terrain
// (docs/terrain.md) the same equations hold per unit plan area with cos(zeta) -> c², sin(zeta) = 0,
// and the bed's own slope, bending and 3-D speed in the basal law (terrain_implicit_step).
#pragma once
#include <array>
#include <algorithm>
#include <cmath>

#include "chute/profile.hpp"
#include "models/basal_laws.hpp"
#include "models/scene_keys.hpp"

namespace granfv {

struct DryModel {
  static constexpr int n_cons = 3;  // h, hu, hv
  static constexpr int n_prim = 3;  // h, u, v: what the scheme reconstructs (h through w = h + b)
  enum Cons { H = 0, HU = 1, HV = 2 };
  static constexpr const char* name = "dry";

  struct Parameters {
    double gravity = 9.81;                // g [m/s²]
    double basal_friction_angle = 0.0;    // delta [rad]
    double bulk_density = 0.0;            // rho [kg/m³]: the equations are per unit density, so it
                                          // enters only loads and pressures (0: not given)
    int basal_law = 0;                    // in models/basal_laws.hpp's table (0: Coulomb)
    std::array<double, 4> basal_parameters{};  // that law's, in its table's order (angles in rad)
  };
  // its [model] keys (models/scene_keys.hpp); the basal law's come from models/basal_laws.hpp
  static constexpr std::array<ModelKey<Parameters>, 4> scene_keys{{
      {"basal_friction_angle", " degrees", 0.0, 90.0, true, true, &Parameters::basal_friction_angle},
      {"gravity", " m/s^2", 0.0, 1000.0, false, false, &Parameters::gravity},
      // the paper's K = 1 (Appendix B): the key is accepted for it and refused for any other value
      {"earth_pressure_coefficient", " (only K = 1 is implemented)", 1.0, 1.0, false, false, nullptr},
      // loads and pressures only: hashed where given
      {"bulk_density", " kg/m^3", 1e-9, INFINITY, false, false, &Parameters::bulk_density, KeyHash::when_set},
  }};
  static constexpr std::array<RefusedKey, 0> refused_keys{};
  static KeyFault check(const Parameters&) { return {}; }

  Parameters param;
  double tan_delta = 0.0;

  // the material of `granfv bench` (docs/performance.md): Coulomb friction at 20 degrees
  static Parameters bench_parameters() {
    Parameters p;
    p.basal_friction_angle = 20.0 * M_PI / 180;
    return p;
  }

  DryModel() = default;
  explicit DryModel(Parameters p)
      : param(p), tan_delta(std::tan(p.basal_friction_angle)), basal{tan_delta, p.gravity, p.basal_parameters} {}
  BasalContext basal;

  // Depth of a conserved state.
  template <class T>  // T: double or a Batch of cells
  static T depth(const T* U) {
    return U[H];
  }
  // Momentum components of a conserved state and their coefficient: q = mass_density * h * u.
  static constexpr int momentum_x = HU, momentum_y = HV;
  // Mass per unit area of the momentum equations (h for the dry model: densities cancel).
  template <class T>
  static T inertial_mass(const T* U) {
    return U[H];
  }
  static double mass_of_prim(const double* P) { return P[0]; }
  static constexpr int fraction_component = -1;  // no transported mass fraction
  // A state at rest keeps its mass (no explicit mass source) and stays at rest (implicit_step):
  // so a film the scheme holds still, with no mass flux, does not change (the active set skips it).
  static constexpr bool rest_is_steady = true;
  // cells per call of implicit_step in the solver (and per batch of the next stage's primitives
  // after it): one (a square root and a division do not pay for gathering a batch's lanes:
  // docs/performance.md)
  static constexpr int implicit_step_lanes = 1;
  // model fields for the outputs: none beyond h and the velocity
  static constexpr int n_outputs = 0;
  static constexpr std::array<const char*, 0> output_names{};
  void outputs(const double*, const SlopeGeometry&, double*) const {}

  // primitive (h, u, v) -> conserved
  template <class T>  // T: double or a Batch of cells or edge points
  static void conserved(const T* P, T* U) {
    U[H] = P[0];
    U[HU] = P[0] * P[1];
    U[HV] = P[0] * P[2];
  }
  // conserved -> primitive with the given velocities (the scheme desingularises them)
  template <class T>
  static void primitive(const T* U, T u, T v, T* P) {
    P[0] = U[H];
    P[1] = u;
    P[2] = v;
  }

  // Hydrostatic normal stress of the momentum flux, per unit "inertial mass" units: g cos h²/2.
  template <class T>
  T pressure(const T* P, T cos_zeta) const {
    return 0.5 * param.gravity * cos_zeta * P[0] * P[0];
  }
  // The flow's bulk density [kg/m³] (loads and pressures) and the factor that turns a momentum
  // equation's terms, times area, into newtons: the equations are per unit density.
  double bulk_density(const double*) const { return param.bulk_density; }
  double force_density() const { return param.bulk_density; }
  // Weight per unit area normal to the bed, the coefficient of -grad b: g cos(zeta) h.
  double weight(const double* P, double cos_zeta) const { return param.gravity * cos_zeta * P[0]; }
  // Gravity wave speed sqrt(g cos(zeta) h): the eigenvalues are u_n and u_n ± c.
  template <class T>
  T celerity(const T* P, T cos_zeta) const {
    return lanes::sqrt(param.gravity * cos_zeta * P[0]);
  }

  // Physical flux normal to (nx, ny).
  template <class T>
  void flux(const T* P, T nx, T ny, T cos_zeta, T* F) const {
    const T un = P[1] * nx + P[2] * ny;
    const T p = pressure(P, cos_zeta);
    F[H] = P[0] * un;
    F[HU] = P[0] * P[1] * un + p * nx;
    F[HV] = P[0] * P[2] * un + p * ny;
  }

  // Explicit source except the bed term: gravity along the slope.
  void explicit_source(const double* U, const SlopeGeometry& s, double* S) const {
    S[H] = 0.0;
    S[HU] = param.gravity * s.sin_zeta * U[H];
    S[HV] = 0.0;
  }
  // Implicit part over dt: the basal law's friction on the tentative momentum q* (models/basal_laws.hpp;
  // Coulomb: q = 0 if |q*| <= P, else q* (1 - P/|q*|), P = dt tan(delta) N). The normal load
  // N = h (g cos zeta + kappa u²) is the stage's input state's (U_stage, conserved), as an
  // explicit source's would be: over an SSP-RK2 step the two stages' loads, from U0 and U1, then
  // average as the trapezoidal rule and the step is second order in time (the load of the
  // tentative state, both near the step's end, was first order: docs/scheme.md, "Time").
  // T: double, or a Batch of cells (common/batch.hpp).
  template <class T>
  void implicit_step(T* U, const T* U_stage, T cos_zeta, T kappa, double dt) const {
    const T h = U[H];
    const T h_stage = U_stage[H];
    const T u_stage = h_stage > 0.0 ? U_stage[HU] / h_stage : 0.0;
    const T normal = lanes::max(0.0, h_stage * (param.gravity * cos_zeta + kappa * u_stage * u_stage));
    T qx = U[HU], qy = U[HV];
    with_basal_law(param.basal_law, [&]<class Law>() { Law::apply(qx, qy, h, normal, dt, basal); });
    const auto empty = h <= 0.0;
    U[HU] = empty ? 0.0 : qx;
    U[HV] = empty ? 0.0 : qy;
  }
  // (on a terrain without the flow's bending, which the solver adds: Solver::terrain_implicit_step)
  void implicit_step(double* U, const double* U_stage, const SlopeGeometry& s, double dt) const {
    if (s.terrain) return terrain_implicit_step(U, U_stage, *s.terrain, 0.0, dt);
    implicit_step<double>(U, U_stage, s.cos_zeta, s.kappa, dt);
  }

  // On a plan-view terrain (docs/terrain.md, "The equations"), h is the column's volume per plan
  // area and (u, v) the plan velocity V. The bed's reaction per unit plan area is
  // -c² (g h + h V^T Hess(b) V) grad b: the scheme's bed term is its weight part, -g c² h grad b;
  // the bending part comes here, with the flow's bending B = h V^T Hess(b) V that the scheme
  // measures on the piecewise linear bed (Solver::inflow_bending): the momenta's source
  // (S[0], S[1]) = -c² B grad b.
  static constexpr bool runs_on_terrain = true;
  void terrain_source(const SlopeGeometry& s, double bending, double* S) const {
    S[0] = -s.cos_zeta * bending * s.terrain->bed_gx;  // s.cos_zeta = c² on a terrain
    S[1] = -s.cos_zeta * bending * s.terrain->bed_gy;
  }
  // The basal law on a terrain acts on the bed's own quantities: the slope-normal thickness c h,
  // the load N = c² (g h + B) per unit bed area (h the stage's input state's, B its bending),
  // and the 3-D momentum per bed area p = c h |u_3| along q* (|p| = |q*| / f,
  // f = 1 / (c sqrt(1 + (grad b . q*/|q*|)²))); the plan momentum is then f p: the bed's shear
  // tau, per unit plan area and projected onto the plan, is tau f along -V.
  void terrain_implicit_step(double* U, const double* U_stage, const TerrainSlope& t, double bending, double dt) const {
    const double h = U[H];
    const double qx = U[HU], qy = U[HV];
    const double q = std::sqrt(qx * qx + qy * qy);
    if (!(h > 0.0) || q == 0.0) {
      U[HU] = h > 0.0 ? qx : 0.0;
      U[HV] = h > 0.0 ? qy : 0.0;
      return;
    }
    const double c = t.normal_z;
    const double normal = std::max(0.0, c * c * (param.gravity * U_stage[H] + bending));
    const double rise = t.rise(qx, qy) / q;
    const double f = 1.0 / (c * std::sqrt(1.0 + rise * rise));
    double px = qx / f, py = qy / f;
    with_basal_law(param.basal_law, [&]<class Law>() { Law::apply(px, py, c * h, normal, dt, basal); });
    U[HU] = px * f;
    U[HV] = py * f;
  }
};

}  // namespace granfv
