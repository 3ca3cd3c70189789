// SPDX-License-Identifier: GPL-3.0-or-later
// World queries: contact-capable elements, whether contact, damping and loads can matter, and
// the largest penalty each material meets.
#include "physics/world_queries.hpp"

#include <algorithm>
#include <cmath>

namespace gouge {

bool needs_contact(const World& w) {
  return w.bodies.size() >= 2 && w.contact_laws.materials > 0 &&
         w.bodies.count(BodyKind::Fixed) < w.bodies.size();
}

std::vector<std::int32_t> contact_capable_elements(const World& w) {
  const auto& el = w.elements;
  std::vector<std::uint8_t> on_boundary(w.nodes.size(), 0);
  for (std::size_t e = 0; e < el.size(); ++e)
    for (int k = 0; k < 3; ++k)
      if ((el.boundary[e] >> k) & 1u)
        on_boundary[static_cast<std::size_t>(el.node[k][e])] =
            on_boundary[static_cast<std::size_t>(el.node[(k + 1) % 3][e])] = 1;
  std::vector<std::int32_t> out;
  for (std::size_t e = 0; e < el.size(); ++e)
    if (on_boundary[static_cast<std::size_t>(el.node[0][e])] ||
        on_boundary[static_cast<std::size_t>(el.node[1][e])] ||
        on_boundary[static_cast<std::size_t>(el.node[2][e])])
      out.push_back(static_cast<std::int32_t>(e));
  return out;
}

bool any_damping(const World& w) {
  for (const auto& r : w.bodies.element_ranges(BodyKind::Deformable))
    for (auto e = r.begin; e < r.end; ++e)
      if (w.elements.eta[e] > 0.0) return true;
  return false;
}

MaterialPenalty largest_penalty_per_material(const World& w) {
  const auto& laws = w.contact_laws;
  MaterialPenalty out;
  out.penalty.assign(w.materials.size(), 0.0);
  out.partner.resize(w.materials.size());
  if (laws.materials == 0) return out;
  for (std::size_t i = 0; i < w.bodies.size(); ++i)
    for (std::size_t j = 0; j < w.bodies.size(); ++j) {
      if (i == j || w.bodies.kind[i] == BodyKind::Fixed) continue;
      const MaterialId a = w.bodies.material[i], o = w.bodies.material[j];
      const double pen = laws.penalty[laws.index(a, o)];
      if (pen > out.penalty[a.index()]) out.penalty[a.index()] = pen, out.partner[a.index()] = w.materials[o].name;
    }
  return out;
}

std::vector<double> largest_tangential_stiffness_per_material(const World& w) {
  const auto& laws = w.contact_laws;
  std::vector<double> out(w.materials.size(), 0.0);
  if (laws.materials == 0) return out;
  for (std::size_t i = 0; i < w.bodies.size(); ++i)
    for (std::size_t j = 0; j < w.bodies.size(); ++j) {
      if (i == j || w.bodies.kind[i] == BodyKind::Fixed) continue;
      const MaterialId a = w.bodies.material[i], o = w.bodies.material[j];
      const std::size_t law = laws.index(a, o);
      if (!(laws.mu[law] > 0.0)) continue;
      out[a.index()] = std::max(out[a.index()], laws.tangential_stiffness[law]);
    }
  return out;
}

BoundaryEdgeSums boundary_edges_per_material(const World& w) {
  BoundaryEdgeSums out;
  out.length.assign(w.materials.size(), 0.0);
  out.count.assign(w.materials.size(), 0);
  const auto& el = w.elements;
  const auto& p = w.nodes.reference;
  for (std::size_t e = 0; e < el.size(); ++e)
    for (int k = 0; k < 3; ++k) {
      if (!((el.boundary[e] >> k) & 1u)) continue;
      const auto i = el.node[k][e], j = el.node[(k + 1) % 3][e];
      const std::size_t m = el.material[e].index();
      out.length[m] += std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
      ++out.count[m];
    }
  return out;
}

}  // namespace gouge
