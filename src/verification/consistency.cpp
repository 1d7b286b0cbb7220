#include "verification/consistency.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "common/error.hpp"
#include "mesh/gmsh_io.hpp"
#include "models/dry.hpp"
#include "models/mixture.hpp"
#include "solver/solver.hpp"

namespace granfv::verification {
namespace {

constexpr double deg = M_PI / 180;
// the domain, and the box inside it where the test functions live and the cells are measured
constexpr double x0 = 0.0, x1 = 2.0, y0 = -0.6, y1 = 0.6;
constexpr double bx0 = 0.25, bx1 = 1.75, by0 = -0.35, by1 = 0.35;

double bed(double x, double y) { return 0.03 * std::exp(-((x - 1) * (x - 1) + y * y) / 0.08); }

// the prescribed primitives (h, u, v[, phi]): smooth, wet, phi varying
void fields(double x, double y, double* P, int np) {
  P[0] = 0.1 + 0.02 * std::sin(2 * x + 1) * std::cos(3 * y);
  P[1] = 1.0 + 0.2 * std::cos(1.5 * x - y);
  P[2] = 0.3 * std::sin(x + 2 * y);
  if (np > 3) P[3] = 0.55 + 0.04 * std::sin(3 * x + 2 * y + 0.5);
}

// test functions: a smooth bump on the box, and it times a wave along and across
double test_function(int k, double x, double y) {
  const double xi = (x - bx0) / (bx1 - bx0), eta = (y - by0) / (by1 - by0);
  if (xi <= 0 || xi >= 1 || eta <= 0 || eta >= 1) return 0.0;
  const double bump = std::pow(std::sin(M_PI * xi) * std::sin(M_PI * eta), 2);
  return k == 0 ? bump : k == 1 ? bump * std::sin(2 * M_PI * xi) : bump * std::cos(2 * M_PI * eta);
}
constexpr int n_tests = 3;

// Dunavant's 7-point rule on the triangle (degree 5): barycentric (a, b, b) and permutations
struct QuadPoint {
  double l0, l1, l2, w;
};
constexpr double a1 = 0.059715871789770, b1 = 0.470142064105115, a2 = 0.797426985353087, b2 = 0.101286507323456;
constexpr double w0 = 0.225, w1 = 0.132394152788506, w2 = 0.125939180544827;
constexpr QuadPoint quadrature[7] = {{1.0 / 3, 1.0 / 3, 1.0 / 3, w0}, {a1, b1, b1, w1}, {b1, a1, b1, w1}, {b1, b1, a1, w1},
                                     {a2, b2, b2, w2},                {b2, a2, b2, w2}, {b2, b2, a2, w2}};

// the point of cell c at barycentric coordinates (l0, l1, l2)
std::array<double, 2> point_of(const Mesh& m, int c, double l0, double l1, double l2) {
  const auto& n = m.cell_nodes[c];
  return {l0 * m.node_x[n[0]] + l1 * m.node_x[n[1]] + l2 * m.node_x[n[2]],
          l0 * m.node_y[n[0]] + l1 * m.node_y[n[1]] + l2 * m.node_y[n[2]]};
}

// the 7-point average over cell c of the N values f(x, y, values)
template <int N, class F>
void cell_average(const Mesh& m, int c, F f, double* average) {
  for (int v = 0; v < N; ++v) average[v] = 0.0;
  for (const auto& q : quadrature) {
    const auto [x, y] = point_of(m, c, q.l0, q.l1, q.l2);
    double values[N];
    f(x, y, values);
    for (int v = 0; v < N; ++v) average[v] += q.w * values[v];
  }
}

// The weak error of each conserved component (over the smooth test functions) and its cell-wise
// relative L1 error over the interior cells, of the operator R against the exact one, into r
void measure_errors(const Mesh& m, int NC, const std::vector<double>& R, const std::vector<double>& exact,
                    ConsistencyResult& r) {
  const int n = m.n_cells;
  for (int v = 0; v < NC; ++v) {
    double worst = 0.0, err = 0.0, norm = 0.0;
    for (int k = 0; k < n_tests; ++k) {
      double e = 0.0, s = 0.0;
      for (int c = 0; c < n; ++c) {
        const double psi = test_function(k, m.centroid_x[c], m.centroid_y[c]) * m.area[c];
        const std::size_t i = static_cast<std::size_t>(v) * n + c;
        e += (R[i] - exact[i]) * psi;
        s += std::abs(exact[i] * psi);
      }
      worst = std::max(worst, std::abs(e) / s);
    }
    int interior = 0;
    for (int c = 0; c < n; ++c) {
      const double x = m.centroid_x[c], y = m.centroid_y[c];
      if (x <= bx0 || x >= bx1 || y <= by0 || y >= by1) continue;
      const std::size_t i = static_cast<std::size_t>(v) * n + c;
      err += std::abs(R[i] - exact[i]) * m.area[c];
      norm += std::abs(exact[i]) * m.area[c];
      ++interior;
    }
    r.interior_cells = interior;
    r.weak.push_back(worst);
    r.pointwise.push_back(err / norm);
  }
}

template <class Model>
ConsistencyResult check(const Model& model, const std::string& name, double size, const SchemeOptions& options) {
  constexpr int NC = Model::n_cons, NP = Model::n_prim;
  const ChuteProfile chute({ChuteSegment{x1 - x0, 40 * deg, 20 * deg}}, x0);
  const Mesh m = build_mesh(mesh_rectangle(x0, x1, y0, y1, size, {"wall", "wall", "wall", "wall"}, bed));
  Solver<Model> solver(m, chute, model, options, {BoundaryCondition{BoundaryKind::wall, {}}});

  auto conserved_at = [&](double x, double y, double* U) {
    double P[NP];
    fields(x, y, P, NP);
    model.conserved(P, U);
  };
  // the flux along (nx, ny) at a point
  auto flux_at = [&](double x, double y, double nx, double ny, double* F) {
    double P[NP];
    fields(x, y, P, NP);
    model.flux(P, nx, ny, std::cos(chute.zeta(x)), F);
  };
  // the equations' right-hand side at a point, grad b the cell's (the mesh's linear bed)
  auto rhs_at = [&](double x, double y, const std::array<double, 2>& grad_b, double* R) {
    constexpr double d = 1e-3;  // fourth-order central differences of the flux
    double Fp[NC], Fm[NC], Fpp[NC], Fmm[NC];
    for (int v = 0; v < NC; ++v) R[v] = 0.0;
    for (int dir = 0; dir < 2; ++dir) {
      const double nx = dir == 0, ny = dir == 1;
      flux_at(x + d * nx, y + d * ny, nx, ny, Fp);
      flux_at(x - d * nx, y - d * ny, nx, ny, Fm);
      flux_at(x + 2 * d * nx, y + 2 * d * ny, nx, ny, Fpp);
      flux_at(x - 2 * d * nx, y - 2 * d * ny, nx, ny, Fmm);
      for (int v = 0; v < NC; ++v) R[v] -= (8 * (Fp[v] - Fm[v]) - (Fpp[v] - Fmm[v])) / (12 * d);
    }
    double U[NC], S[NC], P[NP];
    conserved_at(x, y, U);
    model.explicit_source(U, chute.local(x), S);
    fields(x, y, P, NP);
    const double weight = model.weight(P, std::cos(chute.zeta(x)));
    for (int v = 0; v < NC; ++v) R[v] += S[v];
    R[Model::momentum_x] -= weight * grad_b[0];
    R[Model::momentum_y] -= weight * grad_b[1];
  };

  const int n = m.n_cells;
  std::vector<double> exact(static_cast<std::size_t>(NC) * n, 0.0);
  for (int c = 0; c < n; ++c) {
    double Uavg[NC], Ravg[NC];
    cell_average<NC>(m, c, conserved_at, Uavg);
    cell_average<NC>(m, c, [&](double x, double y, double* R) { rhs_at(x, y, m.cell_bed_gradient[c], R); }, Ravg);
    for (int v = 0; v < NC; ++v) {
      solver.mutable_cons(v)[c] = Uavg[v];
      exact[static_cast<std::size_t>(v) * n + c] = Ravg[v];
    }
  }
  std::vector<double> R;
  solver.semi_discrete_rhs(R);

  ConsistencyResult r;
  r.model = name;
  r.size = size;
  r.cells = n;
  measure_errors(m, NC, R, exact, r);
  return r;
}

}  // namespace

ReleaseResult mixture_release(double size, const SchemeOptions& options) {
  constexpr double length = 4.0, half_width = 0.6, bin = 0.1;
  const ChuteProfile chute({ChuteSegment{length, 35 * deg, 15 * deg}}, 0.0);
  const Mesh m = build_mesh(mesh_rectangle(0, length, -half_width, half_width, size, {"wall", "wall", "wall", "wall"}));
  MixtureModel::Parameters p;
  p.basal_friction_angle = 25 * deg;
  const MixtureModel model(p);
  Solver<MixtureModel> solver(m, chute, model, options, {BoundaryCondition{BoundaryKind::wall, {}}});
  // the cap h = 0.1 (1 - r²/R²)² about (0.8, 0), R = 0.35 m, averaged by the 7-point rule
  auto primitives = [](double x, double y, double* P) {
    const double r2 = ((x - 0.8) * (x - 0.8) + y * y) / (0.35 * 0.35);
    P[0] = r2 < 1 ? 0.1 * (1 - r2) * (1 - r2) : 0.0;
    P[1] = P[2] = 0.0;
    P[3] = 0.55 + 0.05 * std::tanh((x - 0.8) / 0.15);
  };
  for (int c = 0; c < m.n_cells; ++c) {
    double Uavg[4];
    cell_average<4>(m, c, [&](double x, double y, double* U) {
      double P[4];
      primitives(x, y, P);
      model.conserved(P, U);
    }, Uavg);
    for (int v = 0; v < 4; ++v) solver.mutable_cons(v)[c] = Uavg[v];
  }
  constexpr double end = 0.4;
  while (solver.time < end * (1 - 1e-14)) solver.step(end - solver.time);

  ReleaseResult r;
  r.size = size;
  r.cells = m.n_cells;
  r.steps = solver.steps;
  const int nx = static_cast<int>(std::lround(length / bin)), ny = static_cast<int>(std::lround(2 * half_width / bin));
  r.depth.assign(static_cast<std::size_t>(nx) * ny, 0.0);
  r.solid.assign(r.depth.size(), 0.0);
  // each cell's content spread over the bins by its 64 sub-triangles (centroids of the
  // triangle's split into 8 x 8), so cells larger than a bin are binned right too
  constexpr int split = 8;
  for (int c = 0; c < m.n_cells; ++c) {
    const double h = solver.depth(c) * m.area[c] / (bin * bin * split * split);
    const double ms = solver.cons(MixtureModel::MS)[c] * m.area[c] / (bin * bin * split * split);
    auto add = [&](double l1, double l2) {
      const auto [x, y] = point_of(m, c, 1 - l1 - l2, l1, l2);
      const int i = std::clamp(static_cast<int>(x / bin), 0, nx - 1);
      const int j = std::clamp(static_cast<int>((y + half_width) / bin), 0, ny - 1);
      r.depth[static_cast<std::size_t>(i) * ny + j] += h;
      r.solid[static_cast<std::size_t>(i) * ny + j] += ms;
    };
    for (int a = 0; a < split; ++a)
      for (int b = 0; a + b < split; ++b) {
        add((a + 1.0 / 3) / split, (b + 1.0 / 3) / split);
        if (a + b < split - 1) add((a + 2.0 / 3) / split, (b + 2.0 / 3) / split);
      }
  }
  return r;
}

double release_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d += std::abs(a[i] - b[i]), norm += std::abs(b[i]);
  return d / norm;
}

ConsistencyResult consistency(const std::string& model, double size, const SchemeOptions& options) {
  if (model == DryModel::name) {
    ConsistencyResult r = check(DryModel(DryModel::Parameters{}), model, size, options);
    r.components = {"h", "hu", "hv"};
    return r;
  }
  if (model == MixtureModel::name) {
    MixtureModel::Parameters p;
    p.solid_density = 2700;
    p.fluid_density = 1100;
    ConsistencyResult r = check(MixtureModel(p), model, size, options);
    r.components = {"m", "m_s", "mu", "mv"};
    return r;
  }
  throw InputError("verify consistency", "--model", "unknown model \"" + model + "\" (expected dry or mixture)");
}

}  // namespace granfv::verification
