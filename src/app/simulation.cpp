#include "app/simulation.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "common/error.hpp"
#include "io/vtu.hpp"
#include "mesh/gmsh_io.hpp"
#include "models/dry.hpp"
#include "scheme/wet_dry.hpp"

namespace granfv {

Mesh load_scene_mesh(const Scene& scene) {
  return build_mesh(load_mesh(scene.mesh_file, scene.geo_parameters));
}

template <class Model>
void set_initial_state(Solver<Model>& solver, const InitialCondition& ic) {
  const Mesh& m = solver.mesh();
  for (int c = 0; c < m.n_cells; ++c) {
    double h = 0.0;
    if (ic.kind == "spherical_cap") {
      h = cell_average(m, c, [&](double x, double y) {
        const double r2 = ic.radius * ic.radius - (x - ic.center[0]) * (x - ic.center[0]) - (y - ic.center[1]) * (y - ic.center[1]);
        return r2 > 0 ? std::max(0.0, std::sqrt(r2) - ic.offset) : 0.0;
      });
    } else if (ic.kind == "dam_break") {
      h = cell_average(m, c, [&](double x, double) { return x < ic.x0 ? ic.depth_left : ic.depth_right; });
    } else if (ic.kind == "lake") {  // exact cell volumes of a flat surface over the linear bed
      const auto& t = m.cell_nodes[c];
      h = flooded_depth(ic.level, m.node_b[t[0]], m.node_b[t[1]], m.node_b[t[2]]);
    } else if (ic.kind == "uniform") {
      h = ic.depth;
    }
    double P[Model::n_prim] = {};
    P[0] = h;
    if (h > 0) P[1] = ic.velocity[0], P[2] = ic.velocity[1];
    solver.set_primitive(c, P);
  }
}

namespace {

template <class Model>
double total_mass(const Solver<Model>& s) {
  const double* h = s.cons(0);
  double m = 0;
  for (int c = 0; c < s.n_cells(); ++c) m += h[c] * s.mesh().area[c];
  return m;
}

int locate(const Mesh& m, double x, double y) {
  for (int c = 0; c < m.n_cells; ++c) {
    const auto& t = m.cell_nodes[c];
    bool inside = true;
    for (int i = 0; i < 3 && inside; ++i) {
      const int a = t[i], b = t[(i + 1) % 3];
      const double cross = (m.node_x[b] - m.node_x[a]) * (y - m.node_y[a]) - (m.node_y[b] - m.node_y[a]) * (x - m.node_x[a]);
      inside = cross >= -1e-14;
    }
    if (inside) return c;
  }
  return -1;
}

std::string format_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

// Running per-cell peaks and the output fields.
template <class Model>
class FieldRecorder {
 public:
  FieldRecorder(const Solver<Model>& s, const ChuteProfile& chute, const Scene& scene)
      : s_(s), chute_(chute), scene_(scene), h_max_(s.n_cells(), 0.0), speed_max_(s.n_cells(), 0.0) {}

  void track() {
    const int n = s_.n_cells();
    for (int c = 0; c < n; ++c) {
      double P[Model::n_prim];
      s_.primitive(c, P);
      h_max_[c] = std::max(h_max_[c], P[0]);
      speed_max_[c] = std::max(speed_max_[c], std::hypot(P[1], P[2]));
    }
  }

  std::vector<CellField> fields() const {
    const int n = s_.n_cells();
    const Mesh& m = s_.mesh();
    CellField h{"h", 1, {}}, vel{"velocity", 3, {}}, speed{"speed", 1, {}}, bed{"bed", 1, {}}, surface{"surface", 1, {}},
        rest{"at_rest", 1, {}};
    for (int c = 0; c < n; ++c) {
      double P[Model::n_prim];
      s_.primitive(c, P);
      const double sp = std::hypot(P[1], P[2]);
      h.values.push_back(P[0]);
      if (scene_.physical_frame) {
        const auto d = chute_.downslope(m.centroid_x[c]);  // u e_downslope + v e_y
        vel.values.insert(vel.values.end(), {P[1] * d[0], P[2], P[1] * d[2]});
      } else {
        vel.values.insert(vel.values.end(), {P[1], P[2], 0.0});
      }
      speed.values.push_back(sp);
      bed.values.push_back(m.cell_bed[c]);
      surface.values.push_back(m.cell_bed[c] + P[0]);
      rest.values.push_back(P[0] > scene_.at_rest_depth && sp < scene_.at_rest_speed ? 1.0 : 0.0);
    }
    return {h, vel, speed, bed, surface, rest, CellField{"h_max", 1, h_max_}, CellField{"speed_max", 1, speed_max_}};
  }

