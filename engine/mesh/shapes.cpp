// SPDX-License-Identifier: GPL-3.0-or-later
// The built-in shapes of mesh.hpp (rectangle, disk, half disk), meshed with Gmsh's geo kernel.
#include "engine/mesh/mesh.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/errors.hpp"
#include "engine/mesh/gmsh_detail.hpp"

namespace gouge {
namespace detail {
namespace {

// Built-in shapes refuse element sizes that would give more triangles than this.
constexpr double kMaxShapeTriangles = 2e7;

}  // namespace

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

}  // namespace detail

using namespace detail;
namespace {

// Meshes, at target size element_size, the model `model` that `build` makes with Gmsh's geo
// kernel (its points, curves and surface, geo::synchronize, then any physical groups), in a
// Gmsh session of its own with the C numeric locale.
template <class Build>
MeshData mesh_geo(const std::string& origin, const char* model, double element_size,
                  Build&& build) {
  ensure_gmsh();
  const NumericLocaleC locale;
  const FinalizeOnExit clear;
  gmsh_call(origin, [&] {
    gmsh::clear();
    gmsh::model::add(model);
    build();
  });
  return generate_and_extract(origin, element_size);
}

// The origin of a disk shape's messages, after checking its centre and radius and the element
// size for `fraction` (1 or 0.5) of the disk's area.
std::string checked_disk(const char* shape, double cx, double cy, double r, double element_size,
                         double fraction) {
  const std::string origin =
      shape_origin(shape, {{"cx", cx}, {"cy", cy}, {"r", r}, {"size", element_size}});
  if (!(std::isfinite(cx) && std::isfinite(cy) && std::isfinite(r)))
    throw InputError(origin + ": centre and radius must be finite");
  if (!(r > 0)) throw InputError(origin + ": radius must be positive");
  check_shape_size(origin, fraction * std::numbers::pi * r * r, element_size);
  return origin;
}

// The point at `angle` (radians from +x) on the circle.
std::pair<double, double> arc_point(double cx, double cy, double r, double angle) {
  return {cx + r * std::cos(angle), cy + r * std::sin(angle)};
}

// Corner k of the regular n-gon inscribed in the circle, corner 0 at (cx + r, cy).
std::pair<double, double> circle_point(double cx, double cy, double r, int k, int n) {
  return arc_point(cx, cy, r, 2 * std::numbers::pi * static_cast<double>(k) / n);
}

// An edge count of `length / element_size`, rounded, at least `least`; capped far above
// anything check_shape_size lets through.
int even_edges(double length, double element_size, int least) {
  const double n = std::round(length / element_size);
  return n < least ? least : static_cast<int>(std::min(n, 1e8));
}

// Gmsh's 2D algorithms (Mesh.Algorithm).
constexpr int kMeshAdapt = 1, kDelaunay = 5, kFrontalDelaunay = 6;
// Disks of at most this many boundary edges (about 4,000 triangles) choose among them.
constexpr int kMaxEdgesForChoice = 200;

// The smallest altitude of the mesh's triangles: twice the area over the longest side.
double smallest_altitude(const MeshData& m) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.tri) {
    const double ax = m.x[t[0]], ay = m.y[t[0]], bx = m.x[t[1]], by = m.y[t[1]];
    const double qx = m.x[t[2]], qy = m.y[t[2]];
    const double area2 = std::fabs((bx - ax) * (qy - ay) - (qx - ax) * (by - ay));
    const double longest = std::max({std::hypot(bx - ax, by - ay), std::hypot(qx - bx, qy - by),
                                     std::hypot(ax - qx, ay - qy)});
    best = std::min(best, area2 / longest);
  }
  return best;
}

}  // namespace

int disk_boundary_edges(double r, double element_size) {
  return even_edges(2 * std::numbers::pi * r, element_size, 8);
}

int half_disk_arc_edges(double r, double element_size) {
  return even_edges(std::numbers::pi * r, element_size, 4);
}

