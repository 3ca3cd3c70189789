// SPDX-License-Identifier: GPL-3.0-or-later
// Probes: a handful of nodes read on sample steps; sequential, the cost is the probe count.
#include "systems/probes/probes.hpp"

#include "components/resources.hpp"

#include <algorithm>

#include "physics/rigid_state.hpp"

namespace gouge {

Probes::Probes(World& world, std::vector<ProbePoint> probes, std::vector<ForceChannel> channels)
    : world_(world), probes_(std::move(probes)), channels_(std::move(channels)),
      values_(4 * probes_.size(), 0.0) {
  for (const auto& p : probes_)
    rigid_.push_back(world_.rigid.of_body.empty()
                         ? -1
                         : world_.rigid.of_body[world_.nodes.body[static_cast<std::size_t>(p.node)].index()]);
}

Access Probes::access() const {
  Access a;
  a.reads = {res::node_position, res::node_velocity, res::node_mass};
  for (auto c : channels_) a.reads.push_back(kForceChannelResource[static_cast<std::size_t>(c)]);
  if (std::any_of(rigid_.begin(), rigid_.end(), [](std::int32_t r) { return r >= 0; }))
    a.reads.insert(a.reads.end(), {res::rigid_state, res::rigid_wrench});
  a.writes = {res::probe_samples};
  return a;
}

void Probes::run(const StepContext& ctx) {
  if (!ctx.sample) return;
  const auto& n = world_.nodes;
  for (std::size_t k = 0; k < probes_.size(); ++k) {
    const auto i = static_cast<std::size_t>(probes_[k].node);
    if (rigid_[k] >= 0) {
      double vx, vy;
      rigid_point_velocity(world_.rigid, static_cast<std::size_t>(rigid_[k]), n.position.x[i],
                           n.position.y[i], ctx.dt, vx, vy);
      values_[4 * k] = n.position.x[i];
      values_[4 * k + 1] = n.position.y[i];
      values_[4 * k + 2] = vx;
      values_[4 * k + 3] = vy;
      continue;
    }
    double fx = 0.0, fy = 0.0;
    for (auto c : channels_) {
      fx += n.channel(c).x[i];
      fy += n.channel(c).y[i];
    }
    double vx = n.velocity.x[i] + 0.5 * ctx.dt * fx * n.inv_mass[i];
    double vy = n.velocity.y[i] + 0.5 * ctx.dt * fy * n.inv_mass[i];
    for (std::size_t q = 0; q < world_.constraints.size(); ++q)
      if (world_.constraints.node[q] == probes_[k].node) {
        const double req = world_.constraints.velocity(q, ctx.time);
        (world_.constraints.component[q] == 0 ? vx : vy) = req;
      }
    values_[4 * k] = n.position.x[i];
    values_[4 * k + 1] = n.position.y[i];
    values_[4 * k + 2] = vx;
    values_[4 * k + 3] = vy;
  }
}

}  // namespace gouge
