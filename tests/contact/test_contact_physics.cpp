// SPDX-License-Identifier: GPL-3.0-or-later
// Contact physics against exact answers: momentum of an oblique collision, energy of a head-on
// collision, energy over many confined bounces (docs/physics.md section 7).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tests/support.hpp"

using namespace gouge;

namespace {

struct Momenta {
  double px = 0, py = 0, l = 0;
};

// Linear and angular momentum of the half-step velocities with x_{n+1}: central differences
// conserve both exactly when the forces sum to zero with zero moment.
Momenta momenta(const World& w) {
  Momenta m;
  for (std::size_t i = 0; i < w.nodes.size(); ++i) {
    const double mi = w.nodes.mass[i], vx = w.nodes.velocity.x[i], vy = w.nodes.velocity.y[i];
    m.px += mi * vx;
    m.py += mi * vy;
    m.l += mi * (w.nodes.position.x[i] * vy - w.nodes.position.y[i] * vx);
  }
  return m;
}

double mean_vx(const World& w, const std::string& body) {
  return test::body_mean(w, body, w.nodes.velocity.x);
}

// The confined bounce (verification/confined_bounce.toml) with the energy sampled every 10
// steps: contact cycles, the drift (mean energy of the last 10 % of the samples against the
// first 10 %, relative) and the worst deviation from the first sample.
struct Bounce {
  int cycles = 0;
  double drift = 0, worst = 0;
  std::size_t late_detections = 0;
};

Bounce bounce(std::vector<std::string> overrides) {
  overrides.push_back("output.series_every=10");
  auto sim = test::load_sim("verification/confined_bounce.toml", overrides);
  World& w = sim->world();
  const Step steps = sim->planned_steps();
  std::vector<double> e;
  Bounce b;
  bool touching = false;
  for (Step n = 0; n < steps; ++n) {
    sim->step();
    if (n % 10 == 0) {
      e.push_back(w.energy.total());
      const bool now = w.energy.contact > 0;
      if (now && !touching) ++b.cycles;
      touching = now;
    }
  }
  const std::size_t k = e.size() / 10;
  double first = 0, last = 0;
  for (std::size_t i = 0; i < k; ++i) first += e[i] / k, last += e[e.size() - 1 - i] / k;
  for (double v : e) b.worst = std::fmax(b.worst, std::fabs(v - e[0]) / e[0]);
  b.drift = std::fabs(last - first) / first;
  b.late_detections = w.contact.late_detections;
  MESSAGE(b.cycles << " contact cycles; mean energy first 10 % " << first << ", last 10 % " << last
                   << "; worst deviation " << b.worst);
  return b;
}

}  // namespace

TEST_SUITE("contact") {
  TEST_CASE("oblique collision: linear momentum to 1e-12 and angular momentum to 1e-9") {
    auto sim = test::load_sim("verification/discs_head_on.toml",
                              {"body.right.center=[\"5.5 mm\", \"3 mm\"]",
                               "body.right.velocity=[\"-0.5 m/s\", \"-0.2 m/s\"]",
                               "body.left.angular_velocity=\"40 rad/s\""});
    World& w = sim->world();
    sim->step();
    const Momenta m0 = momenta(w);
    // Scales: the sums of |m v| and |m x x v| (the totals themselves nearly cancel head on).
    double worst_p = 0, worst_l = 0, pscale = 0, lscale = 0;
    for (std::size_t i = 0; i < w.nodes.size(); ++i) {
      const double mv = w.nodes.mass[i] * std::hypot(w.nodes.velocity.x[i], w.nodes.velocity.y[i]);
      pscale += mv;
      lscale += mv * std::hypot(w.nodes.position.x[i], w.nodes.position.y[i]);
    }
    for (Step n = 1; n < sim->planned_steps(); ++n) {
      sim->step();
      const Momenta m = momenta(w);
      worst_p = std::fmax(worst_p, std::hypot(m.px - m0.px, m.py - m0.py) / pscale);
      worst_l = std::fmax(worst_l, std::fabs(m.l - m0.l) / lscale);
    }
    MESSAGE("momentum drift " << worst_p << ", angular momentum drift " << worst_l
                              << ", detections " << w.contact.detections);
    CHECK(w.contact.late_detections == 0);
    CHECK(worst_p < 1e-12);
    CHECK(worst_l < 1e-9);
    CHECK(mean_vx(w, "left") < 0.4);  // they did collide
  }

  TEST_CASE("head-on collision without damping or friction: total energy within 0.5 %") {
    auto sim = test::load_sim("verification/discs_head_on.toml", {"output.series_every=1"});
    World& w = sim->world();
    double e0 = -1, worst = 0, peak_contact = 0;
    for (Step n = 0; n < sim->planned_steps(); ++n) {
      sim->step();
      if (e0 < 0) e0 = w.energy.total();
      worst = std::fmax(worst, std::fabs(w.energy.total() - e0) / e0);
      peak_contact = std::fmax(peak_contact, w.energy.contact);
    }
    MESSAGE("worst energy change " << worst << ", peak contact energy " << peak_contact / e0
                                   << " of the total");
    CHECK(peak_contact > 1e-3 * e0);
    CHECK(mean_vx(w, "left") < -0.3);  // rebounded
    CHECK(mean_vx(w, "right") > 0.3);
    CHECK(worst < 5e-3);
  }

  TEST_CASE("a disc bouncing between walls for 50+ contact cycles: energy stays flat") {
    const Bounce b = bounce({});
    CHECK(b.cycles >= 50);
    // 2e-3: at the default step (0.5 x the per-node limit) the drift is 1.06e-3 in this loop,
    // 8e-5 in the results file of the same scene run by `gouge run` (its series samples other
    // steps) and 2.6e-6 there at a step 1e-6 smaller: the polygonal
    // disc's impacts are chaotic, each adds an energy error of order (omega dt)^2 of its contact
    // energy with a sign set by the impact's geometry, and the drift is their sum. The next
    // case checks that it vanishes with the step.
    CHECK(b.drift < 2e-3);
    CHECK(b.worst < 0.01);
    CHECK(b.late_detections == 0);
  }

  TEST_CASE("the bouncing disc's energy drift vanishes as the step falls") {
    // At 1/16 and 1/8 of the contact limit (6.28e-7 s) the drift is 1.1e-6 and 3.0e-5 and the
    // worst deviation 2.6e-5 and 7.7e-5 (the results files of `gouge run` gave drifts of 4.0e-6
    // and 1.7e-5, at 1/4 1.7e-4): it falls at least as fast as dt^2, with the scatter of a sum
    // of chaotic per-impact errors. Bounds: about 10 x the drifts of the fine step, 3 x at 1/8.
    const auto scene = test::load_sim("verification/confined_bounce.toml");
    const double limit = scene->budget().limit;
    auto dt = [](double t) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "run.dt=%.17g", t);
      return std::string(buf);
    };
    const Bounce fine = bounce({dt(limit / 16)});
    const Bounce mid = bounce({dt(limit / 8)});
    MESSAGE("drift at limit / 16: " << fine.drift << ", at limit / 8: " << mid.drift);
    CHECK(fine.cycles >= 50);
    CHECK(fine.drift < 2e-5);
    CHECK(mid.drift < 1e-4);
    CHECK(fine.worst < 1e-4);
    CHECK(fine.worst < mid.worst);
  }
}
