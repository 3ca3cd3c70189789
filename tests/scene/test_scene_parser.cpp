// SPDX-License-Identifier: GPL-3.0-or-later
// Scene parsing: values and defaults, overrides, mesh paths, and the content of error messages.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/scene/scene_spec.hpp"

using namespace gouge;
namespace fs = std::filesystem;

namespace {

const std::string kMinimal = R"([run]
steps = 10

[[material]]
name = "rubber"
density = "1150 kg/m^3"
young = "2.5 MPa"
poisson = 0.4

[[body]]
name = "block"
material = "rubber"
shape = "rectangle"
size = ["10 mm", "5 mm"]
element_size = "1 mm"
)";

// The InputError message parsing `text` (with `overrides`) gives, or "" if it parses.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene_text(text, "scene.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

bool has(const std::string& message, const std::string& part) {
  return message.find(part) != std::string::npos;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_SUITE("scene") {
  TEST_CASE("a full scene parses to SI values") {
    const std::string text = R"([run]
dt = "1e-4 ms"
dt_safety = 0.8
end_time = "2 ms"
allow_unstable_dt = true
threads = 2
progress_interval = "5 s"

[model]
plane = "stress"
gravity = [0, "-9.81 m/s^2"]
gravity_ramp = "1 ms"

[output]
file = "out.h5"
series_every = 10
snapshot_every = 100
energy = false

[[material]]
name = "rubber"
density = "1150 kg/m^3"
young = "2.5 MPa"
poisson = 0.45
damping = "5 %"

[[material]]
name = "steel"
density = 7800
young = 200e9
poisson = 0.3

[[body]]
name = "block"
material = "rubber"
group = "blocks"
shape = "rectangle"
origin = ["-5 mm", "1 cm"]
size = ["10 mm", "5 mm"]
element_size = "1 mm"
velocity = ["5e-4 mm/ms", 0]
angular_velocity = "10 rad/s"

[[body]]
name = "ball"
material = "steel"
shape = "disk"
center = ["0 mm", "20 mm"]
radius = "4 mm"
element_size = "0.5 mm"

[[constraint]]
body = "block"
set = "bottom"
vy = 0
ramp = "0.1 ms"

[[constraint]]
body = "block"
set = "left"
vx = "1 mm/s"

[[traction]]
body = "block"
set = "top"
pressure = "10 kPa"

[[traction]]
body = "ball"
set = "boundary"
traction = ["1 kPa", "-2 kPa"]
ramp = "1 ms"

[[probe]]
name = "tip"
body = "ball"
point = ["0 mm", "24 mm"]
)";
    const SceneSpec s = parse_scene_text(text, "dir/drop.toml");
    CHECK(s.path == "dir/drop.toml");
    CHECK(s.name == "drop");
    CHECK(s.text == text);
    CHECK(*s.run.dt == doctest::Approx(1e-7).epsilon(1e-14));
    CHECK(s.run.dt_safety == 0.8);
    CHECK(*s.run.end_time == doctest::Approx(2e-3).epsilon(1e-14));
    CHECK_FALSE(s.run.steps);
    CHECK(s.run.allow_unstable_dt);
    CHECK(s.run.threads == 2);
    CHECK(s.run.progress_interval == 5.0);
    CHECK(s.model.plane == PlaneMode::Stress);
    CHECK(s.model.gravity[0] == 0.0);
    CHECK(s.model.gravity[1] == -9.81);
    CHECK(s.model.gravity_ramp == doctest::Approx(1e-3));
    CHECK(s.output.file == "out.h5");
    CHECK(s.output.series_every == 10);
    CHECK(s.output.snapshot_every == 100);
    CHECK_FALSE(s.output.energy);

    REQUIRE(s.materials.size() == 2);
    CHECK(s.materials[0].name == "rubber");
    CHECK(s.materials[0].density == 1150.0);
    CHECK(s.materials[0].young == 2.5e6);
    CHECK(s.materials[0].poisson == 0.45);
    CHECK(s.materials[0].damping_ratio == doctest::Approx(0.05));
    CHECK(s.materials[0].line == 20);
    CHECK(s.materials[1].young == 200e9);
    CHECK(s.materials[1].damping_ratio == 0.0);

    REQUIRE(s.bodies.size() == 2);
    const BodySpec& b = s.bodies[0];
    CHECK(b.name == "block");
    CHECK(b.material == "rubber");
    CHECK(b.group == "blocks");
    CHECK(b.kind == "deformable");
    CHECK(b.shape == ShapeKind::Rectangle);
    CHECK(b.origin[0] == doctest::Approx(-5e-3));
    CHECK(b.origin[1] == doctest::Approx(1e-2));
    CHECK(b.size[0] == doctest::Approx(1e-2));
    CHECK(b.size[1] == doctest::Approx(5e-3));
    CHECK(b.element_size == doctest::Approx(1e-3));
    CHECK(b.velocity[0] == 5e-4);
    CHECK(b.velocity[1] == 0.0);
    CHECK(b.angular_velocity == 10.0);
    CHECK(b.line == 33);
    const BodySpec& d = s.bodies[1];
    CHECK(d.shape == ShapeKind::Disk);
    CHECK(d.group == "ball");
    CHECK(d.center[1] == doctest::Approx(2e-2));
    CHECK(d.radius == doctest::Approx(4e-3));
    CHECK(d.element_size == doctest::Approx(5e-4));

    REQUIRE(s.constraints.size() == 2);
    CHECK(s.constraints[0].body == "block");
    CHECK(s.constraints[0].set == "bottom");
    CHECK_FALSE(s.constraints[0].vx);
    CHECK(*s.constraints[0].vy == 0.0);
    CHECK(s.constraints[0].ramp == doctest::Approx(1e-4));
    CHECK(*s.constraints[1].vx == doctest::Approx(1e-3));
    CHECK_FALSE(s.constraints[1].vy);

    REQUIRE(s.tractions.size() == 2);
    CHECK(*s.tractions[0].pressure == 1e4);
    CHECK_FALSE(s.tractions[0].traction);
    CHECK((*s.tractions[1].traction)[0] == 1e3);
    CHECK((*s.tractions[1].traction)[1] == -2e3);
    CHECK(s.tractions[1].ramp == doctest::Approx(1e-3));

    REQUIRE(s.probes.size() == 1);
    CHECK(s.probes[0].name == "tip");
    CHECK(s.probes[0].body == "ball");
    CHECK(s.probes[0].point[1] == doctest::Approx(2.4e-2));
  }

  TEST_CASE("defaults") {
    const SceneSpec s = parse_scene_text(kMinimal);
    CHECK(s.path == "<string>");
    CHECK(s.name == "scene");
    CHECK_FALSE(s.run.dt);
    CHECK(s.run.dt_safety == 0.5);
    CHECK(*s.run.steps == 10);
    CHECK_FALSE(s.run.end_time);
    CHECK_FALSE(s.run.allow_unstable_dt);
    CHECK(s.run.threads == 0);
    CHECK(s.run.progress_interval == 2.0);
    CHECK(s.model.plane == PlaneMode::Strain);
    CHECK(s.model.gravity == std::array<double, 2>{0, 0});
    CHECK(s.model.gravity_ramp == 0.0);
    CHECK(s.output.file.empty());
    CHECK(s.output.series_every == 1);
    CHECK(s.output.snapshot_every == 0);
    CHECK(s.output.energy);
    CHECK(s.materials[0].damping_ratio == 0.0);
    CHECK(s.bodies[0].group == "block");
    CHECK(s.bodies[0].kind == "deformable");
    CHECK(s.bodies[0].origin == std::array<double, 2>{0, 0});
    CHECK(s.bodies[0].velocity == std::array<double, 2>{0, 0});
    CHECK(s.bodies[0].angular_velocity == 0.0);
    CHECK(s.constraints.empty());
    CHECK(s.tractions.empty());
    CHECK(s.probes.empty());
    CHECK(parse_scene_text(kMinimal, "<test>").name == "scene");
  }

  TEST_CASE("overrides edit the TOML before validation") {
    SUBCASE("table keys, new keys and new sections") {
      const SceneSpec s =
          parse_scene_text(kMinimal, "<string>",
                           {"run.steps=100", "run.threads = 3", "model.gravity=[0,-9.81]",
                            "model.plane=stress", "output.file=x.h5"});
      CHECK(*s.run.steps == 100);
      CHECK(s.run.threads == 3);
      CHECK(s.model.gravity[1] == -9.81);
      CHECK(s.model.plane == PlaneMode::Stress);
      CHECK(s.output.file == "x.h5");
    }
    SUBCASE("array entries by name and by index; bare units become strings") {
      const SceneSpec s =
          parse_scene_text(kMinimal, "<string>",
                           {"material.rubber.young=\"5 MPa\"", "material.0.density=1000",
                            "body.0.element_size=0.5mm", "body.block.velocity=[\"1 mm/s\", 0]",
                            "material.rubber.damping=2%"});
      CHECK(s.materials[0].young == 5e6);
      CHECK(s.materials[0].density == 1000.0);
      CHECK(s.materials[0].damping_ratio == doctest::Approx(0.02));
      CHECK(s.bodies[0].element_size == doctest::Approx(5e-4));
      CHECK(s.bodies[0].velocity[0] == doctest::Approx(1e-3));
    }
    SUBCASE("unquoted unit value") {
      CHECK(parse_scene_text(kMinimal, "<string>", {"material.rubber.young=5MPa"})
                .materials[0]
                .young == 5e6);
    }
    SUBCASE("later overrides win; the scene text is kept as read") {
      const SceneSpec s = parse_scene_text(kMinimal, "<string>", {"run.steps=5", "run.steps=7"});
      CHECK(*s.run.steps == 7);
      CHECK(s.text == kMinimal);
    }
    SUBCASE("an override may switch end_time for steps") {
      const std::string no_steps = replaced(kMinimal, "steps = 10", "");
      CHECK(*parse_scene_text(no_steps, "<string>", {"run.end_time=1ms"}).run.end_time ==
            doctest::Approx(1e-3));
    }
    SUBCASE("a missing [run] table is created") {
      const std::string no_run = replaced(kMinimal, "[run]\nsteps = 10\n", "");
      CHECK(*parse_scene_text(no_run, "<string>", {"run.steps=3"}).run.steps == 3);
    }
    SUBCASE("override values are validated and errors name the override") {
      const std::string e = error_of(kMinimal, {"material.rubber.poisson=0.7"});
      CHECK(has(e, "scene.toml: override 'material.rubber.poisson=0.7'"));
      CHECK(has(e, "must be < 0.5"));
      CHECK(has(error_of(kMinimal, {"run.stepz=3"}),
                "override 'run.stepz=3': unknown key 'stepz' in [run]; valid keys: dt, dt_safety"));
      CHECK(
          has(error_of(kMinimal, {"material.rubber.young=5m"}), "has dimension m but a pressure"));
    }
    SUBCASE("malformed overrides and missing entries") {
      CHECK(has(error_of(kMinimal, {"run.steps"}),
                "override 'run.steps': expected section.key=value"));
      CHECK(has(error_of(kMinimal, {"steps=3"}), "override 'steps=3': expected section.key=value"));
      CHECK(has(error_of(kMinimal, {"run..steps=3"}), "expected section.key=value"));
      CHECK(has(error_of(kMinimal, {"solver.tol=3"}),
                "unknown section 'solver'; valid sections: [run]"));
      CHECK(has(error_of(kMinimal, {"run.a.steps=3"}), "[run] keys are set as run.KEY=VALUE"));
      CHECK(has(error_of(kMinimal, {"material.young=1"}),
                "override 'material.young=1': [[material]] entries are selected by name or 0-based "
                "index"));
      CHECK(has(error_of(kMinimal, {"material.steel.young=1"}),
                "no [[material]] entry named 'steel' (entries: rubber)"));
      CHECK(has(
          error_of(kMinimal, {"body.3.element_size=1mm"}),
          "override 'body.3.element_size=1mm': index 3 is out of range: the scene has 1 [[body]] "
          "entries"));
      CHECK(has(error_of(kMinimal, {"probe.0.point=[0,0]"}), "index 0 is out of range"));
    }
  }

  TEST_CASE("mesh file paths are resolved against the scene file's directory") {
    const fs::path dir = fs::temp_directory_path() / "gouge_test_scene_parser";
    fs::create_directories(dir / "meshes");
    std::ofstream(dir / "meshes" / "part.msh") << "$MeshFormat\n";
    const std::string text =
        replaced(kMinimal,
                 "shape = \"rectangle\"\nsize = [\"10 mm\", \"5 mm\"]\n"
                 "element_size = \"1 mm\"\n",
                 "shape = \"mesh\"\nfile = \"meshes/part.msh\"\nscale = \"1 mm\"\n");
    std::ofstream(dir / "part_scene.toml") << text;
    const SceneSpec s = parse_scene_file((dir / "part_scene.toml").string());
    CHECK(s.name == "part_scene");
    CHECK(s.text == text);
    CHECK(s.bodies[0].shape == ShapeKind::MeshFile);
    CHECK(fs::path(s.bodies[0].file) == (dir / "meshes" / "part.msh").lexically_normal());
    CHECK(s.bodies[0].scale == 1e-3);
    CHECK(parse_scene_file((dir / "part_scene.toml").string(), {"body.block.scale=2"})
              .bodies[0]
              .scale == 2.0);

    std::string e;
    try {
      parse_scene_file((dir / "part_scene.toml").string(), {"body.block.file=missing.msh"});
    } catch (const InputError& x) {
      e = x.what();
    }
    CHECK(has(e, "mesh file '" + (dir / "missing.msh").string() + "' does not exist"));
    fs::remove_all(dir);
  }

  TEST_CASE("missing scene file") {
    std::string e;
    try {
      parse_scene_file("/nonexistent/dir/scene.toml");
    } catch (const InputError& x) {
      e = x.what();
    }
    CHECK(e == "scene file '/nonexistent/dir/scene.toml' does not exist or cannot be reached");
  }

  TEST_CASE("error messages name file and line and key and allowed values") {
    CHECK(error_of(replaced(kMinimal, "density =", "densty =")) ==
          "scene.toml:6: unknown key 'densty' in [[material]]; valid keys: name, density, young, "
          "poisson, damping");
    CHECK(has(error_of(kMinimal + "[solver]\ntol = 1\n"),
              "scene.toml:16: unknown section [solver]; valid sections: [run], [model], [output], "
              "[contact], [fault], [effects], [checkpoint], [numerics], [[material]], [[body]]"));
    CHECK(has(error_of("[run]\nsteps = 10\nx = [1,\n"), "scene.toml:3:9: TOML syntax error: "));
    CHECK(error_of(replaced(kMinimal, "\"2.5 MPa\"", "\"2.5 m\"")) ==
          "scene.toml:7: key 'material.rubber.young': \"2.5 m\" has dimension m but a pressure "
          "(kg m^-1 s^-2, e.g. \"2.5 MPa\") is expected");
    CHECK(
        error_of(replaced(kMinimal, "poisson = 0.4", "poisson = 0.5")) ==
        "scene.toml:8: key 'material.rubber.poisson': 0.5 is out of range: must be < 0.5 (allowed "
        "range -1 < poisson < 0.5; 0.5 is incompressible, which the explicit solver cannot "
        "represent)");
    CHECK(has(error_of(replaced(kMinimal, "poisson = 0.4", "poisson = -1")),
              "-1 is out of range: must be > -1"));
    CHECK(
        error_of(replaced(kMinimal, "\"1150 kg/m^3\"", "\"-1 kg/m^3\"")) ==
        "scene.toml:6: key 'material.rubber.density': \"-1 kg/m^3\" is out of range: must be > 0");
    CHECK(error_of(replaced(kMinimal, "young = \"2.5 MPa\"\n", "")) ==
          "scene.toml:4: [[material]] 'rubber' is missing required key 'young'");
    CHECK(error_of(replaced(kMinimal, "name = \"rubber\"\n", "")) ==
          "scene.toml:4: [[material]] #0 is missing required key 'name'");
    CHECK(error_of(replaced(kMinimal, "steps = 10", "steps = \"10\"")) ==
          "scene.toml:2: key 'run.steps': expected an integer, got string \"10\"");
    CHECK(error_of(replaced(kMinimal, "steps = 10", "steps = 1.5")) ==
          "scene.toml:2: key 'run.steps': expected an integer, got number 1.5");
    CHECK(*parse_scene_text(replaced(kMinimal, "steps = 10", "steps = 1e3")).run.steps == 1000);
    CHECK(error_of(replaced(kMinimal, "steps = 10", "steps = 0")) ==
          "scene.toml:2: key 'run.steps': 0 is out of range: must be > 0");
    CHECK(has(error_of(replaced(kMinimal, "steps = 10", "steps = 10\nend_time = 1.0")),
              "[run] has both 'end_time' and 'steps'"));
    CHECK(error_of(replaced(kMinimal, "steps = 10", "")) ==
          "scene.toml:1: [run] is missing required key 'end_time' or 'steps' (give exactly one)");
    CHECK(error_of(replaced(kMinimal, "name = \"block\"", "name = 5")) ==
          "scene.toml:11: key 'body.0.name': expected a string, got integer 5");
    CHECK(error_of(replaced(kMinimal, "\"rectangle\"", "\"circle\"")) ==
          "scene.toml:13: key 'body.block.shape': \"circle\" is not allowed; allowed values: "
          "\"rectangle\", \"disk\", \"mesh\"");
    CHECK(
        error_of(replaced(kMinimal, "element_size = \"1 mm\"", "element_size = \"5 mm\"")) ==
        "scene.toml:15: key 'body.block.element_size': \"5 mm\" is out of range: must satisfy 0 < "
        "element_size < 0.005 m (the smaller side of the rectangle)");
    CHECK(error_of(replaced(kMinimal, "material = \"rubber\"", "material = \"steel\"")) ==
          "scene.toml:12: key 'body.block.material': unknown material 'steel'; materials: rubber");
    CHECK(
        has(error_of(kMinimal + "[model]\nplane = \"3d\"\n"),
            "scene.toml:17: key 'model.plane': \"3d\" is not allowed; allowed values: \"strain\", "
            "\"stress\""));
    CHECK(has(error_of(kMinimal + "[model]\ngravity = [0, \"9.81 m/s\"]\n"),
              "key 'model.gravity[1]': \"9.81 m/s\" has dimension m s^-1 but an acceleration"));
    CHECK(has(error_of(kMinimal + "[run]\n"), "TOML syntax error"));
    CHECK(has(error_of("[[run]]\nsteps = 1\n"), "'run' must be a table: write [run] once"));
    CHECK(has(error_of(replaced(kMinimal, "[[body]]", "[[bodies]]")), "unknown section [bodies]"));
    CHECK(error_of(replaced(kMinimal, "[[body]]",
                            "[[material]]\nname = \"rubber\"\ndensity = 1\n"
                            "young = 1\npoisson = 0\n[[body]]")) ==
          "scene.toml:11: key 'material.1.name': duplicate material name 'rubber' (first defined "
          "at line 4)");
    CHECK(has(error_of("[run]\nsteps = 1\n[[material]]\nname = \"a\"\ndensity = 1\nyoung = 1\n"
                       "poisson = 0\n"),
              "the scene has no [[body]]"));
    CHECK(has(error_of(kMinimal + "[[probe]]\nname = \"p\"\nbody = \"blok\"\npoint = [0, 0]\n"),
              "scene.toml:18: key 'probe.p.body': unknown body 'blok'; bodies: block"));
    CHECK(has(error_of(kMinimal + "[[constraint]]\nbody = \"block\"\nset = \"left\"\n"),
              "scene.toml:16: [[constraint]] #0 needs at least one of 'vx' or 'vy'"));
    CHECK(has(error_of(kMinimal + "[[traction]]\nbody = \"block\"\nset = \"top\"\n"),
              "needs exactly one of 'traction' = [tx, ty] or 'pressure'"));
    CHECK(has(error_of(kMinimal + "[[constraint]]\nbody = \"block\"\nset = \"\"\nvx = 0\n"),
              "key 'constraint.0.set': must not be empty"));
    CHECK(has(error_of(replaced(kMinimal, "element_size = \"1 mm\"",
                                "element_size = \"1 mm\"\nfile = \"a.msh\"")),
              "key 'body.block.file': does not apply to shape = \"rectangle\" (keys for rectangle: "
              "origin, size, element_size, symmetric)"));
  }
}

