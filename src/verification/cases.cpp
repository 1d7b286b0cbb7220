#include "verification/cases.hpp"

#include <chrono>
#include <cstdio>
#include <cmath>
#include <functional>
#include <map>
#include <memory>

#include "common/error.hpp"
#include "mesh/gmsh_io.hpp"
#include "models/dry.hpp"
#include "solver/solver.hpp"
#include "verification/exact.hpp"

namespace granfv::verification {
namespace {

constexpr double deg = M_PI / 180;

// A strip for 1-D solutions: four triangle sizes wide, walls along its sides.
Mesh strip(double x0, double x1, double size, const std::function<double(double, double)>& bed, const std::string& left,
           const std::string& right) {
  return build_mesh(mesh_rectangle(x0, x1, 0.0, 4 * size, size, {"wall", right, "wall", left}, bed));
}

using ExactFn = std::function<exact::State(double x, double y, double t)>;

// Where a front is measured: the largest (leading) or smallest x in [x_lo, x_hi] of a cell
// centroid whose depth exceeds `threshold`; the same rule on the exact cell averages.
struct FrontRule {
  double threshold = 0, x_lo = -INFINITY, x_hi = INFINITY;
  bool leading = true;
};

struct Setup {
  Mesh mesh;
  ChuteProfile chute;
  DryModel model;
  std::map<std::string, BoundaryCondition> boundaries;  // by mesh name
  ExactFn exact;
  double end_time = 0;
  // steady cases run until the depth's relative L1 change over one second falls below
  // steady_tolerance, or to end_time
  bool steady = false;
  double steady_tolerance = 1e-6;
  double start_level = 0, start_discharge = 0;  // steady cases start from this level and discharge
  FrontRule front;
};

// Cell averages of the exact depth and momenta by the edge-midpoint rule: exact for quadratics,
// so the averaging error stays below the scheme's in the order study (cell_average's 16-point
// midpoint rule is only second order).
void exact_averages(const Mesh& m, const ExactFn& f, double t, std::vector<double>& h, std::vector<double>& hu,
                    std::vector<double>& hv) {
  h.assign(m.n_cells, 0);
  hu.assign(m.n_cells, 0);
  hv.assign(m.n_cells, 0);
  for (int c = 0; c < m.n_cells; ++c) {
    const auto& n = m.cell_nodes[c];
    for (int i = 0; i < 3; ++i) {
      const int a = n[i], b = n[(i + 1) % 3];
      const exact::State s = f(0.5 * (m.node_x[a] + m.node_x[b]), 0.5 * (m.node_y[a] + m.node_y[b]), t);
      h[c] += s.h / 3;
      hu[c] += s.h * s.u / 3;
      hv[c] += s.h * s.v / 3;
    }
  }
}

double front_position(const Mesh& m, const double* h, const FrontRule& r) {
  double x = r.leading ? -INFINITY : INFINITY;
  for (int c = 0; c < m.n_cells; ++c) {
    const double xc = m.centroid_x[c];
    if (h[c] > r.threshold && xc >= r.x_lo && xc <= r.x_hi) x = r.leading ? std::max(x, xc) : std::min(x, xc);
  }
  return x;
}

// A plane chute of inclination zeta from x_start over length, basal friction angle delta.
void incline(Setup& s, double x_start, double length, double zeta, double delta) {
  s.chute = ChuteProfile({ChuteSegment{length, zeta, zeta}}, x_start);
  DryModel::Parameters p;
  p.basal_friction_angle = delta;
  s.model = DryModel(p);
}

// the steady flows over a bump (SWASHES §3.1.1): their inlet discharge, outlet and start
void set_up_bump(Setup& s, const std::string& name, double size) {
  const auto kind = name == "bump_subcritical"     ? exact::BumpFlow::subcritical
                    : name == "bump_transcritical" ? exact::BumpFlow::transcritical
                                                   : exact::BumpFlow::jump;
  const exact::BumpFlow bf(kind);
  s.mesh = strip(0, 25, size, [](double x, double) { return exact::BumpFlow::bed(x); }, "inlet", "outlet");
  BoundaryCondition inlet{BoundaryKind::discharge, {1.0}};
  inlet.discharge = bf.q;
  BoundaryCondition outlet{BoundaryKind::outflow, {}};
  if (kind != exact::BumpFlow::transcritical) {
    outlet.kind = BoundaryKind::fixed_depth;
    outlet.depth = bf.h_out;
  }
  s.boundaries["inlet"] = inlet;
  s.boundaries["outlet"] = outlet;
  s.exact = [bf](double x, double, double) { return exact::State{bf.depth(x), bf.q / bf.depth(x), 0}; };
  s.steady = true;
  s.start_level = kind == exact::BumpFlow::transcritical ? 0.66 : bf.h_out;
  s.start_discharge = bf.q;
  s.end_time = 300.0;  // the longest it may take to settle
  if (kind == exact::BumpFlow::jump) {
    // the jump: the first cell past the crest deeper than the mean conjugate depth
    s.front = FrontRule{0.5 * (bf.depth(bf.jump_x - 1e-9) + bf.depth(bf.jump_x + 1e-9)), 10.5, 25.0, false};
  }
}

// the incline cases on a plan-view terrain
void set_up_terrain_incline(Setup& s, const std::string& name, double size) {
  // The two incline cases on a plan-view terrain (docs/terrain.md): the plane b = -tan(theta) x
  // as the bed, meshed in plan at the size times cos(theta) (the chute's resolution along the
  // slope); the exact state at plan x is the chute's at s = x / cos(theta), as the column's
  // plan depth h_n / cos(theta) and plan velocity (u cos(theta), v)
  const bool dam = name == "terrain_dam_break";
  const double theta = (dam ? 22 : 40) * deg, c = std::cos(theta), slope = std::tan(theta);
  const double x0 = dam ? -20 : -3, x1 = dam ? 40 : 10.5;
  s.mesh = build_mesh(mesh_rectangle(x0 * c, x1 * c, 0.0, 4 * size, size * c,
                                     {"wall", "wall", "wall", dam ? "upper" : "wall"},
                                     [slope](double x, double) { return -slope * x; }));
  s.mesh.plan_view = true;
  if (dam) s.boundaries["upper"] = BoundaryCondition{BoundaryKind::outflow, {}};
  DryModel::Parameters p;
  p.basal_friction_angle = (dam ? 21 : 24) * deg;
  s.model = DryModel(p);
  ExactFn on_slope;
  if (dam) {
    const exact::GranularDamBreak gd(1.0, theta, 21 * deg);
    on_slope = [gd](double x, double, double t) { return gd.at(x, t); };
  } else {
    const exact::SlidingCap cap(theta, 24 * deg, 0.1, 2.0, 0.0);
    on_slope = [cap](double x, double, double t) { return cap.at(x, t); };
  }
  s.exact = [on_slope, c](double x, double y, double t) {
    const exact::State e = on_slope(x / c, y, t);
    return exact::State{e.h / c, e.u * c, e.v};
  };
  s.end_time = dam ? 5.0 : 2.0;
  s.front.threshold = (dam ? 1e-2 : 1e-3) / c;
}

// the 2-D similarity solution on a plan-view terrain
void set_up_terrain_similarity(Setup& s, const std::string& name, double size) {
  // Hutter et al. (1993)'s spreading cap as AvaFrame's avaSimilaritySol sets it: 4 m high (normal
  // to the slope), 80 m in radius on the 35 degree plane, delta = 25 degrees, to t = 5 s; in plan
  // as the terrain cases above, walls beyond its reach (at 5 s the cap spans xi in [-66, 113],
  // |y| < 83 m on the slope). The solution takes the friction across the slope as g C v / u_c
  // for g C v / |u|, so it solves the equations exactly only without friction: the frictionless
  // twin (delta = 0, xi in [-19, 160] at 5 s) has no such approximation (docs/terrain.md)
  const bool friction = name == "terrain_similarity";
  const double theta = 35 * deg, delta = (friction ? 25 : 0) * deg, c = std::cos(theta), slope = std::tan(theta);
  const double xi0 = -90, xi1 = friction ? 130 : 180;  // the cap starts on xi in [-80, 80]
  s.mesh = build_mesh(mesh_rectangle(xi0 * c, xi1 * c, -95, 95, size * c, {"wall", "wall", "wall", "wall"},
                                     [slope](double x, double) { return -slope * x; }));
  s.mesh.plan_view = true;
  DryModel::Parameters p;
  p.basal_friction_angle = delta;
  s.model = DryModel(p);
  s.end_time = 5.0;
  const auto cap = std::make_shared<const exact::SpreadingCap>(theta, delta, 4.0, 80.0, s.end_time);
  s.exact = [cap, c](double x, double y, double t) {
    const exact::State e = cap->at(x / c, y, t);
    return exact::State{e.h / c, e.u * c, e.v};
  };
  s.front.threshold = 1e-2 / c;
}

Setup make_setup(const std::string& name, double size) {
  Setup s;
  auto wall = BoundaryCondition{BoundaryKind::wall, {}};
  s.boundaries["wall"] = wall;
  if (name == "ritter") {
    // Ritter's dry-bed dam break: h0 = 1 m for x < 5 on [0, 10], to t = 0.5 s
    s.mesh = strip(0, 10, size, nullptr, "wall", "wall");
    s.exact = [](double x, double, double t) { return exact::ritter(1.0, 5.0, x, t); };
    s.end_time = 0.5;
    s.front.threshold = 1e-2;  // 1 % of the initial depth, as for every dry front here
  } else if (name == "stoker") {
    // Stoker's wet-bed dam break (SWASHES): 5 mm on 1 mm, dam at 5 m of 10, to t = 6 s
    const exact::Stoker st(0.005, 0.001, 5.0);
    s.mesh = strip(0, 10, size, nullptr, "wall", "wall");
    s.exact = [st](double x, double, double t) { return st.at(x, t); };
    s.end_time = 6.0;
    s.front.threshold = 0.5 * (st.h_mid + st.h_right);
  } else if (name == "thacker") {
    // Thacker's planar surface rotating in a paraboloid, one period
    const exact::Thacker th;
    s.mesh = build_mesh(mesh_rectangle(0, th.L, 0, th.L, size, {"wall", "wall", "wall", "wall"},
                                       [th](double x, double y) { return th.bed(x, y); }));
    s.exact = [th](double x, double y, double t) { return th.at(x, y, t); };
    s.end_time = th.period();
  } else if (name == "bump_subcritical" || name == "bump_transcritical" || name == "bump_jump") {
    set_up_bump(s, name, size);
  } else if (name == "granular_dam_break") {
    // Mangeney et al. (2000): 1 m of grains for x <= 0 on a 22 degree incline, delta = 21 degrees,
    // to t = 5 s (front at 32.4514 m); the uniform part enters through the open upper end
    const exact::GranularDamBreak gd(1.0, 22 * deg, 21 * deg);
    s.mesh = strip(-20, 40, size, nullptr, "upper", "wall");
    s.boundaries["upper"] = BoundaryCondition{BoundaryKind::outflow, {}};
    incline(s, -20.0, 60.0, gd.theta, gd.delta);
    s.exact = [gd](double x, double, double t) { return gd.at(x, t); };
    s.end_time = 5.0;
    s.front.threshold = 1e-2;
  } else if (name == "sliding_cap") {
    // Savage & Hutter's parabolic cap: H0 = 0.1 m, L0 = 2 m on 40 degrees, delta = 24, to t = 2 s
    const exact::SlidingCap cap(40 * deg, 24 * deg, 0.1, 2.0, 0.0);
    s.mesh = strip(-3, 10.5, size, nullptr, "wall", "wall");
    incline(s, -3.0, 13.5, cap.zeta, cap.delta);
    s.exact = [cap](double x, double, double t) { return cap.at(x, t); };
    s.end_time = 2.0;
    s.front.threshold = 1e-3;
  } else if (name == "terrain_dam_break" || name == "terrain_sliding_cap") {
    set_up_terrain_incline(s, name, size);
  } else if (name == "terrain_similarity" || name == "terrain_similarity_frictionless") {
    set_up_terrain_similarity(s, name, size);
  } else if (name == "vortex") {
    // a smooth vortex carried at 1 m/s across [-3, 4] x [-3, 3] for 1 s: at the boundaries its
    // perturbation is below 1e-6 (at [-2, 3] x [-2, 2], 1e-3 m/s: the inflow and the walls, which
    // take the uniform state, held the error at 6.5e-6 from 0.025 m down, order 1.2)
    const exact::TravellingVortex vx;
    s.mesh = build_mesh(mesh_rectangle(-3, 4, -3, 3, size, {"wall", "outflow", "wall", "inflow"}));
    BoundaryCondition in{BoundaryKind::inflow, {vx.h_inf, vx.u0, 0.0}};
    s.boundaries["inflow"] = in;
    s.boundaries["outflow"] = BoundaryCondition{BoundaryKind::outflow, {}};
    s.exact = [vx](double x, double y, double t) { return vx.at(x, y, t); };
    s.end_time = 1.0;
  } else {
    find_case(name);  // throws with the list
  }
  return s;
}

}  // namespace

const std::vector<CaseInfo>& cases() {
  constexpr double water_film = 1e-9;  // [m] the thin-film depth of the water cases
  static const std::vector<CaseInfo> list = {
      {"ritter", "Ritter dry-bed dam break, 1 m, t = 0.5 s", 0.05, {0.2, 0.1, 0.05, 0.025, 0.0125}, "dry front (h > 1 cm)",
       water_film},
      {"stoker", "Stoker wet-bed dam break, 5 mm on 1 mm, t = 6 s", 0.05, {0.2, 0.1, 0.05, 0.025, 0.0125}, "shock",
       water_film},
      {"thacker", "Thacker planar surface in a paraboloid, one period", 0.05, {0.2, 0.1, 0.05, 0.025, 0.0125}, "",
       water_film},
      {"bump_subcritical", "steady subcritical flow over a bump, q = 4.42", 0.1, {0.8, 0.4, 0.2, 0.1}, "", water_film},
      {"bump_transcritical", "steady transcritical flow over a bump, q = 1.53", 0.1, {0.8, 0.4, 0.2, 0.1}, "",
       water_film},
      {"bump_jump", "steady transcritical flow over a bump with a hydraulic jump, q = 0.18", 0.1, {0.8, 0.4, 0.2, 0.1},
       "hydraulic jump", water_film},
      {"granular_dam_break", "granular dam break on 22 degrees, delta = 21, t = 5 s", 0.1, {0.4, 0.2, 0.1, 0.05},
       "dry front (h > 1 cm)"},
      {"sliding_cap", "Savage-Hutter parabolic cap on 40 degrees, delta = 24, t = 2 s", 0.1, {0.2, 0.1, 0.05, 0.025},
       "dry front (h > 1 mm)"},
      {"terrain_dam_break", "granular_dam_break on a plan-view terrain: the 22 degree plane as the bed", 0.1,
       {0.4, 0.2, 0.1, 0.05}, "dry front (h_n > 1 cm), plan x"},
      {"terrain_sliding_cap", "sliding_cap on a plan-view terrain: the 40 degree plane as the bed", 0.1,
       {0.2, 0.1, 0.05, 0.025}, "dry front (h_n > 1 mm), plan x"},
      {"terrain_similarity", "Hutter et al. (1993) 2-D cap on a 35 degree plan-view terrain, delta = 25, t = 5 s", 2.0,
       {8, 4, 2, 1}, "dry front (h_n > 1 cm), plan x"},
      {"terrain_similarity_frictionless", "terrain_similarity without friction (delta = 0): exact, t = 5 s", 2.0,
       {8, 4, 2, 1}, "dry front (h_n > 1 cm), plan x"},
      {"vortex", "smooth vortex carried by a uniform flow, t = 1 s", 0.1, {0.2, 0.1, 0.05, 0.025}, "", water_film},
  };
  return list;
}

namespace {
// The entry of a list by name, or an InputError that lists the names.
template <class T>
const T& find_named(const std::vector<T>& list, const std::string& name, const std::string& what) {
  std::string all;
  for (const auto& entry : list) {
    if (entry.name == name) return entry;
    all += (all.empty() ? "" : ", ") + entry.name;
  }
  throw InputError("verify", what, "unknown " + what + " \"" + name + "\" (expected one of: " + all + ")");
}
}  // namespace

const CaseInfo& find_case(const std::string& name) { return find_named(cases(), name, "case"); }

SchemeOptions case_options(const std::string& name, SchemeOptions options) {
  if (name.rfind("terrain_", 0) == 0) options.wet_dry_reconstruction = false;  // a terrain's default (docs/terrain.md)
  if (const double film = find_case(name).film_depth; film > 0) {
    options.dry_depth = film;
    options.desingularisation_depth = film;
  }
  return options;
}

const std::vector<Variant>& variants() {
  static const std::vector<Variant> list = [] {
    std::vector<Variant> v;
    auto add = [&](const std::string& name, int order, Limiter lim, TimeIntegrator ti, int gp) {
      SchemeOptions o;
      o.order = order;
      o.limiter = lim;
      o.time_integrator = ti;
      o.edge_gauss_points = gp;
      v.push_back({name, o});
    };
    add("o2-bj-rk2", 2, Limiter::barth_jespersen, TimeIntegrator::ssp_rk2, 1);  // the default (a test checks)
    add("o1-euler", 1, Limiter::minmod, TimeIntegrator::euler, 1);
    add("o2-minmod-rk2", 2, Limiter::minmod, TimeIntegrator::ssp_rk2, 1);
    add("o2-bj-rk3", 2, Limiter::barth_jespersen, TimeIntegrator::ssp_rk3, 1);
    add("o2-bj-rk2-gp2", 2, Limiter::barth_jespersen, TimeIntegrator::ssp_rk2, 2);
    add("o2-minmod-rk3-gp2", 2, Limiter::minmod, TimeIntegrator::ssp_rk3, 2);
    add("o2-bj-rk32", 2, Limiter::barth_jespersen, TimeIntegrator::ssp_rk32, 1);
    add("o2-bj-rk42", 2, Limiter::barth_jespersen, TimeIntegrator::ssp_rk42, 1);
    return v;
  }();
  return list;
}

const Variant& find_variant(const std::string& name) { return find_named(variants(), name, "variant"); }

namespace {

// The relative L1, L2 and Linf errors of the cells' depths against the exact averages h, into r
void depth_errors(const Mesh& m, const double* depth, const std::vector<double>& h, CaseResult& r) {
  double err = 0, norm = 0, err2 = 0, norm2 = 0, emax = 0, hmax = 0;
  for (int c = 0; c < m.n_cells; ++c) {
    const double e = std::abs(depth[c] - h[c]);
    err += e * m.area[c];
    norm += std::abs(h[c]) * m.area[c];
    err2 += e * e * m.area[c];
    norm2 += h[c] * h[c] * m.area[c];
    emax = std::max(emax, e);
    hmax = std::max(hmax, std::abs(h[c]));
  }
  r.l1 = err / norm;
  r.l2 = std::sqrt(err2 / norm2);
  r.linf = emax / hmax;
}

// Each cell's depth and velocity beside the exact ones, as CSV (granfv verify --cells-out)
void write_cells(const std::string& path, const Mesh& m, const Solver<DryModel>& solver, const std::vector<double>& h,
                 const std::vector<double>& hu, const std::vector<double>& hv) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw InputError(path, "", "cannot write the cells file");
  std::fprintf(f, "x,y,h,h_exact,u,v,u_exact,v_exact\n");
  for (int c = 0; c < m.n_cells; ++c) {
    double P[3];
    solver.primitive(c, P);
    const double ue = h[c] > 0 ? hu[c] / h[c] : 0.0, ve = h[c] > 0 ? hv[c] / h[c] : 0.0;
    std::fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", m.centroid_x[c], m.centroid_y[c], solver.cons(0)[c], h[c],
                 P[1], P[2], ue, ve);
  }
  std::fclose(f);
}

}  // namespace

