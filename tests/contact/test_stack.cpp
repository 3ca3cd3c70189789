// SPDX-License-Identifier: GPL-3.0-or-later
// A column of five discs dropped on a floor settles into a stack without drifting sideways.
#include <doctest/doctest.h>

#include <cmath>

#include "tests/support.hpp"

using namespace gouge;

TEST_SUITE("contact") {
  TEST_CASE("a column of 5 discs settles into a stack: lateral drift under 1e-6 of a diameter") {
    auto sim = test::load_sim("verification/disc_stack.toml");
    World& w = sim->world();
    auto centroid = [&](const std::string& body, bool x) {
      return test::body_mean(w, body, x ? w.nodes.position.x : w.nodes.position.y);
    };
    double x0[5];
    for (int k = 0; k < 5; ++k) x0[k] = centroid("disc" + std::to_string(k), true);
    for (Step n = 0; n < sim->planned_steps(); ++n) sim->step();
    double drift = 0;
    for (int k = 0; k < 5; ++k)
      drift = std::fmax(drift, std::fabs(centroid("disc" + std::to_string(k), true) - x0[k]));
    const double top = centroid("disc4", false);
    MESSAGE("largest lateral drift " << drift << " m; top disc centre at " << top << " m");
    CHECK(drift < 1e-6 * 0.01);
    // Settled: the top disc rests about four diameters up (small elastic compression). The
    // meshes are mirror-symmetric (symmetric = true); a column is unstable, so round-off
    // asymmetry grows exponentially in time (1e-12 m at 40 ms, 1e-8 m at 60 ms): the run
    // stops at 50 ms, once the stack has settled.
    CHECK(top == doctest::Approx(0.045).epsilon(0.01));
    CHECK(w.contact.late_detections == 0);
    // Nearly at rest: the kinetic energy left is under 1 % of the weight times a diameter.
    double mass = 0;
    for (std::size_t i = 0; i < w.nodes.size(); ++i) mass += w.nodes.mass[i];
    MESSAGE("kinetic energy " << w.energy.kinetic << " J/m against m g d = " << mass * 9.81 * 0.01);
    CHECK(w.energy.kinetic < 1e-2 * mass * 9.81 * 0.01);
  }
}
