// SPDX-License-Identifier: GPL-3.0-or-later
// The built-in shapes of mesh.hpp (rectangle, disk, half disk), meshed with Gmsh's geo kernel.
#include "engine/mesh/mesh.hpp"

#include <gmsh.h>

#include <cmath>
#include <initializer_list>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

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

}  // namespace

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
  return mesh_geo(origin, "gouge_disk", element_size, [&] {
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
}

MeshData mesh_half_disk(double cx, double cy, double r, double element_size) {
  const std::string origin = checked_disk("mesh_half_disk", cx, cy, r, element_size, 0.5);
  return mesh_geo(origin, "gouge_half_disk", element_size, [&] {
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
}

}  // namespace gouge
