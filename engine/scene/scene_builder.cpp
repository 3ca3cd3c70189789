// SPDX-License-Identifier: GPL-3.0-or-later
// Scene building: bodies in scene order, each a contiguous range of nodes and elements.
#include "engine/scene/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <numbers>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "engine/errors.hpp"
#include "engine/input_file.hpp"
#include "engine/mesh/mesh.hpp"
#include "engine/mesh/mesh_mirror.hpp"
#include "engine/mesh/mesh_order.hpp"
#include "engine/input_file.hpp"
#include "engine/scene/value_ranges.hpp"
#include "physics/rigid_state.hpp"
#include "physics/sensor_location.hpp"
#include "physics/stable_step.hpp"
#include "physics/world_queries.hpp"

namespace gouge {

namespace {

std::string where(const SceneSpec& spec, int line) {
  return line > 0 ? spec.path + ":" + std::to_string(line) : spec.path;
}

// The names of a mesh's node sets (every set), or of its edge sets only; cut for messages.
std::string set_names(const MeshData& m, bool edges_only = false) {
  std::string s;
  if (edges_only)
    for (const auto& [name, edges] : m.edge_sets) s += (s.empty() ? "" : ", ") + name;
  else
    for (const auto& [name, nodes] : m.node_sets) s += (s.empty() ? "" : ", ") + name;
  return s.empty() ? "(none)" : cut(s, 300);
}

// A mesh file's coordinates times its scale: within ranges::kMaxCoordinate, and a body of at
// least ranges::kMinLength across (the file's own check keeps its triangles non-degenerate
// relative to its size).
void check_mesh_file_extent(const SceneSpec& spec, const BodySpec& b, const MeshData& m) {
  double reach = 0, x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    reach = std::max({reach, std::abs(m.x[i]), std::abs(m.y[i])});
    x0 = i ? std::min(x0, m.x[i]) : m.x[i], x1 = i ? std::max(x1, m.x[i]) : m.x[i];
    y0 = i ? std::min(y0, m.y[i]) : m.y[i], y1 = i ? std::max(y1, m.y[i]) : m.y[i];
  }
  const double extent = std::max(x1 - x0, y1 - y0);
  const std::string at = where(spec, b.line) + ": key 'body." + b.name + ".scale'";
  if (!(reach <= ranges::kMaxCoordinate))
    throw InputError(at + ": the mesh file's coordinates times scale = " + num4(b.scale) +
                     " reach " + num4(reach) + " m, out of range: |x| <= " +
                     num4(ranges::kMaxCoordinate) + " m");
  if (!(extent >= ranges::kMinLength && extent >= ranges::kMinElementPerCoordinate * reach))
    throw InputError(at + ": the mesh file's coordinates times scale = " + num4(b.scale) +
                     " span " + num4(extent) + " m, out of range: at least " +
                     num4(std::max(ranges::kMinLength,
                                            ranges::kMinElementPerCoordinate * reach)) +
                     " m (" + num4(ranges::kMinLength) + " m, and " +
                     num4(ranges::kMinElementPerCoordinate) +
                     " x the largest coordinate)");
}

MeshData mesh_shape(const SceneSpec& spec, const BodySpec& b) {
  switch (b.shape) {
    case ShapeKind::Rectangle: {
      if (!b.symmetric)
        return mesh_rectangle(b.origin[0], b.origin[1], b.size[0], b.size[1], b.element_size);
      const double cx = b.origin[0] + 0.5 * b.size[0];
      return mirror_about_vertical(
          mesh_rectangle(cx, b.origin[1], 0.5 * b.size[0], b.size[1], b.element_size), cx);
    }
    case ShapeKind::Disk:
      if (b.fan) return mesh_disk_fan(b.center[0], b.center[1], b.radius, b.element_size);
      if (!b.symmetric) return mesh_disk(b.center[0], b.center[1], b.radius, b.element_size);
      return mirror_about_vertical(
          mesh_half_disk(b.center[0], b.center[1], b.radius, b.element_size), b.center[0]);
    case ShapeKind::Generated:
      return translate_rotate(*b.mesh, b.mesh_offset[0], b.mesh_offset[1], b.mesh_rotation);
    case ShapeKind::MeshFile: {
      MeshData m = read_msh(b.file);
      for (auto& x : m.x) x *= b.scale;
      for (auto& y : m.y) y *= b.scale;
      check_mesh_file_extent(spec, b, m);
      return m;
    }
  }
  throw InputError(where(spec, b.line) + ": body '" + b.name + "': unknown shape");
}

// The body's mesh; a meshing or mesh-file error names the scene file, line and body too.
MeshData mesh_body(const SceneSpec& spec, const BodySpec& b) {
  try {
    return mesh_shape(spec, b);
  } catch (const InputError& e) {
    const std::string origin = where(spec, b.line) + ": body '" + b.name + "'";
    if (std::string_view(e.what()).rfind(origin, 0) == 0) throw;
    throw InputError(origin + ": " + e.what());
  }
}

void fill_element(World& w, std::size_t e, std::size_t body_node0, const std::array<std::int32_t, 3>& t,
                  const Material& mat, const std::string& origin) {
  auto& el = w.elements;
  for (int k = 0; k < 3; ++k) el.node[k][e] = static_cast<std::int32_t>(body_node0) + t[k];
  const auto& p = w.nodes.reference;
  const cst::Tri r{p.x[el.node[0][e]], p.y[el.node[0][e]], p.x[el.node[1][e]],
                   p.y[el.node[1][e]], p.x[el.node[2][e]], p.y[el.node[2][e]]};
  cst::Inv2 inv{};
  double area = 0;
  if (!cst::invert_reference(r, inv, area))
    throw InputError(origin + ": triangle " + std::to_string(e) +
                     " has non-positive area (nodes must be counter-clockwise and distinct)");
  el.inv_f0_a[e] = inv.a;
  el.inv_f0_b[e] = inv.b;
  el.inv_f0_c[e] = inv.c;
  el.inv_f0_d[e] = inv.d;
  el.area0[e] = area;
  el.mu[e] = mat.shear_modulus();
  el.lambda[e] = mat.lame_lambda(w.plane);
  // eta = 2 h xi sqrt(E rho) with h the element's smallest altitude (docs/physics.md section 1).
  el.eta[e] = 2.0 * cst::min_altitude(r) * mat.damping_ratio * std::sqrt(mat.young * mat.density);
  for (int k = 0; k < 3; ++k) w.nodes.mass[el.node[k][e]] += mat.density * area / 3.0;
}

// The triangles the scene will have, estimated from areas and element sizes before anything is
// meshed (2.31 A / s^2 for a shape of area A at size s, plus a boundary term; the fault's parts
// likewise, engine/fault/fault_scene.hpp); mesh files
// are counted when read. Refuses a scene above run.max_elements, naming the largest part's key.
void check_element_estimate(const SceneSpec& spec) {
  struct Part {
    std::string what, key;
    double triangles;
  };
  constexpr double kPerArea = 2.31;
  std::vector<Part> parts;
  for (const BodySpec& b : spec.bodies) {
    const double s2 = b.element_size * b.element_size;
    const std::string key = "body." + b.name + ".element_size";
    // Area term plus a boundary term (perimeter / s for a rectangle, 2 perimeter / s for a
    // disk): within 15 % of Gmsh's counts from 50 to 70,000 triangles.
    if (b.shape == ShapeKind::Rectangle)
      parts.push_back({"body '" + b.name + "'", key,
                       kPerArea * b.size[0] * b.size[1] / s2 +
                           2 * (b.size[0] + b.size[1]) / b.element_size});
    else if (b.shape == ShapeKind::Disk)
      parts.push_back({"body '" + b.name + "'", key,
                       kPerArea * std::numbers::pi * b.radius * b.radius / s2 +
                           4 * std::numbers::pi * b.radius / b.element_size});
  }
  if (spec.fault.present) {
    const FaultEstimate f = estimate_fault_elements(spec.fault);
    parts.push_back({"the fault's particles", "fault.particles and fault.particle_element",
                     f.particles});
    parts.push_back({"the fault's plates", "fault.plate_element_teeth", f.plates});
    parts.push_back({"the fault's bars", "fault.bar_element", f.bars});
    parts.push_back({"the fault's foam blocks", "fault.plate_element_teeth", f.foam});
  }
  double total = 0;
  const Part* largest = nullptr;
  for (const Part& p : parts) {
    total += p.triangles;
    if (!largest || p.triangles > largest->triangles) largest = &p;
  }
  const auto limit = static_cast<double>(spec.run.max_elements);
  if (!(total > limit)) return;  // (NaN cannot arise: the readers keep sizes positive)
  std::ostringstream msg;
  msg.precision(3);
  msg << spec.path << ": element size too small for run.max_elements = " << spec.run.max_elements
      << ": the scene would have about " << total << " triangles (about "
      << total * ranges::kBytesPerElement / 1e9 << " GB of memory); the most in "
      << largest->what << " (about " << largest->triangles << ", key '" << largest->key
      << "'); coarsen it, or raise the limit with --set run.max_elements=N";
  throw InputError(msg.str());
}

// Contact laws per material pair, interfaces, the detection buffer. Contact is on when the
// scene has two or more bodies.
void build_contact(const SceneSpec& spec, World& w) {
  if (w.bodies.size() < 2) return;
  const std::size_t nm = w.materials.size();
  auto& laws = w.contact_laws;
  laws.resize(nm);
  const ContactSpec& c = spec.contact;
  if (c.penalty)
    for (std::size_t i = 0; i < nm * nm; ++i) {
      laws.penalty[i] = *c.penalty;
      laws.mu[i] = c.friction;
      laws.tangential_stiffness[i] = c.tangential_stiffness.value_or(-1.0);  // < 0: default
    }
  for (const auto& l : spec.contact_laws) {
    const MaterialId a = w.materials.find(l.material_a), b = w.materials.find(l.material_b);
    for (const auto idx : {laws.index(a, b), laws.index(b, a)}) {
      laws.penalty[idx] = l.penalty;
      laws.mu[idx] = l.friction;
      laws.tangential_stiffness[idx] = l.tangential_stiffness.value_or(-1.0);
    }
  }
  // The default tangential stiffness per unit length: the law's penalty over the mean length of
  // the boundary edges of its two materials, so that a whole edge of that length carries the
  // spring p of the per-edge rule this replaces (docs/physics.md section 2.8).
  {
    const BoundaryEdgeSums edges = boundary_edges_per_material(w);
    double all_length = 0.0;
    std::size_t all_count = 0;
    for (std::size_t m = 0; m < nm; ++m) all_length += edges.length[m], all_count += edges.count[m];
    for (std::size_t a = 0; a < nm; ++a)
      for (std::size_t b = 0; b < nm; ++b) {
        double& kt = laws.tangential_stiffness[a * nm + b];
        if (!(kt < 0.0)) continue;
        double len = edges.length[a] + (a != b ? edges.length[b] : 0.0);
        std::size_t n = edges.count[a] + (a != b ? edges.count[b] : 0);
        if (n == 0) len = all_length, n = all_count;
        kt = n > 0 && len > 0.0 ? laws.penalty[a * nm + b] / (len / static_cast<double>(n))
                                : laws.penalty[a * nm + b];
      }
  }
  // Every pair of materials of two different bodies can touch (unless both are fixed): each
  // needs a law. The bodies fall into classes (material, fixed or not); a pair of classes
  // without a law is looked for first, in O(bodies + classes^2), and only then the first pair
  // of bodies that shows it, so that a scene of many bodies is not O(bodies^2).
  auto class_of = [&](std::size_t i) {
    return 2 * w.bodies.material[i].index() + (w.bodies.kind[i] == BodyKind::Fixed ? 1 : 0);
  };
  std::vector<std::size_t> members(2 * nm, 0);
  for (std::size_t i = 0; i < w.bodies.size(); ++i) ++members[class_of(i)];
  bool lawless = false;
  for (std::size_t p = 0; p < 2 * nm && !lawless; ++p)
    for (std::size_t q = p; q < 2 * nm && !lawless; ++q) {
      if (!members[p] || !members[q] || (p == q && members[p] < 2) || (p % 2 && q % 2)) continue;
      lawless = std::isnan(laws.penalty[laws.index(MaterialId(p / 2), MaterialId(q / 2))]);
    }
  for (std::size_t i = 0; i < w.bodies.size() && lawless; ++i)
    for (std::size_t j = i + 1; j < w.bodies.size(); ++j) {
      if (w.bodies.kind[i] == BodyKind::Fixed && w.bodies.kind[j] == BodyKind::Fixed) continue;
      const MaterialId a = w.bodies.material[i], b = w.bodies.material[j];
      if (std::isnan(laws.penalty[laws.index(a, b)]))
        throw InputError(spec.path + ": bodies '" + w.bodies.name[i] + "' and '" +
                         w.bodies.name[j] + "' can touch but materials '" + w.materials[a].name +
                         "' and '" + w.materials[b].name +
                         "' have no contact law; add [[contact_law]] materials = [\"" +
                         w.materials[a].name + "\", \"" + w.materials[b].name +
                         "\"] with a penalty, or a default [contact] penalty");
    }
  for (const auto& i : spec.interfaces) w.interfaces.push_back({i.name, i.group_a, i.group_b});
  w.contact.interface_force.assign(w.interfaces.size(), {0.0, 0.0});
  // Default buffer: a quarter of the smallest altitude of the contact-capable triangles.
  double h = std::numeric_limits<double>::infinity();
  const auto& p = w.nodes.reference;
  const auto& el = w.elements;
  for (const auto e : contact_capable_elements(w))
    h = std::min(h, cst::min_altitude({p.x[el.node[0][e]], p.y[el.node[0][e]], p.x[el.node[1][e]],
                                       p.y[el.node[1][e]], p.x[el.node[2][e]], p.y[el.node[2][e]]}));
  w.contact.buffer = c.buffer.value_or(0.25 * h);
}

}  // namespace

