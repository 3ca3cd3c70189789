// SPDX-License-Identifier: GPL-3.0-or-later
// Loads: gravity per node (parallel), then boundary edges in table order (sequential, so the sum
// at a shared node is the same for any thread count).
#include "systems/loads/loads.hpp"

#include "components/resources.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <type_traits>

namespace gouge {

Loads::Loads(World& world) : world_(world) {
  world_.nodes.channel(ForceChannel::External).resize(world_.nodes.size());
}

Access Loads::access() const {
  Access a;
  a.reads = {res::node_mass, res::load_table};
  if (world_.tractions.size() > 0) a.reads.push_back(res::node_position);
  if (world_.drag.present) a.reads.push_back(res::node_velocity);
  a.writes = {res::node_force_external};
  return a;
}

void Loads::run(const StepContext& ctx) {
  World& w = world_;
  auto& f = w.nodes.channel(ForceChannel::External);
  const double g = ramp_factor(ctx.time, w.gravity.ramp_time);
  const double gx = g * w.gravity.gx, gy = g * w.gravity.gy;
  const double* m = w.nodes.mass.data();
  const double* im = w.nodes.inv_mass.data();
  // Explicit drag on the half-step velocity (stable for rate dt < 2, far below in practice);
  // a scene without drag takes the loop without the velocity read.
  auto body_forces = [&](auto drag) {
    const double c = w.drag.rate;
    const auto& v = w.nodes.velocity;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, w.nodes.size(), kBlock),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i < r.end(); ++i) {
                          const double mi = im[i] > 0.0 ? m[i] : 0.0;
                          if constexpr (decltype(drag)::value) {
                            f.x[i] = mi * (gx - c * v.x[i]);
                            f.y[i] = mi * (gy - c * v.y[i]);
                          } else {
                            f.x[i] = mi * gx;
                            f.y[i] = mi * gy;
                          }
                        }
                      });
  };
  if (w.drag.present) body_forces(std::true_type{});
  else body_forces(std::false_type{});
  // Edge a->b runs counter-clockwise around its body, so the outward normal scaled by the
  // edge length is (yb - ya, xa - xb). Traction t: force t L; pressure p: force -p n (current).
  const auto& t = w.tractions;
  const auto& p = w.nodes.position;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const auto a = t.node_a[k], b = t.node_b[k];
    const double s = t.factor(k, ctx.time);
    const double nx = p.y[b] - p.y[a], ny = p.x[a] - p.x[b];
    const double len = std::hypot(nx, ny);
    const double fx = s * (t.tx[k] * len - t.pressure[k] * nx);
    const double fy = s * (t.ty[k] * len - t.pressure[k] * ny);
    f.x[a] += 0.5 * fx;
    f.y[a] += 0.5 * fy;
    f.x[b] += 0.5 * fx;
    f.y[b] += 0.5 * fy;
  }
}

}  // namespace gouge
