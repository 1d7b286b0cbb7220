// Saturated grain–fluid mixture with granular dilatancy and pore-fluid pressure feedback
// (paper eqs. 15–24; docs/mixture.md). Physics only.
//   U = (m, m_s, m u, m v), m = rho h, m_s = rho_s h (partial densities rho_s = rho_s~ phi,
//   rho_f = rho_f~ (1 - phi), rho = rho_s + rho_f); h = m_s/rho_s~ + (m - m_s)/rho_f~.
//   F·n = (m u_n, m_s u_n, m u u_n + p n_x, m v u_n + p n_y), p = rho g cos(zeta) h²/2.
//   Wave speeds u_n, u_n ± sqrt(g cos zeta h), as for the dry model.
// Closures (c = cos zeta, |u| the speed):
//   basal shear rate gdot = 3|u|/h (3|u|/max(h, 3 d) with a grain diameter d: at most |u|/d,
//   docs/mixture.md "Thin layers"); tan psi = k1 (phi - phi_eq), phi_eq = phi_c - k2 mu_f gdot / sigma_e
//   [reading: mu_f in eq. 23, as I_v = mu_f gdot / T_e of eq. 9 needs]; sigma_e = rho g h c - p_bed;
//   p_bed = rho_f~ g h c - (mu_f h²/(2k)) gdot tan psi. With A = (rho - rho_f~) g h c and
//   E = mu_f h² gdot/(2k), T = tan psi solves E T² + (A - D E) T - (D A + K) = 0, D = k1 (phi - phi_c),
//   K = k1 k2 mu_f gdot: solved exactly (the root with sigma_e >= 0; sigma_e = 0 is full liquefaction).
//   mu_s = tan(delta + psi), delta + psi clamped to [0, 89] degrees;
//   N = max(0, sigma_e + (rho_s~ - rho_f~) kappa h phi u²);
//   s_s = -(rho_s rho_f~ / rho) 3|u| tan psi [reading: eq. 20 prints u; h gdot = 3|u| gives the speed];
//   s_x = rho g h sin zeta - (u/|u|) mu_s N - k_fb (1 - phi) u - rho g h c db/dx, and the y analogue.
// The bed term is discretised by the scheme; drag, Coulomb friction and the dilatancy source are
// the implicit step.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

#include "chute/profile.hpp"
#include "models/coulomb.hpp"
#include "models/scene_keys.hpp"

namespace granfv {

template <class T>
struct BasicMixtureClosure {  // the coupled basal closure at one state (T: double or a Batch)
  T shear_rate{}, tan_psi{}, phi_eq{}, effective_stress{}, pore_pressure{}, friction{};
};
using MixtureClosure = BasicMixtureClosure<double>;

struct MixtureModel {
  static constexpr int n_cons = 4;  // m, m_s, m u, m v
  static constexpr int n_prim = 4;  // h, u, v, phi
  enum Cons { M = 0, MS = 1, MU = 2, MV = 3 };
  static constexpr const char* name = "mixture";
  static constexpr int momentum_x = MU, momentum_y = MV;
  // m_s = Y m is carried by the mass flux with the donor cell's mass fraction Y (a transported
  // fraction of component 0): 0 <= Y <= 1, hence 0 <= phi <= 1, is kept exactly.
  static constexpr int fraction_component = MS;
  // At rest no source changes m or m_s (explicit_source: momentum only; implicit_step: no
  // dilatancy without speed) and the momentum stays zero: a film held still with no mass flux
  // does not change (the active set skips it).
  static constexpr bool rest_is_steady = true;
  // the plan-view terrain's equations are the dry model's (docs/terrain.md)
  static constexpr bool runs_on_terrain = false;
  // cells per call of implicit_step in the solver (and per batch of the next stage's primitives
  // after it): its chains of divisions and square roots run in vector lanes (common/batch.hpp)
  static constexpr int implicit_step_lanes = batch_width;

