// SPDX-License-Identifier: GPL-3.0-or-later
// Rigid bodies (kind = "rigid"): RigidForce sums the force channels on each rigid body's nodes
// into a force and a torque about its centre of mass (rigid.wrench); RigidMotion integrates the
// body's translation and rotation with central differences and sets its nodes' positions and
// velocities from that rigid motion, so contact, sensors and output see them. Rigid bodies have
// no internal force; their triangles still take part in contact.
#pragma once
#include <vector>

#include "components/world.hpp"
#include "systems/system.hpp"

namespace gouge {


class RigidForce final : public System {
 public:
  // `channels`: the force channels present in the scene (internal is ignored: rigid bodies
  // have none).
  RigidForce(World& world, std::vector<ForceChannel> channels);
  std::string_view name() const override { return "rigid_force"; }
  Access access() const override;
  void run(const StepContext& ctx) override;

 private:
  World& world_;
  std::vector<ForceChannel> channels_;
};

class RigidMotion final : public System {
 public:
  // track_work: accumulate the work of loads on rigid nodes in node.work (energy bookkeeping).
  RigidMotion(World& world, bool track_work);
  std::string_view name() const override { return "rigid_motion"; }
  Access access() const override;
  void run(const StepContext& ctx) override;

 private:
  World& world_;
  bool track_work_;
};


}  // namespace gouge
