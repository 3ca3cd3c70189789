// SPDX-License-Identifier: GPL-3.0-or-later
// Interface force accounting: the contact force between two named body groups, summed in the
// force pass. At rest it carries the weight; sliding, shear / normal is the friction coefficient.
#include <doctest/doctest.h>

#include <cmath>

#include "tests/support.hpp"

using namespace gouge;

namespace {
double block_mass(const World& w) {
  const BodyId b = w.bodies.find("block");
  double m = 0;
  for (auto i = w.bodies.node_begin[b.index()]; i < w.bodies.node_end[b.index()]; ++i) m += w.nodes.mass[i];
  return m;
}
}  // namespace

TEST_SUITE("contact") {
  TEST_CASE("interface force: a block at rest on the floor reads its weight within 1 %") {
    auto sim = test::load_sim("verification/block_on_floor.toml", {"model.gravity_ramp=\"5 ms\""});
    World& w = sim->world();
    REQUIRE(w.interfaces.size() == 1);
    for (Step n = 0; n < sim->planned_steps(); ++n) sim->step();
    const auto f = w.contact.interface_force[0];  // on the block, from the floor
    const double weight = block_mass(w) * 9.81;
    MESSAGE("normal " << f[1] << " N/m, weight " << weight << " N/m, shear " << f[0]);
    CHECK(f[1] == doctest::Approx(weight).epsilon(0.01));
    CHECK(std::fabs(f[0]) < 1e-3 * weight);
  }

  TEST_CASE("interface force: a block dragged over the floor reads mu = shear / normal within 5 %") {
    auto sim = test::load_sim("verification/block_on_floor.toml",
                              {"body.block.velocity=[0.1, 0]", "run.end_time=\"25 ms\""});
    World& w = sim->world();
    double shear = 0, normal = 0;
    for (Step n = 0; n < sim->planned_steps(); ++n) {
      sim->step();
      if (n > sim->planned_steps() / 5) {  // sliding, past the first contact transient
        shear += w.contact.interface_force[0][0];
        normal += w.contact.interface_force[0][1];
      }
    }
    const double mu = -shear / normal;  // friction on the block opposes its +x motion
    MESSAGE("mu from the interface forces " << mu << " (law 0.3)");
    CHECK(mu == doctest::Approx(0.3).epsilon(0.05));
  }
}
