// SPDX-License-Identifier: GPL-3.0-or-later
// Coulomb friction against the analytic answers of docs/physics.md section 7, with tilted gravity
// standing in for an incline (scenarios/verification/block_on_floor.toml, mu = 0.3).
#include <doctest/doctest.h>

#include <cmath>

#include "tests/support.hpp"

using namespace gouge;

namespace {

constexpr double kMu = 0.3, kG = 9.81;

struct BodyMean {
  double x = 0, vx = 0;
};

BodyMean block_mean(const World& w) {
  return {test::body_mean(w, "block", w.nodes.position.x), test::body_mean(w, "block", w.nodes.velocity.x)};
}

std::string tilted_gravity(double theta) {
  return "model.gravity=[" + std::to_string(kG * std::sin(theta)) + ", " +
         std::to_string(-kG * std::cos(theta)) + "]";
}

}  // namespace

TEST_SUITE("friction") {
  TEST_CASE("block on an incline at 0.8 atan(mu) sticks: creep under 1e-3 of its size") {
    const double theta = 0.8 * std::atan(kMu);
    auto sim = test::load_sim("verification/block_on_floor.toml",
                              {tilted_gravity(theta), "model.gravity_ramp=\"5 ms\""});
    World& w = sim->world();
    const Step settle = sim->planned_steps() * 2 / 5;  // 20 ms: ramp done, transient damped
    double x_settled = 0;
    for (Step n = 0; n < sim->planned_steps(); ++n) {
      sim->step();
      if (n == settle) x_settled = block_mean(w).x;
    }
    const double creep = std::fabs(block_mean(w).x - x_settled);
    MESSAGE("creep over 30 ms after settling: " << creep << " m (block 10 mm)");
    CHECK(creep < 1e-3 * 0.01);
  }

  TEST_CASE("block on an incline at 1.3 atan(mu) accelerates at g (sin - mu cos) within 3 %") {
    const double theta = 1.3 * std::atan(kMu);
    auto sim = test::load_sim("verification/block_on_floor.toml",
                              {tilted_gravity(theta), "model.gravity_ramp=\"5 ms\""});
    World& w = sim->world();
    const Step t1 = sim->planned_steps() * 2 / 5, t2 = sim->planned_steps() - 1;
    double v1 = 0, v2 = 0;
    for (Step n = 0; n < sim->planned_steps(); ++n) {
      sim->step();
      if (n == t1) v1 = block_mean(w).vx;
      if (n == t2) v2 = block_mean(w).vx;
    }
    const double a = (v2 - v1) / (static_cast<double>(t2 - t1) * w.clock.dt);
    const double expected = kG * (std::sin(theta) - kMu * std::cos(theta));
    MESSAGE("acceleration " << a << " m/s^2, expected " << expected);
    CHECK(a == doctest::Approx(expected).epsilon(0.03));
  }

  TEST_CASE("block pushed at v0 on the flat stops after v0^2 / (2 mu g) within 3 %") {
    const double v0 = 0.1;
    auto sim = test::load_sim("verification/block_on_floor.toml",
                              {"body.block.velocity=[0.1, 0]", "run.end_time=\"60 ms\""});
    World& w = sim->world();
    const double x0 = block_mean(w).x;
    double stop = -1;
    for (Step n = 0; n < sim->planned_steps() && stop < 0; ++n) {
      sim->step();
      const BodyMean m = block_mean(w);
      if (m.vx <= 0) stop = m.x - x0;
    }
    const double expected = v0 * v0 / (2 * kMu * kG);
    // The kinetic energy went into frictional (and some viscous) dissipation: the balance,
    // with the work of gravity and of the clamp, closes.
    const EnergyState& e = w.energy;
    MESSAGE("stopping distance " << stop << " m, expected " << expected << "; friction "
                                 << e.friction << " J/m, viscous " << e.viscous
                                 << " J/m, balance error " << sim->balance_error());
    CHECK(e.friction > 0.5 * e.initial_total);
    CHECK(sim->balance_error() < 0.01);
    REQUIRE(stop > 0);
    CHECK(stop == doctest::Approx(expected).epsilon(0.03));
  }
}
