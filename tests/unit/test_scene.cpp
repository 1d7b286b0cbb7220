// Scene files: the shipped scenes parse; bad ones name the file, the key and the problem.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "common/files.hpp"
#include "app/simulation.hpp"
#include "io/scene.hpp"
#include "models/basal_laws.hpp"
#include "test_support.hpp"

using namespace granfv;

namespace {
std::string write_scene(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "granfv_scene_tests";
  std::filesystem::create_directories(dir);
  const auto geo = dir / "box.geo";
  std::ofstream(geo) << "Point(1) = {0,0,0,0.1}; Point(2) = {1,0,0,0.1}; Point(3) = {1,1,0,0.1}; Point(4) = {0,1,0,0.1};\n"
                        "Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};\n"
                        "Curve Loop(1) = {1,2,3,4}; Plane Surface(1) = {1};\n"
                        "Physical Curve(\"wall\") = {1,2,3,4}; Physical Surface(\"d\") = {1};\n";
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

const std::string good = R"(
[mesh]
file = "box.geo"
[model]
kind = "dry"
basal_friction_angle = 20.0
[initial]
kind = "uniform"
depth = 0.1
[time]
end = 0.1
)";

std::string error_of(const std::string& text) {
  const std::string path = write_scene("bad.toml", text);
  try {
    read_scene(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scene, ShippedScenesParse) {
  int chute = 0, terrain = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("scenes"))) {
    if (entry.is_directory()) continue;
    const Scene sc = read_scene(entry.path().string());
    EXPECT_EQ(sc.name, entry.path().stem().string());
    if (sc.on_terrain()) {  // AvaFrame's cases: the reference's settings (docs/terrain.md)
      ++terrain;
      EXPECT_TRUE(std::filesystem::exists(sc.terrain.dem) && std::filesystem::exists(sc.terrain.release)) << sc.name;
      EXPECT_EQ(sc.initial.kind, "release") << sc.name;
      EXPECT_EQ(sc.parameters_of<DryModel>().bulk_density, 200.0) << sc.name;
      EXPECT_EQ(sc.kinetic_energy_stop, sc.name == "terrain_avafptest" ? 0.0 : 0.01) << sc.name;  // its stopCrit = 0
      EXPECT_FALSE(sc.numerics.wet_dry_reconstruction) << sc.name;
      continue;
    }
    EXPECT_EQ(sc.chute.size(), 3u) << sc.name;
    if (sc.name.rfind("chute_", 0) == 0) {  // the Darmstadt scenes: to 1.5 s at the paper's times
      ++chute;
      EXPECT_EQ(sc.model, sc.name.find("_wet") != std::string::npos ? "mixture" : "dry") << sc.name;
      EXPECT_EQ(sc.end_time, 1.5) << sc.name;
      EXPECT_EQ(sc.output_times.size(), 6u) << sc.name;
    }
  }
  EXPECT_EQ(chute, 6);
  EXPECT_EQ(terrain, 4);
  int stress = 0;  // the stress suite's scenes (tests/stress)
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("scenes/stress"))) {
    const Scene sc = read_scene(entry.path().string());
    EXPECT_EQ(sc.name, "stress_" + entry.path().stem().string());
    ++stress;
  }
  EXPECT_GE(stress, 8);
  EXPECT_THROW(read_scene(test::source_path("scenes")), InputError);
}

TEST(Scene, MinimalSceneTakesTheDefaults) {
  const Scene sc = read_scene(write_scene("good.toml", good));
  EXPECT_EQ(sc.numerics.order, 2);
  EXPECT_EQ(sc.numerics.cfl, 0.45);
  EXPECT_EQ(sc.numerics.limiter, Limiter::barth_jespersen);
  EXPECT_NEAR(sc.parameters_of<DryModel>().basal_friction_angle, 20 * M_PI / 180, 1e-15);
}

