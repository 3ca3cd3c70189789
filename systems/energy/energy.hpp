// SPDX-License-Identifier: GPL-3.0-or-later
// Energy: kinetic and strain energy of the state at step n, and the accumulated work of loads
// and prescribed motion and viscous dissipation, on sample steps (StepContext::sample;
// docs/physics.md section 8).
// Runs after the force systems and before Integration (it needs f_n and v_{n-1/2}). Rigid
// bodies count with their rigid kinetic energy (after RigidForce, before RigidMotion).
#pragma once
#include <vector>

#include "components/world.hpp"
#include "systems/system.hpp"

namespace gouge {

class Energy final : public System {
 public:
  Energy(World& world, std::vector<ForceChannel> channels);
  std::string_view name() const override { return "energy"; }
  Access access() const override;
  void run(const StepContext& ctx) override;
  bool samples() const override { return true; }

 private:
  World& world_;
  std::vector<ForceChannel> channels_;
  std::vector<IndexRange> node_chunks_;  // deformable nodes
  std::vector<IndexRange> elements_;     // deformable elements
};

}  // namespace gouge
