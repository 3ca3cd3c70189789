// SPDX-License-Identifier: GPL-3.0-or-later
// Sensors: points fixed in a body's material, each interpolated in its host triangle with the
// barycentric weights of its reference position; on sample steps they record displacement
// and velocity (the synchronised v_n = v_{n-1/2} + dt/2 f_n / m; on a rigid body that of its
// rigid motion at step n) per sensor row.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "components/samplers.hpp"
#include "components/world.hpp"
#include "systems/system.hpp"

namespace gouge {

class Sensors final : public System {
 public:
  Sensors(World& world, std::vector<SensorRow> rows, std::vector<ForceChannel> channels);
  std::string_view name() const override { return "sensors"; }
  Access access() const override;
  void run(const StepContext& ctx) override;
  bool samples() const override { return true; }
  const std::vector<SensorRow>& rows() const { return rows_; }
  // Latest sample of row r: ux, uy, vx, vy, each one value per sensor, in that order.
  const std::vector<double>& values(std::size_t r) const { return values_[r]; }

 private:
  World& world_;
  std::vector<SensorRow> rows_;
  std::vector<ForceChannel> channels_;
  std::vector<std::vector<double>> values_;
  std::vector<std::int32_t> rigid_;  // per row: its body's rigid row, -1 if not rigid
};

}  // namespace gouge
