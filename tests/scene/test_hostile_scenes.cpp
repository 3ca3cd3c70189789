// SPDX-License-Identifier: GPL-3.0-or-later
// Hostile scenes end to end through the CLI (issue 17): deep nesting, paths that are not regular
// files, names that are not names, enormous values echoed in messages, unit strings that wrap
// their exponents or take minutes, and a traction on a point set. Each exits 2 naming the file,
// the key and the bound, creates no file and changes no input (tests/refusal.hpp). The inputs
// are generated here; each is one that an unfixed reader crashes on, hangs on (a FIFO, /dev/zero,
// billions of exponent multiplications) or answers with an enormous message.
#include <doctest/doctest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "engine/scene/toml_entry.hpp"
#include "engine/scene/units.hpp"
#include "tests/refusal.hpp"

namespace fs = std::filesystem;
using gouge::test::expect_refused;
using gouge::test::Sandbox;

namespace {

const std::string kHead = R"([run]
steps = 2

[[material]]
name = "rubber"
density = 1000
young = 1e6
poisson = 0.3
)";

const std::string kScene = kHead + R"(
[[body]]
name = "block"
material = "rubber"
shape = "rectangle"
size = [1, 1]
element_size = 0.5
)";

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

// `gouge run` on `scene` (in the sandbox) into the sandbox's out.h5, with `extra` arguments.
std::string run_args(const Sandbox& s, const fs::path& scene, const std::string& extra = "") {
  return "run " + Sandbox::q(scene) + " -q -o " + Sandbox::q(s.dir.path / "out.h5") + extra;
}

// Writes `text` as scene.toml; the arguments that run it.
std::string scene_args(const Sandbox& s, const std::string& text, const std::string& extra = "") {
  return run_args(s, s.write("scene.toml", text), extra);
}

// The fixture itself is a valid scene: the refusals below are of what was added to it.
void fixture_is_valid(Sandbox& s, const std::string& text) {
  s.run_ok("check " + Sandbox::q(s.write("scene.toml", text)));
}

}  // namespace

