// SPDX-License-Identifier: GPL-3.0-or-later
// Bodies that start inside each other (identical, partly overlapping, one inside the other; of
// any kind the contact pairs) exit 2 at build naming both bodies and elements, unless
// contact.allow_initial_overlap = true; bodies that touch along an edge or at a point, two
// fixed bodies, and scenes without contact are accepted. The query itself (the first
// overlapping pair and its area) is checked against the exact overlap of two unit squares.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "physics/initial_overlap.hpp"
#include "tests/refusal.hpp"
#include "tests/support.hpp"

namespace {

using gouge::test::expect_refused;

// Two rectangles a and b (bodies of kind ka and kb) with a contact penalty; `extra` is appended.
std::string two_boxes(const std::string& a, const std::string& b,
                      const std::string& ka = "deformable", const std::string& kb = "deformable",
                      const std::string& extra = "") {
  return "[run]\nsteps = 5\n[output]\nenergy = false\n[contact]\npenalty = 1e6\n" +
         gouge::test::kSoftMaterial + "[[body]]\nname = \"a\"\nmaterial = \"m\"\nkind = \"" + ka +
         "\"\nshape = \"rectangle\"\n" + a +
         "\n[[body]]\nname = \"b\"\nmaterial = \"m\"\nkind = \"" + kb +
         "\"\nshape = \"rectangle\"\n" + b + "\n" + extra;
}

const std::string kUnit = "origin = [0, 0]\nsize = [1, 1]\nelement_size = 0.25";

}  // namespace

TEST_SUITE("contact") {
  TEST_CASE("first_body_overlap: two unit squares shifted by half overlap over half a square") {
    auto sim = gouge::test::make_sim(
        two_boxes(kUnit, "origin = [0.5, 0]\nsize = [1, 1]\nelement_size = 0.25", "deformable",
                  "deformable"),
        {"contact.allow_initial_overlap=true"});
    const auto& w = sim->world();
    const gouge::ElementOverlap o = gouge::first_body_overlap(w);
    REQUIRE(o.found());
    CHECK(w.elements.body[static_cast<std::size_t>(o.a)].index() == 0);
    CHECK(w.elements.body[static_cast<std::size_t>(o.b)].index() == 1);
    CHECK(o.area > 0);
    // The overlap of all pairs adds up to the exact 0.5 m^2 (elements of a body do not overlap).
    double total = 0;
    const auto& el = w.elements;
    const auto& p = w.nodes.position;
    const auto tri = [&](std::size_t e) {
      gouge::contact::Tri t{};
      for (int k = 0; k < 3; ++k) t.p[k] = {p.x[el.node[k][e]], p.y[el.node[k][e]]};
      return t;
    };
    for (std::size_t i = 0; i < el.size(); ++i)
      for (std::size_t j = 0; j < el.size(); ++j)
        if (el.body[i].index() == 0 && el.body[j].index() == 1)
          total += gouge::significant_overlap(tri(i), tri(j));
    CHECK(std::abs(total - 0.5) <= 1e-12);
  }
}

TEST_SUITE("bad_input") {
  TEST_CASE("bodies that overlap at the start exit 2 naming both bodies and elements") {
    gouge::test::Sandbox s("initial_overlap");
    const auto refuse = [&](const std::string& name, const std::string& scene) {
      CAPTURE(name);
      const auto path = s.write(name + ".toml", scene);
      const std::vector<std::string> words{path.string(), "bodies 'a' and 'b' overlap at the start",
                                           "of 'a')", "of 'b')", "allow_initial_overlap"};
      expect_refused(s, "check " + s.q(path), words);
      expect_refused(s, "run " + s.q(path) + " -q", words);
    };
    refuse("identical", two_boxes(kUnit, kUnit));
    refuse("identical_other_mesh",
           two_boxes(kUnit, "origin = [0, 0]\nsize = [1, 1]\nelement_size = 0.3"));
    refuse("partly", two_boxes(kUnit, "origin = [0.9, 0.9]\nsize = [1, 1]\nelement_size = 0.2"));
    refuse("inside", two_boxes("origin = [0, 0]\nsize = [10, 10]\nelement_size = 2.5",
                               "origin = [4, 4]\nsize = [1, 1]\nelement_size = 0.25"));
    refuse("inside_fixed",
           two_boxes("origin = [0, 0]\nsize = [10, 10]\nelement_size = 2.5",
                     "origin = [4, 4]\nsize = [1, 1]\nelement_size = 0.25", "fixed"));
    refuse("rigid", two_boxes(kUnit, "origin = [0.5, -0.5]\nsize = [1, 1]\nelement_size = 0.25",
                              "deformable", "rigid"));
    // A disk pressed a little into a block, and a body across two others (the first pair named).
    refuse("disk", "[run]\nsteps = 5\n[contact]\npenalty = 1e6\n" + gouge::test::kSoftMaterial +
                       "[[body]]\nname = \"a\"\nmaterial = \"m\"\nshape = \"rectangle\"\n" + kUnit +
                       "\n[[body]]\nname = \"b\"\nmaterial = \"m\"\nshape = \"disk\"\n"
                       "center = [0.5, 1.45]\nradius = 0.5\nelement_size = 0.2\n");
  }

  TEST_CASE("a rejected overlap message is short and says what to do") {
    gouge::test::Sandbox s("initial_overlap_msg");
    const auto path = s.write("scene.toml", two_boxes(kUnit, kUnit));
    const std::string err = expect_refused(
        s, "check " + s.q(path),
        {"m^2", "% of the smaller", "tolerance is 0.0001 %", "touching along an edge is fine"});
    CHECK(err.size() < 700);
  }
}

