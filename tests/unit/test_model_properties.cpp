// Properties every model must have (models/model.hpp), as typed tests over DryModel and
// MixtureModel on random states and normals: the central-upwind flux is consistent with the
// physical flux and conservative; the flux is rotationally invariant; the local speed bounds the
// eigenvalues of the flux Jacobian (computed with Eigen); conserved and primitive states convert
// back and forth; the explicit sources hold mass; the implicit step never reverses motion,
// never speeds it up, and never starts it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "models/dry.hpp"
#include "models/mixture.hpp"
#include "models/model.hpp"
#include "scheme/central_upwind.hpp"

using namespace granfv;

namespace {

static_assert(FlowModel<DryModel> && FlowModel<MixtureModel>);

template <class Model>
struct Sample;

template <>
struct Sample<DryModel> {
  static DryModel model() {
    DryModel::Parameters p;
    p.basal_friction_angle = 30 * M_PI / 180;
    return DryModel(p);
  }
  static void prim(std::mt19937& rng, double* P) {
    std::uniform_real_distribution<double> depth(0.0, 0.5), speed(-3.0, 3.0);
    P[0] = depth(rng), P[1] = speed(rng), P[2] = speed(rng);
  }
};

template <>
struct Sample<MixtureModel> {
  static MixtureModel model() {  // the paper's Table 1, with dilatancy
    MixtureModel::Parameters p;
    p.basal_friction_angle = 30 * M_PI / 180;
    p.dilatancy_k1 = 1.0, p.dilatancy_k2 = 0.5;
    return MixtureModel(p);
  }
  static void prim(std::mt19937& rng, double* P) {
    std::uniform_real_distribution<double> depth(0.0, 0.5), speed(-3.0, 3.0), phi(0.4, 0.7);
    P[0] = depth(rng), P[1] = speed(rng), P[2] = speed(rng), P[3] = phi(rng);
  }
};

template <class Model>
class ModelProperties : public ::testing::Test {
 protected:
  static constexpr int NC = Model::n_cons, NP = Model::n_prim;
  Model model = Sample<Model>::model();
  std::mt19937 rng{2026};
  void prim(double* P) { Sample<Model>::prim(rng, P); }
  std::pair<double, double> normal() {
    const double a = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng);
    return {std::cos(a), std::sin(a)};
  }
  // the primitive state of a conserved one (velocities = momenta / inertial mass)
  void to_prim(const double* U, double* P) const {
    const double m = Model::inertial_mass(U);
    model.primitive(U, U[Model::momentum_x] / m, U[Model::momentum_y] / m, P);
  }
};

using Models = ::testing::Types<DryModel, MixtureModel>;
TYPED_TEST_SUITE(ModelProperties, Models);

TYPED_TEST(ModelProperties, CentralUpwindIsConsistentAndConservative) {
  constexpr int NC = TestFixture::NC, NP = TestFixture::NP;
  for (int k = 0; k < 1000; ++k) {
    double PL[NP], PR[NP], H[NC], F[NC], H1[NC], H2[NC];
    this->prim(PL), this->prim(PR);
    const auto [nx, ny] = this->normal();
    central_upwind_flux(this->model, PL, PL, nx, ny, 0.8, true, H);
    this->model.flux(PL, nx, ny, 0.8, F);
    for (int v = 0; v < NC; ++v) EXPECT_NEAR(H[v], F[v], 1e-12 * (1 + std::abs(F[v])));
    // from L into R through n is minus from R into L through -n
    central_upwind_flux(this->model, PL, PR, nx, ny, 0.8, true, H1);
    central_upwind_flux(this->model, PR, PL, -nx, -ny, 0.8, true, H2);
    for (int v = 0; v < NC; ++v) EXPECT_NEAR(H1[v], -H2[v], 1e-12 * (1 + std::abs(H1[v])));
  }
}

TYPED_TEST(ModelProperties, FluxIsRotationallyInvariant) {
  // F(P)·n equals the rotation back of the x-flux of the state rotated into the normal's frame
  using Model = TypeParam;
  constexpr int NC = TestFixture::NC, NP = TestFixture::NP;
  const int mx = Model::momentum_x, my = Model::momentum_y;
  for (int k = 0; k < 500; ++k) {
    double P[NP], Pr[NP], F[NC], Fr[NC];
    this->prim(P);
    const auto [nx, ny] = this->normal();
    this->model.flux(P, nx, ny, 0.9, F);
    for (int v = 0; v < NP; ++v) Pr[v] = P[v];
    Pr[1] = P[1] * nx + P[2] * ny, Pr[2] = -P[1] * ny + P[2] * nx;
    this->model.flux(Pr, 1.0, 0.0, 0.9, Fr);
    const double scale = 1e-12 * (1 + std::abs(F[mx]) + std::abs(F[my]));
    for (int v = 0; v < NC; ++v)
      if (v != mx && v != my) EXPECT_NEAR(F[v], Fr[v], scale);
    EXPECT_NEAR(F[mx], Fr[mx] * nx - Fr[my] * ny, scale);
    EXPECT_NEAR(F[my], Fr[mx] * ny + Fr[my] * nx, scale);
  }
}

