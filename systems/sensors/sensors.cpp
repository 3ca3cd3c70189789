// SPDX-License-Identifier: GPL-3.0-or-later
// Sensors: barycentric interpolation of nodal displacement and synchronised velocity.
#include "systems/sensors/sensors.hpp"

#include "components/resources.hpp"

#include <algorithm>
#include <cmath>

#include "physics/rigid_state.hpp"

namespace gouge {

Sensors::Sensors(World& world, std::vector<SensorRow> rows, std::vector<ForceChannel> channels)
    : world_(world), rows_(std::move(rows)), channels_(std::move(channels)) {
  for (const auto& r : rows_) {
    values_.emplace_back(4 * r.nodes.size(), 0.0);
    const auto n = r.nodes.empty() ? -1 : r.nodes[0][0];
    rigid_.push_back(n < 0 || world_.rigid.of_body.empty()
                         ? -1
                         : world_.rigid.of_body[world_.nodes.body[static_cast<std::size_t>(n)].index()]);
  }
}

Access Sensors::access() const {
  Access a;
  a.reads = {res::node_position, res::node_velocity, res::node_mass};
  for (auto c : channels_) a.reads.push_back(kForceChannelResource[static_cast<std::size_t>(c)]);
  if (std::any_of(rigid_.begin(), rigid_.end(), [](std::int32_t r) { return r >= 0; }))
    a.reads.insert(a.reads.end(), {res::rigid_state, res::rigid_wrench});
  a.writes = {res::sensor_samples};
  return a;
}

void Sensors::run(const StepContext& ctx) {
  if (!ctx.sample) return;
  const auto& n = world_.nodes;
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const SensorRow& row = rows_[r];
    const std::size_t count = row.nodes.size();
    double* out = values_[r].data();
    if (rigid_[r] >= 0) {  // the rigid motion's displacement and velocity at the sensor
      for (std::size_t s = 0; s < count; ++s) {
        double x = 0, y = 0;
        for (int k = 0; k < 3; ++k) {
          const auto i = static_cast<std::size_t>(row.nodes[s][k]);
          x += row.weights[s][k] * n.position.x[i];
          y += row.weights[s][k] * n.position.y[i];
        }
        double vx, vy;
        rigid_point_velocity(world_.rigid, static_cast<std::size_t>(rigid_[r]), x, y, ctx.dt, vx, vy);
        out[s] = x - row.reference[s][0];
        out[count + s] = y - row.reference[s][1];
        out[2 * count + s] = vx;
        out[3 * count + s] = vy;
      }
      continue;
    }
    for (std::size_t s = 0; s < count; ++s) {
      double ux = 0, uy = 0, vx = 0, vy = 0;
      for (int k = 0; k < 3; ++k) {
        const auto i = static_cast<std::size_t>(row.nodes[s][k]);
        double fx = 0, fy = 0;
        for (auto c : channels_) {
          fx += n.channel(c).x[i];
          fy += n.channel(c).y[i];
        }
        const double wk = row.weights[s][k];
        ux += wk * (n.position.x[i] - n.reference.x[i]);
        uy += wk * (n.position.y[i] - n.reference.y[i]);
        vx += wk * (n.velocity.x[i] + 0.5 * ctx.dt * fx * n.inv_mass[i]);
        vy += wk * (n.velocity.y[i] + 0.5 * ctx.dt * fy * n.inv_mass[i]);
      }
      out[s] = ux;
      out[count + s] = uy;
      out[2 * count + s] = vx;
      out[3 * count + s] = vy;
    }
  }
}

}  // namespace gouge
