// SPDX-License-Identifier: GPL-3.0-or-later
// Results do not depend on the number of threads: fixed blocks, block-ordered sums, CSR
// gathers and canonical pair order make 1-, 2- and 4-thread runs bitwise identical (4 threads
// oversubscribe a 2-core machine, which changes the task interleaving, not the result).
#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <array>
#include <cstring>

#include "tests/support.hpp"

using namespace gouge;

namespace {

struct Snapshot {
  std::vector<double> x, y, vx, vy;
  double energy = 0, friction = 0;
  std::size_t pairs = 0;
  std::vector<FrictionState> slip;
  std::vector<std::array<double, 2>> interface_force;
};

Snapshot run(const std::string& scene, const std::vector<std::string>& overrides, int threads, Step steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  auto sim = test::load_sim(scene, overrides);
  for (Step n = 0; n < steps; ++n) sim->step();
  const World& w = sim->world();
  return {w.nodes.position.x, w.nodes.position.y, w.nodes.velocity.x, w.nodes.velocity.y,
          w.energy.total(), w.contact.friction_dissipated, w.pairs.size(), w.pairs.slip,
          w.contact.interface_force};
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void check_same(const Snapshot& one, const Snapshot& other) {
  CHECK(std::memcmp(&one.friction, &other.friction, sizeof(double)) == 0);
  CHECK(std::memcmp(&one.energy, &other.energy, sizeof(double)) == 0);
  CHECK(one.pairs == other.pairs);
  CHECK(same_bits(one.x, other.x));
  CHECK(same_bits(one.y, other.y));
  CHECK(same_bits(one.vx, other.vx));
  CHECK(same_bits(one.vy, other.vy));
  CHECK(same_bits(one.slip, other.slip));
  CHECK(same_bits(one.interface_force, other.interface_force));
}

}  // namespace

TEST_SUITE("determinism") {
  TEST_CASE("a stack of discs landing with friction is bitwise identical on 1 or 2 or 4 threads") {
    const std::vector<std::string> set = {"run.end_time=\"10 ms\""};
    const Snapshot one = run("verification/disc_stack.toml", set, 1, 15000);
    CHECK(one.pairs > 20);
    CHECK(one.friction > 0);
    for (int threads : {2, 4}) {
      CAPTURE(threads);
      check_same(one, run("verification/disc_stack.toml", set, threads, 15000));
    }
  }

  TEST_CASE("a long block dragged over a floor is bitwise identical on 1 or 2 or 4 threads") {
    // Large enough (about 19,000 nodes, several hundred pairs) that nodes and pairs span
    // several fixed blocks, so the 2- and 4-thread runs really split every loop and reduction.
    const std::vector<std::string> set = {
        "body.floor.origin=[\"-100 mm\", \"-20 mm\"]", "body.floor.size=[\"200 mm\", \"20 mm\"]",
        "body.floor.element_size=\"0.7 mm\"",           "body.block.origin=[\"-50 mm\", 0]",
        "body.block.size=[\"100 mm\", \"5 mm\"]",      "body.block.element_size=\"0.7 mm\"",
        "body.block.velocity=[0.1, 0]"};
    const Snapshot one = run("verification/block_on_floor.toml", set, 1, 1500);
    CHECK(one.x.size() > 2 * kBlock);
    CHECK(one.pairs > 256);  // more than one of contact_force's 256-pair blocks
    CHECK(one.friction > 0);
    for (int threads : {2, 4}) {
      CAPTURE(threads);
      check_same(one, run("verification/block_on_floor.toml", set, threads, 1500));
    }
  }

  TEST_CASE("the reduced fault model with contact and friction and tractions is bitwise identical on 1 or 2 or 4 threads") {
    // About 25,000 nodes, 40,000 triangles and 700 pairs: every loop spans several blocks.
    const Snapshot one = run("fault/reduced.toml", {}, 1, 300);
    CHECK(one.x.size() > 4 * kBlock);
    CHECK(one.pairs > 2 * 256);  // several of contact_force's 256-pair blocks
    // The friction path ran: its springs hold slip. (In these first 300 steps nothing slides,
    // so /energy/friction is zero to round-off, about 1e-22 J/m of either sign against a
    // kinetic energy of 1e-13 J/m; the one-sided rule before issue 17 could not go below 0.)
    bool slipping = false;
    for (const auto& s : one.slip)
      for (int k = 0; k < 6; ++k) slipping = slipping || s[k] != 0.0;
    CHECK(slipping);
    CHECK(std::fabs(one.friction) < 1e-18);
    for (int threads : {2, 4}) {
      CAPTURE(threads);
      check_same(one, run("fault/reduced.toml", {}, threads, 300));
    }
  }
}
