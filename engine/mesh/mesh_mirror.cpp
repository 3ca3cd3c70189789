// SPDX-License-Identifier: GPL-3.0-or-later
// Mirror join of a half mesh: image nodes appended after the originals, axis nodes shared.
#include "engine/mesh/mesh_mirror.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace gouge {

MeshData mirror_about_vertical(const MeshData& half, double cx) {
  const std::size_t n = half.x.size();
  double span = 0;
  for (std::size_t i = 0; i < n; ++i) span = std::max(span, std::fabs(half.x[i] - cx));
  const double tol = 1e-9 * std::max(span, 1e-300);
  MeshData m;
  m.x = half.x;
  m.y = half.y;
  std::vector<std::int32_t> image(n);
  std::vector<bool> on_axis(n);
  for (std::size_t i = 0; i < n; ++i) {
    on_axis[i] = std::fabs(half.x[i] - cx) <= tol;
    if (on_axis[i]) {
      m.x[i] = cx;
      image[i] = static_cast<std::int32_t>(i);
    } else {
      image[i] = static_cast<std::int32_t>(m.x.size());
      m.x.push_back(2 * cx - half.x[i]);
      m.y.push_back(half.y[i]);
    }
  }
  m.tri = half.tri;
  for (const auto& t : half.tri) m.tri.push_back({image[t[0]], image[t[2]], image[t[1]]});
  auto mirrored_name = [](const std::string& s) {
    return s == "left" ? std::string("right") : s == "right" ? std::string("left") : s;
  };
  for (const auto& [name, edges] : half.edge_sets) {
    if (name == "boundary") continue;
    for (const auto& e : edges) {
      if (on_axis[e[0]] && on_axis[e[1]]) continue;
      m.edge_sets[name].push_back(e);
      m.edge_sets[mirrored_name(name)].push_back({image[e[1]], image[e[0]]});
    }
  }
  // Boundary from topology: directed edges whose reverse no triangle uses.
  std::map<std::pair<std::int32_t, std::int32_t>, int> directed;
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) directed[{t[k], t[(k + 1) % 3]}] = 1;
  auto& boundary = m.edge_sets["boundary"];
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k)
      if (!directed.count({t[(k + 1) % 3], t[k]})) boundary.push_back({t[k], t[(k + 1) % 3]});
  for (const auto& [name, edges] : m.edge_sets) {
    auto& nodes = m.node_sets[name];
    for (const auto& e : edges) nodes.insert(nodes.end(), {e[0], e[1]});
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  }
  return m;
}

}  // namespace gouge
