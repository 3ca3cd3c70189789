// SPDX-License-Identifier: GPL-3.0-or-later
// CSR node-to-element adjacency by counting sort: linear in the number of triangles.
#include "components/adjacency.hpp"

namespace gouge {

NodeElementAdjacency build_adjacency(const ElementStore& elements, std::size_t node_count,
                                     const std::vector<IndexRange>& given) {
  const std::vector<IndexRange> ranges =
      given.empty() ? std::vector<IndexRange>{{0, static_cast<std::int32_t>(elements.size())}} : given;
  NodeElementAdjacency adj;
  adj.offset.assign(node_count + 1, 0);
  for (const auto& r : ranges)
    for (auto e = r.begin; e < r.end; ++e)
      for (int k = 0; k < 3; ++k) ++adj.offset[static_cast<std::size_t>(elements.node[k][e]) + 1];
  for (std::size_t i = 0; i < node_count; ++i) adj.offset[i + 1] += adj.offset[i];
  adj.slot.assign(static_cast<std::size_t>(adj.offset[node_count]), -1);
  std::vector<std::int32_t> cursor(adj.offset.begin(), adj.offset.end() - 1);
  std::int32_t local = 0;  // the element's position in the ranges
  for (const auto& r : ranges)
    for (auto e = r.begin; e < r.end; ++e, ++local)
      for (int k = 0; k < 3; ++k) {
        const auto n = static_cast<std::size_t>(elements.node[k][e]);
        adj.slot[static_cast<std::size_t>(cursor[n]++)] = 3 * local + k;
      }
  return adj;
}

}  // namespace gouge
