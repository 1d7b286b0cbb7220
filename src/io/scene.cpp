#include "io/scene.hpp"
#include "io/scene_overrides.hpp"
#include "io/scene_section.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>
#include <toml++/toml.h>

#include "common/error.hpp"
#include "common/files.hpp"
#include "models/basal_laws.hpp"
#include "models/model.hpp"
#include "models/registry.hpp"

namespace granfv {
namespace {
using namespace scene_detail;

constexpr double deg = M_PI / 180.0;

// a boundary kind by its scene name (scheme/boundaries.hpp); unknown names are input errors
BoundaryKind kind_of(const std::string& s, const std::string& file, const std::string& where) {
  if (const BoundaryKindInfo* k = find_boundary_kind(s)) return k->kind;
  throw InputError(file, where, "expected a boundary kind, one of: " + boundary_kind_names() + "; found \"" + s + "\"");
}

}  // namespace

BoundarySpec Scene::boundary_for(const std::string& mesh_name, const std::string& mesh_source) const {
  auto it = boundaries.find(mesh_name);
  if (it != boundaries.end()) return it->second;
  if (mesh_name == "wall" || mesh_name == "outflow") return BoundarySpec{kind_of(mesh_name, file, "[boundaries]"), 0, {}};
  if (mesh_name == "inflow")
    throw InputError(file, "[boundaries] inflow", "the mesh " + mesh_source +
                                                      " has an \"inflow\" boundary: give its state as "
                                                      "inflow = { kind = \"inflow\", depth = ..., velocity = [u, v] }");
  throw InputError(file, "[boundaries]", "the mesh " + mesh_source + " has the boundary name \"" + mesh_name +
                                             "\", which is neither wall, outflow nor inflow; map it, e.g. " + mesh_name +
                                             " = \"wall\"");
}

Scene read_scene(const std::string& path, const std::vector<SceneOverride>& overrides) {
  require_regular_file(path, 16u << 20, "a scene .toml file of at most 16 MiB");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot open the scene file");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return read_scene_text(text, path, overrides);
}

namespace {

// [mesh], or a terrain scene's [terrain] (io/scene_terrain.cpp): the mesh and its parameters
void read_mesh(const std::string& path, const toml::table& root, Scene& sc, bool on_terrain) {
  if (on_terrain) {  // the mesh and the release from a DEM and vector files (docs/terrain.md)
    for (const char* other : {"mesh", "chute", "initial"})
      if (root.contains(other))
        throw InputError(path, std::string("[") + other + "]", "a terrain scene takes none (its mesh, bed and release come from [terrain])");
    read_terrain(path, root, sc);
  } else {
    Section mesh(path, "mesh", sub(path, root, "mesh", true), {"file", "parameters"});
    const std::string mesh_file = mesh.any_string("file", "", true);
    sc.mesh_file = (std::filesystem::path(path).parent_path() / mesh_file).lexically_normal().string();
    const std::string ext = std::filesystem::path(mesh_file).extension().string();
    if (ext != ".msh" && ext != ".geo")
      mesh.fail("file", "expected a .msh or .geo file, found \"" + mesh_file + "\" (unknown mesh file extension '" + ext + "')");
    // the error_code forms: a path the system refuses (a name too long, say) is an input error too
    std::error_code status_error;
    const auto status = std::filesystem::status(sc.mesh_file, status_error);
    if (status_error && status_error != std::errc::no_such_file_or_directory)
      mesh.fail("file", "the mesh file \"" + mesh_file + "\" cannot be looked up (" + status_error.message() + ")");
    if (!std::filesystem::exists(status))
      mesh.fail("file", "the mesh file \"" + mesh_file + "\" (resolved to " + sc.mesh_file + ") does not exist");
    if (!std::filesystem::is_regular_file(status))
      mesh.fail("file", "the mesh file \"" + mesh_file + "\" (resolved to " + sc.mesh_file + ") is not a regular file");
    if (const toml::table* p = mesh.table("parameters")) {
      for (const auto& [key, node] : *p) {
        if (!(node.is_floating_point() || node.is_integer()))
          throw InputError(path, "[mesh.parameters] " + std::string(key.str()),
                           "expected a number (a .geo DefineConstant), found " + describe(node) + line_of(node));
        sc.geo_parameters.emplace_back(std::string(key.str()), *node.value<double>());
      }
    }
  }
}

// [chute]: a list of segments; absent means a horizontal plane
void read_chute(const std::string& path, const toml::table& root, Scene& sc) {
  Section chute(path, "chute", sub(path, root, "chute", false), {"segments", "x_start"});
  sc.chute_x_start = chute.number_or("x_start", 0.0, -INFINITY, INFINITY, " m");
  if (const toml::array* segs = chute.array("segments")) {
    int i = 0;
    for (const auto& item : *segs) {
      const std::string name = "chute.segments[" + std::to_string(i++) + "]";
      if (!item.is_table()) throw InputError(path, name, "expected a table { kind = ..., length = ... }" + line_of(item));
      Section s(path, name, item.as_table(), {"kind", "length", "angle", "angle_start", "angle_end"});
      const std::string kind = s.string("kind", {"plane", "arc"});
      const double length = s.number("length", 1e-9, INFINITY, " m");
      if (kind == "plane") {
        const double a = s.number("angle", -89.9, 89.9, " degrees") * deg;
        sc.chute.push_back({length, a, a});
      } else {
        const double a0 = s.number("angle_start", -89.9, 89.9, " degrees") * deg;
        const double a1 = s.number("angle_end", -89.9, 89.9, " degrees") * deg;
        sc.chute.push_back({length, a0, a1});
      }
    }
  }
  if (sc.chute.empty()) sc.chute.push_back({1.0, 0.0, 0.0});
}

// the name of the first model of the table with basal laws, for messages
std::string basal_law_model() {
  std::string name;
  for (const auto& m : model_name_list())
    with_model(m, [&]<class Model>() {
      if (name.empty() && TakesBasalLaws<Model>) name = Model::name;
    });
  return name;
}

// [model] basal_law and the law's parameters; another law's keys are refused
template <class Model>
void read_basal_law(Section& model, typename Model::Parameters& p) {
  std::string laws;
  for (int i = 0; i < n_basal_laws; ++i) with_basal_law(i, [&]<class Law>() { laws += std::string(laws.empty() ? "" : ", ") + Law::name; });
  const std::string law_name = model.has("basal_law") ? model.any_string("basal_law", "coulomb") : "coulomb";
  p.basal_law = basal_law_index(law_name);
  if (p.basal_law < 0) model.fail("basal_law", "unknown law \"" + law_name + "\" (expected one of " + laws + ")");
  for (int i = 0; i < n_basal_laws; ++i)
    with_basal_law(i, [&]<class Law>() {
      for (std::size_t k = 0; k < Law::parameters.size(); ++k) {
        const BasalParameter& q = Law::parameters[k];
        if (i != p.basal_law) {
          if (model.has(q.key)) model.fail(q.key, std::string("is a parameter of the ") + Law::name + " law, not of " + law_name);
          continue;
        }
        const double value = std::isnan(q.default_value) ? model.number(q.key, q.low, q.high, q.unit)
                                                          : model.number_or(q.key, q.default_value, q.low, q.high, q.unit);
        p.basal_parameters[k] = value * held_per_given(q.unit);
      }
    });
}

// what the model's keys refuse: another model's key, the basal laws' keys in a model without them
template <class Model>
void refuse_other_keys(Section& model) {
  const std::string kind = std::string(" model (kind = \"") + Model::name + "\") takes none";
  auto reason = [](const std::string& key) {
    for (const RefusedKey& r : Model::refused_keys)
      if (key == r.key) return std::string(" (") + r.why + ")";
    return std::string();
  };
  auto own = [](const std::string& key) {
    for (const auto& k : Model::scene_keys)
      if (key == k.key) return true;
    return false;
  };
  for (const auto& other : model_name_list())
    with_model(other, [&]<class Other>() {
      for (const auto& k : Other::scene_keys)
        if (!own(k.key) && model.has(k.key))
          model.fail(k.key, std::string("is a parameter of the ") + Other::name + " model" + reason(k.key) + "; the " +
                                Model::name + kind);
    });
  if constexpr (!TakesBasalLaws<Model>) {
    const std::string owner = basal_law_model();
    if (model.has("basal_law"))
      model.fail("basal_law", "is a key of the " + owner + " model" + reason("basal_law") + "; the " + Model::name + kind);
    for (int i = 0; i < n_basal_laws; ++i)
      with_basal_law(i, [&]<class Law>() {
        for (const auto& q : Law::parameters)
          if (model.has(q.key))
            model.fail(q.key, "is a parameter of the " + owner + " model's " + Law::name + " law; the " + Model::name + kind);
      });
  }
}

// [model] of one model: its keys as it declares them (models/scene_keys.hpp)
template <class Model>
void read_model_keys(Section& model, typename Model::Parameters& p) {
  refuse_other_keys<Model>(model);
  for (const auto& k : Model::scene_keys) {
    const double scale = held_per_given(k.unit);
    const double value = k.required ? model.number(k.key, k.low, k.high, k.unit, nullptr, k.open_high)
                                    : model.number_or(k.key, k.field ? p.*k.field / scale : k.low, k.low, k.high, k.unit, k.open_high);
    if (k.field) p.*k.field = value * scale;
  }
  if constexpr (TakesBasalLaws<Model>) read_basal_law<Model>(model, p);
  if (const KeyFault fault = Model::check(p); !fault.first.empty()) model.fail(fault.first, fault.second);
}

// [model]: its kind and that model's parameters
void read_model(const std::string& path, const toml::table& root, Scene& sc, bool on_terrain) {
  std::set<std::string> keys = {"kind", "basal_law"};  // every model's and every basal law's
  for (const auto& m : model_name_list())
    with_model(m, [&]<class Model>() {
      for (const auto& k : Model::scene_keys) keys.insert(k.key);
    });
  for (int i = 0; i < n_basal_laws; ++i)  // (models/basal_laws.hpp)
    with_basal_law(i, [&]<class Law>() {
      for (const auto& p : Law::parameters) keys.insert(p.key);
    });
  Section model(path, "model", sub(path, root, "model", true), keys);
  const std::vector<std::string> kinds = model_name_list();  // models/registry.hpp
  sc.model = model.string("kind", std::set<std::string>(kinds.begin(), kinds.end()));
  with_model(sc.model, [&]<class Model>() {
    if (on_terrain && !Model::runs_on_terrain)
      model.fail("kind", "the " + sc.model + " model does not run on a terrain yet (expected the " +
                             std::tuple_element_t<0, Models>::name + " model)");
    read_model_keys<Model>(model, sc.parameters_of<Model>());
  });
}

// [initial], or a terrain scene's releases
void read_initial(const std::string& path, const toml::table& root, Scene& sc, bool on_terrain) {
  if (on_terrain) {
    sc.initial.kind = "release";  // the site's releases (io/scene_terrain.cpp)
  } else {
    Section init(path, "initial", sub(path, root, "initial", true),
                 {"kind", "center", "radius", "offset", "x0", "depth_left", "depth_right", "level", "depth", "velocity",
                  "points", "solid_fraction"});
    auto& ic = sc.initial;
    ic.kind = init.string("kind", {"spherical_cap", "dam_break", "lake", "uniform", "profile"});
    if (ic.kind == "spherical_cap") {
      const auto c = init.numbers("center", 2);
      if (c.empty()) init.fail("center", "missing (expected [x0, y0] in m)");
      ic.center = {c[0], c[1]};
      ic.radius = init.number("radius", 1e-9, INFINITY, " m");
      ic.offset = init.number("offset", -INFINITY, INFINITY, " m");
      if (ic.offset >= ic.radius) init.fail("offset", "must be smaller than radius, or the cap is empty");
    } else if (ic.kind == "dam_break") {
      ic.x0 = init.number("x0", -INFINITY, INFINITY, " m");
      ic.depth_left = init.number("depth_left", 0.0, INFINITY, " m");
      ic.depth_right = init.number("depth_right", 0.0, INFINITY, " m");
    } else if (ic.kind == "lake") {
      ic.level = init.number("level", -INFINITY, INFINITY, " m");
    } else if (ic.kind == "profile") {
      const toml::array* pts = init.array("points");
      if (!pts) init.fail("points", "missing (expected [[x, h], ...] with x increasing)");
      for (const auto& item : *pts) {
        const toml::array* xy = item.as_array();
        if (!xy || xy->size() != 2 || !(*xy)[0].value<double>() || !(*xy)[1].value<double>())
          init.fail("points", "expected [[x, h], ...] pairs of numbers" + line_of(item));
        const double x = *(*xy)[0].value<double>(), h = *(*xy)[1].value<double>();
        if (!std::isfinite(x) || !std::isfinite(h)) init.fail("points", "expected finite numbers" + line_of(item));
        if (h < 0) init.fail("points", "depths must be >= 0" + line_of(item));
        if (!ic.profile.empty() && x < ic.profile.back()[0]) init.fail("points", "x must increase" + line_of(item));
        ic.profile.push_back({x, h});
      }
      if (ic.profile.size() < 2) init.fail("points", "expected at least two points");
    } else {
      ic.depth = init.number("depth", 0.0, INFINITY, " m");
    }
    if (init.has("velocity")) {
      const auto v = init.numbers("velocity", 2);
      ic.velocity = {v[0], v[1]};
    }
    bool transports_fraction = false;  // the release's solid fraction: for a model that carries one
    with_model(sc.model, [&]<class Model>() { transports_fraction = FractionModel<Model>; });
    if (transports_fraction) {
      ic.solid_fraction = init.number("solid_fraction", 0.0, 1.0, "", nullptr, true);
      if (!(ic.solid_fraction > 0)) init.fail("solid_fraction", "expected a number in (0, 1), found 0");
    } else if (init.has("solid_fraction")) {
      init.fail("solid_fraction", "is for the mixture model only");
    }
  }
}

// [boundaries]: mesh name = "wall" | "outflow" | { kind = "inflow", depth = .., velocity = [..] }
//   | { kind = "discharge", discharge = q } | { kind = "fixed_depth", depth = h }
void read_boundaries(const std::string& path, const toml::table& root, Scene& sc) {
  if (const toml::table* b = sub(path, root, "boundaries", false)) {
    for (const auto& [key, node] : *b) {
      const std::string name(key.str());
      BoundarySpec spec;
      if (node.is_string()) {
        const std::string k = node.as_string()->get();
        if (k != "wall" && k != "outflow")
          throw InputError(path, "[boundaries] " + name,
                           "expected \"wall\", \"outflow\" or a table (kind = \"inflow\", \"discharge\" or \"fixed_depth\"), found \"" + k + "\"" + line_of(node));
        spec.kind = kind_of(k, path, "[boundaries] " + name);
      } else if (node.is_table()) {
        const toml::node* kind_node = node.as_table()->get("kind");
        const BoundaryKindInfo* info = kind_node && kind_node->is_string() ? find_boundary_kind(kind_node->as_string()->get()) : nullptr;
        std::set<std::string> allowed = {"kind"};
        if (info) allowed.insert(info->keys.begin(), info->keys.end());
        Section s(path, "boundaries." + name, node.as_table(), allowed);
        std::set<std::string> kinds;
        for (const auto& k : boundary_kinds()) kinds.insert(k.name);
        spec.kind = kind_of(s.string("kind", kinds), path, "[boundaries." + name + "] kind");
        if (spec.kind == BoundaryKind::inflow) {
          spec.depth = s.number("depth", 0.0, INFINITY, " m");
          const auto v = s.numbers("velocity", 2);
          if (v.empty()) s.fail("velocity", "missing (expected [u, v] in m/s)");
          spec.velocity = {v[0], v[1]};
        } else if (spec.kind == BoundaryKind::discharge) {
          spec.discharge = s.number("discharge", 0.0, INFINITY, " m^2/s");
        } else if (spec.kind == BoundaryKind::fixed_depth) {
          spec.depth = s.number("depth", 0.0, INFINITY, " m");
        }
        if (spec.kind == BoundaryKind::inflow || spec.kind == BoundaryKind::discharge)
          spec.solid_fraction = s.number_or("solid_fraction", 0.0, 0.0, 1.0);
      } else {
        throw InputError(path, "[boundaries] " + name, "expected a string or a table, found " + describe(node) + line_of(node));
      }
      sc.boundaries[name] = spec;
    }
  }
}

// [time]
void read_time(const std::string& path, const toml::table& root, Scene& sc) {
  Section time(path, "time", sub(path, root, "time", true),
               {"end", "output_interval", "output_times", "max_steps", "min_time_step", "kinetic_energy_stop"});
  sc.end_time = time.number("end", 1e-9, INFINITY, " s");  // a run of no time is a slip
  sc.output_interval_given = time.has("output_interval");
  sc.output_interval = time.number_or("output_interval", sc.end_time, 1e-12, INFINITY, " s");
  if (sc.end_time / sc.output_interval > Scene::max_outputs)
  {
    std::ostringstream s;
    s << "asks for " << sc.end_time / sc.output_interval << " outputs (end / output_interval), more than " << Scene::max_outputs;
    time.fail("output_interval", s.str());
  }
  sc.output_times = time.numbers("output_times");
  if (sc.output_times.size() > Scene::max_outputs) time.fail("output_times", "more than " + std::to_string(Scene::max_outputs) + " times");
  for (double t : sc.output_times)
    if (t < 0 || t > sc.end_time) time.fail("output_times", "every time must lie in [0, end]; found " + std::to_string(t));
  sc.max_steps = static_cast<long>(time.number_or("max_steps", 1e8, 1.0, 1e15));
  sc.min_time_step = time.number_or("min_time_step", 1e-10, 0.0, INFINITY, " s");
  sc.kinetic_energy_stop = time.number_or("kinetic_energy_stop", 0.0, 0.0, 1.0, " (a fraction of the peak kinetic energy)", true);
}

// [gate]
void read_gate(const std::string& path, const toml::table& root, Scene& sc) {
  if (const toml::table* g = sub(path, root, "gate", false)) {
    Section gate(path, "gate", g, {"x", "opening_time"});
    sc.gate = true;
    if (!g->contains("x")) gate.fail("x", "missing (expected the mesh's x of the gate's line of edges, in m)");
    sc.gate_x = gate.number("x", -INFINITY, INFINITY, " m");
    sc.gate_opening_time = gate.number("opening_time", 0.0, INFINITY, " s");
  }
}

// [numerics] (after [initial] and [boundaries]: their speeds are checked against max_speed)
void read_numerics(const std::string& path, const toml::table& root, Scene& sc, bool on_terrain) {
  Section num(path, "numerics", sub(path, root, "numerics", false),
              {"order", "limiter", "time_integrator", "edge_gauss_points", "cfl", "desingularisation_depth", "draining",
               "wet_dry_reconstruction", "rest_preserving", "dry_depth", "speed_limit_depth", "max_speed", "active_set",
               "time_levels"});
  auto& o = sc.numerics;
  const double order = num.number_or("order", 2, 1, 2);
  if (order != 1 && order != 2) num.fail("order", "expected 1 or 2");
  o.order = static_cast<int>(order);
  const SchemeOptions defaults;
  const std::string default_limiter = to_string(defaults.limiter), rk2 = to_string(defaults.time_integrator);
  const std::string lim = num.string("limiter", {"minmod", "barth_jespersen", "none"}, &default_limiter);
  o.limiter = limiter_named(lim);
  const std::string ti = num.string("time_integrator", {"euler", "ssp_rk2", "ssp_rk3", "ssp_rk32", "ssp_rk42"}, &rk2);
  for (TimeIntegrator t : {TimeIntegrator::euler, TimeIntegrator::ssp_rk2, TimeIntegrator::ssp_rk3,
                           TimeIntegrator::ssp_rk32, TimeIntegrator::ssp_rk42})
    if (ti == to_string(t)) o.time_integrator = t;
  const double gp = num.number_or("edge_gauss_points", 1, 1, 2);
  if (gp != 1 && gp != 2) num.fail("edge_gauss_points", "expected 1 or 2");
  o.edge_gauss_points = static_cast<int>(gp);
  o.cfl = num.number_or("cfl", defaults.cfl, 1e-6, 1.0, "", true);
  o.desingularisation_depth = num.number_or("desingularisation_depth", defaults.desingularisation_depth, 0.0, 1.0, " m");
  o.dry_depth = num.number_or("dry_depth", defaults.dry_depth, 0.0, 1.0, " m");
  o.speed_limit_depth = num.number_or("speed_limit_depth", defaults.speed_limit_depth, 0.0, 1.0, " m");
  o.max_speed = num.number_or("max_speed", defaults.max_speed, 1e-9, INFINITY, " m/s");
  // a speed the run would stop at from its first step: refused here, before anything is written
  const auto too_fast = [&](const std::array<double, 2>& v) {
    if (!(std::hypot(v[0], v[1]) > o.max_speed)) return std::string();
    std::ostringstream m;
    m << "a speed of " << std::hypot(v[0], v[1]) << " m/s, above [numerics] max_speed (" << o.max_speed << " m/s)";
    return m.str();
  };
  if (const auto why = too_fast(sc.initial.velocity); !why.empty()) throw InputError(path, "[initial] velocity", why);
  for (const auto& [name, b] : sc.boundaries)
    if (const auto why = too_fast({b.velocity[0], b.velocity[1]}); !why.empty())
      throw InputError(path, "[boundaries." + name + "] velocity", why);
  o.draining = num.boolean("draining", true);
  // a terrain's layer on a slope is no lake: its partly covered cells are not flat pools
  // (docs/terrain.md), so the flat-surface reconstruction is off there unless asked for
  o.wet_dry_reconstruction = num.boolean("wet_dry_reconstruction", !on_terrain);
  o.rest_preserving = num.boolean("rest_preserving", true);
  o.active_set = num.boolean("active_set", true);
  const double levels = num.number_or("time_levels", 1, 1, SchemeOptions::max_time_levels);
  if (levels != std::floor(levels)) num.fail("time_levels", "expected a whole number of levels (1: one step for every cell)");
  o.time_levels = static_cast<int>(levels);
  if (o.time_levels > 1 && on_terrain) num.fail("time_levels", "local time steps do not run on a terrain yet (expected 1)");
  if (o.time_levels > 1) {  // what local time steps are built for (docs/scheme.md, "Local time steps")
    if (o.time_integrator != TimeIntegrator::ssp_rk2)
      num.fail("time_levels", "local time steps need time_integrator = \"ssp_rk2\" (the scene gives \"" + ti + "\")");
    bool local_steps = false;
    with_model(sc.model, [&]<class Model>() { local_steps = takes_local_time_steps<Model>; });
    if (!local_steps) num.fail("time_levels", "local time steps are built for model.kind = \"dry\" only");
    if (sc.gate) num.fail("time_levels", "local time steps take no [gate]");
  }
}

// [output]
void read_output(const std::string& path, const toml::table& root, Scene& sc) {
  Section out(path, "output", sub(path, root, "output", false),
              {"directory", "frame", "fields", "at_rest_depth", "at_rest_speed", "front_depth", "arrival_depth", "probes",
               "checkpoint_interval"});
  sc.output_directory = out.any_string("directory", "out");
  const std::string physical = "physical";
  sc.physical_frame = out.string("frame", {"physical", "flat"}, &physical) == "physical";
  sc.write_fields = out.boolean("fields", true);
  sc.at_rest_depth = out.number_or("at_rest_depth", 1e-3, 0.0, INFINITY, " m");
  sc.at_rest_speed = out.number_or("at_rest_speed", 1e-3, 0.0, INFINITY, " m/s");
  sc.front_depth = out.number_or("front_depth", 1e-3, 0.0, INFINITY, " m");
  sc.arrival_depth_given = out.has("arrival_depth");
  sc.arrival_depth = out.number_or("arrival_depth", 1e-3, 0.0, INFINITY, " m");
  const double ckpt = out.number_or("checkpoint_interval", 1, 0, 1e9, " outputs");
  if (ckpt != std::floor(ckpt)) out.fail("checkpoint_interval", "expected a whole number of outputs");
  sc.checkpoint_interval = static_cast<int>(ckpt);
  if (const toml::array* probes = out.array("probes")) {
    int i = 0;
    for (const auto& item : *probes) {
      const std::string name = "output.probes[" + std::to_string(i++) + "]";
      if (!item.is_table()) throw InputError(path, name, "expected a table { name = ..., x = ..., y = ... }" + line_of(item));
      Section s(path, name, item.as_table(), {"name", "x", "y"});
      const std::string probe = s.any_string("name", "", true);
      if (const std::string why = invalid_name_reason(probe); !why.empty())
        s.fail("name", "\"" + probe + "\" " + why + " (probe names head CSV columns: expected 1 to 100 of A-Z a-z 0-9 _ . -)");
      for (const auto& other : sc.probes)
        if (other.name == probe) s.fail("name", "\"" + probe + "\" is the name of an earlier probe (names must differ)");
      sc.probes.push_back({probe, s.number("x", -INFINITY, INFINITY, " m"), s.number_or("y", 0.0, -INFINITY, INFINITY, " m")});
    }
  }
}

}  // namespace

Scene read_scene_text(const std::string& text, const std::string& path, const std::vector<SceneOverride>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << "line " << e.source().begin.line;
    if (e.source().begin.line == 0) throw InputError(path, "", "cannot read the scene file: " + std::string(e.description()));
    throw InputError(path, s.str(), "TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(root, o);  // io/scene_overrides.cpp
  Scene sc;
  sc.file = path;
  Section top(path, "", &root,
              {"name", "description", "mesh", "terrain", "chute", "model", "initial", "boundaries", "gate", "time", "numerics", "output"});
  sc.name = top.any_string("name", std::filesystem::path(path).stem().string());
  if (const std::string why = invalid_name_reason(sc.name); !why.empty())
    top.fail("name", "\"" + sc.name + "\" " + why + " (the name becomes file names: expected 1 to 100 of A-Z a-z 0-9 _ . -, "
                     "not starting with . or -" + (root.contains("name") ? "" : "; the file's stem is the default, give name = ...") + ")");
  top.any_string("description", "");
  // the sections in this order: a scene with several faults reports the first of them
  const bool on_terrain = root.contains("terrain");
  read_mesh(path, root, sc, on_terrain);
  read_chute(path, root, sc);
  read_model(path, root, sc, on_terrain);
  read_initial(path, root, sc, on_terrain);
  read_boundaries(path, root, sc);
  read_time(path, root, sc);
  read_gate(path, root, sc);
  read_numerics(path, root, sc, on_terrain);
  read_output(path, root, sc);
  return sc;
}

}  // namespace granfv
