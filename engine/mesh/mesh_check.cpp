// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh checks and transforms declared in mesh.hpp: validate_mesh and translate_rotate.
#include "engine/mesh/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/mesh/gmsh_detail.hpp"
#include "physics/grid_search.hpp"
#include "physics/initial_overlap.hpp"

namespace gouge {
using namespace detail;

namespace detail {

std::optional<std::array<std::size_t, 2>> overlapping_triangles(const MeshData& m) {
  const std::size_t n = m.tri.size();
  if (n < 2) return std::nullopt;
  std::vector<std::int32_t> n0(n), n1(n), n2(n), id(n);
  for (std::size_t t = 0; t < n; ++t) {
    n0[t] = m.tri[t][0];
    n1[t] = m.tri[t][1];
    n2[t] = m.tri[t][2];
  }
  // Every triangle its own "body", so that the search pairs any two whose boxes touch.
  std::iota(id.begin(), id.end(), 0);
  const SearchInput in{m.x, m.y, n0, n1, n2, id, id, 0.0};
  SearchScratch scratch;
  std::vector<CandidatePair> pairs;
  find_pairs(in, scratch, pairs);
  const auto tri = [&](std::int32_t t) {
    contact::Tri out{};
    for (int k = 0; k < 3; ++k) {
      const auto i = static_cast<std::size_t>(m.tri[static_cast<std::size_t>(t)][k]);
      out.p[k] = {m.x[i], m.y[i]};
    }
    return out;
  };
  for (const auto& [a, b] : pairs)
    if (significant_overlap(tri(a), tri(b)) > 0)
      return std::array<std::size_t, 2>{static_cast<std::size_t>(a), static_cast<std::size_t>(b)};
  return std::nullopt;
}

}  // namespace detail

void validate_mesh(const MeshData& m, const std::string& origin) {
  const std::size_t n = m.x.size();
  if (m.y.size() != n)
    throw InputError(origin + ": " + std::to_string(n) + " x but " + std::to_string(m.y.size()) +
                     " y coordinates");
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw InputError(origin + ": too many nodes");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(m.x[i]) || !std::isfinite(m.y[i]))
      throw InputError(origin + ": node " + std::to_string(i) + " has a non-finite coordinate");
  const auto in_range = [n](std::int32_t i) { return i >= 0 && static_cast<std::size_t>(i) < n; };
  const double size = bbox_size(m);
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * m.tri.size());
  for (std::size_t t = 0; t < m.tri.size(); ++t) {
    // Not a structured binding: clang 14 cannot capture one in the lambda below.
    const std::int32_t a = m.tri[t][0], b = m.tri[t][1], c = m.tri[t][2];
    const auto bad = [&](const std::string& what) {
      return InputError(origin + ": triangle " + std::to_string(t) + " (nodes " +
                        std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) +
                        ") " + what);
    };
    if (!in_range(a) || !in_range(b) || !in_range(c))
      throw bad("has a node index out of range 0.." + std::to_string(n));
    if (a == b || b == c || a == c) throw bad("repeats a node");
    const double a2 = signed_area2(m, a, b, c);
    if (!(a2 > 2 * kDegenerateArea * size * size))
      throw bad(a2 < 0 ? "is clockwise" : "has (near) zero area");
    for (int k = 0; k < 3; ++k) {
      const auto p = static_cast<std::uint32_t>(m.tri[t][k]);
      const auto q = static_cast<std::uint32_t>(m.tri[t][(k + 1) % 3]);
      directed.push_back((static_cast<std::uint64_t>(p) << 32) | q);
    }
  }
  std::sort(directed.begin(), directed.end());
  const auto dup = std::adjacent_find(directed.begin(), directed.end());
  if (dup != directed.end())
    throw InputError(origin + ": edge " + std::to_string(*dup >> 32) + "->" +
                     std::to_string(*dup & 0xffffffffu) +
                     " belongs to two triangles (overlapping or duplicated triangles)");
  if (const auto pair = overlapping_triangles(m))
    throw InputError(origin + ": triangles " + std::to_string((*pair)[0]) + " and " +
                     std::to_string((*pair)[1]) + " overlap (triangles may share only edges "
                     "and nodes)");
  for (const auto& [name, edges] : m.edge_sets)
    for (const auto& [a, b] : edges)
      if (!in_range(a) || !in_range(b) || a == b)
        throw InputError(origin + ": edge set '" + name + "' has an invalid edge " +
                         std::to_string(a) + "-" + std::to_string(b));
  for (const auto& [name, nodes] : m.node_sets)
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!in_range(nodes[i]))
        throw InputError(origin + ": node set '" + name + "' has node index " +
                         std::to_string(nodes[i]) + " out of range");
      if (i > 0 && nodes[i] <= nodes[i - 1])
        throw InputError(origin + ": node set '" + name + "' is not sorted and unique");
    }
}

MeshData translate_rotate(MeshData mesh, double dx, double dy, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (std::size_t i = 0; i < mesh.x.size(); ++i) {
    const double x = mesh.x[i], y = mesh.y[i];
    mesh.x[i] = c * x - s * y + dx;
    mesh.y[i] = s * x + c * y + dy;
  }
  for (auto& [x, y] : mesh.markers) {
    const double px = x, py = y;
    x = c * px - s * py + dx;
    y = s * px + c * py + dy;
  }
  return mesh;
}

}  // namespace gouge
