// What a run sets up from its scene (app/simulation.hpp): the mesh, the boundary conditions by
// mesh name, and the scene's hash that a checkpoint must match.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "app/simulation.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "io/checkpoint.hpp"
#include "mesh/gmsh_io.hpp"

namespace granfv {

void read_scene_site(Scene& scene) {
  if (!scene.on_terrain() || scene.site) return;
  try {  // the site's files name themselves; the scene and its table go in front
    scene.site = std::make_shared<const Site>(read_site(scene.terrain));
  } catch (const InputError& e) {
    throw InputError(scene.file, "[terrain]", e.what());
  }
  scene.initial.site = scene.site;
}

Mesh load_scene_mesh(const Scene& scene) {
  if (scene.on_terrain() && !scene.site) throw std::logic_error("load_scene_mesh: the terrain scene's site is not read");
  if (scene.site) {  // a terrain scene: its site meshed in plan view, the bed as z (docs/terrain.md)
    RawMesh raw = mesh_site(*scene.site, scene.terrain);
    stop_if_requested("meshing the site");
    Mesh mesh = [&] {
      const ExitOnStop exit_on_stop("building the site's mesh");  // nothing is written yet
      return build_mesh(raw);
    }();
    mesh.plan_view = true;
    return mesh;
  }
  return build_mesh(load_mesh(scene.mesh_file, scene.geo_parameters));
}

std::vector<BoundaryCondition> boundary_conditions(const Scene& sc, const Mesh& mesh) {
  // a boundary the scene names must be the mesh's (a typo would leave the meant one the default)
  for (const auto& [name, spec] : sc.boundaries)
    if (std::find(mesh.boundary_names.begin(), mesh.boundary_names.end(), name) == mesh.boundary_names.end()) {
      std::string names;
      for (const auto& n : mesh.boundary_names) names += (names.empty() ? "" : ", ") + n;
      throw InputError(sc.file, "[boundaries] " + name, "the mesh " + sc.mesh_file + " has no boundary of this name (its boundaries: " +
                                                           names + ")");
    }
  std::vector<BoundaryCondition> bcs;
  for (const auto& name : mesh.boundary_names) {
    const BoundarySpec spec = sc.boundary_for(name, sc.mesh_file);
    BoundaryCondition bc;
    bc.kind = spec.kind;
    bc.inflow = {spec.depth, spec.velocity[0], spec.velocity[1], spec.solid_fraction};
    if (spec.kind == BoundaryKind::discharge) bc.inflow = {1.0, 0.0, 0.0, spec.solid_fraction};
    bc.discharge = spec.discharge;
    bc.depth = spec.depth;
    bcs.push_back(bc);
  }
  return bcs;
}

std::vector<int> gate_edges(const Scene& sc, const Mesh& mesh) {
  const double tolerance = 1e-9 * std::max(1.0, std::abs(sc.gate_x));
  std::vector<int> edges;
  for (int e = 0; e < mesh.n_edges; ++e) {
    const auto [a, b] = mesh.edge_nodes[e];
    if (!mesh.is_boundary(e) && std::abs(mesh.node_x[a] - sc.gate_x) <= tolerance &&
        std::abs(mesh.node_x[b] - sc.gate_x) <= tolerance)
      edges.push_back(e);
  }
  return edges;
}

void check_gate(const Scene& sc, const Mesh& mesh) {
  if (!gate_edges(sc, mesh).empty()) return;
  std::ostringstream s;
  s << "no interior edge of the mesh " << sc.mesh_file << " lies on x = " << sc.gate_x
    << " (expected the x of a line of mesh nodes across the flow, e.g. 0 for geo/flume_strip.geo)";
  throw InputError(sc.file, "[gate] x", s.str());
}

std::uint64_t scene_hash(const Scene& sc, const Mesh& mesh) {
  Hasher h;
  h.integer(mesh.n_cells);
  for (std::size_t i = 0; i < mesh.node_x.size(); ++i) h.number(mesh.node_x[i]), h.number(mesh.node_y[i]), h.number(mesh.node_b[i]);
  for (const auto& t : mesh.cell_nodes) h.bytes(t.data(), sizeof t);
  for (const auto& s : sc.chute) h.number(s.length), h.number(s.zeta_start), h.number(s.zeta_end);
  h.number(sc.chute_x_start);
  h.text(sc.model);
  with_model(sc.model, [&]<class Model>() {  // the scene's model's parameters, as it declares them
    const auto& p = sc.parameters_of<Model>();
    const typename Model::Parameters defaults{};
    for (const auto& k : Model::scene_keys) {
      if (!k.field) continue;
      if (k.hash == KeyHash::always) h.number(p.*k.field);
      else if (p.*k.field != defaults.*k.field) h.text(k.key), h.number(p.*k.field);
    }
    if constexpr (TakesBasalLaws<Model>)
      if (p.basal_law != 0) {  // hashed when not Coulomb, so Coulomb scenes keep their hashes
        h.integer(p.basal_law);
        for (double v : p.basal_parameters) h.number(v);
      }
  });
  h.number(sc.initial.solid_fraction);
  if (sc.arrival_depth_given) h.number(sc.arrival_depth);
  if (sc.gate) h.text("gate"), h.number(sc.gate_x), h.number(sc.gate_opening_time);  // hashed when given
  for (const auto& p : sc.initial.profile) h.number(p[0]), h.number(p[1]);
  if (sc.site) {  // a terrain's releases (its mesh and bed are hashed above)
    for (std::size_t r = 0; r < sc.site->releases.size(); ++r) {
      h.number(sc.site->release_thickness[r]);
      for (const auto& ring : sc.site->releases[r].parts)
        for (const auto& p : ring) h.number(p.x), h.number(p.y);
    }
    if (const auto& map = sc.site->release_thickness_map) {  // hashed when given
      h.text("release_thickness_raster"), h.integer(map->grid.columns), h.integer(map->grid.rows);
      h.number(map->grid.west), h.number(map->grid.north), h.number(map->grid.cell_x), h.number(map->grid.cell_y);
      for (double v : map->values) h.number(std::isnan(v) ? -1.0 : v);
    }
  }
  const auto& ic = sc.initial;
  h.text(ic.kind);
  for (double v : {ic.center[0], ic.center[1], ic.radius, ic.offset, ic.x0, ic.depth_left, ic.depth_right, ic.level, ic.depth,
                   ic.velocity[0], ic.velocity[1]})
    h.number(v);
  for (const auto& [name, b] : sc.boundaries)
    h.text(name), h.integer(static_cast<int>(b.kind)), h.number(b.depth), h.number(b.discharge), h.number(b.velocity[0]),
        h.number(b.velocity[1]), h.number(b.solid_fraction);
  const auto& o = sc.numerics;
  h.integer(o.order), h.integer(static_cast<int>(o.limiter)), h.integer(static_cast<int>(o.time_integrator));
  h.integer(o.edge_gauss_points), h.number(o.cfl), h.number(o.desingularisation_depth), h.number(o.dry_depth);
  h.number(o.speed_limit_depth);
  h.integer(o.draining), h.integer(o.wet_dry_reconstruction), h.integer(o.rest_preserving);
  if (o.time_levels > 1) h.text("time_levels"), h.integer(o.time_levels);  // hashed when given
  h.number(sc.output_interval_given ? sc.output_interval : -1.0);
  for (double t : sc.output_times) h.number(t);
  return h.value();
}

}  // namespace granfv
