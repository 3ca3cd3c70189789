// SPDX-License-Identifier: GPL-3.0-or-later
// Morton-order renumbering of triangles and first-touch renumbering of nodes.
#include "engine/mesh/mesh_order.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace gouge {

namespace {

std::uint64_t spread_bits(std::uint32_t v) {  // interleave zeros between the 32 bits of v
  std::uint64_t x = v;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
  x = (x | (x << 8)) & 0x00FF00FF00FF00FFull;
  x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0Full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  x = (x | (x << 1)) & 0x5555555555555555ull;
  return x;
}

}  // namespace

void reorder_for_locality(MeshData& m) {
  const std::size_t nt = m.tri.size(), nn = m.x.size();
  if (nt == 0) return;
  const auto [xmin, xmax] = std::minmax_element(m.x.begin(), m.x.end());
  const auto [ymin, ymax] = std::minmax_element(m.y.begin(), m.y.end());
  const double span = std::max(*xmax - *xmin, *ymax - *ymin);
  const double scale = span > 0 ? 65535.0 / span : 0.0;
  std::vector<std::uint64_t> key(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tr = m.tri[t];
    const double cx = (m.x[tr[0]] + m.x[tr[1]] + m.x[tr[2]]) / 3.0 - *xmin;
    const double cy = (m.y[tr[0]] + m.y[tr[1]] + m.y[tr[2]]) / 3.0 - *ymin;
    key[t] = spread_bits(static_cast<std::uint32_t>(cx * scale)) |
             (spread_bits(static_cast<std::uint32_t>(cy * scale)) << 1);
  }
  std::vector<std::size_t> order(nt);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  std::vector<std::int32_t> new_id(nn, -1);
  std::int32_t next = 0;
  std::vector<std::array<std::int32_t, 3>> tri(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      auto& id = new_id[static_cast<std::size_t>(m.tri[order[t]][k])];
      if (id < 0) id = next++;
      tri[t][k] = id;
    }
  }
  for (auto& id : new_id)
    if (id < 0) id = next++;  // nodes used by no triangle keep a place at the end
  std::vector<double> x(nn), y(nn);
  for (std::size_t i = 0; i < nn; ++i) {
    x[static_cast<std::size_t>(new_id[i])] = m.x[i];
    y[static_cast<std::size_t>(new_id[i])] = m.y[i];
  }
  m.x = std::move(x);
  m.y = std::move(y);
  m.tri = std::move(tri);
  for (auto& [name, edges] : m.edge_sets)
    for (auto& e : edges) e = {new_id[static_cast<std::size_t>(e[0])], new_id[static_cast<std::size_t>(e[1])]};
  for (auto& [name, nodes] : m.node_sets) {
    for (auto& n : nodes) n = new_id[static_cast<std::size_t>(n)];
    std::sort(nodes.begin(), nodes.end());
  }
}

}  // namespace gouge
