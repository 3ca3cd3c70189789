// SPDX-License-Identifier: GPL-3.0-or-later
// The world query of initial_overlap.hpp: bodies that start inside each other.
#include "physics/initial_overlap.hpp"

#include <numeric>
#include <vector>

#include "physics/grid_search.hpp"

namespace gouge {

ElementOverlap first_body_overlap(const World& w) {
  const auto& el = w.elements;
  const auto& p = w.nodes.position;
  // Search ids as the contact search's: all fixed bodies share one, so never pair.
  std::int32_t fixed_id = -1;
  for (std::size_t b = 0; b < w.bodies.size() && fixed_id < 0; ++b)
    if (w.bodies.kind[b] == BodyKind::Fixed) fixed_id = static_cast<std::int32_t>(b);
  std::vector<std::int32_t> body(el.size()), all(el.size());
  for (std::size_t e = 0; e < el.size(); ++e)
    body[e] = w.bodies.kind[el.body[e].index()] == BodyKind::Fixed ? fixed_id : el.body[e].value;
  std::iota(all.begin(), all.end(), 0);
  SearchInput in{p.x, p.y, el.node[0], el.node[1], el.node[2], body, all, 0.0};
  SearchScratch scratch;
  std::vector<CandidatePair> pairs;
  find_pairs(in, scratch, pairs);
  const auto tri = [&](std::int32_t e) {
    contact::Tri t{};
    for (int k = 0; k < 3; ++k) {
      const auto n = el.node[k][static_cast<std::size_t>(e)];
      t.p[k] = {p.x[n], p.y[n]};
    }
    return t;
  };
  for (const auto& [a, b] : pairs)
    if (const double area = significant_overlap(tri(a), tri(b)); area > 0) return {a, b, area};
  return {};
}

}  // namespace gouge