TEST_SUITE("contact") {
  TEST_CASE("bodies that touch along an edge or at a corner build and run") {
    gouge::test::Sandbox s("touch_ok");
    // Different meshes on the two sides of the shared line y = 1 (nodes do not match).
    s.run_ok("run " +
             s.q(s.write("edge.toml",
                         two_boxes(kUnit, "origin = [0, 1]\nsize = [1, 1]\nelement_size = 0.3"))) +
             " -q -o " + s.q(s.dir.path / "edge.h5"));
    s.run_ok(
        "run " +
        s.q(s.write("part.toml",
                    two_boxes(kUnit, "origin = [0.37, 1]\nsize = [2, 0.5]\nelement_size = 0.2"))) +
        " -q -o " + s.q(s.dir.path / "part.h5"));
    s.run_ok("run " +
             s.q(s.write("corner.toml",
                         two_boxes(kUnit, "origin = [1, 1]\nsize = [1, 1]\nelement_size = 0.2"))) +
             " -q -o " + s.q(s.dir.path / "corner.h5"));
    // Side by side at x = 0.1 + 0.2 (not exactly 0.3 in binary).
    s.run_ok(
        "run " +
        s.q(s.write(
            "sum.toml",
            two_boxes("origin = [0.1, 0]\nsize = [0.2, 1]\nelement_size = 0.05",
                      "origin = [0.30000000000000004, 0]\nsize = [1, 1]\nelement_size = 0.25"))) +
        " -q -o " + s.q(s.dir.path / "sum.h5"));
  }

  TEST_CASE("contact.allow_initial_overlap = true lets an overlapping scene run") {
    gouge::test::Sandbox s("overlap_allowed");
    const std::string scene = two_boxes(
        kUnit, "origin = [0, 0.98]\nsize = [1, 1]\nelement_size = 0.25", "fixed", "deformable", "");
    const auto refused = s.write("refused.toml", scene);
    expect_refused(s, "check " + s.q(refused), {"bodies 'a' and 'b' overlap at the start"});
    const auto allowed = s.write("allowed.toml", scene);
    s.run_ok("run " + s.q(allowed) + " -q --set contact.allow_initial_overlap=true -o " +
             s.q(s.dir.path / "allowed.h5"));
    CHECK(std::filesystem::exists(s.dir.path / "allowed.h5"));
    // The key in the scene file does the same; and the contact pushes b up (away from a).
    auto sim = gouge::test::make_sim(scene, {"contact.allow_initial_overlap=true"});
    const auto& w = sim->world();
    for (int k = 0; k < 50; ++k) sim->step();
    CHECK(gouge::test::body_mean(w, "b", w.nodes.velocity.y) > 0);
  }

  TEST_CASE("overlapping fixed bodies and overlaps without contact are not checked") {
    gouge::test::Sandbox s("overlap_unseen");
    s.run_ok("check " + s.q(s.write("fixed.toml", two_boxes(kUnit, kUnit, "fixed", "fixed"))) +
             " --set run.dt=1e-4");
    s.run_ok("check " + s.q(s.write("off.toml", two_boxes(kUnit, kUnit, "deformable", "deformable",
                                                          "[effects]\ncontact = \"off\"\n"))));
  }
}
