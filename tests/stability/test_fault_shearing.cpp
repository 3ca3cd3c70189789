// SPDX-License-Identifier: GPL-3.0-or-later
// The fault demo's shearing stage (issue 7): plates at nu = 0.49, particles 20 times stiffer than
// the plates, 0.4 GPa penalty between particles, friction, stick-slip. Asserted: the energy
// balance closes within 1 % of the largest energy term, no guard fires (a guard stops the run
// with an exception, which fails the case), the worst penetration stays below the guard's cap
// with a margin (0.25 x the smaller altitude against the cap of 0.5), and no pair is found
// already deeply overlapping (no late detection). This slow case runs the whole demo (0.95e6
// steps, 74 ms of shearing); the CI variant is the demo test in tests/fault/test_demo.cpp, whose
// 22 ms run (the consolidation and 11 ms of shearing) asserts the same.
#include <doctest/doctest.h>

#include <string>

#include "engine/simulation.hpp"
#include "tests/support.hpp"

namespace {

void shear_and_check() {
  auto sim = gouge::test::load_sim("demo.toml");
  gouge::test::TempDir tmp("fault_shearing");
  gouge::RunOptions opt;
  opt.output_path = (tmp.path / "demo.h5").string();
  opt.progress = false;
  const gouge::RunSummary s = sim->run(opt);
  const auto& w = sim->world();
  REQUIRE(s.stage_begin.size() == 2);
  const double dt = w.clock.dt;
  MESSAGE("steps " << s.steps << " (shearing from " << s.stage_begin[1] * 1e3 << " ms, "
                   << (w.clock.step - static_cast<gouge::Step>(s.stage_begin[1] / dt)) << " steps)"
                   << ", dt " << dt << " s, worst balance error " << s.worst_balance_error
                   << ", worst penetration " << w.guard.worst_penetration << " x altitude"
                   << ", detections " << w.contact.detections << ", late "
                   << w.contact.late_detections);
  CHECK(s.worst_balance_error < 0.01);
  CHECK(w.guard.worst_penetration < 0.25);
  CHECK(w.contact.late_detections == 0);
  CHECK(w.guard.smallest_step_ratio > 1.0);
}

}  // namespace

TEST_SUITE("stability_slow") {
  TEST_CASE("fault demo shearing for 74 ms (0.95e6 steps in all): energy balance within 1 % and no guard fires") {
    shear_and_check();
  }
}
