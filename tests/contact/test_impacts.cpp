// SPDX-License-Identifier: GPL-3.0-or-later
// High-speed disc impacts at 1, 10, 100 and 1000 m/s with dt within the limit: no missed
// detection (counted), no tunnelling (the discs rebound and never pass through each other).
#include <doctest/doctest.h>

#include <cmath>

#include "tests/support.hpp"

using namespace gouge;

namespace {
double mean(const World& w, const std::string& body, bool velocity) {
  return test::body_mean(w, body, velocity ? w.nodes.velocity.x : w.nodes.position.x);
}
}  // namespace

TEST_SUITE("contact") {
  TEST_CASE("disc-on-disc impacts at 1 to 1000 m/s: no missed detection and no tunnelling") {
    for (double v : {1.0, 10.0, 100.0, 1000.0}) {
      // Gap 0.1 mm closed at relative speed 2 v, then about ten wave transits for the contact.
      const double t_end = 0.1e-3 / (2 * v) + 20e-6;
      auto sim = test::load_sim("verification/discs_impact.toml",
                                {"body.left.velocity=[" + std::to_string(v) + ", 0]",
                                 "body.right.velocity=[" + std::to_string(-v) + ", 0]",
                                 "run.end_time=" + std::to_string(t_end)});
      World& w = sim->world();
      double min_gap = 1;
      for (Step n = 0; n < sim->planned_steps(); ++n) {
        sim->step();
        min_gap = std::fmin(min_gap, mean(w, "right", false) - mean(w, "left", false));
      }
      MESSAGE(v << " m/s: " << w.contact.detections << " detections, "
                << w.contact.late_detections << " late; closest centre distance " << min_gap
                << " m; rebound " << mean(w, "left", true) << " m/s");
      CHECK(w.contact.late_detections == 0);
      CHECK(min_gap > 0.005);  // the centres stay apart by more than R (5 mm): no tunnelling
      CHECK(mean(w, "left", true) < 0);           // the left disc bounced back
      CHECK(mean(w, "right", true) > 0);
    }
  }
}