TEST_SUITE("scene") {
  TEST_CASE("checkpoint section keys and per-stage output rates with their defaults and errors") {
    const std::string stages =
        "[[stage]]\nname = \"a\"\nduration = \"1 ms\"\nseries_every = 5\nsnapshot_every = 0\n"
        "[[stage]]\nname = \"b\"\nduration = \"1 ms\"\n";
    const SceneSpec s = parse_scene_text(
        kMinimal + "[checkpoint]\nfile = \"c.h5\"\nevery_steps = 1000\nevery_wall = \"10 min\"\n" + stages,
        "scene.toml", {"checkpoint.every_steps=2000"});
    CHECK(s.checkpoint.file == "c.h5");
    CHECK(s.checkpoint.every_steps == 2000);
    CHECK(s.checkpoint.every_wall == 600.0);
    CHECK(s.overrides == std::vector<std::string>{"checkpoint.every_steps=2000"});
    REQUIRE(s.stages.size() == 2);
    CHECK(s.stages[0].series_every == 5);
    CHECK(s.stages[0].snapshot_every == 0);
    CHECK_FALSE(s.stages[1].series_every);
    CHECK_FALSE(s.stages[1].snapshot_every);
    const SceneSpec d = parse_scene_text(kMinimal, "scene.toml");
    CHECK(d.checkpoint.file.empty());
    CHECK(d.checkpoint.every_steps == 0);
    CHECK(d.checkpoint.every_wall == 0.0);
    CHECK(has(error_of(kMinimal + "[checkpoint]\nevery = 5\n"),
              "scene.toml:17: unknown key 'every' in [checkpoint]; valid keys: file, every_steps, every_wall"));
    CHECK(has(error_of(kMinimal + "[checkpoint]\nevery_steps = -1\n"),
              "key 'checkpoint.every_steps': -1 is out of range: must be >= 0"));
    CHECK(has(error_of(kMinimal + "[checkpoint]\nevery_wall = \"5 m\"\n"), "key 'checkpoint.every_wall'"));
    CHECK(has(error_of(kMinimal + "[checkpoint]\nfile = 3\n"), "key 'checkpoint.file': expected a string"));
    CHECK(has(error_of(kMinimal + replaced(stages, "series_every = 5", "series_every = 0")),
              "key 'stage.a.series_every': 0 is out of range: must be >= 1"));
    CHECK(has(error_of(kMinimal + replaced(stages, "snapshot_every = 0", "snapshot_every = -2")),
              "key 'stage.a.snapshot_every': -2 is out of range"));
  }
}

