// SPDX-License-Identifier: GPL-3.0-or-later
// Probes: position and velocity of chosen nodes at step n, on sample steps, for the time
// series. Velocity is the synchronised v_n = v_{n-1/2} + dt/2 f_n / m, like the energy (on a
// rigid body, that of its rigid motion).
#pragma once
#include <string>
#include <vector>

#include "components/samplers.hpp"
#include "components/world.hpp"
#include "systems/system.hpp"

namespace gouge {

class Probes final : public System {
 public:
  Probes(World& world, std::vector<ProbePoint> probes, std::vector<ForceChannel> channels);
  std::string_view name() const override { return "probes"; }
  Access access() const override;
  void run(const StepContext& ctx) override;
  bool samples() const override { return true; }
  const std::vector<ProbePoint>& points() const { return probes_; }
  // Latest sample: x, y, vx, vy per probe, in probe order.
  const std::vector<double>& values() const { return values_; }

 private:
  World& world_;
  std::vector<ProbePoint> probes_;
  std::vector<ForceChannel> channels_;
  std::vector<double> values_;
  std::vector<std::int32_t> rigid_;  // per probe: its body's rigid row, -1 if not rigid
};

}  // namespace gouge
