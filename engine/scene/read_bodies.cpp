// SPDX-License-Identifier: GPL-3.0-or-later
// Readers of [[body]] and what refers to bodies: constraint, traction, probe, interface, sensors.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/errors.hpp"
#include "engine/input_file.hpp"
#include "engine/scene/section_readers.hpp"
#include "engine/scene/units.hpp"
#include "engine/scene/value_ranges.hpp"

namespace gouge {
namespace {

namespace fs = std::filesystem;

// The body an entry refers to by its `body` key.
std::string body_ref(const Entry& e, const Key& key, const std::vector<BodySpec>& bodies) {
  std::string name = e.required_string(key);
  if (std::none_of(bodies.begin(), bodies.end(),
                   [&](const BodySpec& b) { return b.name == name; })) {
    std::string known;
    for (const BodySpec& b : bodies) known += (known.empty() ? "" : ", ") + b.name;
    throw InputError(e.where(key) + ": unknown body " + quote_cut(name, 80) + "; bodies: " +
                     cut(known, 300));
  }
  return name;
}

// Whether a [[body]] key belongs to `shape` (its table's `shapes`; "" belongs to every shape).
bool belongs(const Key& key, std::string_view shape) {
  if (key.shapes.empty()) return true;
  for (std::size_t b = 0; b < key.shapes.size();) {
    const auto end = std::min(key.shapes.find(' ', b), key.shapes.size());
    if (key.shapes.substr(b, end - b) == shape) return true;
    b = end + 1;
  }
  return false;
}

// The keys only some shapes take, for `shape`.
Keys shape_keys(std::string_view shape) {
  Keys out;
  for (const Key& key : kBodySection.keys)
    if (!key.shapes.empty() && belongs(key, shape)) out.push_back(key.name);
  return out;
}

}  // namespace

BodySpec read_body(Entry& e, const Context& ctx, const std::vector<MaterialSpec>& materials,
                   std::map<std::string, int>& seen) {
  constexpr const Section& k = kBodySection;
  e.check_keys();
  BodySpec b;
  b.line = e.line();
  b.name = entry_name(e, k["name"], seen);
  b.material = e.required_string(k["material"]);
  require_material(e, k["material"], b.material, materials);
  b.group = e.string(k["group"]).value_or(b.name);
  if (e.has(k["group"])) check_name(e, k["group"], b.group);
  b.kind = e.choice(k["kind"]).value_or(b.kind);
  e.required(k["shape"]);
  const std::string shape = *e.choice(k["shape"]);
  for (std::string_view other : k["shape"].choices)
    for (const Key& key : k.keys)
      if (!key.shapes.empty() && belongs(key, other) && e.has(key) && !belongs(key, shape))
        throw InputError(e.where(key) + ": does not apply to shape = \"" + shape + "\" (keys for " +
                         shape + ": " + join(shape_keys(shape)) + ")");
  if (shape == "rectangle") {
    b.shape = ShapeKind::Rectangle;
    b.origin = e.pair(k["origin"]).value_or(b.origin);
    ranges::check_point(e, k["origin"], b.origin);
    b.size = e.required_pair(k["size"]);
    e.check(b.size[0] > 0 && b.size[1] > 0, k["size"], "width and height must be > 0");
    ranges::check_length(e, k["size"], std::min(b.size[0], b.size[1]));
    const std::array<double, 2> far{b.origin[0] + b.size[0], b.origin[1] + b.size[1]};
    e.check(std::abs(far[0]) <= ranges::kMaxCoordinate && std::abs(far[1]) <= ranges::kMaxCoordinate,
            k["size"],
            "the far corner origin + size = (" + format_number(far[0]) + ", " +
                format_number(far[1]) + ") m must lie within |x| <= " +
                format_number(ranges::kMaxCoordinate) + " m");
    b.element_size = e.required_quantity(k["element_size"]);
    const double side = std::min(b.size[0], b.size[1]);
    e.check(b.element_size > 0 && b.element_size < side, k["element_size"],
            "must satisfy 0 < element_size < " + format_number(side) +
                " m (the smaller side of the rectangle)");
    ranges::check_element_size(e, k["element_size"], b.element_size,
                               std::max({std::abs(b.origin[0]), std::abs(b.origin[1]),
                                         std::abs(far[0]), std::abs(far[1])}));
  } else if (shape == "disk") {
    b.shape = ShapeKind::Disk;
    b.center = e.pair(k["center"]).value_or(b.center);
    ranges::check_point(e, k["center"], b.center);
    b.radius = e.required_quantity(k["radius"]);
    e.check(b.radius > 0, k["radius"], "must be > 0");
    ranges::check_length(e, k["radius"], b.radius);
    const double reach = std::max(std::abs(b.center[0]), std::abs(b.center[1])) + b.radius;
    e.check(reach <= ranges::kMaxCoordinate, k["radius"],
            "the disk must lie within |x| <= " + format_number(ranges::kMaxCoordinate) +
                " m (its centre's larger coordinate plus the radius is " + format_number(reach) +
                " m)");
    b.element_size = e.required_quantity(k["element_size"]);
    e.check(b.element_size > 0 && b.element_size < b.radius, k["element_size"],
            "must satisfy 0 < element_size < " + format_number(b.radius) + " m (the disk radius)");
    ranges::check_element_size(e, k["element_size"], b.element_size, reach);
  } else {
    b.shape = ShapeKind::MeshFile;
    const std::string file = e.required_string(k["file"]);
    const fs::path resolved = (ctx.dir / fs::path(file)).lexically_normal();
    // Before reading: a directory, device or pipe (or a link to one) says what it is.
    if (const auto problem = regular_file_problem(resolved.string()))
      throw InputError(e.where(k["file"]) + ": mesh file " + quote_cut(resolved.string()) + " " +
                       *problem + " (relative paths are taken from the scene file's directory)");
    b.file = resolved.string();
    if (const auto* n = e.find(k["scale"])) {
      std::optional<Quantity> q;
      if (const auto* s = n->as_string()) try {
          q = parse_quantity(s->get());
        } catch (const InputError&) {
        }
      b.scale =
          q && q->dim == kLength ? q->value : value_as(*n, kDimensionless, e.where(k["scale"]));
      e.check(b.scale > 0, k["scale"], "must be > 0");
      e.check(std::isnormal(b.scale) && b.scale >= 1e-12 && b.scale <= 1e12, k["scale"],
              "must satisfy 1e-12 <= scale <= 1e12");
    }
  }
  b.symmetric = e.boolean(k["symmetric"]).value_or(false);
  if (b.shape == ShapeKind::Disk) {
    b.fan = e.choice(k["disk_mesh"]).value_or("free") == "fan";
    e.check(!(b.fan && b.symmetric), k["disk_mesh"],
            "\"fan\" cannot be mirrored: use symmetric = false or disk_mesh = \"free\"");
  }
  b.velocity = e.pair(k["velocity"]).value_or(b.velocity);
  b.angular_velocity = e.quantity(k["angular_velocity"], 0.0);
  return b;
}

ConstraintSpec read_constraint(const Entry& e, const std::vector<BodySpec>& bodies) {
  constexpr const Section& k = kConstraintSection;
  e.check_keys();
  ConstraintSpec c;
  c.line = e.line();
  c.body = body_ref(e, k["body"], bodies);
  c.set = e.required_string(k["set"]);
  c.vx = e.quantity(k["vx"]);
  c.vy = e.quantity(k["vy"]);
  if (!c.vx && !c.vy)
    throw InputError(e.at() + ": " + e.label() + " needs at least one of 'vx' or 'vy'");
  c.ramp = e.quantity(k["ramp"], 0.0);
  e.check(c.ramp >= 0, k["ramp"], "must be >= 0");
  c.start = e.quantity(k["start"], 0.0);
  e.check(c.start >= 0, k["start"], "must be >= 0");
  c.stage = e.string(k["stage"]).value_or("");
  return c;
}

TractionSpec read_traction(const Entry& e, const std::vector<BodySpec>& bodies) {
  constexpr const Section& k = kTractionSection;
  e.check_keys();
  TractionSpec t;
  t.line = e.line();
  t.body = body_ref(e, k["body"], bodies);
  t.set = e.required_string(k["set"]);
  t.traction = e.pair(k["traction"]);
  t.pressure = e.quantity(k["pressure"]);
  if (t.traction.has_value() == t.pressure.has_value())
    throw InputError(e.at() + ": " + e.label() +
                     " needs exactly one of 'traction' = [tx, ty] or 'pressure'" +
                     (t.traction ? " (both are given)" : ""));
  t.ramp = e.quantity(k["ramp"], 0.0);
  e.check(t.ramp >= 0, k["ramp"], "must be >= 0");
  t.stage = e.string(k["stage"]).value_or("");
  return t;
}

ProbeSpec read_probe(Entry& e, const std::vector<BodySpec>& bodies,
                     std::map<std::string, int>& seen) {
  constexpr const Section& k = kProbeSection;
  e.check_keys();
  ProbeSpec p;
  p.line = e.line();
  p.name = entry_name(e, k["name"], seen);
  p.body = body_ref(e, k["body"], bodies);
  p.point = e.required_pair(k["point"]);
  ranges::check_point(e, k["point"], p.point);
  return p;
}

InterfaceSpec read_interface(Entry& e, const std::vector<BodySpec>& bodies,
                             std::map<std::string, int>& seen) {
  constexpr const Section& k = kInterfaceSection;
  e.check_keys();
  InterfaceSpec i;
  i.line = e.line();
  i.name = entry_name(e, k["name"], seen);
  const auto groups = e.names(k["groups"]);
  for (const auto& g : groups)
    if (std::none_of(bodies.begin(), bodies.end(),
                     [&](const BodySpec& b) { return b.group == g; })) {
      std::string known;
      for (const BodySpec& b : bodies)
        if (known.find(b.group) == std::string::npos)
          known += (known.empty() ? "" : ", ") + b.group;
      throw InputError(e.where(k["groups"]) + ": no body is in group " + quote_cut(g, 80) +
                       "; groups: " + cut(known, 300));
    }
  i.group_a = groups[0];
  i.group_b = groups[1];
  return i;
}

SensorSpec read_sensors(Entry& e, const std::vector<BodySpec>& bodies,
                        std::map<std::string, int>& seen) {
  constexpr const Section& k = kSensorsSection;
  e.check_keys();
  SensorSpec s;
  s.line = e.line();
  s.name = entry_name(e, k["name"], seen);
  s.body = body_ref(e, k["body"], bodies);
  const Key& points = k["points"];
  const auto* arr = e.required(points).as_array();
  if (!arr || arr->empty())
    throw InputError(e.where(points) + ": must be a non-empty array of [x, y] points");
  e.check(arr->size() <= ranges::kMaxSensorPoints, points,
          "a row may have at most " + std::to_string(ranges::kMaxSensorPoints) + " points, not " +
              std::to_string(arr->size()));
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* pt = arr->get(i)->as_array();
    if (!pt || pt->size() != 2)
      throw InputError(e.where(points) + ": point " + std::to_string(i) + " must be [x, y]");
    const std::string where = e.where(points) + " point " + std::to_string(i);
    s.points.push_back({value_as(*pt->get(0), points.type.dim, where),
                        value_as(*pt->get(1), points.type.dim, where)});
    if (std::abs(s.points.back()[0]) > ranges::kMaxCoordinate ||
        std::abs(s.points.back()[1]) > ranges::kMaxCoordinate)
      throw InputError(where + ": (" + format_number(s.points.back()[0]) + ", " +
                       format_number(s.points.back()[1]) +
                       ") m is out of range: each coordinate must satisfy |x| <= " +
                       format_number(ranges::kMaxCoordinate) + " m");
  }
  return s;
}

}  // namespace gouge