TYPED_TEST(ModelProperties, LocalSpeedBoundsTheEigenvaluesOfTheFluxJacobian) {
  // dF(U)·n/dU by central differences; every eigenvalue's size is at most |u_n| + celerity,
  // which the central-upwind flux returns as its local speed
  constexpr int NC = TestFixture::NC, NP = TestFixture::NP;
  for (int k = 0; k < 300; ++k) {
    double P[NP], U[NC];
    this->prim(P);
    P[0] = 0.05 + P[0];  // away from dry states, where the Jacobian is singular
    this->model.conserved(P, U);
    const auto [nx, ny] = this->normal();
    Eigen::Matrix<double, NC, NC> J;
    for (int j = 0; j < NC; ++j) {
      double Up[NC], Um[NC], Pp[NP], Pm[NP], Fp[NC], Fm[NC];
      const double d = 1e-6 * (1 + std::abs(U[j]));
      for (int v = 0; v < NC; ++v) Up[v] = Um[v] = U[v];
      Up[j] += d, Um[j] -= d;
      this->to_prim(Up, Pp), this->to_prim(Um, Pm);
      this->model.flux(Pp, nx, ny, 0.9, Fp);
      this->model.flux(Pm, nx, ny, 0.9, Fm);
      for (int i = 0; i < NC; ++i) J(i, j) = (Fp[i] - Fm[i]) / (2 * d);
    }
    double H[NC];
    const double a = central_upwind_flux(this->model, P, P, nx, ny, 0.9, true, H);
    const double un = P[1] * nx + P[2] * ny;
    EXPECT_NEAR(a, std::abs(un) + this->model.celerity(P, 0.9), 1e-12 * (1 + a));
    const Eigen::EigenSolver<Eigen::Matrix<double, NC, NC>> eig(J, false);
    for (int i = 0; i < NC; ++i) {
      EXPECT_NEAR(eig.eigenvalues()[i].imag(), 0.0, 1e-4 * (1 + a)) << "a complex wave speed";
      EXPECT_LE(std::abs(eig.eigenvalues()[i].real()), a * (1 + 1e-6) + 1e-6);
    }
  }
}

TYPED_TEST(ModelProperties, ConservedAndPrimitiveConvertBackAndForth) {
  constexpr int NC = TestFixture::NC, NP = TestFixture::NP;
  for (int k = 0; k < 1000; ++k) {
    double P[NP], U[NC], Q[NP];
    this->prim(P);
    P[0] += 1e-3;
    this->model.conserved(P, U);
    this->to_prim(U, Q);
    for (int v = 0; v < NP; ++v) EXPECT_NEAR(Q[v], P[v], 1e-12 * (1 + std::abs(P[v])));
    EXPECT_NEAR(this->model.depth(U), P[0], 1e-14);
  }
}

TYPED_TEST(ModelProperties, ExplicitSourcesHoldMass) {
  // gravity along the slope moves momentum only: every component but the momenta has no source
  using Model = TypeParam;
  constexpr int NC = TestFixture::NC, NP = TestFixture::NP;
  for (int k = 0; k < 200; ++k) {
    double P[NP], U[NC], S[NC];
    this->prim(P);
    this->model.conserved(P, U);
    const double zeta = std::uniform_real_distribution<double>(-1.0, 1.0)(this->rng);
    this->model.explicit_source(U, SlopeGeometry{std::sin(zeta), std::cos(zeta), 0.0}, S);
    for (int v = 0; v < NC; ++v)
      if (v != Model::momentum_x && v != Model::momentum_y) EXPECT_EQ(S[v], 0.0);
  }
}

TYPED_TEST(ModelProperties, ImplicitStepNeverReversesSpeedsUpOrStartsMotion) {
  using Model = TypeParam;
  constexpr int NC = TestFixture::NC, NP = TestFixture::NP;
  const int mx = Model::momentum_x, my = Model::momentum_y;
  std::uniform_real_distribution<double> step(0.0, 0.2), zeta(0.0, 0.6);
  for (int k = 0; k < 1000; ++k) {
    double P[NP], U[NC];
    this->prim(P);
    P[0] += 1e-3;
    this->model.conserved(P, U);
    const double qx = U[mx], qy = U[my], z = zeta(this->rng);
    const SlopeGeometry slope{std::sin(z), std::cos(z), 0.0};
    double Ustage[NC];
    std::copy_n(U, NC, Ustage);
    this->model.implicit_step(U, Ustage, slope, step(this->rng));
    EXPECT_GE(U[mx] * qx + U[my] * qy, 0.0) << "the motion reversed";
    EXPECT_LE(std::hypot(U[mx], U[my]), std::hypot(qx, qy) * (1 + 1e-14)) << "the friction sped the flow up";
    // at rest it stays at rest
    double R[NP], V[NC];
    for (int v = 0; v < NP; ++v) R[v] = P[v];
    R[1] = R[2] = 0.0;
    this->model.conserved(R, V);
    double Vstage[NC];
    std::copy_n(V, NC, Vstage);
    this->model.implicit_step(V, Vstage, slope, step(this->rng));
    EXPECT_EQ(V[mx], 0.0);
    EXPECT_EQ(V[my], 0.0);
  }
}

}  // namespace

// The optional hooks are in the concept: a model declares each whole or not at all.
namespace {
struct DryWithHalfAViscosity : DryModel {  // a viscosity without the least density that bounds its step
  double viscosity() const { return 1.0; }
};
}  // namespace
static_assert(ViscousModel<MixtureModel> && !ViscousModel<DryModel>);
static_assert(FractionModel<MixtureModel> && !FractionModel<DryModel>);
static_assert(!FlowModel<DryWithHalfAViscosity>, "a half-declared hook is refused by the concept");
