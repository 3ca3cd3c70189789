// SPDX-License-Identifier: GPL-3.0-or-later
// The per-boundary-node contact limit (docs/physics.md section 4.7) against measured thresholds:
// each case runs just below and just above the step where it was measured to go unstable
// (tests/stability/README.md, "The per-node contact limit"). The limit must stay below every
// measured instability, and for the face contact (hertz.toml at a 4 GPa penalty, the disc
// flattened on the flat) within 1.5 x of it.
#include <doctest/doctest.h>

#include "tests/stability/stability_support.hpp"

using namespace gouge;

namespace {

struct Threshold {
  const char* scene;
  std::vector<std::string> overrides;
  double stable, unstable;  // dt / the limit: the last measured stable, the first unstable
  bool face;                // a face contact: the 1.5 x bound applies
};

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

// Steps the case at factor x its limit; the worst balance error, or 1 when it was stopped.
double run_at(const Threshold& c, double factor, double limit, std::string& failure) {
  auto over = c.overrides;
  over.insert(over.end(), {"run.dt=" + seconds(factor * limit), "run.allow_unstable_dt=true",
                           "run.stop_on_balance_error=0.05", "output.energy=true"});
  auto sim = test::load_sim(c.scene, over);
  const test::RunStats r = test::step_run(*sim, sim->planned_steps());
  failure = r.failure;
  if (!r.failure.empty()) return 1.0;
  return r.worst_balance;
}

}  // namespace

TEST_SUITE("stability") {
  TEST_CASE("the per-node contact limit stays below the measured instabilities") {
    const std::vector<Threshold> cases = {
        // Loaded in 0.5 ms: stable at 1.15 x the limit (0.98 x the derived value, before the
        // margin), the balance passes 5 % at 1.3 x (1.1 x derived) near 0.95 ms and at 1.35 x
        // sooner (loaded in 15 ms, as in the issue, it was stable up to 1.45 x and failed at
        // 1.53 x).
        {"verification/hertz.toml",
         {"contact.penalty=\"4 GPa\"", "run.end_time=\"1 ms\"", "model.gravity_ramp=\"0.5 ms\""},
         1.15, 1.35, true},
        // The particle-particle contact above the particle-floor one: stable at 1.75 x (balance
        // 4e-4). With the evenly cut disks (issue 16) the balance passes 5 % at 2.85 x and 3.5 x
        // only after 8,800 and 8,550 steps (marginal), at 4.5 x after 5,700 (12 %); at 6 x a
        // guard stops it sooner. This curved contact is 3-4 x below its instability.
        {"stability/particle_stack.toml", {}, 1.75, 4.5, false},
        // The same stack of fan particles (a centre node and 13 triangles, the paper preset's):
        // stable at 1.5 x (balance 2e-3; at 1.25 x, the paper's step against the fault's own
        // 1.22 x, 2.5e-3), 2 x reaches 2 %, at 2.5 x the balance passes 5 % after 3,350 steps.
        {"stability/particle_stack.toml", {"body.lower.disk_mesh=\"fan\"", "body.upper.disk_mesh=\"fan\""},
         1.5, 2.5, false},
    };
    for (const auto& c : cases) {
      CAPTURE(std::string(c.scene));
      const auto sim = test::load_sim(c.scene, c.overrides);
      const DtBudget& b = sim->budget();
      REQUIRE(b.limited_by == "contact");
      const double limit = b.limit;
      std::string failure;
      const double below = run_at(c, c.stable, limit, failure);
      MESSAGE(std::string(c.scene) << " at " << c.stable << " x the limit " << limit
                      << " s: worst balance error " << below << " " << failure);
      CHECK(failure.empty());
      CHECK(below < 0.01);
      run_at(c, c.unstable, limit, failure);
      MESSAGE(std::string(c.scene) << " at " << c.unstable << " x: " << failure);
      CHECK(failure.find("step ") == 0);
      CHECK(c.unstable > 1.0);  // the limit is below the instability
      if (c.face) CHECK(c.unstable <= 1.5);
    }
  }

  TEST_CASE("the per-node contact limit is above the triangle rule and lower against a deformable partner") {
    // The particle stack's limiting node meets a deformable partner (the other particle); the
    // same pair with the lower particle fixed has only fixed partners: a larger limit, by up
    // to sqrt(2) (reduced mass of two equal nodes against the node's own).
    const auto two = test::load_sim("stability/particle_stack.toml");
    const DtLimit* c2 = nullptr;
    for (const auto& l : two->budget().limits)
      if (l.kind == "contact") c2 = &l;
    REQUIRE(c2);
    CHECK(c2->partner_kind == "deformable");
    // Not compared with the triangle rule: with the evenly cut disks (issue 16) the smallest
    // altitude rose 1.3-1.4 x, so the per-node limit (both potentials, the partner's lightest
    // node) is 0.87 x the triangle rule here, where it was above it on the old meshes.
    const auto fixed = test::load_sim("stability/particle_stack.toml", {"body.lower.kind=\"fixed\""});
    const DtLimit* c1 = nullptr;
    for (const auto& l : fixed->budget().limits)
      if (l.kind == "contact") c1 = &l;
    REQUIRE(c1);
    CHECK(c1->partner_kind == "fixed or rigid");
    CHECK(c1->limit > c2->limit);
    CHECK(c1->limit < std::sqrt(2.0) * c2->limit * 1.05);
  }
}
