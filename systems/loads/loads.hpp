// SPDX-License-Identifier: GPL-3.0-or-later
// Loads: gravity, the stage's mass-proportional drag (-rate m v_{n-1/2}, explicit) and boundary
// tractions or pressures, optionally ramped in time, written to node.force_external. Prescribed velocities are constraints, applied by Integration.
#pragma once
#include "components/world.hpp"
#include "systems/system.hpp"

namespace gouge {

class Loads final : public System {
 public:
  // Allocates node.force_external. Present in the graph only when the scene has gravity or
  // tractions (see needs_loads).
  explicit Loads(World& world);
  std::string_view name() const override { return "loads"; }
  Access access() const override;
  void run(const StepContext& ctx) override;

 private:
  World& world_;
};


}  // namespace gouge
