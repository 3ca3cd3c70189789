// SPDX-License-Identifier: GPL-3.0-or-later
// Integration: one fused pass over nodes (velocity, position, finiteness check per block), then
// the prescribed components in constraint-table order.
#include "systems/integration/integration.hpp"

#include "components/resources.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "physics/chunks.hpp"

namespace gouge {

Integration::Integration(World& world, std::vector<ForceChannel> channels, bool track_work)
    : world_(world), channels_(std::move(channels)), track_work_(track_work) {
  std::sort(channels_.begin(), channels_.end());
  if (track_work_ && world_.nodes.work.empty()) world_.nodes.work.assign(world_.nodes.size(), 0.0);
  const auto ranges = world_.bodies.node_ranges(BodyKind::Deformable);
  for (const auto& r : ranges) count_ += r.size();
  chunks_ = chunk_ranges(ranges, kBlock);
}

Access Integration::access() const {
  Access a;
  a.reads = {res::node_mass, res::constraint_table};
  for (auto c : channels_) a.reads.push_back(kForceChannelResource[static_cast<std::size_t>(c)]);
  a.writes = {res::node_position, res::node_velocity};
  if (track_work_) a.writes.push_back(res::node_work);
  return a;
}

namespace {

struct Channels {  // up to three force columns, unused ones point at a zero column
  const double* x[kForceChannelCount];
  const double* y[kForceChannelCount];
  std::size_t count;
};

template <std::size_t N, bool kWork>
void node_pass(World& w, const Channels& ch, const double* fext_x, const double* fext_y,
               std::size_t begin, std::size_t end, double dt) {
  auto& p = w.nodes.position;
  auto& v = w.nodes.velocity;
  const double* im = w.nodes.inv_mass.data();
  double check = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    double fx = ch.x[0][i], fy = ch.y[0][i];
    for (std::size_t c = 1; c < N; ++c) {
      fx += ch.x[c][i];
      fy += ch.y[c][i];
    }
    const double vx0 = v.x[i], vy0 = v.y[i];
    const double vx = vx0 + dt * fx * im[i];
    const double vy = vy0 + dt * fy * im[i];
    v.x[i] = vx;
    v.y[i] = vy;
    p.x[i] += dt * vx;
    p.y[i] += dt * vy;
    if constexpr (kWork)
      w.nodes.work[i] += 0.5 * dt * (fext_x[i] * (vx0 + vx) + fext_y[i] * (vy0 + vy));
    check += p.x[i] + p.y[i] + vx + vy;
  }
  if (!std::isfinite(check)) {
    for (std::size_t i = begin; i < end; ++i)
      if (!std::isfinite(p.x[i] + p.y[i] + v.x[i] + v.y[i])) {
        w.guard.note_node(static_cast<std::int64_t>(i));
        break;
      }
  }
}

}  // namespace

void Integration::run(const StepContext& ctx) {
  World& w = world_;
  const double dt = ctx.dt;
  Channels ch{};
  ch.count = channels_.size();
  for (std::size_t k = 0; k < ch.count; ++k) {
    const auto& col = w.nodes.channel(channels_[k]);
    ch.x[k] = col.x.data();
    ch.y[k] = col.y.data();
  }
  const auto& ext = w.nodes.channel(ForceChannel::External);
  const bool has_ext = ext.allocated();
  const bool work = track_work_ && has_ext;
  tbb::parallel_for(
      std::size_t{0}, chunks_.size(), [&](std::size_t k) {
        const auto b = static_cast<std::size_t>(chunks_[k].begin);
        const auto e = static_cast<std::size_t>(chunks_[k].end);
        switch (ch.count * 2 + (work ? 1 : 0)) {
          case 2: node_pass<1, false>(w, ch, nullptr, nullptr, b, e, dt); break;
          case 3: node_pass<1, true>(w, ch, ext.x.data(), ext.y.data(), b, e, dt); break;
          case 4: node_pass<2, false>(w, ch, nullptr, nullptr, b, e, dt); break;
          case 5: node_pass<2, true>(w, ch, ext.x.data(), ext.y.data(), b, e, dt); break;
          case 6: node_pass<3, false>(w, ch, nullptr, nullptr, b, e, dt); break;
          default: node_pass<3, true>(w, ch, ext.x.data(), ext.y.data(), b, e, dt); break;
        }
      });
  // Prescribed components at t + dt/2 replace the free update. The reaction that enforces them
  // is R = m (v_new - v_old) / dt - f; its work R v dt counts as external work.
  const auto& c = w.constraints;
  auto& p = w.nodes.position;
  auto& v = w.nodes.velocity;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const auto i = static_cast<std::size_t>(c.node[k]);
    const double req = c.velocity(k, ctx.time + 0.5 * dt);
    auto& vc = c.component[k] == 0 ? v.x[i] : v.y[i];
    auto& pc = c.component[k] == 0 ? p.x[i] : p.y[i];
    double f = 0.0;
    for (std::size_t q = 0; q < ch.count; ++q) f += c.component[k] == 0 ? ch.x[q][i] : ch.y[q][i];
    const double v_free = vc;
    const double v_old = v_free - dt * f * w.nodes.inv_mass[i];
    if (track_work_) {
      const double fe = !has_ext ? 0.0 : (c.component[k] == 0 ? ext.x[i] : ext.y[i]);
      const double reaction = w.nodes.mass[i] * (req - v_old) / dt - f;
      // Replace the free update's external work with that of the prescribed motion.
      w.nodes.work[i] += 0.5 * dt * (reaction * (v_old + req) + fe * (req - v_free));
    }
    pc += dt * (req - v_free);
    vc = req;
  }
}

}  // namespace gouge
