// SPDX-License-Identifier: GPL-3.0-or-later
// InternalForce: element pass (stress, slots, inversion guard), then node gather pass.
#include "systems/internal_force/internal_force.hpp"

#include "components/resources.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "components/adjacency.hpp"
#include "physics/chunks.hpp"
#include "physics/gather.hpp"

namespace gouge {

namespace {

// Elements [begin, end) write their slots from 3 * slot0 on.
template <bool kDamped, bool kTrackDissipation>
void element_pass(World& w, std::size_t begin, std::size_t end, std::size_t slot0, double dt) {
  auto& el = w.elements;
  const auto& pos = w.nodes.position;
  const auto& vel = w.nodes.velocity;
  const std::int32_t* n0 = el.node[0].data();
  const std::int32_t* n1 = el.node[1].data();
  const std::int32_t* n2 = el.node[2].data();
  double* sfx = el.slot_fx.data();
  double* sfy = el.slot_fy.data();
  for (std::size_t e = begin; e < end; ++e) {
    const std::size_t q = 3 * (slot0 + (e - begin));  // this element's first slot
    const cst::Tri x = triangle_at(pos, n0[e], n1[e], n2[e]);
    const cst::Inv2 r{el.inv_f0_a[e], el.inv_f0_b[e], el.inv_f0_c[e], el.inv_f0_d[e]};
    const cst::Gradient g = cst::deformation_gradient(x, r);
    if (!(g.j > 0.0)) {
      w.guard.note_element(static_cast<std::int64_t>(e));
      for (int k = 0; k < 3; ++k) sfx[q + k] = sfy[q + k] = 0.0;
      continue;
    }
    cst::Stress s = cst::elastic_stress(g, el.mu[e], el.lambda[e]);
    if constexpr (kDamped) {
      const cst::Tri v = triangle_at(vel, n0[e], n1[e], n2[e]);
      const cst::Stress d = cst::rate_of_deformation(x, v);
      const double eta = el.eta[e];
      s.xx += eta * d.xx;
      s.yy += eta * d.yy;
      s.xy += eta * d.xy;
      if constexpr (kTrackDissipation)
        el.dissipated[e] += dt * cst::viscous_power_density(d, eta) * g.j * el.area0[e];
    }
    const cst::NodalForces f = cst::nodal_forces(x, s);
    sfx[q] = f.fx0;
    sfy[q] = f.fy0;
    sfx[q + 1] = f.fx1;
    sfy[q + 1] = f.fy1;
    sfx[q + 2] = f.fx2;
    sfy[q + 2] = f.fy2;
  }
}

}  // namespace

InternalForce::InternalForce(World& world, bool damped, bool track_dissipation)
    : world_(world), damped_(damped), track_dissipation_(track_dissipation && damped) {
  World& w = world_;
  const auto elements = w.bodies.element_ranges(BodyKind::Deformable);
  std::int32_t slot = 0;
  for (const auto& c : chunk_ranges(elements, kBlock / 4)) {
    element_chunks_.push_back({c.begin, c.end, slot});
    slot += c.end - c.begin;
  }
  count_ = static_cast<std::size_t>(slot);
  node_chunks_ = chunk_ranges(w.bodies.node_ranges(BodyKind::Deformable), kBlock);
  w.nodes.channel(ForceChannel::Internal).resize(w.nodes.size());
  w.elements.slot_fx.assign(3 * count_, 0.0);
  w.elements.slot_fy.assign(3 * count_, 0.0);
  w.adjacency = build_adjacency(w.elements, w.nodes.size(), elements);
  if (track_dissipation_) w.elements.dissipated.assign(w.elements.size(), 0.0);
}

Access InternalForce::access() const {
  Access a;
  a.reads = {res::node_position, res::element_topology, res::element_reference, res::node_adjacency};
  if (damped_) a.reads.push_back(res::node_velocity);
  a.writes = {res::element_force_slots, res::node_force_internal};
  if (track_dissipation_) a.writes.push_back(res::element_dissipated);
  return a;
}

void InternalForce::run(const StepContext& ctx) {
  World& w = world_;
  tbb::parallel_for(std::size_t{0}, element_chunks_.size(), [&](std::size_t k) {
    const Chunk& c = element_chunks_[k];
    const auto b = static_cast<std::size_t>(c.begin), e = static_cast<std::size_t>(c.end);
    const auto s0 = static_cast<std::size_t>(c.slot0);
    if (!damped_)
      element_pass<false, false>(w, b, e, s0, ctx.dt);
    else if (!track_dissipation_)
      element_pass<true, false>(w, b, e, s0, ctx.dt);
    else
      element_pass<true, true>(w, b, e, s0, ctx.dt);
  });
  auto& f = w.nodes.channel(ForceChannel::Internal);
  const auto& adj = w.adjacency;
  const double* sx = w.elements.slot_fx.data();
  const double* sy = w.elements.slot_fy.data();
  tbb::parallel_for(std::size_t{0}, node_chunks_.size(), [&](std::size_t k) {
    for (auto i = node_chunks_[k].begin; i < node_chunks_[k].end; ++i) {
      const auto [fx, fy] = gather_slots(adj, sx, sy, static_cast<std::size_t>(i));
      f.x[i] = fx;
      f.y[i] = fy;
    }
  });
}

}  // namespace gouge
