// SPDX-License-Identifier: GPL-3.0-or-later
// ContactForce skips a pair settled as apart until its nodes may have moved its budget
// (systems/contact_force, physics/separation.hpp apart_budget). Checked against the kernel: at
// every step each pair's slots hold what pair_forces_frictionless gives at the positions of the
// step's contact pass, exactly zero where the kernel gives zero (a skipped pair that should
// have touched would show here as zero slots against a non-zero kernel force).
#include <doctest/doctest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "physics/contact_potential.hpp"
#include "physics/gather.hpp"
#include "tests/support.hpp"

using namespace gouge;

namespace {

struct Tally {
  long pairs = 0, forced = 0, steps = 0, node_mismatch = 0;
};

// Steps the scene and compares every pair's slots with the kernel, for `steps` steps.
Tally check_against_kernel(Simulation& sim, long steps) {
  World& w = sim.world();
  Tally t;
  for (long n = 0; n < steps; ++n) {
    // The contact pass of the coming step sees these positions (the search runs first and
    // moves nothing).
    const auto x = w.nodes.position.x, y = w.nodes.position.y;
    sim.step();
    const auto x1 = w.nodes.position.x, y1 = w.nodes.position.y;
    w.nodes.position.x = x;
    w.nodes.position.y = y;
    for (std::size_t p = 0; p < w.pairs.size(); ++p) {
      contact::PairInput in{};
      load_pair(w, p, in);
      in.dt = w.clock.dt;
      const contact::PairResult r = contact::pair_forces_frictionless(in);
      const contact::P2* f[2] = {r.fa, r.fb};
      bool any = false;
      for (int k = 0; k < 6; ++k) {
        const double kx = f[k / 3][k % 3].x, ky = f[k / 3][k % 3].y;
        const double sx = w.pairs.slot_fx[6 * p + k], sy = w.pairs.slot_fy[6 * p + k];
        any = any || kx != 0.0 || ky != 0.0;
        // The same arithmetic in another translation unit may contract into other fused
        // multiply-adds: equal to about 1e-12 of the force, and zero exactly where it is zero.
        const double scale = 1e-12 * (std::fabs(kx) + std::fabs(ky)) + 1e-300;
        if (kx == 0.0) CHECK(sx == 0.0);
        else CHECK(std::fabs(sx - kx) <= scale);
        if (ky == 0.0) CHECK(sy == 0.0);
        else CHECK(std::fabs(sy - ky) <= scale);
      }
      t.forced += any ? 1 : 0;
    }
    // The gathered nodal force (only the slots of the pairs tested this step are visited) is
    // bitwise the sum over the node's whole CSR row of slots, zero for nodes in no pair.
    const auto& fc = w.nodes.channel(ForceChannel::Contact);
    const auto& csr = w.pairs.node_slots;
    for (std::size_t i = 0; i < w.nodes.size(); ++i) {
      const auto [gx, gy] = i + 1 < csr.offset.size()
                                ? gather_slots(csr, w.pairs.slot_fx.data(), w.pairs.slot_fy.data(), i)
                                : std::array<double, 2>{0.0, 0.0};
      if (std::bit_cast<std::uint64_t>(gx) != std::bit_cast<std::uint64_t>(fc.x[i]) ||
          std::bit_cast<std::uint64_t>(gy) != std::bit_cast<std::uint64_t>(fc.y[i]))
        ++t.node_mismatch;
    }
    t.pairs += static_cast<long>(w.pairs.size());
    ++t.steps;
    w.nodes.position.x = x1;
    w.nodes.position.y = y1;
  }
  return t;
}

}  // namespace

TEST_SUITE("contact") {
  TEST_CASE("contact force slots equal the kernel's at every step while apart pairs are skipped") {
    // The demo's fault, frictionless: a deposited pack settling under its load, about 2,000
    // candidate pairs of which a few hundred touch.
    auto sim = test::load_sim("demo.toml", {"contact.friction=0", "contact_law.0.friction=0",
                                            "contact_law.2.friction=0", "fault.bar_friction=0"});
    const Tally t = check_against_kernel(*sim, 3000);
    MESSAGE(t.steps << " steps, " << t.pairs << " pair-steps, " << t.forced << " with a force, "
                    << sim->world().contact.skipped_pairs << " skipped");
    CHECK(t.forced > 1000);            // contacts happened
    CHECK(t.pairs > 10 * t.forced);    // most pairs were apart
    // and most of those were skipped (measured: 4,624,277 of 5,400,000)
    CHECK(sim->world().contact.skipped_pairs > t.pairs / 2);
    CHECK(sim->world().contact.detections >= 1);
    CHECK(t.node_mismatch == 0);
    // The pass's diagnostics: every pair-step counted, the kernel saw at least the forced ones.
    const auto& c = sim->world().contact;
    CHECK(c.pair_steps == t.pairs);
    CHECK(c.kernel_pairs >= t.forced);
    CHECK(c.skipped_pairs + c.kernel_pairs <= c.pair_steps);
  }

  TEST_CASE("contact force gathers bitwise the whole CSR row with friction") {
    // The demo as it is (friction on: pairs with state skip the separation test, the state goes
    // through the kernel as one block). (A restored force after a restart is covered by the
    // checkpoint tests: a resumed run is bitwise the uninterrupted one.)
    auto sim = test::load_sim("demo.toml");
    auto gather_ok = [](const World& w) {
      const auto& fc = w.nodes.channel(ForceChannel::Contact);
      const auto& csr = w.pairs.node_slots;
      long bad = 0;
      for (std::size_t i = 0; i + 1 < csr.offset.size() && i < w.nodes.size(); ++i) {
        const auto [gx, gy] = gather_slots(csr, w.pairs.slot_fx.data(), w.pairs.slot_fy.data(), i);
        if (std::bit_cast<std::uint64_t>(gx) != std::bit_cast<std::uint64_t>(fc.x[i]) ||
            std::bit_cast<std::uint64_t>(gy) != std::bit_cast<std::uint64_t>(fc.y[i]))
          ++bad;
      }
      return bad;
    };
    long bad = 0, with_state = 0;
    for (int n = 0; n < 2000; ++n) {
      sim->step();
      bad += gather_ok(sim->world());
    }
    for (const auto& st : sim->world().pairs.slip)
      for (double v : st)
        if (v != 0.0) {
          ++with_state;
          break;
        }
    CHECK(bad == 0);
    CHECK(with_state > 10);  // friction state was there to be carried
  }
}

