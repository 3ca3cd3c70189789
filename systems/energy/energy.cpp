// SPDX-License-Identifier: GPL-3.0-or-later
// Energy: exact sums (physics/exact_sum.hpp) over nodes and elements on sample steps only.
#include "systems/energy/energy.hpp"

#include "components/resources.hpp"

#include "physics/block_reduce.hpp"
#include "physics/chunks.hpp"
#include "physics/rigid_state.hpp"
#include "physics/world_sums.hpp"

namespace gouge {

Energy::Energy(World& world, std::vector<ForceChannel> channels)
    : world_(world), channels_(std::move(channels)) {
  node_chunks_ = chunk_ranges(world_.bodies.node_ranges(BodyKind::Deformable), kBlock);
  elements_ = world_.bodies.element_ranges(BodyKind::Deformable);
}

Access Energy::access() const {
  Access a;
  a.reads = {res::node_position, res::node_velocity, res::node_mass, res::element_topology,
             res::element_reference};
  for (auto c : channels_) a.reads.push_back(kForceChannelResource[static_cast<std::size_t>(c)]);
  if (!world_.nodes.work.empty()) a.reads.push_back(res::node_work);
  if (!world_.elements.dissipated.empty()) a.reads.push_back(res::element_dissipated);
  if (world_.contact_laws.materials > 0)
    a.reads.insert(a.reads.end(),
                   {res::contact_pairs, res::contact_totals, res::element_boundary, res::contact_laws});
  if (world_.rigid.size() > 0) a.reads.insert(a.reads.end(), {res::rigid_state, res::rigid_wrench});
  if (world_.contact_laws.any_friction()) a.reads.push_back(res::contact_slip);
  a.writes = {res::energy_totals};
  return a;
}

void Energy::run(const StepContext& ctx) {
  if (!ctx.sample) return;
  World& w = world_;
  const auto& v = w.nodes.velocity;
  const double* m = w.nodes.mass.data();
  const double* im = w.nodes.inv_mass.data();
  const double dt = ctx.dt;
  std::vector<const Vec2Column*> cols;
  for (auto c : channels_) cols.push_back(&w.nodes.channel(c));
  const bool has_work = !w.nodes.work.empty();
  const auto& ext = w.nodes.channel(ForceChannel::External);
  const bool has_ext = has_work && ext.allocated();
  // Kinetic energy of the deformable nodes (fixed nodes are at rest, rigid bodies below); work
  // of loads and prescribed motion on every node.
  auto sums = chunk_sum<3>(node_chunks_, [&](std::size_t b, std::size_t e, ExactSums<3>& acc) {
    for (std::size_t i = b; i < e; ++i) {
      double fx = 0.0, fy = 0.0;
      for (const auto* col : cols) {
        fx += col->x[i];
        fy += col->y[i];
      }
      // Leapfrog's discrete kinetic energy 1/2 m v_{n-1/2} . v_{n+1/2}: with the strain energy
      // at x_n it is conserved exactly by central differences on a linear system (no O(dt^2)
      // oscillation, unlike 1/2 m v_n^2).
      const double vx1 = v.x[i] + dt * fx * im[i];
      const double vy1 = v.y[i] + dt * fy * im[i];
      acc[0].add(0.5 * m[i] * (v.x[i] * vx1 + v.y[i] * vy1));
      if (has_work) acc[1].add(w.nodes.work[i]);
      if (has_ext) acc[2].add(ext.x[i] * v.x[i] + ext.y[i] * v.y[i]);
    }
  });
  ExactSum& ke = sums[0];
  ExactSum& external_work = sums[1];
  ExactSum& fv = sums[2];
  add_rigid_kinetic_energy(w.rigid, dt, ke);
  if (has_work && w.rigid.size() > 0)
    for (std::size_t k = 0; k < w.rigid.size(); ++k)
      for (auto i = w.rigid.node_begin[k]; i < w.rigid.node_end[k]; ++i) external_work.add(w.nodes.work[i]);
  // Prescribed components: v_{n+1/2} is the prescribed velocity at t_n + dt/2; the reaction
  // R = m (v_{n+1/2} - v_{n-1/2}) / dt - f does work on them.
  const auto& c = w.constraints;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const auto i = static_cast<std::size_t>(c.node[k]);
    double f = 0.0;
    for (const auto* col : cols) f += c.component[k] == 0 ? col->x[i] : col->y[i];
    const double vold = c.component[k] == 0 ? v.x[i] : v.y[i];
    const double vfree = vold + dt * f * im[i];
    const double req = c.velocity(k, ctx.time + 0.5 * dt);
    ke.add(0.5 * m[i] * vold * (req - vfree));
    if (has_work && im[i] > 0.0) fv.add((m[i] * (req - vold) / dt - f) * vold);
  }
  // The work consistent with that kinetic energy: KE_{n+1} - KE_n = (f_n + f_{n+1}) / 2 .
  // (x_{n+1} - x_n), so W_n = sum_{k<n} dt (F_k + F_{k+1}) / 2 . v_{k+1/2} for the external and
  // reaction forces F. Integration accumulates sum_{k<n} dt F_k . (v_{k-1/2} + v_{k+1/2}) / 2
  // (node.work); summation by parts makes the two differ by dt/2 (F_n . v_{n-1/2} - F_0 .
  // v_{-1/2}), a term of order omega dt relative to the work (3 % of it for a suddenly loaded
  // block at 120 steps per period) that is added here.
  const double edge = 0.5 * dt * fv.value();
  if (std::isnan(w.energy.initial_total)) w.energy.work_start = edge;
  double viscous = 0.0;
  if (!w.elements.dissipated.empty()) {
    const auto& d = w.elements.dissipated;
    viscous = block_sum<1>(d.size(), [&](std::size_t b, std::size_t e, ExactSums<1>& s) {
      for (std::size_t k = b; k < e; ++k) s[0].add(d[k]);
    })[0].value();
  }
  auto& en = w.energy;
  en.kinetic = ke.value();
  en.strain = elements_.empty() ? 0.0 : total_strain_energy(w, elements_);
  en.external_work = external_work.value() + edge - en.work_start;
  en.viscous = viscous;
  en.contact = w.pairs.size() > 0 ? total_contact_energy(w) : 0.0;
  en.friction = w.contact.friction_dissipated;
  en.sampled_step = ctx.step;
  if (std::isnan(en.initial_total)) en.initial_total = en.total();
}

}  // namespace gouge
