// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of Integration and Loads on a hand-built world: the exact discrete kinematics of
// central differences under a constant force, prescribed components, channel sums, traction
// and pressure resultants, ramps.
#include <doctest/doctest.h>

#include <cmath>

#include "systems/integration/integration.hpp"
#include "systems/loads/loads.hpp"

using namespace gouge;

namespace {
// Two free nodes of mass 2 kg/m forming one edge from (0, 0) to (0.5, 0).
void two_nodes(World& w) {
  w.nodes.resize(2);
  w.nodes.position.x = {0.0, 0.5};
  w.nodes.reference.x = {0.0, 0.5};
  w.nodes.mass = {2.0, 2.0};
  w.nodes.inv_mass = {0.5, 0.5};
  w.bodies.name = {"b"};
  w.bodies.kind = {BodyKind::Deformable};
  w.bodies.node_begin = {0};
  w.bodies.node_end = {2};
  w.bodies.element_begin = {0};
  w.bodies.element_end = {0};
  w.nodes.body = {BodyId(0), BodyId(0)};
}
}  // namespace

TEST_SUITE("integration") {
  TEST_CASE("constant force: v_{n+1/2} = v0 + (n+1) a dt and x_n = x0 + n v0 dt + n(n+1)/2 a dt^2") {
    World w;
    two_nodes(w);
    w.nodes.velocity.x = {0.1, 0.1};
    w.gravity = {0.0, -3.0, 0.0};
    Loads loads(w);
    Integration integ(w, {ForceChannel::External}, false);
    const double dt = 1e-3;
    const int n = 1000;
    for (int k = 0; k < n; ++k) {
      loads.run({k, k * dt, dt});
      integ.run({k, k * dt, dt});
    }
    CHECK(w.nodes.velocity.y[0] == doctest::Approx(-3.0 * n * dt).epsilon(1e-12));
    CHECK(w.nodes.position.y[0] == doctest::Approx(-3.0 * dt * dt * n * (n + 1) / 2.0).epsilon(1e-12));
    CHECK(w.nodes.position.x[1] == doctest::Approx(0.5 + 0.1 * n * dt).epsilon(1e-12));
  }

  TEST_CASE("a prescribed component follows its ramped value and the free one does not") {
    World w;
    two_nodes(w);
    w.gravity = {0.0, -3.0, 0.0};
    w.constraints.node = {0};
    w.constraints.component = {0};
    w.constraints.value = {2.0};
    w.constraints.ramp_time = {0.1};
    w.constraints.start = {0.0};
    w.constraints.stage = {-1};
    w.constraints.offset = {0.0};
    Loads loads(w);
    Integration integ(w, {ForceChannel::External}, true);
    const double dt = 1e-3;
    for (int k = 0; k < 50; ++k) {
      loads.run({k, k * dt, dt});
      integ.run({k, k * dt, dt});
    }
    // v at t = 49.5 ms is 2 * 0.495 = 0.99 m/s; x = sum of dt * v = dt^2 * 2/0.1 * sum (k + 1/2).
    CHECK(w.nodes.velocity.x[0] == doctest::Approx(0.99).epsilon(1e-12));
    CHECK(w.nodes.position.x[0] == doctest::Approx(1e-6 * 20 * 50 * 50 / 2.0).epsilon(1e-12));
    CHECK(w.nodes.velocity.y[0] == doctest::Approx(-0.15).epsilon(1e-12));
    // The work of the reaction that enforces vx and of gravity telescopes exactly to the
    // kinetic energy given: sum of m dv (v_old + v_new) / 2 = 1/2 m (vx^2 + vy^2).
    const double vx = w.nodes.velocity.x[0], vy = w.nodes.velocity.y[0];
    CHECK(w.nodes.work[0] == doctest::Approx(0.5 * 2.0 * (vx * vx + vy * vy)).epsilon(1e-12));
  }

  TEST_CASE("traction and follower pressure on an edge give their resultants with half per node") {
    World w;
    two_nodes(w);
    w.tractions.node_a = {0, 0};
    w.tractions.node_b = {1, 1};
    w.tractions.tx = {10.0, 0.0};
    w.tractions.ty = {0.0, 0.0};
    w.tractions.pressure = {0.0, 4.0};
    w.tractions.ramp_time = {0.0, 1.0};
    w.tractions.start = {0.0, 0.0};
    w.tractions.stage = {-1, -1};
    Loads loads(w);
    loads.run({0, 0.5, 1e-3});  // pressure half ramped
    const auto& f = w.nodes.channel(ForceChannel::External);
    // Edge a->b along +x with the body on its left (above): outward normal -y, length 0.5.
    CHECK(f.x[0] == doctest::Approx(0.5 * 10.0 * 0.5));
    CHECK(f.x[1] == doctest::Approx(0.5 * 10.0 * 0.5));
    CHECK(f.y[0] == doctest::Approx(0.5 * 0.5 * 4.0 * 0.5));  // pressure pushes into the body: +y
    CHECK(f.y[1] == doctest::Approx(0.5 * 0.5 * 4.0 * 0.5));
  }
}
