// Meshing through Gmsh's C++ API (session in gmsh_session.cpp): the built-in shapes (with the
// fault model's toothed plates), .msh reading (behind a screening pass that keeps malformed
// files away from Gmsh 4.8's readers), and the mesh checks and transforms declared in mesh.hpp.
#include "engine/mesh/mesh.hpp"

#include <gmsh.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <new>
#include <numbers>
#include <sstream>
#include <string_view>
#include <utility>

#include "engine/errors.hpp"
#include "engine/mesh/gmsh_detail.hpp"
#include "engine/mesh/msh_screen.hpp"

namespace gouge {
using namespace detail;
namespace {

namespace fs = std::filesystem;

// Built-in shapes refuse element sizes that would give more triangles than this.
constexpr double kMaxShapeTriangles = 2e7;
// Triangles with area at or below this times (bounding box size)^2 count as degenerate.
constexpr double kDegenerateArea = 1e-12;

// A private temporary directory holding one file, removed with the object.
class PrivateFile {
 public:
  PrivateFile(const std::string& content, const std::string& origin) {
    std::string templ = (fs::temp_directory_path() / "gouge-msh-XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr)
      throw std::runtime_error(origin + ": cannot create a temporary directory");
    dir_ = templ;
    file_ = dir_ / "mesh.msh";
    std::ofstream out(file_, std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      remove();
      throw std::runtime_error(origin + ": cannot write a temporary copy in " + dir_.string());
    }
  }
  ~PrivateFile() { remove(); }
  PrivateFile(const PrivateFile&) = delete;
  PrivateFile& operator=(const PrivateFile&) = delete;
  std::string path() const { return file_.string(); }

 private:
  void remove() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_, file_;
};

std::string read_file_bytes(const std::string& path, const std::string& origin) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw InputError(origin + ": cannot access the file: " + ec.message());
  if (!fs::exists(st)) throw InputError(origin + ": file not found");
  if (fs::is_directory(st)) throw InputError(origin + ": is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(origin + ": cannot open the file for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(origin + ": error while reading the file");
  return bytes;
}

// ---------------------------------------------------------------------------------------------
// From Gmsh's current model to MeshData

double signed_area2(const MeshData& m, std::int32_t a, std::int32_t b, std::int32_t c) {
  return (m.x[b] - m.x[a]) * (m.y[c] - m.y[a]) - (m.x[c] - m.x[a]) * (m.y[b] - m.y[a]);
}

double bbox_size(const MeshData& m) {
  if (m.x.empty()) return 0;
  const auto [x0, x1] = std::minmax_element(m.x.begin(), m.x.end());
  const auto [y0, y1] = std::minmax_element(m.y.begin(), m.y.end());
  return std::max(*x1 - *x0, *y1 - *y0);
}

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

// Reads the current Gmsh model's 3-node triangles, nodes and physical groups.
MeshData extract_model(const std::string& origin) {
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
        throw InputError(origin + ": node " + std::to_string(node_tags[i]) +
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
      throw InputError(origin + ": a triangle uses node " + std::to_string(tag) +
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
      msg << origin << ": triangle element " << tri_tags[e] << " (nodes " << tri_nodes[3 * e]
          << ' ' << tri_nodes[3 * e + 1] << ' ' << tri_nodes[3 * e + 2]
          << ") is degenerate (area " << 0.5 * std::abs(a2) << ")";
      throw InputError(msg.str());
    }
    if (a2 < 0) std::swap(t[1], t[2]);
    m.tri[e] = t;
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

std::string shape_origin(const char* shape,
                         std::initializer_list<std::pair<const char*, double>> args) {
  std::ostringstream o;
  o.precision(17);
  o << shape << '(';
  bool first = true;
  for (const auto& [name, v] : args) {
    o << (first ? "" : ", ") << name << '=' << v;
    first = false;
  }
  o << ')';
  return o.str();
}

void check_shape_size(const std::string& origin, double area, double element_size) {
  if (!(std::isfinite(element_size) && element_size > 0))
    throw InputError(origin + ": element size must be positive and finite");
  const double estimate = 2.31 * area / (element_size * element_size);
  if (!(estimate <= kMaxShapeTriangles)) {
    std::ostringstream msg;
    msg << origin << ": element size too small: about " << estimate << " triangles (limit "
        << kMaxShapeTriangles << ")";
    throw InputError(msg.str());
  }
}

// Meshes the current model's surfaces in 2D with target size `size` and reads the result.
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

}  // namespace

MeshData mesh_rectangle(double x0, double y0, double w, double h, double element_size) {
  const std::string origin = shape_origin(
      "mesh_rectangle", {{"x0", x0}, {"y0", y0}, {"w", w}, {"h", h}, {"size", element_size}});
  if (!(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(w) && std::isfinite(h)))
    throw InputError(origin + ": corner and sides must be finite");
  if (!(w > 0 && h > 0)) throw InputError(origin + ": width and height must be positive");
  check_shape_size(origin, w * h, element_size);
  ensure_gmsh();
  const NumericLocaleC locale;
  const FinalizeOnExit clear;
  gmsh_call(origin, [&] {
    gmsh::clear();
    gmsh::model::add("gouge_rectangle");
    namespace geo = gmsh::model::geo;
    const int p1 = geo::addPoint(x0, y0, 0, element_size);
    const int p2 = geo::addPoint(x0 + w, y0, 0, element_size);
    const int p3 = geo::addPoint(x0 + w, y0 + h, 0, element_size);
    const int p4 = geo::addPoint(x0, y0 + h, 0, element_size);
    const int bottom = geo::addLine(p1, p2);
    const int right = geo::addLine(p2, p3);
    const int top = geo::addLine(p3, p4);
    const int left = geo::addLine(p4, p1);
    const int loop = geo::addCurveLoop({bottom, right, top, left});
    geo::addPlaneSurface({loop});
    geo::synchronize();
    const std::pair<const char*, int> sides[] = {
        {"bottom", bottom}, {"right", right}, {"top", top}, {"left", left}};
    for (const auto& [name, line] : sides) {
      const int group = gmsh::model::addPhysicalGroup(1, {line});
      gmsh::model::setPhysicalName(1, group, name);
    }
  });
  return generate_and_extract(origin, element_size);
}

MeshData mesh_disk(double cx, double cy, double r, double element_size) {
  const std::string origin =
      shape_origin("mesh_disk", {{"cx", cx}, {"cy", cy}, {"r", r}, {"size", element_size}});
  if (!(std::isfinite(cx) && std::isfinite(cy) && std::isfinite(r)))
    throw InputError(origin + ": centre and radius must be finite");
  if (!(r > 0)) throw InputError(origin + ": radius must be positive");
  check_shape_size(origin, std::numbers::pi * r * r, element_size);
  ensure_gmsh();
  const NumericLocaleC locale;
  const FinalizeOnExit clear;
  gmsh_call(origin, [&] {
    gmsh::clear();
    gmsh::model::add("gouge_disk");
    namespace geo = gmsh::model::geo;
    const int c = geo::addPoint(cx, cy, 0, element_size);
    const int e = geo::addPoint(cx + r, cy, 0, element_size);
    const int n = geo::addPoint(cx, cy + r, 0, element_size);
    const int w = geo::addPoint(cx - r, cy, 0, element_size);
    const int s = geo::addPoint(cx, cy - r, 0, element_size);
    const int loop = geo::addCurveLoop({geo::addCircleArc(e, c, n), geo::addCircleArc(n, c, w),
                                        geo::addCircleArc(w, c, s), geo::addCircleArc(s, c, e)});
    geo::addPlaneSurface({loop});
    geo::synchronize();
  });
  return generate_and_extract(origin, element_size);
}

MeshData mesh_half_disk(double cx, double cy, double r, double element_size) {
  const std::string origin =
      shape_origin("mesh_half_disk", {{"cx", cx}, {"cy", cy}, {"r", r}, {"size", element_size}});
  if (!(std::isfinite(cx) && std::isfinite(cy) && std::isfinite(r)))
    throw InputError(origin + ": centre and radius must be finite");
  if (!(r > 0)) throw InputError(origin + ": radius must be positive");
  check_shape_size(origin, 0.5 * std::numbers::pi * r * r, element_size);
  ensure_gmsh();
  const NumericLocaleC locale;
  const FinalizeOnExit clear;
  gmsh_call(origin, [&] {
    gmsh::clear();
    gmsh::model::add("gouge_half_disk");
    namespace geo = gmsh::model::geo;
    const int c = geo::addPoint(cx, cy, 0, element_size);
    const int s = geo::addPoint(cx, cy - r, 0, element_size);
    const int e = geo::addPoint(cx + r, cy, 0, element_size);
    const int n = geo::addPoint(cx, cy + r, 0, element_size);
    const int loop = geo::addCurveLoop({geo::addCircleArc(s, c, e), geo::addCircleArc(e, c, n),
                                        geo::addLine(n, c), geo::addLine(c, s)});
    geo::addPlaneSurface({loop});
    geo::synchronize();
  });
  return generate_and_extract(origin, element_size);
}

MeshData read_msh(const std::string& path) {
  const std::string origin = "mesh file '" + path + "'";
  ensure_gmsh();
  const NumericLocaleC locale;
  const std::string bytes = read_file_bytes(path, origin);
  const std::string screened = screen_msh(bytes, origin);
  const PrivateFile copy(screened, origin);
  const FinalizeOnExit clear;
  MeshData m;
  gmsh_call(
      origin,
      [&] {
        gmsh::clear();
        gmsh::merge(copy.path());
        m = extract_model(origin);
      },
      copy.path(), path);
  return m;
}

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
    const auto& [a, b, c] = m.tri[t];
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

// ---------------------------------------------------------------------------------------------
// Toothed plates of the sheared granular fault model (paper section 2.2, Figure 1a)

namespace {

// Leaves the element size to the background field (and Mesh.MeshSizeMax) alone: switches off
// the sizes taken from points, from curvature and extended from the boundary, and puts the
// previous values back when leaving (the other shapes size by their points).
class FieldSizingOnly {
 public:
  FieldSizingOnly() {
    for (const char* name : kNames) {
      double v = 0;
      try {
        gmsh::option::getNumber(name, v);
      } catch (...) {
        throw std::runtime_error(std::string("Gmsh: cannot read option ") + name);
      }
      saved_.emplace_back(name, v);
    }
    try {
      for (const char* name : kNames) set_option(name, 0);
    } catch (...) {
      restore();
      throw;
    }
  }
  ~FieldSizingOnly() { restore(); }
  FieldSizingOnly(const FieldSizingOnly&) = delete;
  FieldSizingOnly& operator=(const FieldSizingOnly&) = delete;

 private:
  static constexpr const char* kNames[] = {"Mesh.MeshSizeExtendFromBoundary",
                                           "Mesh.MeshSizeFromPoints",
                                           "Mesh.MeshSizeFromCurvature"};

  void restore() noexcept {
    for (const auto& [name, v] : saved_) {
      try {
        gmsh::option::setNumber(name, v);
      } catch (...) {
        spdlog::debug("Gmsh: cannot restore option {}", name);
      }
    }
  }

  std::vector<std::pair<const char*, double>> saved_;
};

std::string number_text(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

void require_positive(const std::string& origin, const char* name, double v) {
  if (!(std::isfinite(v) && v > 0))
    throw InputError(origin + ": " + name + " must be positive and finite (got " +
                     number_text(v) + ")");
}

void require_non_negative(const std::string& origin, const char* name, double v) {
  if (!(std::isfinite(v) && v >= 0))
    throw InputError(origin + ": " + name + " must be zero or positive and finite (got " +
                     number_text(v) + ")");
}

// A plate with more teeth than this is refused (the paper's plate has 237).
constexpr double kMaxTeeth = 1e6;

}  // namespace

MeshData mesh_toothed_plate(const ToothedPlateSpec& p) {
  const std::string origin = shape_origin(
      "mesh_toothed_plate",
      {{"x0", p.x0}, {"width", p.width}, {"y_base", p.y_base}, {"height", p.height},
       {"teeth_up", p.teeth_up ? 1.0 : 0.0}, {"tooth_diameter", p.tooth_diameter},
       {"tooth_gap", p.tooth_gap}, {"tooth_margin", p.tooth_margin},
       {"size_teeth", p.size_teeth}, {"size_far", p.size_far}, {"grading", p.grading}});
  if (!std::isfinite(p.x0)) throw InputError(origin + ": x0 must be finite");
  if (!std::isfinite(p.y_base)) throw InputError(origin + ": y_base must be finite");
  require_positive(origin, "width", p.width);
  require_positive(origin, "height", p.height);
  require_positive(origin, "tooth_diameter", p.tooth_diameter);
  require_non_negative(origin, "tooth_gap", p.tooth_gap);
  require_non_negative(origin, "tooth_margin", p.tooth_margin);
  require_positive(origin, "size_teeth", p.size_teeth);
  require_positive(origin, "size_far", p.size_far);
  require_positive(origin, "grading", p.grading);

  // Teeth of diameter d, gap g: a row of n teeth is n d + (n - 1) g long and must fit in
  // width - 2 margin, so n = floor((width - 2 margin + g) / (d + g)); the row is centred.
  const double d = p.tooth_diameter, r = 0.5 * d, gap = p.tooth_gap;
  const double pitch = d + gap;
  const double room = p.width - 2 * p.tooth_margin;
  const double fit = std::floor((room + gap) / pitch + 1e-9);
  if (!(fit >= 1))
    throw InputError(origin + ": teeth wider than the plate: width - 2 tooth_margin = " +
                     number_text(room) + " m fits no tooth of tooth_diameter " +
                     number_text(d) + " m");
  if (!(fit <= kMaxTeeth))
    throw InputError(origin + ": " + number_text(fit) + " teeth (more than " +
                     number_text(kMaxTeeth) +
                     "): tooth_diameter + tooth_gap is too small for the width");
  const int n = static_cast<int>(fit);

  // Rough triangle count, as an area meshed at size_teeth: the fine band and the teeth, the
  // graded band (integral of 1/size^2 across it) and the rest at size_far.
  const double st = p.size_teeth, sf = p.size_far;
  const double fine = std::min(r, p.height);
  const double graded = std::min(p.grading, p.height - fine);
  const double equivalent_area = p.width * fine + n * std::numbers::pi * d * d / 8 +
                                 p.width * graded * st / sf +
                                 p.width * p.height * (st / sf) * (st / sf) + 4.0 * n * st * st;
  check_shape_size(origin, equivalent_area, st);

  ensure_gmsh();
  const NumericLocaleC locale;
  const FinalizeOnExit clear;
  const FieldSizingOnly sizing;
  std::vector<std::array<double, 2>> centres_xy;
  gmsh_call(origin, [&] {
    gmsh::clear();
    gmsh::model::add("gouge_toothed_plate");
    namespace geo = gmsh::model::geo;
    namespace field = gmsh::model::mesh::field;
    const double x1 = p.x0 + p.width;
    const double edge_y = p.teeth_up ? p.y_base + p.height : p.y_base;
    const double outer_y = p.teeth_up ? p.y_base : p.y_base + p.height;
    const double out = p.teeth_up ? 1.0 : -1.0;  // direction in which the teeth protrude
    const double eps = 1e-9 * pitch;              // closer points along the edge are one point

    // The tooth row in increasing x, every curve oriented towards +x. Straight pieces are cut
    // to at most one pitch so that the Distance field samples all curves equally densely.
    std::vector<int> row, centres;
    auto straight = [&](int a, double xa, int b, double xb) {
      const int pieces = std::max(1, static_cast<int>(std::ceil((xb - xa) / pitch - 1e-9)));
      int prev = a;
      for (int k = 1; k <= pieces; ++k) {
        const int q = k == pieces ? b : geo::addPoint(xa + (xb - xa) * k / pieces, edge_y, 0);
        row.push_back(geo::addLine(prev, q));
        prev = q;
      }
    };
    const int left_corner = geo::addPoint(p.x0, edge_y, 0);
    int prev = left_corner;
    double prev_x = p.x0;
    for (int i = 0; i < n; ++i) {
      const double c = p.x0 + 0.5 * p.width + (i - 0.5 * (n - 1)) * pitch;
      int start = prev;
      if (c - r - prev_x > eps) {
        start = geo::addPoint(c - r, edge_y, 0);
        straight(prev, prev_x, start, c - r);
      }
      const int centre = geo::addPoint(c, edge_y, 0);
      const int apex = geo::addPoint(c, edge_y + out * r, 0);
      const double end_x = i == n - 1 && x1 - (c + r) <= eps ? x1 : c + r;
      const int end = geo::addPoint(end_x, edge_y, 0);
      row.push_back(geo::addCircleArc(start, centre, apex));
      row.push_back(geo::addCircleArc(apex, centre, end));
      centres.push_back(centre);
      centres_xy.push_back({c, edge_y});
      prev = end;
      prev_x = end_x;
    }
    int right_corner = prev;
    if (x1 - prev_x > eps) {
      right_corner = geo::addPoint(x1, edge_y, 0);
      straight(prev, prev_x, right_corner, x1);
    }
    const int left_outer = geo::addPoint(p.x0, outer_y, 0);
    const int right_outer = geo::addPoint(x1, outer_y, 0);
    const int outer = geo::addLine(left_outer, right_outer);
    const int left = geo::addLine(left_corner, left_outer);
    const int right = geo::addLine(right_corner, right_outer);

    // Counter-clockwise: with the teeth on top, outer edge, right end up, the row backwards,
    // left end down; with the teeth below, the row, right end up, outer edge back, left down.
    std::vector<int> loop;
    if (p.teeth_up) {
      loop = {outer, -right};
      for (auto it = row.rbegin(); it != row.rend(); ++it) loop.push_back(-*it);
      loop.push_back(left);
    } else {
      loop = row;
      loop.insert(loop.end(), {right, -outer, -left});
    }
    const int surface = geo::addPlaneSurface({geo::addCurveLoop(loop)});
    geo::synchronize();
    gmsh::model::mesh::embed(0, centres, 2, surface);

    const std::pair<const char*, std::vector<int>> groups[] = {
        {"teeth", row}, {"outer", {outer}}, {"left", {left}}, {"right", {right}}};
    for (const auto& [name, curves] : groups) {
      const int group = gmsh::model::addPhysicalGroup(1, curves);
      gmsh::model::setPhysicalName(1, group, name);
    }

    // Size field as in scenarios/verification/meshes/hertz_disc.geo: distance to the tooth
    // row, sampled at most size_teeth / 2 apart on every curve (all are at most one pitch
    // long), then size_teeth within d/2 of the row, linear to size_far over `grading`.
    const int samples = std::max(20, static_cast<int>(std::ceil(pitch / (0.5 * st))) + 1);
    const int distance = field::add("Distance");
    field::setNumbers(distance, "CurvesList", std::vector<double>(row.begin(), row.end()));
    field::setNumber(distance, "NumPointsPerCurve", samples);
    const int threshold = field::add("Threshold");
    field::setNumber(threshold, "InField", distance);
    field::setNumber(threshold, "SizeMin", st);
    field::setNumber(threshold, "SizeMax", sf);
    field::setNumber(threshold, "DistMin", r);
    field::setNumber(threshold, "DistMax", r + p.grading);
    field::setAsBackgroundMesh(threshold);
  });
  MeshData m = generate_and_extract(origin, std::max(st, sf));
  m.markers = std::move(centres_xy);
  return m;
}

}  // namespace gouge