TEST(Scene, ErrorsNameTheFileTheKeyAndWhatWasExpected) {
  struct Case { std::string edit, expect; };
  const Case cases[] = {
      {"[numerics]\ncfl = 1.2\n", "[numerics] cfl: expected a number in [1e-06, 1), found 1.2"},
      {"[numerics]\nlimiter = \"superbee\"\n", "[numerics] limiter: expected one of: barth_jespersen, minmod, none; found \"superbee\""},
      {"[numerics]\nspeed = 3\n", "[numerics] speed: unknown key"},
      {"[output]\nframe = 3\n", "[output] frame: expected a string, found 3"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(good + c.edit);
    EXPECT_NE(msg.find("bad.toml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
  }
  std::string text = good;
  text.replace(text.find("basal_friction_angle = 20.0"), 27, "basal_friction_angle = -3");
  EXPECT_NE(error_of(text).find("[model] basal_friction_angle: expected a number in [0, 90) degrees, found -3"), std::string::npos)
      << error_of(text);
  text = good;
  text.replace(text.find("depth = 0.1"), 11, "");
  EXPECT_NE(error_of(text).find("[initial] depth: missing"), std::string::npos) << error_of(text);
  text = good;
  text.replace(text.find("box.geo"), 7, "nothere.msh");
  EXPECT_NE(error_of(text).find("does not exist"), std::string::npos) << error_of(text);
  EXPECT_NE(error_of("[mesh\nfile = 1").find("line 1"), std::string::npos) << error_of("[mesh\nfile = 1");
}

TEST(Scene, UnmappedBoundaryNamesAreInputErrors) {
  const Scene sc = read_scene(write_scene("good.toml", good + "[boundaries]\nsides = \"wall\"\n"));
  EXPECT_EQ(sc.boundary_for("sides", "m.msh").kind, BoundaryKind::wall);
  EXPECT_EQ(sc.boundary_for("outflow", "m.msh").kind, BoundaryKind::outflow);
  try {
    sc.boundary_for("gate", "m.msh");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"gate\""), std::string::npos);
  }
}

TEST(Scene, BasalLawsAndTheirKeys) {
  auto with = [](const std::string& keys) {
    std::string text = good;
    text.replace(text.find("basal_friction_angle = 20.0"), 27, "basal_friction_angle = 20.0\n" + keys);
    return text;
  };
  const Scene v = read_scene(write_scene("voellmy.toml", with("basal_law = \"voellmy\"\nturbulence_coefficient = 400")));
  EXPECT_EQ(v.parameters_of<DryModel>().basal_law, basal_law_index("voellmy"));
  EXPECT_EQ(v.parameters_of<DryModel>().basal_parameters[0], 400.0);
  const Scene pf = read_scene(write_scene(
      "pf.toml", with("basal_law = \"pouliquen_forterre\"\nfast_friction_angle = 32\npouliquen_beta = 0.136\npouliquen_length = 0.001")));
  EXPECT_NEAR(pf.parameters_of<DryModel>().basal_parameters[0], 32 * M_PI / 180, 1e-15);  // degrees in, radians held
  EXPECT_EQ(read_scene(write_scene("coulomb.toml", good)).parameters_of<DryModel>().basal_law, 0);
  std::string laws;  // the table's names, in its order
  for (int i = 0; i < n_basal_laws; ++i) with_basal_law(i, [&]<class Law>() { laws += (laws.empty() ? "" : ", ") + std::string(Law::name); });
  EXPECT_NE(error_of(with("basal_law = \"glue\"")).find("[model] basal_law: unknown law \"glue\" (expected one of " + laws + ")"),
            std::string::npos) << error_of(with("basal_law = \"glue\""));
  // a law's parameter with a default may be left out (samosAT's constants), and its range holds
  const Scene samos = read_scene(write_scene("samos.toml", with("basal_law = \"samos_at\"\nsamos_roughness = 0.1")));
  EXPECT_EQ(samos.parameters_of<DryModel>().basal_law, basal_law_index("samos_at"));
  EXPECT_EQ(samos.parameters_of<DryModel>().basal_parameters[0], 0.222);
  EXPECT_EQ(samos.parameters_of<DryModel>().basal_parameters[2], 0.1);
  EXPECT_NE(error_of(with("basal_law = \"samos_at\"\nsamos_kappa = -1")).find("[model] samos_kappa"), std::string::npos);
  EXPECT_NE(error_of(with("basal_law = \"voellmy\"")).find("[model] turbulence_coefficient: missing"), std::string::npos)
      << error_of(with("basal_law = \"voellmy\""));
  EXPECT_NE(error_of(with("turbulence_coefficient = 400")).find("is a parameter of the voellmy law, not of coulomb"), std::string::npos)
      << error_of(with("turbulence_coefficient = 400"));
}

TEST(OutputNames, TheRunsFilesAndTheRanksPiecesAreTheScenes) {
  // the names a run of scene "dam" writes (and may clear or check on restart), none of another's
  for (const char* f : {"dam.pvd", "dam.ckpt", "dam_0000.vtu", "dam_12345.vtu", "dam_0003.pvtu", "dam_0003_p0.vtu",
                        "dam_0003_p17.vtu", "dam_maps.vtu", "dam_summary.csv"})
    EXPECT_TRUE(granfv::is_scene_output(f, "dam")) << f;
  for (const char* f : {"dam_003.vtu", "dam_0003_p.vtu", "dam_0003_px.vtu", "dam_0003_q1.vtu", "dam_003.pvtu", "dam_0003.pvd",
                        "dam2_0003.vtu", "dams_0003.pvtu", "dam_0003_p1.pvtu", "other.pvd"})
    EXPECT_FALSE(granfv::is_scene_output(f, "dam")) << f;
}

TEST(Scene, EachModelsDeclaredKeysAreReadRefusedAndHashed) {
  // a model's [model] keys come from its scene_keys (models/scene_keys.hpp): read with their
  // ranges, another model's refused naming it (with the refusing model's reason where it gives
  // one), and hashed as declared
  auto with_model_keys = [](const std::string& scene, const std::string& keys) {
    std::string s = scene;
    const std::string at = "basal_friction_angle = 20.0\n";
    return s.replace(s.find(at), at.size(), at + keys);
  };
  EXPECT_NE(error_of(with_model_keys(good, "permeability = 1e-8\n"))
                .find("[model] permeability: is a parameter of the mixture model; the dry model (kind = \"dry\") takes none"),
            std::string::npos);
  std::string mixture = good;
  mixture.replace(mixture.find("kind = \"dry\""), 12, "kind = \"mixture\"");
  mixture = with_model_keys(mixture, "solid_density = 2500\nfluid_density = 1000\ncritical_solid_fraction = 0.6\n"
                                     "permeability = 1e-8\nfluid_viscosity = 0.001\ndrag_coefficient = 50\n"
                                     "dilatancy_k1 = 1\ndilatancy_k2 = 0.5\n");
  mixture.replace(mixture.find("depth = 0.1"), 11, "depth = 0.1\nsolid_fraction = 0.55");
  const Scene mx = read_scene(write_scene("mixture.toml", mixture));
  EXPECT_EQ(mx.parameters_of<MixtureModel>().permeability, 1e-8);
  EXPECT_NEAR(mx.parameters_of<MixtureModel>().basal_friction_angle, 20 * M_PI / 180, 1e-15);
  EXPECT_NE(error_of(with_model_keys(mixture, "bulk_density = 2000\n"))
                .find("[model] bulk_density: is a parameter of the dry model (its density follows from solid_density"),
            std::string::npos);
  EXPECT_NE(error_of(with_model_keys(mixture, "basal_law = \"voellmy\"\n"))
                .find("[model] basal_law: is a key of the dry model; the mixture model (kind = \"mixture\") takes none"),
            std::string::npos);
  EXPECT_NE(error_of(mixture.replace(mixture.find("fluid_density = 1000"), 20, "fluid_density = 2600"))
                .find("[model] fluid_density: must be below solid_density"),
            std::string::npos);
  // the hash: a value given as its default leaves it; a parameter set (when_set: with its name)
  // or changed moves it
  const Mesh mesh = test::rectangle(0, 1, 0, 1, 0.25);
  const auto hash = [&](const std::string& text) { return scene_hash(read_scene(write_scene("hash.toml", text)), mesh); };
  const std::uint64_t base = hash(good);
  EXPECT_EQ(hash(with_model_keys(good, "gravity = 9.81\n")), base);
  EXPECT_NE(hash(with_model_keys(good, "gravity = 9.8\n")), base);
  EXPECT_NE(hash(with_model_keys(good, "bulk_density = 200\n")), base);
  EXPECT_NE(hash(with_model_keys(good, "basal_law = \"voellmy\"\nturbulence_coefficient = 400\n")), base);
}
