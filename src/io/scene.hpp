// Scene files (TOML; the README's "Scenes"): everything a run depends on. read_scene validates the
// whole file before anything is written: unknown keys, missing keys, wrong types and values out
// of range are InputErrors naming the file, the key and its line.
#pragma once
#include <array>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "chute/profile.hpp"
#include "mesh/gmsh_io.hpp"
#include "models/registry.hpp"
#include "scheme/options.hpp"
#include "scheme/boundaries.hpp"
#include "terrain/site.hpp"

namespace granfv {

struct InitialCondition {
  std::string kind;                      // spherical_cap | dam_break | lake | uniform | profile | release (a terrain's)
  std::array<double, 2> center{};        // spherical_cap: (x0, y0)
  double radius = 0, offset = 0;         // spherical_cap: R, h0 (h = sqrt(R² - r²) - h0)
  double x0 = 0, depth_left = 0, depth_right = 0;  // dam_break along x
  double level = 0;                      // lake: surface w = h + b
  double depth = 0;                      // uniform
  std::array<double, 2> velocity{};      // initial velocity where there is material
  std::vector<std::array<double, 2>> profile;  // profile: (x, h) points, h piecewise linear in x
  double solid_fraction = 0.0;           // mixture: phi_s of the released material
  std::shared_ptr<const Site> site;      // release: the terrain's release polygons and thicknesses
};

struct BoundarySpec {
  BoundaryKind kind = BoundaryKind::wall;
  double depth = 0;      // inflow, fixed_depth
  double discharge = 0;  // discharge: inward q per unit width [m²/s]
  std::array<double, 2> velocity{};
  double solid_fraction = 0;
};

struct Probe {
  std::string name;
  double x = 0, y = 0;
};

struct Scene {
  std::string file;       // the scene file as given
  std::string name;       // output base name (default: file stem)
  // mesh
  std::string mesh_file;  // resolved relative to the scene file (a terrain scene: its DEM)
  GeoParameters geo_parameters;
  // a terrain scene ([terrain], docs/terrain.md): the site's files and sizes (dem empty: a chute
  // scene), and the site, read and checked by read_scene_site (app/simulation.hpp) when the run
  // starts, before anything is written
  SiteSpec terrain;
  std::shared_ptr<const Site> site;
  bool on_terrain() const { return !terrain.dem.empty(); }
  // chute
  std::vector<ChuteSegment> chute;
  double chute_x_start = 0.0;  // x where the first segment begins
  // model
  std::string model{std::tuple_element_t<0, Models>::name};  // a name of models/registry.hpp's table
  ModelParameters parameters;  // every model's: the scene's model's from [model], the others' defaults
  template <class Model>
  typename Model::Parameters& parameters_of() { return std::get<model_index<Model>>(parameters); }
  template <class Model>
  const typename Model::Parameters& parameters_of() const { return std::get<model_index<Model>>(parameters); }
  // the scene's model of that type, from its parameters
  template <class Model>
  Model model_of() const { return Model(parameters_of<Model>()); }
  InitialCondition initial;
  std::map<std::string, BoundarySpec> boundaries;  // mesh name -> kind (wall, outflow, inflow map to themselves)
  // time
  double end_time = 0, output_interval = 0;
  bool output_interval_given = false;  // absent: output_interval = end (then extending end keeps the checkpoint's hash)
  static constexpr std::size_t max_outputs = 100000;
  std::vector<double> output_times;
  long max_steps = 100000000;
  // [time] kinetic_energy_stop: the run ends once the kinetic energy falls below this fraction
  // of its peak so far (AvaFrame's stop rule; 0: it runs to end)
  double kinetic_energy_stop = 0.0;
  double min_time_step = 1e-10;
  SchemeOptions numerics;
  // [gate]: a wall across the flow along the mesh line x = gate_x that opens linearly over
  // gate_opening_time [s] (Solver::set_gate)
  bool gate = false;
  double gate_x = 0.0, gate_opening_time = 0.0;
  // output
  std::string output_directory = "out";
  bool physical_frame = true;
  bool write_fields = true;
  double at_rest_depth = 1e-3, at_rest_speed = 1e-3, front_depth = 1e-3;
  // the hazard maps' threshold: arrival is the first time h > arrival_depth, and the pressures
  // count where h > arrival_depth (docs/engineering.md)
  double arrival_depth = 1e-3;
  bool arrival_depth_given = false;
  std::vector<Probe> probes;
  int checkpoint_interval = 1;  // write OUT/<name>.ckpt every this many outputs (0: only on failure or signal)

  // The kind for a mesh boundary name; throws InputError when it is neither known nor mapped.
  BoundarySpec boundary_for(const std::string& mesh_name, const std::string& mesh_file) const;
};

// A value set from the command line (`granfv run --set`, `granfv sweep`): a dotted key path into
// the scene's tables (model.basal_friction_angle, mesh.parameters.dam_height) and a TOML value
// (a number, true/false, a quoted string or an array; other text is taken as a string).
struct SceneOverride {
  std::string key, value;
};
// Parses "KEY=VALUE"; throws InputError naming the command line's option for anything else.
SceneOverride parse_override(const std::string& text, const std::string& option);

Scene read_scene(const std::string& path, const std::vector<SceneOverride>& overrides = {});
// The same from text already read; path names it in messages and anchors relative paths.
Scene read_scene_text(const std::string& text, const std::string& path, const std::vector<SceneOverride>& overrides = {});

}  // namespace granfv