TEST_SUITE("bad_input") {
  TEST_CASE("deeply nested keys tables arrays and inline tables are refused before parsing") {
    Sandbox s("nesting");
    fixture_is_valid(s, kScene);
    const std::string limit = std::to_string(gouge::kMaxNesting);
    // 200,000 dotted parts overflow the stack of an unfixed toml++ parse (SIGSEGV); nested
    // brackets it stops itself at 256, with a message of its own.
    const std::size_t deep = 200000, brackets = 20000;
    const std::vector<std::string> words = {"scene.toml:", "too deeply nested",
                                            "at most " + limit + " levels"};
    SUBCASE("dotted keys") {
      const auto err = expect_refused(
          s, scene_args(s, kScene + "[model]\n" + "a" + repeat(".a", deep) + " = 1\n"), words, 1000);
      CHECK(err.find("scene.toml:17:") != std::string::npos);  // the line of the key
    }
    SUBCASE("a table header") {
      expect_refused(s, scene_args(s, kScene + "[a" + repeat(".a", deep) + "]\n"), words, 1000);
    }
    SUBCASE("an array-of-tables header") {
      expect_refused(s, scene_args(s, kScene + "[[a" + repeat(".a", deep) + "]]\n"), words, 1000);
    }
    SUBCASE("arrays") {
      expect_refused(
          s,
          scene_args(s, kScene + "[model]\ngravity = " + repeat("[", brackets) + repeat("]", brackets)),
          words, 1000);
    }
    SUBCASE("inline tables") {
      expect_refused(
          s,
          scene_args(s, kScene + "[model]\ng = " + repeat("{a = ", brackets) + "1" + repeat("}", brackets)),
          words, 1000);
    }
    SUBCASE("dotted keys in an inline table") {
      expect_refused(s, scene_args(s, kScene + "[model]\ng = {a" + repeat(".a", deep) + " = 1}\n"),
                     words, 1000);
    }
    SUBCASE("arrays and inline tables mixed over several lines") {
      expect_refused(s,
                     scene_args(s, kScene + "[model]\ng = " + repeat("[\n{a.b = [", brackets / 3) +
                                       "1" + repeat("]}\n]", brackets / 3)),
                     words, 1000);
    }
    SUBCASE("a --set key of thousands of dotted parts") {
      expect_refused(s, scene_args(s, kScene, " --set 'run" + repeat(".a", 5000) + "=1'"),
                     {"override", "at most 3 parts"}, 1000);
      expect_refused(s, scene_args(s, kScene, " --set 'body" + repeat(".a", 5000) + "=1'"),
                     {"override", "at most 3 parts"}, 1000);
    }
    SUBCASE("a --set value of thousands of nested arrays") {
      expect_refused(s,
                     scene_args(s, kScene,
                                " --set 'model.gravity=" + repeat("[", 5000) + repeat("]", 5000) + "'"),
                     {"override", "too deeply nested", "at most " + limit + " levels"}, 1000);
    }
  }

  TEST_CASE("scene and mesh paths that are not regular files are refused unread") {
    Sandbox s("paths");
    fixture_is_valid(s, kScene);
    const fs::path dir = s.dir.path / "folder";
    fs::create_directory(dir);
    const fs::path fifo = s.dir.path / "fifo";  // reading it would block forever
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    fs::create_symlink("/dev/zero", s.dir.path / "zero_link");
    fs::create_directory_symlink(dir, s.dir.path / "folder_link");
    SUBCASE("scene paths") {
      expect_refused(s, run_args(s, "/dev/zero"), {"scene file '/dev/zero'", "character device"});
      expect_refused(s, run_args(s, "/dev/urandom"), {"'/dev/urandom'", "character device"});
      expect_refused(s, run_args(s, fifo), {"scene file", "is a pipe"});
      expect_refused(s, run_args(s, dir), {"scene file", "is a directory"});
      expect_refused(s, run_args(s, s.dir.path / "zero_link"),
                     {"zero_link'", "character device", "symbolic link"});
      expect_refused(s, run_args(s, s.dir.path / "folder_link"),
                     {"folder_link'", "is a directory", "symbolic link"});
      expect_refused(s, "check " + Sandbox::q(fifo), {"is a pipe"});
    }
    SUBCASE("mesh paths") {
      auto mesh_scene = [&](const std::string& file) {
        return scene_args(s, kScene + "\n[[body]]\nname = \"m\"\nmaterial = \"rubber\"\n"
                                      "shape = \"mesh\"\nfile = \"" + file + "\"\n");
      };
      const std::vector<std::string> key = {"scene.toml:", "key 'body.m.file'", "mesh file"};
      auto with = [&](std::vector<std::string> w, const std::string& more) {
        w.push_back(more);
        return w;
      };
      expect_refused(s, mesh_scene("/dev/zero"), with(key, "is a character device"));
      expect_refused(s, mesh_scene("fifo"), with(key, "is a pipe"));
      expect_refused(s, mesh_scene("folder"), with(key, "is a directory"));
      expect_refused(s, mesh_scene("zero_link"), with(key, "symbolic link"));
      expect_refused(s, mesh_scene("folder_link"), with(key, "is a directory"));
      expect_refused(s, mesh_scene("none.msh"), with(key, "does not exist"));
    }
  }

  TEST_CASE("names that are not names are refused at parse naming the key and the allowed set") {
    Sandbox s("names");
    const std::string probe = "\n[[probe]]\nname = \"p\"\nbody = \"block\"\npoint = [0.5, 0.5]\n";
    const std::string row = "\n[[sensors]]\nname = \"row\"\nbody = \"block\"\npoints = [[0.5, 0.5]]\n";
    fixture_is_valid(s, kScene + probe + row);
    const std::string rule = "letter (A-Z, a-z), digit (0-9), '_' or '-'";
    // Each as TOML basic-string text (escapes as TOML reads them).
    const std::vector<std::string> bad = {"a/b",      "/x",        ".",     "..",   ".hidden",
                                          "a.b",      "a\\u0000b", "a\\nb", "a\\tb", "a b",
                                          "caf\\u00e9", std::string(65, 'n'), "a\\\\b"};
    auto renamed = [&](const std::string& text, const std::string& from, const std::string& to) {
      std::string t = text;
      const auto at = t.find("name = \"" + from + "\"");
      REQUIRE(at != std::string::npos);
      return t.replace(at, from.size() + 9, "name = \"" + to + "\"");
    };
    SUBCASE("probe names") {
      for (const auto& n : bad)
        expect_refused(s, scene_args(s, renamed(kScene + probe, "p", n)),
                       {"key 'probe.0.name'", "not a valid name", rule, "64 characters"});
      expect_refused(s, scene_args(s, renamed(kScene + probe, "p", "")),
                     {"key 'probe.0.name'", "not a valid name", rule});
    }
    SUBCASE("sensor-row names") {
      for (const auto& n : {"up/down", "..", "a\\u0000"})
        expect_refused(s, scene_args(s, renamed(kScene + row, "row", n)),
                       {"key 'sensors.0.name'", "not a valid name", rule});
    }
    SUBCASE("interface names") {
      const std::string iface = "\n[[interface]]\nname = \"i/j\"\ngroups = [\"block\", \"block\"]\n";
      expect_refused(s, scene_args(s, kScene + iface), {"key 'interface.0.name'", "not a valid name"});
      expect_refused(s, scene_args(s, renamed(kScene + iface, "i/j", "..")),
                     {"key 'interface.0.name'", "not a valid name"});
    }
    SUBCASE("body material stage and group names") {
      expect_refused(s, scene_args(s, renamed(kScene, "block", "a/b")),
                     {"key 'body.0.name'", "not a valid name"});
      expect_refused(s, scene_args(s, renamed(kScene, "rubber", "rub ber")),
                     {"key 'material.0.name'", "not a valid name"});
      expect_refused(s, scene_args(s, kScene + "group = \"g/h\"\n"),
                     {"key 'body.block.group'", "not a valid name"});
      expect_refused(s, scene_args(s, kScene + "\n[[stage]]\nname = \"a..b\"\nduration = 1\n"),
                     {"key 'stage.0.name'", "not a valid name"});
    }
    SUBCASE("names given by --set") {
      expect_refused(s, scene_args(s, kScene + probe, " --set 'probe.p.name=\"x/y\"'"),
                     {"override 'probe.p.name=", "not a valid name"});
    }
  }

  TEST_CASE("enormous names keys values and paths give short messages") {
    Sandbox s("long");
    const std::string huge(200000, 'x');
    const std::size_t max = 1000;
    SUBCASE("a name") {
      expect_refused(s,
                     scene_args(s, kScene + "\n[[probe]]\nname = \"" + huge +
                                       "\"\nbody = \"block\"\npoint = [0.5, 0.5]\n"),
                     {"key 'probe.0.name'", "not a valid name", "200000 characters"}, max);
    }
    SUBCASE("a key and a section") {
      expect_refused(s, scene_args(s, kScene + "[model]\n" + huge + " = 1\n"),
                     {"unknown key", "200000 characters"}, max);
      expect_refused(s, scene_args(s, kScene + "[" + huge + "]\n"),
                     {"unknown section", "200000 characters"}, max);
      expect_refused(s, scene_args(s, huge + " = 1\n" + kScene),
                     {"unknown key", "200000 characters"}, max);
    }
    SUBCASE("string values") {
      expect_refused(s, scene_args(s, kScene + "[model]\nplane = \"" + huge + "\"\n"),
                     {"key 'model.plane'", "not allowed", "200000 characters"}, max);
      expect_refused(s, scene_args(s, kScene + "[model]\n" + huge + " = 1\n" + huge + " = 2\n"),
                     {"TOML syntax error"}, max);  // the key twice
      expect_refused(s, scene_args(s, kScene + "[model]\ngravity_ramp = \"" + huge + "\"\n"),
                     {"key 'model.gravity_ramp'", "too long", "at most 64"}, max);
      expect_refused(s, scene_args(s, kScene + "[model]\ngravity_ramp = [\"" + huge + "\"]\n"),
                     {"key 'model.gravity_ramp'", "expected a time"}, max);
      expect_refused(s,
                     scene_args(s, kScene + "\n[[probe]]\nname = \"p\"\nbody = \"" + huge +
                                       "\"\npoint = [0.5, 0.5]\n"),
                     {"key 'probe.p.body'", "unknown body", "200000 characters"}, max);
      expect_refused(s, scene_args(s, kScene + "\n[[constraint]]\nbody = \"block\"\nset = \"left\"\n"
                                               "vx = 0\nstage = \"" + huge + "\"\n"),
                     {"unknown stage", "200000 characters"}, max);
      expect_refused(s, scene_args(s, kScene + "\n[[traction]]\nbody = \"block\"\nset = \"" + huge +
                                               "\"\npressure = 1\n"),
                     {"has no set", "200000 characters"}, max);
      expect_refused(s, scene_args(s, kScene + "\n[[interface]]\nname = \"i\"\ngroups = [\"block\", \"" +
                                               huge + "\"]\n"),
                     {"no body is in group", "200000 characters"}, max);
      expect_refused(s, scene_args(s, kScene + "\n[fault]\nparticle_material = \"" + huge + "\"\n"),
                     {"key 'fault.particle_material'", "not a valid name"}, max);
    }
    SUBCASE("the material of a body and a mesh path") {
      std::string t = kScene;
      t.replace(t.find("material = \"rubber\""), 19, "material = \"" + huge + "\"");
      expect_refused(s, scene_args(s, t), {"unknown material", "200000 characters"}, max);
      expect_refused(s,
                     scene_args(s, kScene + "\n[[body]]\nname = \"m\"\nmaterial = \"rubber\"\n"
                                            "shape = \"mesh\"\nfile = \"" + huge + "\"\n"),
                     {"mesh file", "does not exist", "characters)"}, max);
    }
    SUBCASE("overrides and the scene path") {
      const std::string big(100000, 'y');  // (one argument is at most 128 kB)
      expect_refused(s, scene_args(s, kScene, " --set 'run.steps=" + big + "'"),
                     {"override", "expected an integer", "characters"}, max);
      expect_refused(s, scene_args(s, kScene, " --set '" + big + ".steps=1'"),
                     {"override", "unknown section", "characters"}, max);
      expect_refused(s, scene_args(s, kScene, " --set 'run." + big + "=1'"),
                     {"override", "unknown key", "characters"}, max);
      expect_refused(s, scene_args(s, kScene, " --set 'body." + big + ".size=1'"),
                     {"override", "no [[body]] entry named", "characters"}, max);
      expect_refused(s, run_args(s, s.dir.path / big), {"scene file", "does not exist", "characters"},
                     max);
    }
  }

  TEST_CASE("unit strings with huge or wrapping exponents are refused at once") {
    Sandbox s("units");
    fixture_is_valid(s, kScene);
    auto young = [&](const std::string& q) {
      std::string t = kScene;
      return scene_args(s, t.replace(t.find("young = 1e6"), 11, "young = \"" + q + "\""));
    };
    const std::vector<std::string> key = {"key 'material.rubber.young'", "|e| <= 12"};
    // m^2147483647 twice and m^2 add up, wrapped, to m^-1 more: kg m^-1 s^-2, a pressure, and
    // 4e9 multiplications by 1 before the fix.
    expect_refused(s, young("1 Pa m^2147483647 m^2147483647 m^2"), key);
    expect_refused(s, young("1 Pa m^999999999999"), key);
    expect_refused(s, young("1 Pa m^13 m^-13"), key);
    expect_refused(s, young("1 Pa s^12 s^12 s^-24"), key);
    expect_refused(s, young("1 kg^7 kg^6 kg^-12 m^-1 s^-2"), key);  // kg^13 on the way
    expect_refused(s, young("1 MPa " + repeat("m^999999999 ", 30)),
                   {"key 'material.rubber.young'", "too long", "at most 64"});
  }

  TEST_CASE("a traction on a point set says it is a point set and needs an edge set") {
    Sandbox s("point_set");
    fs::copy_file(fs::path(GOUGE_SOURCE_DIR) / "tests/data/meshes/square_v22.msh",
                  s.dir.path / "square.msh");
    const std::string mesh = kHead + "\n[[body]]\nname = \"sq\"\nmaterial = \"rubber\"\n"
                                     "shape = \"mesh\"\nfile = \"square.msh\"\n";
    const std::string ok = mesh + "\n[[traction]]\nbody = \"sq\"\nset = \"top\"\npressure = 1\n";
    fixture_is_valid(s, ok);
    std::string t = ok;
    t.replace(t.find("set = \"top\""), 11, "set = \"corner\"");
    expect_refused(s, scene_args(s, t),
                   {"traction", "'corner'", "'sq'", "is a point set", "needs an edge set",
                    "edge sets are: bottom, boundary, top"});
    t.replace(t.find("set = \"corner\""), 14, "set = \"body\"");  // a surface's nodes
    expect_refused(s, scene_args(s, t), {"'body'", "is a point set", "needs an edge set"});
    t.replace(t.find("set = \"body\""), 12, "set = \"nowhere\"");
    expect_refused(s, scene_args(s, t), {"has no set 'nowhere'", "corner"});
  }
}

