// SPDX-License-Identifier: GPL-3.0-or-later
// ContactForce: Munjiza's distributed potential contact force with Coulomb friction for every
// candidate pair (physics/contact_potential.hpp), written to pair-local slots and gathered per node into
// node.force_contact (no atomics). Also sums the interface forces and frictional dissipation
// exactly (physics/exact_sum.hpp). A frictionless scene gets the variant without friction work.
#pragma once
#include <tbb/enumerable_thread_specific.h>

#include <array>
#include <cstdint>
#include <vector>

#include "components/world.hpp"
#include "physics/exact_sum.hpp"
#include "systems/system.hpp"

namespace gouge {

class ContactForce final : public System {
 public:
  ContactForce(World& world, bool friction);
  std::string_view name() const override { return friction_ ? "contact_force" : "contact_force_frictionless"; }
  Access access() const override;
  void run(const StepContext& ctx) override;

 private:
  World& world_;
  bool friction_;
  // Per thread: the step's dissipation, then fx, fy per interface (exact sums, so bitwise the
  // same however the pairs are split between threads or processes).
  tbb::enumerable_thread_specific<std::vector<ExactSum>> thread_sums_;
  std::vector<std::int64_t> block_counts_;  // per block: pairs skipped, pairs to the kernel this step
  std::vector<std::int32_t> nodes_;  // nodes of contact-capable triangles, ascending
  // Pairs settled as apart and how far they may move before they are tested again
  // (physics/separation.hpp, apart_budget): travelled_[b] bounds the distance any node of body
  // b has moved since this list of pairs was found; pair p, of bodies pair_body_[p], is skipped
  // while the sum of its two bodies' travelled_ is below expires_[p] (-1: test it). Derived
  // state, rebuilt at each detection and after a restart. It assumes node positions change only
  // through the steps (x_n = x_{n-1} + dt v_{n-1/2}, rigid motion) between two detections: code
  // that moves nodes otherwise must start a new detection or a new Simulation.
  std::vector<double> expires_, travelled_;
  std::vector<std::array<std::int32_t, 2>> pair_body_;
  Step detections_seen_ = -1;
  std::vector<double> rigid_reach_;  // per rigid body: its nodes' largest distance from the centre
  // Nodes of the pairs tested this step and the last (only they can have a contact force: every
  // other node's slots are all +0.0, so its gathered force is +0.0); per node 1 + its index in
  // live_ (0: not live), and this step's live slots bucketed by node (live_offset_ into
  // live_slot_, in ascending slot order).
  std::vector<std::int32_t> live_, live_before_;
  std::vector<std::vector<std::int32_t>> block_live_;  // per block: its pairs tested this step
  std::vector<std::int32_t> live_index_, live_offset_, live_cursor_, live_slot_;
  bool full_gather_ = true;
  void add_step_travel(double dt);
};


}  // namespace gouge
