// SPDX-License-Identifier: GPL-3.0-or-later
// From Gmsh's current model to MeshData: triangles, nodes renumbered by tag, named sets.
#include "engine/mesh/gmsh_detail.hpp"

#include <gmsh.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/errors.hpp"
#include "engine/mesh/mesh.hpp"

namespace gouge::detail {
namespace {

std::uint64_t edge_key(std::int32_t a, std::int32_t b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

// Every triangle edge with its direction in that (counter-clockwise) triangle, sorted by
// undirected edge and then triangle.
class EdgeTable {
 public:
  struct Use {
    std::uint64_t key;
    std::int32_t a, b, tri;
  };

  explicit EdgeTable(const std::vector<std::array<std::int32_t, 3>>& tri) {
    uses_.reserve(3 * tri.size());
    for (std::size_t t = 0; t < tri.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const std::int32_t a = tri[t][k], b = tri[t][(k + 1) % 3];
        uses_.push_back({edge_key(a, b), a, b, static_cast<std::int32_t>(t)});
      }
    std::sort(uses_.begin(), uses_.end(), [](const Use& p, const Use& q) {
      return p.key != q.key ? p.key < q.key : p.tri < q.tri;
    });
  }

  // The use of {a, b} by its first triangle, or nullptr if no triangle has that edge.
  const Use* find(std::int32_t a, std::int32_t b) const {
    const std::uint64_t k = edge_key(a, b);
    const auto it = std::lower_bound(uses_.begin(), uses_.end(), k,
                                     [](const Use& u, std::uint64_t key) { return u.key < key; });
    return it != uses_.end() && it->key == k ? &*it : nullptr;
  }

  // Edges used by exactly one triangle, directed as in it, in increasing undirected key.
  std::vector<std::array<std::int32_t, 2>> boundary() const {
    std::vector<std::array<std::int32_t, 2>> out;
    for (std::size_t i = 0; i < uses_.size();) {
      std::size_t j = i + 1;
      while (j < uses_.size() && uses_[j].key == uses_[i].key) ++j;
      if (j == i + 1) out.push_back({uses_[i].a, uses_[i].b});
      i = j;
    }
    return out;
  }

 private:
  std::vector<Use> uses_;
};

std::string element_type_name(int type) {
  try {
    std::string name;
    int dim = 0, order = 0, nodes = 0, primary = 0;
    std::vector<double> local;
    gmsh::model::mesh::getElementProperties(type, name, dim, order, nodes, local, primary);
    return name + " (type " + std::to_string(type) + ")";
  } catch (...) {
    return "type " + std::to_string(type);
  }
}

// Gmsh node tags in increasing order, and a lookup from tag to position.
class TagIndex {
 public:
  explicit TagIndex(std::vector<std::size_t> tags) : tags_(std::move(tags)) {
    std::sort(tags_.begin(), tags_.end());
    tags_.erase(std::unique(tags_.begin(), tags_.end()), tags_.end());
  }
  std::int64_t find(std::size_t tag) const {
    const auto it = std::lower_bound(tags_.begin(), tags_.end(), tag);
    return it != tags_.end() && *it == tag ? it - tags_.begin() : -1;
  }
  const std::vector<std::size_t>& tags() const { return tags_; }

 private:
  std::vector<std::size_t> tags_;
};

void add_physical_groups(MeshData& m, const TagIndex& used, const EdgeTable& edges,
                         const std::string& origin) {
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, -1);
  for (const auto& [dim, tag] : groups) {
    if (dim < 0 || dim > 2) {
      spdlog::warn("{}: physical group of dimension {} (tag {}) ignored", origin, dim, tag);
      continue;
    }
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    if (name.empty()) name = "physical_" + std::to_string(dim) + "_" + std::to_string(tag);
    if (name == "boundary") {
      spdlog::warn("{}: physical group 'boundary' replaced by the computed boundary", origin);
      continue;
    }
    std::vector<std::size_t> node_tags;
    std::vector<double> coord;
    gmsh::model::mesh::getNodesForPhysicalGroup(dim, tag, node_tags, coord);
    auto& nodes = m.node_sets[name];
    std::size_t off_mesh = 0;
    for (std::size_t t : node_tags) {
      const std::int64_t i = used.find(t);
      if (i < 0) ++off_mesh;
      else nodes.push_back(static_cast<std::int32_t>(i));
    }
    if (off_mesh > 0)
      spdlog::warn("{}: {} node(s) of physical group '{}' are on no triangle and are left out",
                   origin, off_mesh, name);
    if (dim != 1) continue;
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(1, tag, entities);
    auto& set = m.edge_sets[name];
    std::size_t skipped = 0;
    for (int e : entities) {
      std::vector<std::size_t> line_tags, line_nodes;
      gmsh::model::mesh::getElementsByType(1, line_tags, line_nodes, e);
      for (std::size_t k = 0; k + 1 < line_nodes.size(); k += 2) {
        const std::int64_t a = used.find(line_nodes[k]), b = used.find(line_nodes[k + 1]);
        const EdgeTable::Use* u =
            a < 0 || b < 0 ? nullptr
                           : edges.find(static_cast<std::int32_t>(a), static_cast<std::int32_t>(b));
        if (u == nullptr) ++skipped;
        else set.push_back({u->a, u->b});
      }
    }
    if (skipped > 0)
      spdlog::warn("{}: {} line(s) of physical curve '{}' are not triangle edges and are left out",
                   origin, skipped, name);
  }
}

}  // namespace

MeshData extract_model(const std::string& origin, const FileTags& tags) {
  std::vector<std::size_t> node_tags;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(node_tags, coord, param, -1, -1, false, false);
  std::vector<int> types;
  gmsh::model::mesh::getElementTypes(types);
  std::vector<std::size_t> tri_tags, tri_nodes;
  gmsh::model::mesh::getElementsByType(2, tri_tags, tri_nodes);

  std::string found, others;
  for (int t : types) {
    found += (found.empty() ? "" : ", ") + element_type_name(t);
    if (t != 1 && t != 2 && t != 15) others += (others.empty() ? "" : ", ") + element_type_name(t);
  }
  if (tri_tags.empty())
    throw InputError(origin + ": no triangles (3-node triangles needed; " +
                     (types.empty() ? std::string("no elements at all") : "found " + found) + ")");
  if (!others.empty()) spdlog::warn("{}: elements ignored: {}", origin, others);
  if (tri_nodes.size() != 3 * tri_tags.size())
    throw InputError(origin + ": Gmsh returned an inconsistent triangle list");

  for (std::size_t i = 0; i < node_tags.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(coord[3 * i + k]))
        throw InputError(origin + ": node " + std::to_string(tags.node_tag(node_tags[i])) +
                         " has a non-finite coordinate");
  std::vector<std::size_t> by_tag(node_tags.size());
  for (std::size_t i = 0; i < by_tag.size(); ++i) by_tag[i] = i;
  std::sort(by_tag.begin(), by_tag.end(),
            [&](std::size_t p, std::size_t q) { return node_tags[p] < node_tags[q]; });

  const TagIndex used(tri_nodes);
  if (used.tags().size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw InputError(origin + ": too many nodes");
  MeshData m;
  m.x.resize(used.tags().size());
  m.y.resize(used.tags().size());
  double zmax = 0;
  for (std::size_t i = 0; i < used.tags().size(); ++i) {
    const std::size_t tag = used.tags()[i];
    const auto it =
        std::lower_bound(by_tag.begin(), by_tag.end(), tag,
                         [&](std::size_t p, std::size_t t) { return node_tags[p] < t; });
    if (it == by_tag.end() || node_tags[*it] != tag)
      throw InputError(origin + ": a triangle uses node " + std::to_string(tags.node_tag(tag)) +
                       ", which is not defined");
    m.x[i] = coord[3 * *it];
    m.y[i] = coord[3 * *it + 1];
    zmax = std::max(zmax, std::abs(coord[3 * *it + 2]));
  }
  const double size = bbox_size(m);
  if (zmax > 1e-9 * size) spdlog::warn("{}: z coordinates (up to {}) ignored", origin, zmax);

  m.tri.resize(tri_tags.size());
  for (std::size_t e = 0; e < tri_tags.size(); ++e) {
    std::array<std::int32_t, 3> t{};
    for (int k = 0; k < 3; ++k) t[k] = static_cast<std::int32_t>(used.find(tri_nodes[3 * e + k]));
    const double a2 = signed_area2(m, t[0], t[1], t[2]);
    if (!(std::abs(a2) > 2 * kDegenerateArea * size * size)) {
      std::ostringstream msg;
      msg.precision(6);
      msg << origin << ": triangle element " << tags.element_tag(tri_tags[e]) << " (nodes "
          << tags.node_tag(tri_nodes[3 * e]) << ' ' << tags.node_tag(tri_nodes[3 * e + 1]) << ' '
          << tags.node_tag(tri_nodes[3 * e + 2]) << ") is degenerate (area "
          << 0.5 * std::abs(a2) << ")";
      throw InputError(msg.str());
    }
    if (a2 < 0) std::swap(t[1], t[2]);  // a clockwise triangle, turned: its overlap is found below
    m.tri[e] = t;
  }
  // Triangles keep Gmsh's order, so index e is element tri_tags[e].
  if (const auto pair = overlapping_triangles(m)) {
    const auto name = [&](std::size_t e) {
      return std::to_string(tags.element_tag(tri_tags[e])) + " (nodes " +
             std::to_string(tags.node_tag(tri_nodes[3 * e])) + " " +
             std::to_string(tags.node_tag(tri_nodes[3 * e + 1])) + " " +
             std::to_string(tags.node_tag(tri_nodes[3 * e + 2])) + ")";
    };
    throw InputError(origin + ": triangle elements " + name((*pair)[0]) + " and " +
                     name((*pair)[1]) +
                     " overlap (duplicated, folded or overlapping triangles; triangles may share "
                     "only edges and nodes)");
  }

  const EdgeTable edges(m.tri);
  add_physical_groups(m, used, edges, origin);
  m.edge_sets["boundary"] = edges.boundary();
  auto& bnodes = m.node_sets["boundary"];
  for (const auto& e : m.edge_sets["boundary"]) bnodes.insert(bnodes.end(), e.begin(), e.end());
  for (auto& [name, set] : m.node_sets) {
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
  }
  validate_mesh(m, origin);
  return m;
}

MeshData generate_and_extract(const std::string& origin, double size) {
  MeshData m;
  gmsh_call(origin, [&] {
    gmsh::option::setNumber("Mesh.MeshSizeMin", 0);
    gmsh::option::setNumber("Mesh.MeshSizeMax", size);
    gmsh::model::mesh::generate(2);
    m = extract_model(origin);
  });
  return m;
}

}  // namespace gouge::detail
