// SPDX-License-Identifier: GPL-3.0-or-later
// Effects: the systems in the graph follow from the scene and its [effects] switches; absent
// systems allocate no columns; forcing an effect on without its prerequisites is an error that
// names them; frictionless variants give the same output bit for bit; sensors on a cadence
// give the every-step samples, subsampled.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>

#include "engine/errors.hpp"
#include "tests/h5_read.hpp"
#include "tests/support.hpp"

using namespace gouge;

namespace {

const std::string& kMaterial = test::kSoftMaterial;

std::string block(const std::string& name, double x, double y, double vx,
                  const std::string& extra = "") {
  return "[[body]]\nname = \"" + name + "\"\nmaterial = \"m\"\nshape = \"rectangle\"\norigin = [" +
         std::to_string(x) + ", " + std::to_string(y) +
         "]\nsize = [0.05, 0.05]\nelement_size = 0.0125\nvelocity = [" + std::to_string(vx) +
         ", 0]\n" + extra;
}

std::string disk(const std::string& name, double x, double y, const std::string& kind,
                 const std::string& extra = "") {
  return "[[body]]\nname = \"" + name + "\"\nmaterial = \"m\"\nkind = \"" + kind +
         "\"\nshape = \"disk\"\ncenter = [" + std::to_string(x) + ", " + std::to_string(y) +
         "]\nradius = 0.01\nelement_size = 0.004\n" + extra;
}

const std::string kRun = "[run]\nsteps = 20\n";
const std::string kContact = "[contact]\npenalty = 1e7\n";

std::vector<std::string> names(const Simulation& s) { return s.system_names(); }

using Names = std::vector<std::string>;

std::string error_of(const std::string& scene, const std::vector<std::string>& o = {}) {
  try {
    test::make_sim(scene, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_SUITE("effects") {
  TEST_CASE("single body: internal force and energy and integration only - no contact or load columns") {
    auto sim = test::make_sim(kRun + kMaterial + block("a", 0, 0, 0));
    CHECK(names(*sim) == Names{"internal_force", "energy", "guards", "integration"});
    const World& w = sim->world();
    CHECK_FALSE(w.nodes.channel(ForceChannel::Contact).allocated());
    CHECK_FALSE(w.nodes.channel(ForceChannel::External).allocated());
    CHECK(w.nodes.channel(ForceChannel::Internal).allocated());
    CHECK(w.elements.slot_fx.size() == 3 * w.elements.size());
    CHECK(w.elements.dissipated.empty());  // undamped
    CHECK(w.pairs.size() == 0);
    CHECK(w.pairs.slot_fx.empty());
    CHECK(w.contact.ref_x.empty());
    CHECK(w.rigid.size() == 0);
  }

  TEST_CASE("two bodies that never meet: no contact systems or columns and no contact dt limit") {
    // At rest, nothing drives the scene: nothing can ever move, 0.2 m apart.
    auto sim = test::make_sim(kRun + kMaterial + kContact + block("a", 0, 0, 0) + block("b", 0.25, 0, 0));
    CHECK(names(*sim) == Names{"internal_force", "energy", "guards", "integration"});
    const World& w = sim->world();
    CHECK_FALSE(w.nodes.channel(ForceChannel::Contact).allocated());
    CHECK(w.pairs.size() == 0);
    CHECK(w.contact.ref_x.empty());
    CHECK(sim->budget().limited_by == "element");
    const auto& c = sim->choices().front();
    CHECK(c.name == "contact_search");
    CHECK_FALSE(c.active);
    CHECK(has(c.reason, "no two bodies can meet"));
    // Moving apart, the energy bound still keeps them apart over 20 steps ...
    auto apart = test::make_sim(kRun + kMaterial + kContact + block("a", 0, 0, -0.1) +
                                block("b", 0.25, 0, 0.1));
    CHECK(names(*apart) == Names{"internal_force", "energy", "guards", "integration"});
    // ... but not over 10 s, nor when they move towards each other, nor under gravity.
    auto long_run = test::make_sim("[run]\nend_time = 10\n" + kMaterial + kContact +
                                   block("a", 0, 0, -0.1) + block("b", 0.25, 0, 0.1));
    CHECK(names(*long_run).front() == "contact_search");
    auto gravity = test::make_sim(kRun + kMaterial + kContact + block("a", 0, 0, 0) + block("b", 0.25, 0, 0),
                                  {"model.gravity=[0, -9.81]"});
    CHECK(names(*gravity).front() == "contact_search");
  }

  TEST_CASE("bodies that all are fixed: no contact and no forces and no integration") {
    auto sim = test::make_sim("[run]\nsteps = 20\ndt = 1e-5\n" + kMaterial + kContact +
                              disk("a", 0, 0, "fixed") + disk("b", 0.015, 0, "fixed"));
    CHECK(names(*sim) == Names{"energy"});
    CHECK(has(sim->choices().front().reason, "every body is fixed"));
    CHECK_FALSE(sim->world().nodes.channel(ForceChannel::Internal).allocated());
    CHECK(sim->world().elements.slot_fx.empty());
  }

  TEST_CASE("frictionless contact: the frictionless variant and no friction state") {
    auto sim = test::make_sim(kRun + kMaterial + kContact + block("a", 0, 0, 1) + block("b", 0.0502, 0, -1));
    CHECK(names(*sim) == Names{"contact_search", "internal_force", "contact_force_frictionless",
                               "energy", "guards", "integration"});
    const World& w = sim->world();
    CHECK(w.nodes.channel(ForceChannel::Contact).allocated());
    CHECK_FALSE(w.nodes.channel(ForceChannel::External).allocated());
    CHECK(w.pairs.size() > 0);
    CHECK(w.pairs.slip.empty());
    auto rough = test::make_sim(kRun + kMaterial + kContact + block("a", 0, 0, 1) + block("b", 0.0502, 0, -1),
                                {"contact.friction=0.3"});
    CHECK(names(*rough)[2] == "contact_force");
    CHECK(rough->world().pairs.slip.size() == rough->world().pairs.size());
  }

  TEST_CASE("rigid particles on a deformable plate: rigid systems and internal force for the plate only") {
    const std::string plate = "[[body]]\nname = \"plate\"\nmaterial = \"m\"\nshape = \"rectangle\"\n"
                              "origin = [-0.05, -0.03]\nsize = [0.1, 0.02]\nelement_size = 0.005\n";
    auto sim = test::make_sim(kRun + kMaterial + kContact + plate + disk("p0", -0.02, 0, "rigid") +
                                  disk("p1", 0.02, 0, "rigid") +
                                  "[[constraint]]\nbody = \"plate\"\nset = \"bottom\"\nvx = 0\nvy = 0\n",
                              {"model.gravity=[0, -9.81]"});
    CHECK(names(*sim) == Names{"contact_search", "loads", "internal_force", "contact_force_frictionless",
                               "rigid_force", "energy", "guards", "rigid_motion", "integration"});
    const World& w = sim->world();
    const auto plate_elements =
        static_cast<std::size_t>(w.bodies.element_end[0] - w.bodies.element_begin[0]);
    REQUIRE(plate_elements < w.elements.size());
    CHECK(w.elements.slot_fx.size() == 3 * plate_elements);  // slots of deformable triangles only
    CHECK(w.rigid.size() == 2);
    for (auto i = w.bodies.node_begin[1]; i < w.bodies.node_end[2]; ++i)  // rigid nodes: no slots
      CHECK(w.adjacency.offset[i + 1] == w.adjacency.offset[i]);
  }

  TEST_CASE("rigid bodies only: no internal force and no element slots or adjacency") {
    auto sim = test::make_sim(kRun + kMaterial + kContact + disk("a", 0, 0, "rigid", "velocity = [1, 0]\n") +
                              disk("b", 0.025, 0, "rigid") + disk("wall", 0.05, 0, "fixed"));
    CHECK(names(*sim) == Names{"contact_search", "contact_force_frictionless", "rigid_force",
                               "energy", "guards", "rigid_motion"});
    const World& w = sim->world();
    CHECK_FALSE(w.nodes.channel(ForceChannel::Internal).allocated());
    CHECK(w.elements.slot_fx.empty());
    CHECK(w.adjacency.offset.empty());
    CHECK(w.nodes.work.size() == w.nodes.size());  // energy bookkeeping of rigid nodes
  }

  TEST_CASE("no loads: gravity switched off by [effects] leaves no loads node and no load column") {
    auto sim = test::make_sim(kRun + kMaterial + block("a", 0, 0, 0),
                              {"model.gravity=[0, -9.81]", "effects.loads=off"});
    CHECK(names(*sim) == Names{"internal_force", "energy", "guards", "integration"});
    CHECK_FALSE(sim->world().nodes.channel(ForceChannel::External).allocated());
    const auto& c = sim->choices()[1];
    CHECK(c.name == "loads");
    CHECK(c.reason == "effects.loads = \"off\"");
    // and without [effects], gravity brings it in
    auto on = test::make_sim(kRun + kMaterial + block("a", 0, 0, 0), {"model.gravity=[0, -9.81]"});
    CHECK(names(*on) == Names{"loads", "internal_force", "energy", "guards", "integration"});
  }

  TEST_CASE("damping: the undamped variant unless a material has damping - effects.damping = off zeroes it") {
    const std::string scene = kRun + kMaterial + block("a", 0, 0, 0);
    auto damped = test::make_sim(scene, {"material.m.damping=0.1"});
    CHECK(has(damped->choices()[2].reason, "with viscous damping"));
    CHECK(damped->world().elements.dissipated.size() == damped->world().elements.size());
    auto off = test::make_sim(scene, {"material.m.damping=0.1", "effects.damping=off"});
    CHECK(has(off->choices()[2].reason, "undamped (effects.damping = \"off\")"));
    CHECK(off->world().elements.dissipated.empty());
    CHECK(std::all_of(off->world().elements.eta.begin(), off->world().elements.eta.end(),
                      [](double e) { return e == 0.0; }));
    CHECK(off->budget().damping_ratio == 0.0);
  }

  TEST_CASE("forcing an effect on without its prerequisites is an error naming what is missing") {
    const std::string one = kRun + kMaterial + block("a", 0, 0, 0);
    std::string e = error_of(one, {"effects.contact=on"});
    CHECK(has(e, "effects.contact"));
    CHECK(has(e, "two or more bodies"));
    e = error_of(one + "[effects]\nfriction = \"on\"\n");
    CHECK(has(e, "<test>:"));  // the file and line of the key
    CHECK(has(e, "effects.friction"));
    CHECK(has(e, "needs contact"));
    e = error_of(one, {"effects.damping=on"});
    CHECK(has(e, "damping > 0"));
    e = error_of(one, {"effects.loads=on"});
    CHECK(has(e, "gravity"));
    CHECK(has(e, "[[traction]]"));
    e = error_of(one, {"effects.sensors=on"});
    CHECK(has(e, "[[sensors]]"));
    e = error_of(one, {"effects.probes=on"});
    CHECK(has(e, "[[probe]]"));
    e = error_of("[run]\nsteps = 20\ndt = 1e-5\n" + kMaterial + kContact + disk("a", 0, 0, "fixed") +
                     disk("b", 0.1, 0, "fixed"),
                 {"effects.contact=on"});
    CHECK(has(e, "not all of them fixed"));
    e = error_of(one, {"effects.contact=maybe"});
    CHECK(has(e, "allowed values: \"auto\", \"on\", \"off\""));
    // Forcing on what the scene has, or off, is fine; contact forced on for bodies that never meet.
    auto forced = test::make_sim(kRun + kMaterial + kContact + block("a", 0, 0, 0) + block("b", 0.25, 0, 0),
                                 {"effects.contact=on"});
    CHECK(names(*forced).front() == "contact_search");
  }

  TEST_CASE("friction coefficients of zero give output bitwise identical to friction switched off") {
    // Two blocks meeting off-centre, so friction would act: mu = 0 with the frictional kernel
    // forced on, mu = 0 (frictionless variant) and mu = 0.4 with friction switched off must all
    // write the same numbers.
    const std::string scene = "[run]\nsteps = 400\n[output]\nseries_every = 10\nsnapshot_every = 200\n" +
                              kMaterial + kContact + block("a", 0, 0, 2) + block("b", 0.052, 0.02, -2) +
                              "[[probe]]\nname = \"corner\"\nbody = \"b\"\npoint = [0.052, 0.02]\n";
    test::TempDir dir("friction_bitwise");
    auto run = [&](const std::vector<std::string>& o, const std::string& file) {
      auto sim = test::make_sim(scene, o);
      RunOptions opt;
      opt.output_path = (dir.path / file).string();
      opt.progress = false;
      sim->run(opt);
      CHECK(sim->world().contact.detections >= 1);
      return test::read_all_doubles(opt.output_path);
    };
    const auto frictionless = run({}, "a.h5");
    const auto kernel_mu0 = run({"effects.friction=on"}, "b.h5");
    const auto switched_off = run({"contact.friction=0.4", "effects.friction=off"}, "c.h5");
    const auto with_friction = run({"contact.friction=0.4"}, "d.h5");
    REQUIRE(frictionless.count("/energy/contact"));
    REQUIRE(frictionless.count("/probes/corner/vy"));
    double peak = 0;
    for (double e : frictionless.at("/energy/contact")) peak = std::max(peak, e);
    CHECK(peak > 0);  // they did touch
    // The datasets that differ, by name ("" when all are bitwise equal).
    auto differing = [](const auto& x, const auto& y) {
      std::string out;
      for (const auto& [name, v] : x) {
        const auto it = y.find(name);
        if (it == y.end() || it->second.size() != v.size() ||
            std::memcmp(v.data(), it->second.data(), v.size() * sizeof(double)) != 0)
          out += name + " ";
      }
      return x.size() == y.size() ? out : out + "(dataset count) ";
    };
    CHECK(differing(frictionless, kernel_mu0) == "");
    CHECK(differing(frictionless, switched_off) == "");
    CHECK(differing(frictionless, with_friction) != "");  // friction does change the answer here
  }

  TEST_CASE("sensors every k steps record the every-step samples subsampled") {
    // A block falls onto a fixed one; sensors on both, the energy series too.
    const std::string scene =
        "[run]\nsteps = 300\n[model]\ngravity = [0, -9.81]\n" + kMaterial + kContact +
        block("top", 0, 0.0502, 0, "angular_velocity = 1\n") + block("base", 0, 0, 0, "kind = \"fixed\"\n") +
        "[[sensors]]\nname = \"top\"\nbody = \"top\"\npoints = [[0.01, 0.06], [0.04, 0.09]]\n"
        "[[sensors]]\nname = \"base\"\nbody = \"base\"\npoints = [[0.025, 0.04]]\n";
    test::TempDir dir("cadence");
    auto run = [&](int every) {
      std::string every_key = "output.series_every=";
      every_key.append(std::to_string(every));
      auto sim = test::make_sim(scene, {every_key});
      RunOptions opt;
      opt.output_path = (dir.path / (std::string("k").append(std::to_string(every)) + ".h5")).string();
      opt.progress = false;
      sim->run(opt);
      const auto names = sim->system_names();
      const auto runs = sim->system_runs();
      const auto k = std::find(names.begin(), names.end(), "sensors") - names.begin();
      CHECK(runs[static_cast<std::size_t>(k)] == (300 + every - 1) / every);  // called on its steps only
      return test::read_all_doubles(opt.output_path);
    };
    const auto every = run(1);
    const std::size_t k = 7;
    const auto sub = run(static_cast<int>(k));
    std::size_t compared = 0;
    for (const char* name : {"/time", "/sensors/top/ux", "/sensors/top/uy", "/sensors/top/vx",
                             "/sensors/top/vy", "/sensors/base/vy", "/energy/kinetic",
                             "/energy/contact"}) {
      REQUIRE(every.count(name));
      REQUIRE(sub.count(name));
      const auto& a = every.at(name);
      const auto& b = sub.at(name);
      const std::size_t width = a.size() / 300;  // values per sample
      REQUIRE(b.size() == width * ((300 + k - 1) / k));
      for (std::size_t j = 0; j < b.size() / width; ++j)
        for (std::size_t c = 0; c < width; ++c) {
          CHECK(a[j * k * width + c] == b[j * width + c]);  // bitwise: the same doubles
          ++compared;
        }
    }
    CHECK(compared > 100);
    double vmin = 0;
    for (double v : every.at("/sensors/top/vy")) vmin = std::min(vmin, v);
    CHECK(vmin < -0.01);  // the sensors saw the fall
    for (double v : every.at("/sensors/base/vy")) CHECK(v == 0.0);  // and the fixed base stayed put
  }

  TEST_CASE("a contact check every 4 steps gives the same motion as every step (no missed contact)") {
    const std::string scene = "[run]\nsteps = 400\n" + kMaterial + kContact +
                              block("a", 0, 0, 2) + block("b", 0.052, 0.02, -2);
    auto one = test::make_sim(scene, {"contact.friction=0.3"});
    auto four = test::make_sim(scene, {"contact.friction=0.3", "contact.check_every=4"});
    for (int n = 0; n < 400; ++n) {
      one->step();
      four->step();
    }
    CHECK(four->world().contact.late_detections == 0);
    CHECK(one->world().contact.detections > 1);
    const auto& p1 = one->world().nodes.position;
    const auto& p4 = four->world().nodes.position;
    CHECK(std::memcmp(p1.x.data(), p4.x.data(), p1.x.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(p1.y.data(), p4.y.data(), p1.y.size() * sizeof(double)) == 0);
  }
}