TEST_SUITE("scene") {
  TEST_CASE("numerics presets fill in the knobs the scene leaves out and lose to explicit values") {
    const std::string fault = "[fault]\nparticles = 10\n";
    // The preset sets dt_safety (and in a [fault] scene the two mesh sizes) ...
    SceneSpec s = parse_scene_text(kMinimal + fault, "scene.toml", {"numerics.preset=draft"});
    CHECK(s.numerics.preset == "draft");
    CHECK(s.run.dt_safety == doctest::Approx(0.9));
    CHECK(s.fault.particle_element == doctest::Approx(0.5e-3));
    CHECK(s.fault.plate_element_teeth == doctest::Approx(0.6e-3));
    CHECK(s.numerics.set.size() == 3);
    // ... a value in the scene wins, and so does one from --set, whatever their order.
    s = parse_scene_text(kMinimal + fault + "particle_element = \"0.35 mm\"\n[numerics]\npreset = \"reference\"\n",
                         "scene.toml", {"run.dt_safety=0.7"});
    CHECK(s.run.dt_safety == doctest::Approx(0.7));
    CHECK(s.fault.particle_element == doctest::Approx(0.35e-3));
    CHECK(s.fault.plate_element_teeth == doctest::Approx(0.3e-3));
    CHECK(s.numerics.kept == std::vector<std::string>{"run.dt_safety", "fault.particle_element"});
    // An explicit run.dt keeps dt_safety moot; without [fault] only the step is touched.
    s = parse_scene_text(kMinimal, "scene.toml", {"numerics.preset=draft", "run.dt=1e-6"});
    CHECK(s.run.dt_safety == doctest::Approx(0.5));
    CHECK(s.numerics.set.empty());
    s = parse_scene_text(kMinimal, "scene.toml", {"numerics.preset=standard"});
    CHECK(s.run.dt_safety == doctest::Approx(0.8));
    CHECK(!s.fault.present);
    // No preset: the defaults.
    CHECK(parse_scene_text(kMinimal).run.dt_safety == doctest::Approx(0.5));
    CHECK(error_of(kMinimal, {"numerics.preset=fine"})
              .find("allowed values: \"draft\", \"standard\", \"reference\", \"paper\"") != std::string::npos);
  }

  TEST_CASE("the paper preset sets the paper's step with the fan particles and 0.8 mm teeth") {
    const std::string fault = "[fault]\nparticles = 10\n";
    SceneSpec s = parse_scene_text(kMinimal + fault, "scene.toml", {"numerics.preset=paper"});
    CHECK(s.run.dt == doctest::Approx(1e-7).epsilon(1e-15));
    CHECK(s.run.allow_unstable_dt);
    CHECK(s.fault.particle_fan);
    CHECK(s.fault.plate_element_teeth == doctest::Approx(0.8e-3));
    CHECK(s.fault.particle_element == doctest::Approx(0.3e-3));  // left at its default
    CHECK(s.numerics.set == std::vector<std::string>{"run.allow_unstable_dt = true", "run.dt = 1e-07 s",
                                                     "fault.plate_element_teeth = 0.8 mm",
                                                     "fault.particle_mesh = \"fan\""});
    // A scene's own step wins, and then the flag is not raised either.
    s = parse_scene_text(kMinimal + fault, "scene.toml", {"numerics.preset=paper", "run.dt=2e-8"});
    CHECK(s.run.dt == doctest::Approx(2e-8));
    CHECK(!s.run.allow_unstable_dt);
    CHECK(s.numerics.kept == std::vector<std::string>{"run.allow_unstable_dt", "run.dt"});
    // Without a preset the particles are the free meshes.
    CHECK(!parse_scene_text(kMinimal + fault).fault.particle_fan);
    CHECK(parse_scene_text(kMinimal + fault, "scene.toml", {"fault.particle_mesh=\"fan\""}).fault.particle_fan);
  }
}