  struct Parameters {
    double gravity = 9.81;
    double basal_friction_angle = 0.0;  // delta [rad]
    double solid_density = 2700;        // rho_s~ [kg/m³]
    double fluid_density = 1100;        // rho_f~ [kg/m³]
    double critical_solid_fraction = 0.64;  // phi_c
    double permeability = 1e-8;         // k [m²]
    double fluid_viscosity = 0.01;      // mu_f [Pa s]
    double drag_coefficient = 50;       // k_fb [N s/m³]
    double dilatancy_k1 = 0.0;          // k1
    double dilatancy_k2 = 0.0;          // k2
    // d [m]: the basal shear rate is at most |u|/d, the velocity across one grain, so layers
    // thinner than 3 d shear as 3|u|/(3 d) (docs/mixture.md, "Thin layers"); 0: 3|u|/h at any depth
    double grain_diameter = 0.0;
    // mu_m [Pa s]: the mixture's depth-averaged Newtonian viscous stress, div(mu_m h grad u) in the
    // momentum (docs/mixture.md, "A short-wave cutoff"); 0: none, the paper's model
    double mixture_viscosity = 0.0;
  };
  // its [model] keys (models/scene_keys.hpp)
  static constexpr std::array<ModelKey<Parameters>, 12> scene_keys{{
      {"basal_friction_angle", " degrees", 0.0, 90.0, true, true, &Parameters::basal_friction_angle},
      {"gravity", " m/s^2", 0.0, 1000.0, false, false, &Parameters::gravity},
      {"solid_density", " kg/m^3", 1e-9, INFINITY, false, true, &Parameters::solid_density},
      {"fluid_density", " kg/m^3", 0.0, INFINITY, false, true, &Parameters::fluid_density},
      {"critical_solid_fraction", "", 0.0, 1.0, true, true, &Parameters::critical_solid_fraction},
      {"permeability", " m^2", 1e-20, 1.0, false, true, &Parameters::permeability},
      {"fluid_viscosity", " Pa s", 0.0, INFINITY, false, true, &Parameters::fluid_viscosity},
      {"drag_coefficient", " N s/m^3", 0.0, INFINITY, false, true, &Parameters::drag_coefficient},
      {"dilatancy_k1", "", 0.0, INFINITY, false, true, &Parameters::dilatancy_k1},
      {"dilatancy_k2", "", 0.0, INFINITY, false, true, &Parameters::dilatancy_k2},
      {"grain_diameter", " m", 1e-9, 1.0, false, false, &Parameters::grain_diameter, KeyHash::when_set},
      {"mixture_viscosity", " Pa s", 0.0, 1e6, false, false, &Parameters::mixture_viscosity, KeyHash::when_set},
  }};
  static constexpr std::array<RefusedKey, 1> refused_keys{{
      {"bulk_density", "its density follows from solid_density, fluid_density and the solid fraction"},
  }};
  static KeyFault check(const Parameters& p) {
    if (p.fluid_density >= p.solid_density) return {"fluid_density", "must be below solid_density (grains heavier than the fluid)"};
    if (!(p.critical_solid_fraction > 0)) return {"critical_solid_fraction", "expected a number in (0, 1)"};
    if (p.mixture_viscosity > 0 && !(p.fluid_density > 0))  // its step bound takes the least density
      return {"mixture_viscosity", "needs a fluid_density above 0"};
    return {};
  }

  Parameters param;

  // tan(delta), tan(89 deg - delta), tan(89 deg): mu_s = tan(delta + psi) by the addition formula
  double tan_delta = 0.0, tan_limit = 0.0, tan_max = 0.0;
  double inverse_solid_density = 0.0, inverse_fluid_density = 0.0;  // 1 / rho~ (0 for a zero density)
  double viscosity_over_twice_permeability = 0.0;                     // mu_f / (2 k)

  // the material of `granfv bench` (docs/performance.md): paper Table 1 at 20 degrees, with dilatancy
  static Parameters bench_parameters() {
    Parameters p;
    p.basal_friction_angle = 20.0 * M_PI / 180;
    p.dilatancy_k1 = 1.0, p.dilatancy_k2 = 0.5;
    return p;
  }

  MixtureModel() : MixtureModel(Parameters{}) {}
  explicit MixtureModel(Parameters p)
      : param(p),
        tan_delta(std::tan(p.basal_friction_angle)),
        tan_limit(std::tan(max_friction_angle - p.basal_friction_angle)),
        tan_max(std::tan(max_friction_angle)),
        inverse_solid_density(p.solid_density > 0.0 ? 1.0 / p.solid_density : 0.0),
        inverse_fluid_density(p.fluid_density > 0.0 ? 1.0 / p.fluid_density : 0.0),
        viscosity_over_twice_permeability(p.fluid_viscosity / (2.0 * p.permeability)) {}
  static constexpr double max_friction_angle = 89.0 * M_PI / 180.0;

