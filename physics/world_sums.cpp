// SPDX-License-Identifier: GPL-3.0-or-later
// Whole-world stress and energy sums (exact, so bitwise the same for any thread count or split).
#include "physics/world_sums.hpp"

#include "physics/block_reduce.hpp"
#include "physics/chunks.hpp"
#include "physics/contact_energy.hpp"
#include "physics/gather.hpp"

namespace gouge {

cst::Stress element_stress(const World& w, ElementId id) {
  const auto& el = w.elements;
  const std::size_t e = id.index();
  const cst::Tri x = triangle_at(w.nodes.position, el.node[0][e], el.node[1][e], el.node[2][e]);
  const cst::Inv2 r{el.inv_f0_a[e], el.inv_f0_b[e], el.inv_f0_c[e], el.inv_f0_d[e]};
  const cst::Gradient g = cst::deformation_gradient(x, r);
  cst::Stress s = cst::elastic_stress(g, el.mu[e], el.lambda[e]);
  if (el.eta[e] > 0.0) {
    const cst::Tri v =
        triangle_at(w.nodes.velocity, el.node[0][e], el.node[1][e], el.node[2][e]);
    const cst::Stress d = cst::rate_of_deformation(x, v);
    s.xx += el.eta[e] * d.xx;
    s.yy += el.eta[e] * d.yy;
    s.xy += el.eta[e] * d.xy;
  }
  return s;
}

double total_strain_energy(const World& w, const std::vector<IndexRange>& given) {
  const auto& el = w.elements;
  const auto ranges =
      given.empty() ? std::vector<IndexRange>{{0, static_cast<std::int32_t>(el.size())}} : given;
  return chunk_sum<1>(chunk_ranges(ranges, kBlock), [&](std::size_t begin, std::size_t end, ExactSums<1>& sum) {
    for (std::size_t e = begin; e < end; ++e) {
      const cst::Tri x =
          triangle_at(w.nodes.position, el.node[0][e], el.node[1][e], el.node[2][e]);
      const cst::Inv2 r{el.inv_f0_a[e], el.inv_f0_b[e], el.inv_f0_c[e], el.inv_f0_d[e]};
      const cst::Gradient g = cst::deformation_gradient(x, r);
      if (g.j > 0.0) sum[0].add(el.area0[e] * cst::strain_energy_density(g, el.mu[e], el.lambda[e]));
    }
  })[0].value();
}

double total_contact_energy(const World& w) {
  // The tangential springs exist only where friction runs (effects.friction off keeps no slip
  // state, whatever the laws' coefficients say).
  const bool springs = w.contact.keeps_slip;
  return block_sum<1>(w.pairs.size(), [&](std::size_t begin, std::size_t end, ExactSums<1>& sum) {
    contact::PairInput in{};
    for (std::size_t p = begin; p < end; ++p) {
      load_pair(w, p, in);
      sum[0].add(contact::pair_energy(in.a, in.b, in.penalty));
      if (springs && in.mu > 0.0 && in.tangential_stiffness > 0.0)
        sum[0].add(contact::tangential_energy(w.pairs.slip[p].data(), in.tangential_stiffness));
    }
  })[0].value();
}

}  // namespace gouge
