// SPDX-License-Identifier: GPL-3.0-or-later
// Integration: central differences (symplectic Euler with constant dt, docs/physics.md section 4):
// v += dt f / m summing the force channels in a fixed order, prescribed velocities applied,
// x += dt v. Guards non-finite state. Accumulates the work of loads and prescribed motion in
// node.work when the energy balance is tracked. Visits only the nodes of deformable bodies:
// rigid bodies move with RigidMotion, fixed bodies never move.
#pragma once
#include <vector>

#include "components/world.hpp"
#include "systems/system.hpp"

namespace gouge {

class Integration final : public System {
 public:
  // `channels`: the force channels present in the scene, summed in ForceChannel order.
  // Constraints must be on nodes of deformable bodies (the scene builder checks it).
  Integration(World& world, std::vector<ForceChannel> channels, bool track_work);
  std::size_t nodes() const { return count_; }
  std::string_view name() const override { return "integration"; }
  Access access() const override;
  void run(const StepContext& ctx) override;

 private:
  World& world_;
  std::vector<ForceChannel> channels_;
  bool track_work_ = false;
  std::size_t count_ = 0;
  std::vector<IndexRange> chunks_;
};

}  // namespace gouge
