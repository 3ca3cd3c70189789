// SPDX-License-Identifier: GPL-3.0-or-later
// Verification: energy conservation of an undamped vibrating body over 1e5 steps, and the
// stresses of a freely spinning disc against the plane-stress rotating-disc solution.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "systems/internal_force/internal_force.hpp"
#include "tests/support.hpp"
#include "tests/verification/analytic_support.hpp"

using namespace gouge;

TEST_SUITE("verification") {
  TEST_CASE("undamped vibrating body: total energy drift under 1e-4 over 1e5 steps") {
    auto sim = test::load_sim("verification/vibrating_block.toml");
    World& w = sim->world();
    // A smooth shear velocity field with zero net momentum.
    for (std::size_t i = 0; i < w.nodes.size(); ++i)
      w.nodes.velocity.x[i] = 0.02 * std::cos(std::numbers::pi * w.nodes.reference.y[i] / 0.05);
    double e0 = -1, worst = 0;
    for (Step n = 0; n < sim->planned_steps(); ++n) {
      sim->step();
      if (w.energy.sampled_step == n && n % 100 == 0) {
        if (e0 < 0) e0 = w.energy.total();
        worst = std::fmax(worst, std::fabs(w.energy.total() - e0) / e0);
      }
    }
    MESSAGE(w.elements.size() << " triangles, worst relative energy change " << worst);
    CHECK(e0 > 0);
    CHECK(w.energy.strain > 0);
    CHECK(worst < 1e-4);
  }

  TEST_CASE("free spinning disc: stresses within 5 % of the plane-stress rotating-disc solution") {
    // sigma_r = (3 + nu)/8 rho w^2 (R^2 - r^2), sigma_t = (3 + nu)/8 rho w^2 R^2 - (1 + 3 nu)/8
    // rho w^2 r^2 (Timoshenko & Goodier). The disc starts in rigid rotation; damping (which
    // does not act on rigid rotation, D = 0) removes the radial oscillation about the steady
    // state; the stresses are averaged over the last radial periods.
    const double R = 0.05, rho = 1000, nu = 0.3, omega = 30.0;
    auto sim = test::load_sim("verification/spinning_disc.toml");
    World& w = sim->world();
    const Step steps = sim->planned_steps();
    const Step avg_from = steps * 3 / 4;
    const std::size_t ne = w.elements.size();
    std::vector<double> srr(ne, 0), stt(ne, 0);
    Step samples = 0;
    for (Step n = 0; n < steps; ++n) {
      sim->step();
      if (n < avg_from) continue;
      ++samples;
      test::add_polar_stresses(w, srr, stt);
    }
    double num = 0, den = 0;
    const double k = rho * omega * omega / 8.0;
    for (std::size_t e = 0; e < ne; ++e) {
      double r0 = 0;
      for (int q = 0; q < 3; ++q)
        r0 += std::hypot(w.nodes.reference.x[w.elements.node[q][e]], w.nodes.reference.y[w.elements.node[q][e]]) / 3;
      const double ar = (3 + nu) * k * (R * R - r0 * r0);
      const double at = (3 + nu) * k * R * R - (1 + 3 * nu) * k * r0 * r0;
      const double a = w.elements.area0[e];
      const double er = srr[e] / samples - ar, et = stt[e] / samples - at;
      num += a * (er * er + et * et);
      den += a * (ar * ar + at * at);
    }
    const double rel = std::sqrt(num / den);
    MESSAGE(ne << " triangles, relative L2 stress error " << 100 * rel << " %");
    CHECK(rel < 0.05);
  }
}
