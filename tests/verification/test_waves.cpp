// SPDX-License-Identifier: GPL-3.0-or-later
// Verification: P-wave arrival in a laterally confined strip (1D strain, c_p exact) and the
// first bending frequency of a cantilever, against the analytic answers of docs/physics.md section 7.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "tests/support.hpp"
#include "tests/verification/analytic_support.hpp"

using namespace gouge;

TEST_SUITE("verification") {
  TEST_CASE("P-wave arrival time in a confined strip within 2 % of L / c_p") {
    // scenarios/verification/p_wave_strip.toml: rollers make the strain one-dimensional, so the
    // front travels at c_p = sqrt((lambda + 2 mu) / rho); the left end is pushed at v0.
    auto sim = test::load_sim("verification/p_wave_strip.toml");
    const Material& m = sim->world().materials.items[0];
    const double cp = m.p_wave_speed(PlaneMode::Strain);
    const double d = 0.1, v0 = 0.01;
    const World& w = sim->world();
    // Average the velocity of the nodes nearest the section x = d (unstructured mesh).
    std::vector<std::size_t> section;
    for (std::size_t i = 0; i < w.nodes.size(); ++i)
      if (std::fabs(w.nodes.reference.x[i] - d) < 0.6e-3) section.push_back(i);
    REQUIRE(section.size() >= 3);
    double prev_v = 0, prev_t = 0, arrival = -1;
    for (Step n = 0; n < sim->planned_steps(); ++n) {
      sim->step();
      double v = 0;
      for (auto i : section) v += w.nodes.velocity.x[i];
      v /= static_cast<double>(section.size());
      const double t = w.clock.time() - 0.5 * w.clock.dt;  // half-step velocity
      if (v >= 0.5 * v0) {
        arrival = prev_t + (0.5 * v0 - prev_v) / (v - prev_v) * (t - prev_t);
        break;
      }
      prev_v = v, prev_t = t;
    }
    const double expected = d / cp;
    MESSAGE("arrival " << arrival << " s, expected " << expected << " s, error "
                       << 100 * (arrival / expected - 1) << " %");
    REQUIRE(arrival > 0);
    CHECK(std::fabs(arrival / expected - 1) < 0.02);
  }

  TEST_CASE("cantilever first frequency: CST error against beam theory shrinks with refinement") {
    // Euler-Bernoulli: omega1 = 1.8751^2 sqrt(E I / (rho A L^4)), I = h^3 / 12, A = h.
    // CST is stiff in bending (shear locking), so the error is large on coarse meshes and must
    // fall as the mesh is refined. The beam starts with the velocity of the first mode shape.
    const double L = 0.2, h = 0.01, E = 1e6, rho = 1000;
    const double omega = 1.8751 * 1.8751 * std::sqrt(E * h * h / (12.0 * rho * std::pow(L, 4)));
    const double period = 2 * std::numbers::pi / omega;
    std::vector<double> errors;
    for (double size : {5e-3, 2.5e-3, 1.25e-3}) {
      auto sim = test::load_sim("verification/cantilever.toml",
                                {"body.beam.element_size=" + std::to_string(size)});
      World& w = sim->world();
      test::set_first_bending_mode_velocity(w, L);
      const std::size_t tip = test::nearest_node(w, L, 0.0);
      const double y0 = w.nodes.position.y[tip];
      // y_tip - y0 ~ A sin(omega t): its second zero crossing (downward -> upward) is one period.
      double prev = 0, prev_t = 0, t_cross = -1;
      int crossings = 0;
      const Step max_steps = static_cast<Step>(1.3 * period / w.clock.dt);
      for (Step n = 0; n < max_steps && t_cross < 0; ++n) {
        sim->step();
        const double y = w.nodes.position.y[tip] - y0, t = w.clock.time();
        if (n > 10 && ((prev > 0 && y <= 0) || (prev < 0 && y >= 0))) {
          if (++crossings == 2) t_cross = prev_t + prev / (prev - y) * (t - prev_t);
        }
        prev = y, prev_t = t;
      }
      REQUIRE(t_cross > 0);
      const double err = period / t_cross - 1.0;  // omega_fem / omega_theory - 1
      MESSAGE("element size " << size << " m: omega error " << 100 * err << " %");
      errors.push_back(std::fabs(err));
    }
    CHECK(errors[1] < errors[0]);
    CHECK(errors[2] < errors[1]);
    CHECK(errors[2] < 0.15);
  }
}
