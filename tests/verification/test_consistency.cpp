// The consistency of the semi-discrete operator (verification/consistency.hpp, docs/scheme.md):
// smooth fields with a varying solid fraction on a curved chute with a bed bump, the scheme's
// right-hand side against the equations', in the weak norm (against smooth test functions),
// over unstructured triangles of 0.1, 0.05 and 0.025 m. Before the bed source took the cell's
// weight coefficient, the momentum's error stalled at every order (mixture, second order: the
// cross-slope momentum at 4.6e-2 from 0.05 m on; the dry model's downslope momentum at 7.9e-3).
#include <gtest/gtest.h>

#include <cmath>

#include "verification/consistency.hpp"

using namespace granfv;
using namespace granfv::verification;

namespace {

const std::vector<double> sizes = {0.1, 0.05, 0.025};

// Least-squares slope of log(weak error of component v) against log size.
double weak_order(const std::vector<ConsistencyResult>& runs, int v) {
  double mx = 0, my = 0;
  const double n = static_cast<double>(runs.size());
  for (const auto& r : runs) mx += std::log(r.size) / n, my += std::log(r.weak[v]) / n;
  double sxy = 0, sxx = 0;
  for (const auto& r : runs) {
    const double dx = std::log(r.size) - mx;
    sxy += dx * (std::log(r.weak[v]) - my);
    sxx += dx * dx;
  }
  return sxy / sxx;
}

std::vector<ConsistencyResult> runs(const std::string& model, const SchemeOptions& o) {
  std::vector<ConsistencyResult> out;
  for (double s : sizes) out.push_back(consistency(model, s, o));
  return out;
}

SchemeOptions scheme(int order, Limiter limiter, int gauss_points) {
  SchemeOptions o;
  o.order = order;
  o.limiter = limiter;
  o.edge_gauss_points = gauss_points;
  return o;
}

// every component, the mixture's solid mass included (its flux took the donor cell's fraction,
// first order: weak order 0.6, until the edge fraction was reconstructed)
std::vector<int> asserted(const std::string& model) { return model == "dry" ? std::vector{0, 1, 2} : std::vector{0, 1, 2, 3}; }

}  // namespace

TEST(Consistency, SecondOrderIsSecondOrderConsistentWithVaryingFractionAndInclination) {
  // measured (weak, mixture, default scheme): m 2.9e-2, 7.8e-3, 2.0e-3; mu 3.2e-3, 8.7e-4,
  // 2.2e-4; mv 6.6e-3, 1.6e-3, 4.0e-4: orders 1.9 to 2.0; the dry model's alike
  for (const std::string model : {"dry", "mixture"}) {
    const auto r = runs(model, SchemeOptions{});
    for (int v : asserted(model)) EXPECT_GE(weak_order(r, v), 1.8) << model << " " << r[0].components[v];
  }
}

TEST(Consistency, TwoGaussPointsUnlimitedAndFirstOrderAreConsistentToo) {
  // two Gauss points unlimited: orders 1.98 to 2.0; with Barth–Jespersen 1.2 to 1.5 (its
  // clipping at six points per cell flattens smooth extrema: docs/accuracy.md); first order 1.0
  for (const std::string model : {"dry", "mixture"}) {
    const auto two = runs(model, scheme(2, Limiter::none, 2));
    const auto first = runs(model, scheme(1, Limiter::minmod, 1));
    for (int v : asserted(model)) {
      EXPECT_GE(weak_order(two, v), 1.8) << model << " " << two[0].components[v];
      EXPECT_GE(weak_order(first, v), 0.9) << model << " " << first[0].components[v];
    }
  }
}

TEST(Consistency, MixtureReleaseAtFirstAndSecondOrderConvergesToOneSolution) {
  // relative L1 of the binned depth, granfv verify release: first against second order 0.099,
  // 0.059, 0.031; second order against the 0.0125 m run 0.056, 0.022; first 0.144, 0.069, 0.031
  const ReleaseResult ref = mixture_release(0.0125, SchemeOptions{});
  SchemeOptions first;
  first.order = 1;
  first.time_integrator = TimeIntegrator::euler;
  std::vector<double> between, second_error, first_error;
  for (double size : {0.1, 0.05, 0.025}) {
    const ReleaseResult a = mixture_release(size, first), b = mixture_release(size, SchemeOptions{});
    between.push_back(release_distance(a.depth, b.depth));
    second_error.push_back(release_distance(b.depth, ref.depth));
    first_error.push_back(release_distance(a.depth, ref.depth));
    EXPECT_LT(release_distance(a.solid, b.solid), 1.1 * between.back()) << size;  // the solid goes with the depth
  }
  for (int k = 1; k < 3; ++k) {
    EXPECT_LT(between[k], 0.65 * between[k - 1]) << k;       // at order >= 0.6 (measured 0.74, 0.94)
    EXPECT_LT(first_error[k], 0.55 * first_error[k - 1]) << k;  // measured 1.06, 1.16
  }
  EXPECT_LT(second_error[1], 0.5 * second_error[0]);  // measured 1.30 (the last pair nears the reference)
}