  // mu_m (Parameters::mixture_viscosity) and the least density a layer can have, min(rho_s~,
  // rho_f~): the solver's viscous fluxes and their step (solver/fluxes.cpp)
  double viscosity() const { return param.mixture_viscosity; }
  double least_density() const { return std::min(param.solid_density, param.fluid_density); }

  template <class T>
  T density(T phi) const {
    return param.solid_density * phi + param.fluid_density * (1.0 - phi);
  }

  template <class T>
  T depth(const T* U) const {
    const T fluid = U[M] - U[MS];
    return U[MS] * inverse_solid_density + (fluid > 0.0 ? fluid * inverse_fluid_density : 0.0);
  }
  template <class T>
  static T inertial_mass(const T* U) {
    return U[M];
  }
  double mass_of_prim(const double* P) const { return density(P[3]) * P[0]; }
  // The transported fraction m_s / m of primitives: rho_s~ phi / rho(phi).
  double fraction(const double* P) const {
    const double rho = density(P[3]);
    return rho > 0.0 ? param.solid_density * P[3] / rho : 0.0;
  }
  // The fraction at a reconstructed point of a cell whose own is Y (= m_s / m of its state) and
  // whose primitives `cell` have the fraction `cell_fraction` (= fraction(cell)): Y moved by the
  // fraction's change from the cell's phi to the point's, within [0, 1]; exactly Y where the
  // point has the cell's phi (order 1: the donor cell's value, to the bit).
  double fraction_at(double Y, double cell_fraction, const double* cell, const double* point) const {
    if (point[3] == cell[3]) return Y;
    return std::clamp(Y + (fraction(point) - cell_fraction), 0.0, 1.0);
  }

  template <class T>  // T: double or a Batch of cells or edge points
  void conserved(const T* P, T* U) const {
    const T m = density(P[3]) * P[0];
    U[M] = m;
    U[MS] = param.solid_density * P[3] * P[0];
    U[MU] = m * P[1];
    U[MV] = m * P[2];
  }
  template <class T>  // T: double or a Batch of cells
  void primitive(const T* U, T u, T v, T* P) const {
    const T h = depth(U);
    P[0] = h;
    P[1] = u;
    P[2] = v;
    P[3] = h > 0.0 ? lanes::clamp(U[MS] / (param.solid_density * h), 0.0, 1.0) : 0.0;
  }

  template <class T>
  T pressure(const T* P, T cos_zeta) const {
    return 0.5 * density(P[3]) * param.gravity * cos_zeta * P[0] * P[0];
  }
  // The mixture's bulk density rho(phi) [kg/m³] (loads and pressures), and the factor that turns a
  // momentum equation's terms, times area, into newtons: 1, its momenta are in kg m/s per m².
  double bulk_density(const double* P) const { return density(P[3]); }
  static double force_density() { return 1.0; }
  double weight(const double* P, double cos_zeta) const { return density(P[3]) * param.gravity * cos_zeta * P[0]; }
  template <class T>
  T celerity(const T* P, T cos_zeta) const {
    return lanes::sqrt(param.gravity * cos_zeta * P[0]);
  }

  template <class T>
  void flux(const T* P, T nx, T ny, T cos_zeta, T* F) const {
    const T un = P[1] * nx + P[2] * ny;
    const T m = density(P[3]) * P[0];
    const T p = pressure(P, cos_zeta);
    F[M] = m * un;
    F[MS] = param.solid_density * P[3] * P[0] * un;
    F[MU] = m * P[1] * un + p * nx;
    F[MV] = m * P[2] * un + p * ny;
  }

  void explicit_source(const double* U, const SlopeGeometry& s, double* S) const {
    S[M] = S[MS] = S[MV] = 0.0;
    S[MU] = param.gravity * s.sin_zeta * U[M];
  }