BuiltScene build_scene(const SceneSpec& scene) {
  BuiltScene out;
  SceneSpec expanded = scene;
  check_element_estimate(scene);  // before the fault is packed or anything meshed
  out.fault = expand_fault(expanded);
  const SceneSpec& spec = expanded;
  out.stages = spec.stages;
  out.world = std::make_unique<World>();
  World& w = *out.world;
  for (const auto& st : spec.stages) w.drag.present = w.drag.present || st.drag > 0;
  w.plane = spec.model.plane;
  for (const auto& m : spec.materials)
    w.materials.items.push_back({m.name, m.density, m.young, m.poisson, m.damping_ratio});

  std::vector<MeshData> meshes;
  std::size_t nn = 0, ne = 0;
  for (const auto& b : spec.bodies) {
    meshes.push_back(mesh_body(spec, b));
    reorder_for_locality(meshes.back());
    nn += meshes.back().x.size();
    ne += meshes.back().tri.size();
    // Mesh files are counted here (the estimate cannot see into them), shapes as a backstop.
    if (ne > static_cast<std::size_t>(spec.run.max_elements))
      throw InputError(where(spec, b.line) + ": body '" + b.name + "': the scene has " +
                       std::to_string(ne) + " triangles with this body's " +
                       std::to_string(meshes.back().tri.size()) + ", above run.max_elements = " +
                       std::to_string(spec.run.max_elements) +
                       "; coarsen the mesh, or raise the limit with --set run.max_elements=N");
  }
  w.nodes.resize(nn);
  w.elements.resize(ne);
  std::size_t node0 = 0, elem0 = 0;
  for (std::size_t bi = 0; bi < spec.bodies.size(); ++bi) {
    const BodySpec& b = spec.bodies[bi];
    const MeshData& m = meshes[bi];
    const std::string origin = where(spec, b.line) + ": body '" + b.name + "'";
    const MaterialId mid = w.materials.find(b.material);
    if (!mid.valid()) throw InputError(origin + ": unknown material '" + b.material + "'");
    const BodyId id(bi);
    w.bodies.name.push_back(b.name);
    w.bodies.group.push_back(b.group.empty() ? b.name : b.group);
    const BodyKind kind = body_kind_from(b.kind);
    if (kind == BodyKind::Fixed && (b.velocity[0] != 0 || b.velocity[1] != 0 || b.angular_velocity != 0))
      throw InputError(origin + ": a fixed body never moves: remove 'velocity' and "
                       "'angular_velocity' or use kind = \"rigid\" or \"deformable\"");
    w.bodies.kind.push_back(kind);
    w.bodies.material.push_back(mid);
    w.bodies.node_begin.push_back(static_cast<std::int32_t>(node0));
    w.bodies.node_end.push_back(static_cast<std::int32_t>(node0 + m.x.size()));
    w.bodies.element_begin.push_back(static_cast<std::int32_t>(elem0));
    w.bodies.element_end.push_back(static_cast<std::int32_t>(elem0 + m.tri.size()));
    for (std::size_t i = 0; i < m.x.size(); ++i) {
      w.nodes.reference.x[node0 + i] = w.nodes.position.x[node0 + i] = m.x[i];
      w.nodes.reference.y[node0 + i] = w.nodes.position.y[node0 + i] = m.y[i];
      w.nodes.body[node0 + i] = id;
    }
    const Material& mat = w.materials[mid];
    std::unordered_set<std::uint64_t> outer;
    auto edge_key = [](std::int32_t a, std::int32_t b) {
      return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
             static_cast<std::uint32_t>(b);
    };
    if (const auto it = m.edge_sets.find("boundary"); it != m.edge_sets.end())
      for (const auto& e : it->second) outer.insert(edge_key(e[0], e[1]));
    for (std::size_t t = 0; t < m.tri.size(); ++t) {
      w.elements.body[elem0 + t] = id;
      w.elements.material[elem0 + t] = mid;
      fill_element(w, elem0 + t, node0, m.tri[t], mat, origin);
      std::uint8_t mask = 0;
      for (int k = 0; k < 3; ++k)
        if (outer.count(edge_key(m.tri[t][k], m.tri[t][(k + 1) % 3]))) mask |= std::uint8_t(1u << k);
      w.elements.boundary[elem0 + t] = mask;
    }
    // Initial velocity: translation plus spin about the area centroid.
    double ax = 0, ay = 0, area = 0;
    for (std::size_t t = elem0; t < elem0 + m.tri.size(); ++t) {
      const double a = w.elements.area0[t];
      for (int k = 0; k < 3; ++k) {
        ax += a * w.nodes.reference.x[w.elements.node[k][t]] / 3.0;
        ay += a * w.nodes.reference.y[w.elements.node[k][t]] / 3.0;
      }
      area += a;
    }
    const double cx = ax / area, cy = ay / area;
    for (std::size_t i = node0; i < node0 + m.x.size(); ++i) {
      w.nodes.velocity.x[i] = b.velocity[0] - b.angular_velocity * (w.nodes.reference.y[i] - cy);
      w.nodes.velocity.y[i] = b.velocity[1] + b.angular_velocity * (w.nodes.reference.x[i] - cx);
    }
    for (const auto& [name, nodes] : m.node_sets) {
      auto& dst = w.sets.nodes[b.name + "/" + name];
      for (auto n : nodes) dst.push_back(static_cast<std::int32_t>(node0) + n);
    }
    for (const auto& [name, edges] : m.edge_sets) {
      auto& dst = w.sets.edges[b.name + "/" + name];
      for (const auto& e : edges)
        dst.push_back({static_cast<std::int32_t>(node0) + e[0], static_cast<std::int32_t>(node0) + e[1]});
    }
    node0 += m.x.size();
    elem0 += m.tri.size();
  }
  // Fixed nodes take no acceleration (inv_mass 0: loads and sensors see them at rest).
  for (std::size_t i = 0; i < nn; ++i)
    w.nodes.inv_mass[i] = w.nodes.mass[i] > 0 && w.bodies.kind[w.nodes.body[i].index()] != BodyKind::Fixed
                              ? 1.0 / w.nodes.mass[i]
                              : 0.0;

  std::unordered_map<std::string, std::size_t> body_index;  // first body of each name
  for (std::size_t i = spec.bodies.size(); i-- > 0;) body_index[spec.bodies[i].name] = i;
  auto find_body = [&](const std::string& name, int line) -> std::size_t {
    if (const auto it = body_index.find(name); it != body_index.end()) return it->second;
    throw InputError(where(spec, line) + ": unknown body '" + name + "'");
  };
  auto missing_set = [&](std::size_t bi, const std::string& set, int line, const char* what) {
    return InputError(where(spec, line) + ": " + what + ": body '" + spec.bodies[bi].name +
                      "' has no set " + quote_cut(set, 80) +
                      "; its sets are: " + set_names(meshes[bi]));
  };
  // A traction acts on edges: a set of points only (a mesh's physical group of dimension 0 or
  // 2) has none to load.
  auto not_edge_set = [&](std::size_t bi, const std::string& set, int line) {
    return InputError(where(spec, line) + ": traction: set " + quote_cut(set, 80) + " of body '" +
                      spec.bodies[bi].name +
                      "' is a point set (nodes, no edges); a traction needs an edge set (a "
                      "physical group of dimension 1); its edge sets are: " +
                      set_names(meshes[bi], true));
  };

  // Constraints: one entry per (node, component); a later constraint overrides an earlier one.
  auto stage_index = [&](const std::string& name) -> std::int32_t {
    for (std::size_t i = 0; i < spec.stages.size(); ++i)
      if (spec.stages[i].name == name) return static_cast<std::int32_t>(i);
    return -1;
  };
  const double kNever = std::numeric_limits<double>::infinity();
  struct Prescribed {
    double value, ramp, start;
    std::int32_t stage;
  };
  std::map<std::pair<std::int32_t, int>, Prescribed> fixed;
  auto kind_name = [&](std::size_t bi) { return spec.bodies[bi].kind; };
  for (const auto& c : spec.constraints) {
    const std::size_t bi = find_body(c.body, c.line);
    if (w.bodies.kind[bi] != BodyKind::Deformable)
      throw InputError(where(spec, c.line) + ": constraint: body '" + c.body + "' is " +
                       kind_name(bi) + "; prescribed velocities apply to deformable bodies only (" +
                       (w.bodies.kind[bi] == BodyKind::Fixed
                            ? "a fixed body never moves anyway)"
                            : "a rigid body moves only under forces; use kind = \"deformable\" "
                              "with a stiff material, or kind = \"fixed\")"));
    const auto it = w.sets.nodes.find(c.body + "/" + c.set);
    if (it == w.sets.nodes.end()) throw missing_set(bi, c.set, c.line, "constraint");
    for (auto n : it->second) {
      const std::int32_t st = stage_index(c.stage);
      if (c.vx) fixed[{n, 0}] = {*c.vx, c.ramp, c.start, st};
      if (c.vy) fixed[{n, 1}] = {*c.vy, c.ramp, c.start, st};
    }
  }
  for (const auto& [key, val] : fixed) {
    w.constraints.node.push_back(key.first);
    w.constraints.component.push_back(static_cast<std::uint8_t>(key.second));
    w.constraints.value.push_back(val.value);
    w.constraints.ramp_time.push_back(val.ramp);
    w.constraints.start.push_back(val.stage >= 0 ? kNever : val.start);
    w.constraints.stage.push_back(val.stage);
    w.constraints.offset.push_back(val.start);
    w.nodes.fixed[key.first] |= key.second == 0 ? kFixX : kFixY;
    // The initial velocity of a prescribed component is the prescribed one at t = 0.
    auto& v = key.second == 0 ? w.nodes.velocity.x : w.nodes.velocity.y;
    v[key.first] = w.constraints.velocity(w.constraints.size() - 1, 0.0);
  }
  for (const auto& t : spec.tractions) {
    const std::size_t bi = find_body(t.body, t.line);
    if (w.bodies.kind[bi] == BodyKind::Fixed)
      throw InputError(where(spec, t.line) + ": traction: body '" + t.body +
                       "' is fixed and never moves, so a load on it does nothing; remove the "
                       "[[traction]] or make the body rigid or deformable");
    const auto it = w.sets.edges.find(t.body + "/" + t.set);
    if (it == w.sets.edges.end()) {
      if (w.sets.nodes.count(t.body + "/" + t.set)) throw not_edge_set(bi, t.set, t.line);
      throw missing_set(bi, t.set, t.line, "traction");
    }
    for (const auto& e : it->second) {
      w.tractions.node_a.push_back(e[0]);
      w.tractions.node_b.push_back(e[1]);
      w.tractions.tx.push_back(t.traction ? (*t.traction)[0] : 0.0);
      w.tractions.ty.push_back(t.traction ? (*t.traction)[1] : 0.0);
      w.tractions.pressure.push_back(t.pressure.value_or(0.0));
      w.tractions.ramp_time.push_back(t.ramp);
      const std::int32_t st = stage_index(t.stage);
      w.tractions.start.push_back(st >= 0 ? kNever : 0.0);
      w.tractions.stage.push_back(st);
    }
  }
  w.gravity = {spec.model.gravity[0], spec.model.gravity[1], spec.model.gravity_ramp};
  init_rigid_bodies(w);

  // Placing probes and sensors searches their body's nodes or triangles: bound the work.
  double placing = 0;
  for (const auto& p : spec.probes) {
    const std::size_t bi = find_body(p.body, p.line);
    placing += w.bodies.node_end[bi] - w.bodies.node_begin[bi];
  }
  for (const auto& row : spec.sensors) {
    const std::size_t bi = find_body(row.body, row.line);
    placing += static_cast<double>(row.points.size()) *
               (w.bodies.element_end[bi] - w.bodies.element_begin[bi]);
  }
  if (placing > ranges::kMaxPlacementTests) {
    std::ostringstream msg;
    msg.precision(3);
    msg << spec.path << ": placing the [[probe]]s and [[sensors]] points would test " << placing
        << " node and triangle candidates (points x their body's nodes or triangles), above "
        << ranges::kMaxPlacementTests << ": fewer points, or on bodies with fewer triangles";
    throw InputError(msg.str());
  }
  for (const auto& p : spec.probes) {
    const std::size_t bi = find_body(p.body, p.line);
    std::int32_t best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (auto i = w.bodies.node_begin[bi]; i < w.bodies.node_end[bi]; ++i) {
      const double d = std::hypot(w.nodes.reference.x[i] - p.point[0], w.nodes.reference.y[i] - p.point[1]);
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    out.probes.push_back({p.name, best});
  }

  for (const auto& row : spec.sensors) {
    const std::size_t bi = find_body(row.body, row.line);
    SensorRow r;
    r.name = row.name;
    for (std::size_t k = 0; k < row.points.size(); ++k)
      if (!locate_sensor(w, BodyId(bi), row.points[k][0], row.points[k][1], r)) {
        std::ostringstream msg;
        msg << where(spec, row.line) << ": sensors '" << row.name << "': point " << k << " ("
            << row.points[k][0] << ", " << row.points[k][1] << ") m lies outside body '"
            << row.body << "'";
        throw InputError(msg.str());
      }
    out.sensors.push_back(std::move(r));
  }

  build_contact(spec, w);
  return out;
}

}  // namespace gouge
