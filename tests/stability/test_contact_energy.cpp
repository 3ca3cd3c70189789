// SPDX-License-Identifier: GPL-3.0-or-later
// Energy balance of contact, isolated (docs/physics.md sections 2 and 8): two deformable discs
// pressed together and released without friction or damping, over penalties from 1 to 100 x E
// and two time steps; then a dense pack of soft particles with the soft 0.4 GPa penalty.
//
// What was wrong and is fixed (physics/contact_potential.hpp, contact_search.hpp): the contact force was
// not the gradient of the contact energy p int_S (phi_a + phi_b) dA when triangles deform.
// (1) Triangles touching their body's boundary only at a node were not contact candidates, so
// near every boundary node a pressing edge felt no force from them; (2) the boundary-integral
// forces lack -p (int_S phi dA) grad w_j, the change of the area element of a deforming
// triangle. Before, the head-on case below had a worst balance error of 2.4e-3 at penalty = E,
// 1.0e-3 at 10 E and 1.2e-3 at 100 E, the same at half the time step (so not time
// integration), returning to ~1e-5 after the release; now about 2e-5 for all of them, and
// 5e-6 at half the step: what is left is leapfrog's O(dt^2) error.
#include <doctest/doctest.h>

#include "tests/stability/stability_support.hpp"

using namespace gouge;

TEST_SUITE("stability") {
  TEST_CASE("discs pressed and released without friction or damping: balance error under 1e-4") {
    // 10 MPa rubber discs at 2 x 0.5 m/s. Threshold 1e-4: five times the measured 2e-5.
    struct Run {
      const char* penalty;
      const char* safety;
    };
    for (const Run run : {Run{"10 MPa", "0.5"}, Run{"100 MPa", "0.5"}, Run{"1000 MPa", "0.5"},
                          Run{"10 MPa", "0.25"}}) {
      auto sim = test::load_sim("verification/discs_head_on.toml",
                                {"output.series_every=1", "run.guard_every=1",
                                 std::string("contact.penalty=\"") + run.penalty + "\"",
                                 std::string("run.dt_safety=") + run.safety});
      World& w = sim->world();
      double peak_contact = 0;
      const auto r = test::step_run(*sim, sim->planned_steps(), [&](Step) {
        peak_contact = std::fmax(peak_contact, w.energy.contact / w.energy.initial_total);
      });
      MESSAGE("penalty " << std::string(run.penalty) << ", dt " << w.clock.dt << " s = "
                         << std::string(run.safety)
                         << " x limit: " << r.steps << " steps, worst balance error "
                         << r.worst_balance << ", final " << r.final_balance
                         << ", peak contact energy " << peak_contact
                         << " of the total, worst penetration " << r.worst_penetration
                         << " x altitude");
      CHECK(r.failure.empty());
      CHECK(peak_contact > 0.02);  // they did press
      CHECK(r.worst_balance < 1e-4);
      CHECK(r.late == 0);
    }
  }

  TEST_CASE("dense soft pack of 0.4 GPa particles with a 0.4 GPa penalty: balance error under 1 %") {
    // scenarios/stability/soft_pack.toml: 16 disks dropped into a box and pressed by a 2 MPa
    // lid, friction 0.15, damping 0.1, 2 ms. Measured: worst balance error 5.2e-4 (early, while
    // the energy scale is still small), 2.4e-4 at the end; with the old contact kernel and
    // work bookkeeping 1e-2 and 4e-4. Without friction and damping the pack keeps ringing and
    // the error is leapfrog's on the kinked contact potential: 6.6e-3 at dt = 0.5 x limit,
    // 1.5e-3 at 0.25, 4e-4 at 0.125 (second order in dt); that variant is checked too, at 0.5.
    for (const bool dissipative : {true, false}) {
      std::vector<std::string> over = {"run.guard_every=1"};
      if (!dissipative) over.insert(over.end(), {"contact.friction=0", "material.particle.damping=0"});
      auto sim = test::load_sim("stability/soft_pack.toml", over);
      const auto r = test::step_run(*sim, sim->planned_steps());
      const World& w = sim->world();
      MESSAGE(std::string(dissipative ? "with" : "without") << " friction and damping: " << r.steps
                  << " steps at dt " << w.clock.dt << " s = " << sim->budget().safety()
                  << " x limit (" << sim->budget().limited_by << "), worst balance error "
                  << r.worst_balance << ", final " << r.final_balance << ", friction "
                  << w.energy.friction << " J/m, viscous " << w.energy.viscous
                  << " J/m, worst penetration " << r.worst_penetration << " x altitude, late "
                  << r.late);
      CHECK(r.failure.empty());
      CHECK(r.worst_balance < 0.01);
      CHECK(r.worst_penetration < 0.5);
      CHECK(r.late == 0);
      if (dissipative) CHECK(w.energy.friction > 0.1 * w.energy.external_work);
    }
  }
}