TEST_SUITE("scene") {
  TEST_CASE("the nesting scan counts tables keys arrays and inline tables but not strings") {
    using gouge::nesting_too_deep;
    CHECK(nesting_too_deep("a = 1\n[b]\nc = [[1, 2], [3]]\n") == 0);
    CHECK(nesting_too_deep("[a.b.c]\nd = 1", 3) == 2);
    CHECK(nesting_too_deep("[a.b]\nd = 1", 3) == 0);
    CHECK(nesting_too_deep("[a.b]\nd.e = 1", 3) == 2);
    CHECK(nesting_too_deep("x = [[[1]]]", 4) == 0);
    CHECK(nesting_too_deep("x = [[[[1]]]]", 4) == 1);
    CHECK(nesting_too_deep("x = {a = {b = 1}}", 3) == 0);
    CHECK(nesting_too_deep("x = {a = {b.c = 1}}", 3) == 1);
    CHECK(nesting_too_deep("x = [1, [2, [3, [4]]]]", 4) == 1);
    CHECK(nesting_too_deep("x = [\n1,\n[\n[\n[\n4]]]]", 4) == 5);
    // Brackets and dots in strings, quoted keys and comments do not count.
    const std::string many(1000, '[');
    CHECK(nesting_too_deep("s = \"" + many + "\"") == 0);
    CHECK(nesting_too_deep("s = '" + many + ".a.a'") == 0);
    CHECK(nesting_too_deep("s = \"\"\"\n" + many + "\n\\\"\"\" " + many + "\"\"\"") == 0);
    CHECK(nesting_too_deep("s = '''\n" + many + "''\n" + many + "'''") == 0);
    CHECK(nesting_too_deep("s = \"a\\\"" + many + "\" # " + many) == 0);
    CHECK(nesting_too_deep("\"a.b.c.d.e\" = 1", 2) == 0);
    CHECK(nesting_too_deep("['a.b.c.d.e'.f]", 2) == 0);
    // ...and the scan resumes after them: a string does not hide what follows it.
    CHECK(nesting_too_deep("s = \"]]]\"\nt = " + many, 32) == 2);
    CHECK(nesting_too_deep("s = \"\"\"a\"\"\"\"\"\nt = " + many, 32) == 2);
    CHECK(nesting_too_deep("s = '''a'''''\nt = " + many, 32) == 2);
    // The scenes of the library nest at most 4 deep (kMaxNesting = 32 is far above).
    for (const auto& e : fs::recursive_directory_iterator(fs::path(GOUGE_SOURCE_DIR) / "scenarios"))
      if (e.path().extension() == ".toml") {
        CAPTURE(e.path().string());
        CHECK(nesting_too_deep(gouge::test::slurp(e.path()), 4) == 0);
      }
  }

  TEST_CASE("names are letters digits underscores and hyphens up to 64 characters") {
    using gouge::is_name;
    for (const char* ok : {"a", "block", "left_wall", "d10", "top-centre", "_x", "-", "A1_b-2"})
      CHECK(is_name(ok));
    CHECK(is_name(std::string(64, 'n')));
    CHECK_FALSE(is_name(std::string(65, 'n')));
    for (const char* bad : {"", ".", "..", "a/b", "a.b", "a b", "a\tb", "a\\b", "caf\xc3\xa9"})
      CHECK_FALSE(is_name(bad));
    CHECK_FALSE(is_name(std::string("a\0b", 3)));
  }
}