 private:
  const Solver<Model>& s_;
  const ChuteProfile& chute_;
  const Scene& scene_;
  std::vector<double> h_max_, speed_max_;
};

std::vector<double> output_schedule(const Scene& sc) {
  std::vector<double> t = sc.output_times;
  t.push_back(0.0);
  t.push_back(sc.end_time);
  const long n = std::lround(std::floor(sc.end_time / sc.output_interval + 1e-9));
  for (long k = 1; k <= n; ++k) t.push_back(std::min(sc.end_time, k * sc.output_interval));
  std::sort(t.begin(), t.end());
  std::vector<double> out;
  for (double x : t)
    if (out.empty() || x - out.back() > 1e-9 * std::max(1.0, sc.end_time)) out.push_back(x);
  return out;
}

template <class Model>
RunSummary run_model(const Scene& sc, const RunOptions& opt, const Mesh& mesh, const Model& model,
                     std::vector<BoundaryCondition> bcs) {
  const auto wall_start = std::chrono::steady_clock::now();
  const ChuteProfile chute(sc.chute);
  Solver<Model> solver(mesh, chute, model, sc.numerics, std::move(bcs));
  set_initial_state(solver, sc.initial);
  const double mass0 = total_mass(solver);
  if (!(mass0 > 0.0))
    throw InputError(sc.file, "[initial]", "the initial state puts no material on the mesh " + sc.mesh_file +
                                               " (is the release outside the chute?)");
  std::vector<int> probe_cells;
  for (const auto& p : sc.probes) {
    const int c = locate(mesh, p.x, p.y);
    if (c < 0) {
      std::ostringstream s;
      s << "probe \"" << p.name << "\" at (" << p.x << ", " << p.y << ") lies outside the mesh " << sc.mesh_file;
      throw InputError(sc.file, "[output] probes", s.str());
    }
    probe_cells.push_back(c);
  }
  // all input valid: now, and only now, write
  const std::string dir = opt.output_directory.empty() ? sc.output_directory : opt.output_directory;
  std::filesystem::create_directories(dir);
  const std::string base = (std::filesystem::path(dir) / sc.name).string();
  PvdWriter pvd(base + ".pvd");
  std::ofstream diag(base + "_diagnostics.csv");
  diag << "t,dt,mass,solid_mass,kinetic_energy,max_speed,front_x,active_cells,wall_s\n";
  diag.precision(12);
  std::ofstream probes;
  if (!sc.probes.empty()) {
    probes.open(base + "_probes.csv");
    probes << "t";
    for (const auto& p : sc.probes) probes << "," << p.name << "_h," << p.name << "_u," << p.name << "_v";
    probes << "\n";
    probes.precision(10);
  }
  FieldRecorder<Model> recorder(solver, chute, sc);
  RunSummary sum;
  sum.mass_initial = mass0;
  sum.pvd = pvd.path();
  sum.diagnostics = base + "_diagnostics.csv";
  const auto schedule = output_schedule(sc);
  std::size_t next = 0;
  auto write_output = [&]() {
    if (!sc.write_fields) return;
    char name[64];
    std::snprintf(name, sizeof name, "_%04d.vtu", sum.outputs_written);
    const std::string file = sc.name + name;
    write_vtu((std::filesystem::path(dir) / file).string(), mesh, chute, sc.physical_frame, recorder.fields());
    pvd.add(solver.time, file);
    ++sum.outputs_written;
  };
  auto write_diagnostics = [&](double dt) {
    double mass = 0, ke = 0, vmax = 0, front = -INFINITY;
    long active = 0;
    for (int c = 0; c < solver.n_cells(); ++c) {
      double P[Model::n_prim];
      solver.primitive(c, P);
      const double a = mesh.area[c];
      const double v2 = P[1] * P[1] + P[2] * P[2];
      mass += P[0] * a;
      ke += 0.5 * Model::inertial_mass_prim(P) * v2 * a;
      if (P[0] > 0) {
        ++active;
        vmax = std::max(vmax, std::sqrt(v2));
      }
      if (P[0] > sc.front_depth) front = std::max(front, mesh.centroid_x[c]);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    diag << solver.time << "," << dt << "," << mass << "," << mass << "," << ke << "," << vmax << ","
         << (std::isfinite(front) ? front : 0.0) << "," << active << "," << wall << "\n";
    if (probes.is_open()) {
      probes << solver.time;
      for (int c : probe_cells) {
        double P[Model::n_prim];
        solver.primitive(c, P);
        probes << "," << P[0] << "," << P[1] << "," << P[2];
      }
      probes << "\n";
    }
  };
  write_diagnostics(0.0);
  recorder.track();
  write_output();
  ++next;
  const auto solve_start = std::chrono::steady_clock::now();
  double last_report = 0;
  while (next < schedule.size()) {
    if (solver.steps >= sc.max_steps)
      throw RunFailure("reached max_steps = " + std::to_string(sc.max_steps) + " at t = " + std::to_string(solver.time) + " s");
    double dt;
    try {
      dt = solver.step(schedule[next] - solver.time);
      if (dt < sc.min_time_step && schedule[next] - (solver.time - dt) > sc.min_time_step) {
        std::ostringstream s;
        s << "step " << solver.steps << " at t = " << solver.time << " s: time step " << dt
          << " s fell below min_time_step = " << sc.min_time_step << " s (time-step collapse)";
        throw RunFailure(s.str());
      }
    } catch (const RunFailure&) {
      write_vtu(base + "_last_good.vtu", mesh, chute, sc.physical_frame, recorder.fields());
      throw;
    }
    if (schedule[next] - solver.time <= 1e-12 * std::max(1.0, sc.end_time)) {
      solver.time = schedule[next];
      recorder.track();
      write_output();
      ++next;
    } else {
      recorder.track();
    }
    write_diagnostics(dt);
    if (!opt.quiet) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - solve_start).count();
      if (wall - last_report > 2.0 || next == schedule.size()) {
        last_report = wall;
        std::cerr << "t = " << format_seconds(solver.time) << " s of " << sc.end_time << " s, step " << solver.steps
                  << ", dt = " << dt << " s, wall " << format_seconds(wall) << " s\n";
      }
    }
  }
  sum.steps = solver.steps;
  sum.cell_steps = solver.cell_steps;
  sum.solver_seconds = solver.times.total();
  sum.phases = solver.times;
  sum.mass_final = total_mass(solver);
  sum.mass_outflow = solver.boundary_outflow;
  sum.relative_mass_error = (sum.mass_final + sum.mass_outflow - sum.mass_initial) / sum.mass_initial;
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return sum;
}

}  // namespace

RunSummary run_scene(const Scene& sc, const RunOptions& opt) {
#ifdef _OPENMP
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
#endif
  const Mesh mesh = load_scene_mesh(sc);
  std::vector<BoundaryCondition> bcs;
  for (const auto& name : mesh.boundary_names) {
    const BoundarySpec spec = sc.boundary_for(name, sc.mesh_file);
    BoundaryCondition bc;
    bc.kind = spec.kind;
    bc.inflow = {spec.depth, spec.velocity[0], spec.velocity[1]};
    bcs.push_back(bc);
  }
  return run_model(sc, opt, mesh, DryModel(sc.dry), std::move(bcs));
}

template void set_initial_state(Solver<DryModel>&, const InitialCondition&);

}  // namespace granfv