CaseResult run_case(const std::string& name, double size, const SchemeOptions& options, const std::string& cells_csv) {
  Setup s = make_setup(name, size);
  const Mesh& m = s.mesh;
  std::vector<BoundaryCondition> bcs;
  for (const auto& bname : m.boundary_names) bcs.push_back(s.boundaries.at(bname));
  Solver<DryModel> solver(m, s.chute, s.model, options, bcs);

  std::vector<double> h, hu, hv;
  exact_averages(m, s.exact, 0.0, h, hu, hv);
  if (s.steady) {
    // steady cases start from a level surface with the discharge everywhere
    for (int c = 0; c < m.n_cells; ++c) {
      h[c] = std::max(0.0, s.start_level - m.cell_bed[c]);
      hu[c] = h[c] > 0 ? s.start_discharge : 0.0;
      hv[c] = 0;
    }
  }
  for (int c = 0; c < m.n_cells; ++c) {
    solver.mutable_cons(0)[c] = h[c];
    solver.mutable_cons(1)[c] = hu[c];
    solver.mutable_cons(2)[c] = hv[c];
  }
  auto mass = [&] {
    double total = 0;
    for (int c = 0; c < m.n_cells; ++c) total += solver.cons(0)[c] * m.area[c];
    return total;
  };
  const double mass0 = mass();

  CaseResult r;
  r.name = name;
  r.size = size;
  r.cells = m.n_cells;
  double min_depth = INFINITY;
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> previous(solver.cons(0), solver.cons(0) + m.n_cells);
  double next_check = 1.0;
  while (solver.time < s.end_time * (1 - 1e-14)) {
    const double stop = s.steady ? std::min(next_check, s.end_time) : s.end_time;
    solver.step(stop - solver.time);
    const double* hn = solver.cons(0);
    for (int c = 0; c < m.n_cells; ++c) min_depth = std::min(min_depth, hn[c]);
    if (s.steady && solver.time >= next_check * (1 - 1e-14)) {
      double change = 0, total = 0;
      for (int c = 0; c < m.n_cells; ++c) {
        change += std::abs(hn[c] - previous[c]) * m.area[c];
        total += hn[c] * m.area[c];
      }
      change /= total;
      if (change < s.steady_tolerance) break;
      previous.assign(hn, hn + m.n_cells);
      next_check += 1.0;
    }
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.steps = solver.steps;
  r.simulated_time = solver.time;
  r.min_depth = min_depth;
  r.mass_change = (mass() + solver.boundary_outflow - mass0) / mass0;

  exact_averages(m, s.exact, solver.time, h, hu, hv);
  depth_errors(m, solver.cons(0), h, r);
  if (!cells_csv.empty()) write_cells(cells_csv, m, solver, h, hu, hv);
  if (!find_case(name).front.empty()) {  // the case measures a front
    double edge = 0;
    for (int e = 0; e < m.n_edges; ++e) edge += m.edge_length[e];
    edge /= m.n_edges;
    r.front_error = std::abs(front_position(m, solver.cons(0), s.front) - front_position(m, h.data(), s.front));
    r.front_cells = r.front_error / edge;
  }
  return r;
}

}  // namespace granfv::verification