MeshData mesh_rectangle(double x0, double y0, double w, double h, double element_size) {
  const std::string origin = shape_origin(
      "mesh_rectangle", {{"x0", x0}, {"y0", y0}, {"w", w}, {"h", h}, {"size", element_size}});
  if (!(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(w) && std::isfinite(h)))
    throw InputError(origin + ": corner and sides must be finite");
  if (!(w > 0 && h > 0)) throw InputError(origin + ": width and height must be positive");
  check_shape_size(origin, w * h, element_size);
  return mesh_geo(origin, "gouge_rectangle", element_size, [&] {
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
}

MeshData mesh_disk(double cx, double cy, double r, double element_size) {
  const std::string origin = checked_disk("mesh_disk", cx, cy, r, element_size, 1.0);
  const int n = disk_boundary_edges(r, element_size);
  auto mesh_with = [&](int algorithm) {
    return mesh_geo(origin, "gouge_disk", element_size, [&] {
      namespace geo = gmsh::model::geo;
      set_option("Mesh.Algorithm", algorithm);
      std::vector<int> points, lines;
      for (int k = 0; k < n; ++k) {
        const auto [x, y] = circle_point(cx, cy, r, k, n);
        points.push_back(geo::addPoint(x, y, 0, element_size));
      }
      for (int k = 0; k < n; ++k) lines.push_back(geo::addLine(points[k], points[(k + 1) % n]));
      geo::addPlaneSurface({geo::addCurveLoop(lines)});
      for (const int line : lines) geo::mesh::setTransfiniteCurve(line, 2);
      geo::synchronize();
    });
  };
  // A small disk (a particle template, meshed once and copied) is meshed by three of Gmsh's
  // algorithms and the mesh with the largest smallest altitude is kept (the first on a tie):
  // which one wins differs by size (at 0.3 mm, MeshAdapt for 1.2 mm disks, 0.164 mm against
  // Frontal-Delaunay's 0.144; Delaunay for 1.6 mm, 0.176 against 0.168), and the smallest
  // altitude sets the stable step. Larger disks take Frontal-Delaunay alone.
  MeshData best = mesh_with(kFrontalDelaunay);
  if (n <= kMaxEdgesForChoice) {
    double best_altitude = smallest_altitude(best);
    for (const int algorithm : {kMeshAdapt, kDelaunay}) {
      MeshData m = mesh_with(algorithm);
      const double a = smallest_altitude(m);
      if (a > best_altitude) {
        best_altitude = a;
        best = std::move(m);
      }
    }
  }
  return best;
}

MeshData mesh_disk_fan(double cx, double cy, double r, double element_size) {
  const std::string origin = checked_disk("mesh_disk_fan", cx, cy, r, element_size, 1.0);
  const int n = disk_boundary_edges(r, element_size);
  MeshData m;
  m.x.reserve(n + 1);
  m.y.reserve(n + 1);
  for (int k = 0; k < n; ++k) {
    const auto [x, y] = circle_point(cx, cy, r, k, n);
    m.x.push_back(x);
    m.y.push_back(y);
  }
  m.x.push_back(cx);
  m.y.push_back(cy);
  auto& edges = m.edge_sets["boundary"];
  auto& nodes = m.node_sets["boundary"];
  for (std::int32_t k = 0; k < n; ++k) {
    const std::int32_t next = (k + 1) % n;
    m.tri.push_back({k, next, n});  // counter-clockwise: the centre lies left of k -> next
    edges.push_back({k, next});
    nodes.push_back(k);
  }
  validate_mesh(m, origin);
  return m;
}

MeshData mesh_half_disk(double cx, double cy, double r, double element_size) {
  const std::string origin = checked_disk("mesh_half_disk", cx, cy, r, element_size, 0.5);
  const int n = half_disk_arc_edges(r, element_size);
  const int radial = even_edges(r, element_size, 1);
  return mesh_geo(origin, "gouge_half_disk", element_size, [&] {
    namespace geo = gmsh::model::geo;
    // The arc from the south pole (k = 0) through the east to the north pole (k = n): points
    // k of 2 n around the full circle, started at -pi/2.
    std::vector<int> points, lines;
    for (int k = 0; k <= n; ++k) {
      const auto [x, y] = arc_point(cx, cy, r, std::numbers::pi * (static_cast<double>(k) / n - 0.5));
      points.push_back(geo::addPoint(x, y, 0, element_size));
    }
    for (int k = 0; k < n; ++k) lines.push_back(geo::addLine(points[k], points[k + 1]));
    const int c = geo::addPoint(cx, cy, 0, element_size);
    const int down = geo::addLine(points[n], c);
    const int up = geo::addLine(c, points[0]);
    std::vector<int> loop = lines;
    loop.insert(loop.end(), {down, up});
    geo::addPlaneSurface({geo::addCurveLoop(loop)});
    for (const int line : lines) geo::mesh::setTransfiniteCurve(line, 2);
    for (const int line : {down, up}) geo::mesh::setTransfiniteCurve(line, radial + 1);
    geo::synchronize();
  });
}

}  // namespace gouge
