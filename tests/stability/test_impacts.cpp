// SPDX-License-Identifier: GPL-3.0-or-later
// Hard contacts (docs/physics.md section 8): a steel disc dropped on 1 MPa foam with a 4 GPa
// penalty, and steel discs colliding head on at 1, 10, 100 and 1000 m/s. Both undamped and
// frictionless, so the energy balance must close on its own (gravity's and the clamp's work
// counted), no contact may be missed (late detections) and nothing may tunnel.
#include <doctest/doctest.h>

#include "tests/stability/stability_support.hpp"

using namespace gouge;

TEST_SUITE("stability") {
  TEST_CASE("steel disc dropped on 1 MPa foam with a 4 GPa penalty: balance < 2 % and shallow contact") {
    // scenarios/stability/foam_drop.toml: 1 m/s, 6 ms. Measured: balance error 1e-4, worst
    // penetration 0.002 of the smaller element altitude (the foam yields long before the
    // penalty does: penalty / E_foam = 4000), the disc leaves again at about 0.95 m/s.
    auto sim = test::load_sim("stability/foam_drop.toml", {"run.guard_every=1"});
    World& w = sim->world();
    double lowest = 1, vy_min = 0;
    const auto r = test::step_run(*sim, sim->planned_steps(), [&](Step) {
      lowest = std::fmin(lowest, test::body_mean(w, "disc", w.nodes.position.y));
      vy_min = std::fmin(vy_min, test::body_mean(w, "disc", w.nodes.velocity.y));
    });
    const double vy_end = test::body_mean(w, "disc", w.nodes.velocity.y);
    MESSAGE(r.steps << " steps at dt " << w.clock.dt << " s = " << sim->budget().safety()
                    << " x limit (" << sim->budget().limited_by << "; the foam's own limit is "
                    << "about 150 x larger); worst balance error " << r.worst_balance
                    << "; worst penetration " << r.worst_penetration
                    << " x altitude; lowest disc centre " << lowest << " m; rebound " << vy_end
                    << " m/s; " << w.contact.detections << " detections, " << r.late << " late");
    CHECK(r.failure.empty());
    CHECK(r.worst_balance < 0.02);
    CHECK(r.worst_penetration < 0.05);
    CHECK(r.late == 0);
    CHECK(lowest > 0.0035);  // it sank into the foam (about 1 mm) but did not pass through
    CHECK(lowest < 0.0048);
    CHECK(vy_end > 0.8);     // and came back up
  }

  TEST_CASE("steel discs colliding at 1 to 1000 m/s: no tunnelling or missed contact and balance < 2 %") {
    // scenarios/verification/discs_impact.toml (200 GPa, 2000 GPa penalty, 0.1 mm gap). At
    // 1000 m/s the discs close the gap in a few steps and are crushed (strains of tens of %):
    // the detection margin widens to 4 v_max dt so the pair list is refreshed every few steps.
    for (double v : {1.0, 10.0, 100.0, 1000.0}) {
      CAPTURE(v);
      const double t_end = 0.1e-3 / (2 * v) + 20e-6;
      auto sim = test::load_sim("verification/discs_impact.toml",
                                {"body.left.velocity=[" + std::to_string(v) + ", 0]",
                                 "body.right.velocity=[" + std::to_string(-v) + ", 0]",
                                 "run.end_time=" + std::to_string(t_end), "run.guard_every=1",
                                 "output.series_every=1"});
      World& w = sim->world();
      double min_gap = 1;
      const auto r = test::step_run(*sim, sim->planned_steps(), [&](Step) {
        min_gap = std::fmin(min_gap, test::body_mean(w, "right", w.nodes.position.x) -
                                         test::body_mean(w, "left", w.nodes.position.x));
      });
      MESSAGE(v << " m/s: " << r.steps << " steps at dt " << w.clock.dt << " s = "
                << sim->budget().safety() << " x limit (" << sim->budget().limited_by
                << "); worst balance error " << r.worst_balance << "; worst penetration "
                << r.worst_penetration << " x altitude; " << w.contact.detections
                << " detections, " << r.late << " late; closest centres " << min_gap << " m"
                << (r.failure.empty() ? "" : "; stopped: " + r.failure));
      CHECK(r.failure.empty());
      CHECK(r.late == 0);
      CHECK(min_gap > 0.005);  // the centres stay more than R = 5 mm apart
      CHECK(r.worst_balance < 0.02);
      CHECK(r.worst_penetration < 0.5);
    }
  }
}
