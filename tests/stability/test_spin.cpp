// SPDX-License-Identifier: GPL-3.0-or-later
// A deformable disc spinning freely for many turns (docs/physics.md sections 7 and 8), undamped:
// the stresses averaged over the run against the plane-stress rotating-disc solution, total
// energy and angular momentum drift. scenarios/stability/spinning_disc.toml: R = 50 mm,
// 100 rad/s, 1 MPa, plane stress, 5 mm elements (780 triangles), 1180 steps per turn.
#include <doctest/doctest.h>

#include <numbers>

#include "systems/internal_force/internal_force.hpp"
#include "tests/stability/stability_support.hpp"
#include "tests/verification/analytic_support.hpp"

using namespace gouge;

namespace {

struct SpinResult {
  Step steps = 0;
  double turns = 0, energy_drift = 0, momentum_drift = 0, stress_error = 0, dt = 0, safety = 0;
  std::string failure;
};

// Angular momentum about the origin of x_{n+1} and v_{n+1/2}: central differences conserve it
// exactly for internal forces with zero moment, so its drift is round-off.
double angular_momentum(const World& w) {
  double l = 0;
  for (std::size_t i = 0; i < w.nodes.size(); ++i)
    l += w.nodes.mass[i] * (w.nodes.position.x[i] * w.nodes.velocity.y[i] -
                            w.nodes.position.y[i] * w.nodes.velocity.x[i]);
  return l;
}

SpinResult spin(double turns) {
  const double R = 0.05, rho = 1000, nu = 0.3, omega = 100.0;
  const double t_end = turns * 2 * std::numbers::pi / omega;
  auto sim = test::load_sim("stability/spinning_disc.toml", {"run.end_time=" + std::to_string(t_end)});
  World& w = sim->world();
  SpinResult r;
  r.dt = w.clock.dt;
  r.safety = sim->budget().safety();
  const std::size_t ne = w.elements.size();
  std::vector<double> srr(ne, 0), stt(ne, 0);
  double e0 = -1, l0 = 0;
  Step samples = 0;
  // The disc breathes radially about the steady state (it starts unstressed); averaging the
  // polar stresses over every 10th step of the whole run gives the steady state.
  const auto stats = test::step_run(*sim, sim->planned_steps(), [&](Step n) {
    if (n == 0) l0 = angular_momentum(w);
    if (w.energy.sampled_step == n) {
      if (e0 < 0) e0 = w.energy.total();
      r.energy_drift = std::fmax(r.energy_drift, std::fabs(w.energy.total() - e0) / e0);
      r.momentum_drift = std::fmax(r.momentum_drift, std::fabs(angular_momentum(w) - l0) / l0);
    }
    if (n % 10 != 0) return;
    ++samples;
    test::add_polar_stresses(w, srr, stt);
  });
  r.steps = stats.steps;
  r.failure = stats.failure;
  r.turns = static_cast<double>(r.steps) * r.dt * omega / (2 * std::numbers::pi);
  double num = 0, den = 0;
  const double k = rho * omega * omega / 8.0;
  for (std::size_t e = 0; e < ne; ++e) {
    double r0 = 0;
    for (int q = 0; q < 3; ++q)
      r0 += std::hypot(w.nodes.reference.x[w.elements.node[q][e]],
                       w.nodes.reference.y[w.elements.node[q][e]]) / 3;
    const double ar = (3 + nu) * k * (R * R - r0 * r0);
    const double at = (3 + nu) * k * R * R - (1 + 3 * nu) * k * r0 * r0;
    const double a = w.elements.area0[e];
    const double er = srr[e] / samples - ar, et = stt[e] / samples - at;
    num += a * (er * er + et * et);
    den += a * (ar * ar + at * at);
  }
  r.stress_error = std::sqrt(num / den);
  return r;
}

void report_and_check(const SpinResult& r) {
  MESSAGE(r.turns << " turns, " << r.steps << " steps at dt " << r.dt << " s = " << r.safety
                  << " x limit: relative L2 stress error " << r.stress_error
                  << ", energy drift " << r.energy_drift << ", angular momentum drift "
                  << r.momentum_drift);
  CHECK(r.failure.empty());
  // 5 mm CST on a 50 mm disc, stresses evaluated at element centroids of the reference
  // configuration, plus the nonlinearity of a 1e-2 hoop strain: measured 2.2 %.
  CHECK(r.stress_error < 0.05);
  CHECK(r.energy_drift < 1e-4);
  CHECK(r.momentum_drift < 1e-4);
}

}  // namespace

TEST_SUITE("stability") {
  TEST_CASE("disc spinning freely for 50 turns: stresses match and energy and momentum drift < 1e-4") {
    report_and_check(spin(50));
  }
}

TEST_SUITE("stability_slow") {
  TEST_CASE("disc spinning freely for 1000 turns: stresses match and energy and momentum drift < 1e-4") {
    report_and_check(spin(1000));
  }
}
