// Options of the central-upwind scheme (docs/scheme.md). Every one is a scene key under [numerics].
#pragma once
#include <string>

namespace granfv {

enum class Limiter { minmod, barth_jespersen, none };
// SSP Runge–Kutta methods (Gottlieb, Shu & Tadmor 2001; Ketcheson 2008 for the s-stage second
// order ones, SSP coefficient s - 1: the step is s - 1 Euler steps long for s stages)
enum class TimeIntegrator { euler, ssp_rk2, ssp_rk3, ssp_rk32, ssp_rk42 };

struct SchemeOptions {
  int order = 2;                       // 1: piecewise constant; 2: piecewise linear, limited
  Limiter limiter = Limiter::barth_jespersen;  // the fastest for a given error (docs/accuracy.md)
  TimeIntegrator time_integrator = TimeIntegrator::ssp_rk2;
  int edge_gauss_points = 1;           // 1 (midpoint) or 2 (Gauss–Legendre) per edge
  double cfl = 0.45;                   // dt = cfl * min(inradius / local speed)
  double desingularisation_depth = 1e-5;  // [m] u = sqrt(2) h q / sqrt(h^4 + max(h^4, eps^4))
  double dry_depth = 1e-5;             // [m] below it a cell keeps its mass but no momentum (GeoClaw's dry tolerance)
  double speed_limit_depth = 1e-4;     // [m] thinner cells: |u| <= the neighbours' largest |u| + 2c (0: off)
  double max_speed = 1000.0;           // [m/s] a faster cell stops the run as non-physical
  bool draining = true;                // limit outflow to the cell's content (Bollermann et al. 2013)
  bool wet_dry_reconstruction = true;  // flat surface in partially flooded cells (Liu et al. 2018)
  bool rest_preserving = true;         // no numerical diffusion between cells exactly at rest
  bool active_set = true;              // compute only cells with material and their neighbours
  int time_levels = 1;                 // local time steps: cells step 2^m finest steps, m < time_levels (1: off)
  static constexpr int max_time_levels = 6;
};

const char* to_string(Limiter l);
// The limiter of a name to_string gives; the caller has checked the name (anything else: none).
Limiter limiter_named(const std::string& name);
const char* to_string(TimeIntegrator t);

}  // namespace granfv