  // The coupled closure for depth h, speed |u|, solid fraction phi (docs/mixture.md). T: double, or a
  // Batch of cells (every branch is computed and selected lane by lane).
  template <class T>
  BasicMixtureClosure<T> closure(T h, T speed, T phi, T cos_zeta) const {
    const auto& p = param;
    const T rho = density(phi);
    const T g_c = p.gravity * cos_zeta;
    const T shear_rate = 3.0 * speed / (p.grain_diameter > 0.0 ? lanes::max(3.0 * p.grain_diameter, h) : h);
    const T A = (rho - p.fluid_density) * g_c * h;
    const T E = viscosity_over_twice_permeability * h * h * shear_rate;  // mu_f h² gdot / (2 k)
    const T D = p.dilatancy_k1 * (phi - p.critical_solid_fraction);
    const T K = p.dilatancy_k1 * p.dilatancy_k2 * p.fluid_viscosity * shear_rate;
    // T = tan psi: E T² + (A - D E) T - (D A + K) = 0, root with sigma_e = A + E T >= 0; the
    // discriminant (A + D E)² + 4 E K is never negative and the larger root is that one.
    const T b = A - D * E, q = D * A + K;
    const T s = A + D * E;
    const T root = lanes::sqrt(s * s + 4.0 * E * K);
    // larger root of E T² + b T - q = 0 without cancellation
    const T tan_psi_quadratic = b >= 0.0 ? (b + root > 0.0 ? 2.0 * q / (b + root) : 0.0) : (root - b) / (2.0 * E);
    // sigma_e = (s + root)/2, without cancellation when s < 0
    const T stress_quadratic = s >= 0.0 ? 0.5 * (s + root) : (root > -s ? 2.0 * E * K / (root - s) : 0.0);
    const auto at_rest = E <= 1e-300 * lanes::max(1.0, lanes::abs(b));  // linear
    const T tan_psi = at_rest ? (A > 0.0 ? q / A : 0.0) : tan_psi_quadratic;
    const T effective_stress = at_rest ? lanes::max(0.0, A) : stress_quadratic;
    const T phi_eq = effective_stress > 0.0 ? p.critical_solid_fraction - p.dilatancy_k2 * p.fluid_viscosity * shear_rate / effective_stress
                                            : (K > 0.0 ? -INFINITY : p.critical_solid_fraction);
    // mu_s = tan(delta + psi) with delta + psi clamped to [0, 89 deg]:
    // (tan delta + tan psi) / (1 - tan delta tan psi) inside, as atan and tan would give
    const T friction = tan_psi <= -tan_delta ? 0.0 : (tan_psi >= tan_limit ? tan_max : (tan_delta + tan_psi) / (1.0 - tan_delta * tan_psi));
    // no material: every field 0
    const auto wet = h > 0.0;
    BasicMixtureClosure<T> c;
    c.shear_rate = wet ? shear_rate : 0.0;
    c.tan_psi = wet ? tan_psi : 0.0;
    c.effective_stress = wet ? effective_stress : 0.0;
    c.pore_pressure = wet ? rho * g_c * h - effective_stress : 0.0;
    c.phi_eq = wet ? phi_eq : 0.0;
    c.friction = wet ? friction : 0.0;
    return c;
  }

