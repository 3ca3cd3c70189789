// SPDX-License-Identifier: GPL-3.0-or-later
// Engine tests on small scenes: systems chosen from the scene, the dt budget, the patch test
// through the whole internal-force system, guards, loads against static equilibrium.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "physics/world_sums.hpp"
#include "engine/errors.hpp"
#include "tests/support.hpp"

using namespace gouge;

namespace {
const std::string kBody = R"(
[[material]]
name = "m"
density = 1000
young = 1e6
poisson = 0.3
[[body]]
name = "block"
material = "m"
shape = "rectangle"
origin = [0, 0]
size = [0.1, 0.05]
element_size = 0.01
)";
const std::string kBlockScene = "[run]\nsteps = 10\n" + kBody;
const std::string kSettle = "[run]\nend_time = 0.3\n" + kBody;

bool has_system(const Simulation& s, const std::string& name) {
  const auto n = s.system_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}
}  // namespace

TEST_SUITE("engine") {
  TEST_CASE("a scene without gravity or tractions has no loads node") {
    auto sim = test::make_sim(kBlockScene);
    CHECK_FALSE(has_system(*sim, "loads"));
    CHECK(has_system(*sim, "internal_force"));
    CHECK(has_system(*sim, "integration"));
    CHECK_FALSE(sim->world().nodes.channel(ForceChannel::External).allocated());
    auto grav = test::make_sim(kBlockScene, {"model.gravity=[0, -9.81]"});
    CHECK(has_system(*grav, "loads"));
    CHECK(grav->world().nodes.channel(ForceChannel::External).allocated());
  }

  TEST_CASE("patch test: a linear displacement field gives uniform stress and zero interior force") {
    auto sim = test::make_sim(kBlockScene, {"output.energy=false"});
    World& w = sim->world();
    for (std::size_t i = 0; i < w.nodes.size(); ++i) {
      const double X = w.nodes.reference.x[i], Y = w.nodes.reference.y[i];
      w.nodes.position.x[i] = X + 1e-3 * X + 2e-3 * Y;
      w.nodes.position.y[i] = Y - 0.5e-3 * X + 1.5e-3 * Y;
      w.nodes.velocity.x[i] = w.nodes.velocity.y[i] = 0;
    }
    const auto s0 = element_stress(w, ElementId(0));
    double worst = 0;
    for (std::size_t e = 0; e < w.elements.size(); ++e) {
      const auto s = element_stress(w, ElementId(e));
      worst = std::max({worst, std::fabs(s.xx - s0.xx), std::fabs(s.yy - s0.yy), std::fabs(s.xy - s0.xy)});
    }
    CHECK(worst < 1e-9 * std::fabs(s0.xx));
    sim->step();
    const auto& f = w.nodes.channel(ForceChannel::Internal);
    const auto& boundary = w.sets.nodes.at("block/boundary");
    double interior = 0, scale = 0;
    for (std::size_t i = 0; i < w.nodes.size(); ++i) {
      const double m = std::hypot(f.x[i], f.y[i]);
      scale = std::max(scale, m);
      if (!std::binary_search(boundary.begin(), boundary.end(), static_cast<std::int32_t>(i)))
        interior = std::max(interior, m);
    }
    CHECK(scale > 0);
    CHECK(interior < 1e-10 * scale);
  }

  TEST_CASE("dt budget: the limit is the smallest altitude over c_p and dt above it is refused") {
    auto sim = test::make_sim(kBlockScene);
    const auto& b = sim->budget();
    const double cp = std::sqrt((sim->world().materials.items[0].lame_lambda(PlaneMode::Strain) +
                                 2 * sim->world().materials.items[0].shear_modulus()) / 1000.0);
    CHECK(b.wave_speed == doctest::Approx(cp));
    CHECK(b.limit == doctest::Approx(b.altitude / cp));
    CHECK(b.dt == doctest::Approx(0.5 * b.limit));
    CHECK(b.body == "block");
    CHECK_THROWS_AS(test::make_sim(kBlockScene, {"run.dt=1.0"}), InputError);
    CHECK_NOTHROW(test::make_sim(kBlockScene, {"run.dt=1.0", "run.allow_unstable_dt=true"}));
  }

  TEST_CASE("a dt far above the limit is stopped by a guard with exit-3 error naming the step") {
    auto sim = test::make_sim(kBlockScene, {"run.dt=1e-3", "run.allow_unstable_dt=true",
                                       "body.block.velocity=[0.01, 0]", "body.block.angular_velocity=2"});
    bool caught = false;
    try {
      for (int n = 0; n < 2000; ++n) sim->step();
    } catch (const NumericalError& e) {
      caught = true;
      const std::string msg = e.what();
      CHECK(msg.find("step") != std::string::npos);
      CHECK(msg.find("block") != std::string::npos);
    }
    CHECK(caught);
  }

  TEST_CASE("a block resting on a fixed base under gravity: base reaction equals weight (0.5 %)") {
    auto sim = test::make_sim(kSettle + R"(
[[constraint]]
body = "block"
set = "bottom"
vx = 0
vy = 0
)", {"model.gravity=[0, -9.81]", "material.m.damping=0.5"});
    World& w = sim->world();
    for (Step n = 0; n < sim->planned_steps(); ++n) sim->step();
    const auto& base = w.sets.nodes.at("block/bottom");
    const auto& fi = w.nodes.channel(ForceChannel::Internal);
    const auto& fe = w.nodes.channel(ForceChannel::External);
    double reaction = 0, weight = 0;
    for (auto i : base) reaction -= fi.y[i] + fe.y[i];
    for (std::size_t i = 0; i < w.nodes.size(); ++i) weight += w.nodes.mass[i] * 9.81;
    CHECK(reaction == doctest::Approx(weight).epsilon(5e-3));
  }

  TEST_CASE("a traction on the right edge is carried to the clamped left edge (0.5 %)") {
    auto sim = test::make_sim(kSettle + R"(
[[constraint]]
body = "block"
set = "left"
vx = 0
vy = 0
[[traction]]
body = "block"
set = "right"
traction = ["1 kPa", 0]
ramp = 0.01
)", {"material.m.damping=0.5"});
    World& w = sim->world();
    for (Step n = 0; n < sim->planned_steps(); ++n) sim->step();
    const auto& fi = w.nodes.channel(ForceChannel::Internal);
    double reaction = 0;
    for (auto i : w.sets.nodes.at("block/left")) reaction += fi.x[i];
    // The clamped nodes carry the internal force that balances the applied 1 kPa x 0.05 m.
    CHECK(reaction == doctest::Approx(1e3 * 0.05).epsilon(5e-3));
  }
}