  // Implicit step over tau: the dilatancy source on m_s (relaxing phi towards phi_eq, never
  // past it, and within (0, 1)), the linear drag k_fb (1 - phi) u (implicit), then Coulomb
  // friction as the projection q = 0 if |q*| <= tau mu_s N, else q* (1 - tau mu_s N / |q*|).
  // The closure (gdot, tan psi, phi_eq, sigma_e, mu_s) and the normal load N are the stage's
  // input state's (U_stage, conserved), as explicit sources' would be: over an SSP-RK2
  // step the two stages' rates, from U0 and U1, then average as the trapezoidal rule (second
  // order in time; the dry model's normal load likewise, docs/scheme.md "Time"). The drag and the
  // projection act on the tentative state. T: double, or a Batch of cells (common/batch.hpp).
  template <class T>
  void implicit_step(T* U, const T* U_stage, T cos_zeta, T kappa, double tau) const {
    const T m = U[M];
    const T h = depth(U);
    const T phi = lanes::clamp(U[MS] / (param.solid_density * h), 0.0, 1.0);
    const T inverse_m = 1.0 / m;
    const T momentum = lanes::sqrt(U[MU] * U[MU] + U[MV] * U[MV]);
    const T h_stage = depth(U_stage);
    const T phi_stage = h_stage > 0.0 ? lanes::clamp(U_stage[MS] / (param.solid_density * h_stage), 0.0, 1.0) : 0.0;
    // (a mass so small that 1/m overflows, a subnormal film, counts as none: inf times a zero
    // momentum or a zero drag would be NaN)
    const T inverse_m_stage_raw = U_stage[M] > 0.0 ? 1.0 / U_stage[M] : 0.0;
    const T inverse_m_stage = inverse_m_stage_raw < INFINITY ? inverse_m_stage_raw : 0.0;
    const T u_stage = U_stage[MU] * inverse_m_stage;
    const T speed_stage = lanes::sqrt(U_stage[MU] * U_stage[MU] + U_stage[MV] * U_stage[MV]) * inverse_m_stage;
    const BasicMixtureClosure<T> c = closure(h_stage, speed_stage, phi_stage, cos_zeta);
    T ms = U[MS];
    if (param.dilatancy_k1 != 0.0) {
      // dilatancy: d m_s/dt = -(rho_s rho_f~ / rho) h gdot tan psi (h gdot = 3 |u|, but in a layer
      // thinner than 3 grain diameters)
      const T rho = density(phi_stage);
      const T coefficient = -(param.solid_density * phi_stage * param.fluid_density / rho);
      const T rate = param.grain_diameter > 0.0 ? coefficient * (h_stage * c.shear_rate) * c.tan_psi
                                                : coefficient * 3.0 * speed_stage * c.tan_psi;
      T phi_new = solid_fraction(m, U[MS] + tau * rate);
      const T target = lanes::clamp(c.phi_eq, 1e-3, 1.0 - 1e-3);
      const auto dilating = c.tan_psi > 0.0, contracting = c.tan_psi < 0.0;
      phi_new = (dilating & (phi_new < target)) | (contracting & (phi_new > target)) ? target : phi_new;
      phi_new = lanes::clamp(phi_new, 1e-3, 1.0 - 1e-3);
      phi_new = (dilating & (phi_new > phi)) | (contracting & (phi_new < phi)) ? phi : phi_new;  // never the wrong way
      ms = speed_stage > 0.0 ? m * param.solid_density * phi_new / density(phi_new) : ms;
    }
    // drag, implicit: q = q* / (1 + tau k_fb (1 - phi) / m); none without a resistance (phi = 1
    // or k_fb = 0, where 0 / m of a subnormal m would be NaN)
    const T resistance = tau * param.drag_coefficient * (1.0 - phi);
    const T drag = resistance > 0.0 ? 1.0 / (1.0 + resistance * inverse_m) : 1.0;
    T qx = U[MU] * drag, qy = U[MV] * drag;
    // Coulomb friction
    const T normal = lanes::max(0.0, c.effective_stress + (param.solid_density - param.fluid_density) * kappa * h_stage *
                                         phi_stage * u_stage * u_stage);
    coulomb_projection(qx, qy, drag * momentum, tau * c.friction * normal);
    // no material: no momentum
    const auto wet = m > 0.0;
    U[MS] = wet ? ms : U[MS];
    U[MU] = wet ? qx : 0.0;
    U[MV] = wet ? qy : 0.0;
  }
  void implicit_step(double* U, const double* U_stage, const SlopeGeometry& s, double tau) const {
    implicit_step<double>(U, U_stage, s.cos_zeta, s.kappa, tau);
  }

  // model fields for the outputs (docs/mixture.md): lambda = p_bed / (rho g h c) (0: depleted pore
  // pressure, 1: full liquefaction)
  static constexpr int n_outputs = 5;
  static constexpr std::array<const char*, 5> output_names{"phi_s", "p_bed", "lambda", "rho", "tan_psi"};
  void outputs(const double* P, const SlopeGeometry& s, double* out) const {
    const double h = P[0], phi = P[3];
    const MixtureClosure c = closure(h, std::hypot(P[1], P[2]), phi, s.cos_zeta);
    const double lithostatic = density(phi) * param.gravity * s.cos_zeta * h;
    out[0] = h > 0.0 ? phi : 0.0;
    out[1] = c.pore_pressure;
    out[2] = lithostatic > 0.0 ? c.pore_pressure / lithostatic : 0.0;
    out[3] = h > 0.0 ? density(phi) : 0.0;
    out[4] = c.tan_psi;
  }

  // phi from the mixture mass m and the solid mass m_s: phi = m_s / (rho_s~ h).
  template <class T>
  T solid_fraction(T m, T ms) const {
    const T fluid = lanes::max(0.0, m - ms);
    const T h = ms * inverse_solid_density + fluid * inverse_fluid_density;
    return h > 0.0 ? ms / (param.solid_density * h) : 0.0;
  }
};

}  // namespace granfv
