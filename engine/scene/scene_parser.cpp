// Scene TOML to a validated SceneSpec in SI units; every message names file, line, key and range.
// Quantities are TOML numbers (SI) or unit strings ("2 mm", see units.hpp). Layout
// (scenarios/README.md has the full description; * = required):
//   [run]          dt (time > 0), dt_safety (0 < x <= 1, 0.5), end_time (time > 0) | steps
//                  (int > 0) (exactly one*), allow_unstable_dt (false), threads (int >= 0, 0),
//                  progress_interval (time >= 0, wall seconds, 2 s), stop_on_balance_error
//                  (> 0, off), max_speed (velocity > 0, off), guard_every (int >= 1, 50)
//   [model]        plane = "strain" | "stress" ("strain"), gravity = [gx, gy] (acceleration,
//                  [0, 0]), gravity_ramp (time >= 0, 0)
//   [output]       file (string, "": SCENE.h5), series_every (int >= 1, 1), snapshot_every
//                  (int >= 0, 0), energy (bool, true)
//   [checkpoint]   file (string, "": RESULTS.checkpoint.h5), every_steps (int >= 0, 0: off),
//                  every_wall (time >= 0, wall-clock, 0: off)
//   [[material]]   name* (unique), density* (> 0), young* (pressure > 0), poisson*
//                  (-1 < nu < 0.5), damping (ratio >= 0, 0)
//   [[body]]       name* (unique), material* (a [[material]] name), group (string, name),
//                  kind = "deformable" | "rigid" | "fixed", shape* = "rectangle" | "disk" | "mesh",
//                  velocity = [vx, vy] ([0, 0]), angular_velocity (1/s, 0);
//                  rectangle: origin = [x, y] ([0, 0]), size* = [w, h] (> 0), element_size*
//                  (0 < e < min(w, h)); disk: center = [x, y] ([0, 0]), radius* (> 0),
//                  element_size* (0 < e < radius); both: symmetric (bool, false: a mesh
//                  mirror-symmetric about the vertical centre line); mesh: file* (relative to the scene file's
//                  directory, must exist), scale (> 0, a number or a length such as "1 mm", 1)
//   [[constraint]] body*, set*, vx and/or vy (velocity, at least one), ramp (time >= 0, 0)
//   [[traction]]   body*, set*, traction = [tx, ty] (pressure) xor pressure (pressure),
//                  ramp (time >= 0, 0)
//   [[probe]]      name* (unique), body*, point* = [x, y] (lengths)
//   [contact]      penalty (pressure > 0, default law), friction (>= 0, 0), tangential_penalty
//                  (pressure > 0, the penalty), buffer (length > 0, derived), check_every
//                  (int >= 1, 1), max_penetration (> 0, 0.5)
//   [[contact_law]] materials* = ["a", "b"], penalty* (> 0), friction (>= 0, 0),
//                  tangential_penalty (> 0, the penalty)
//   [[interface]]  name* (unique), groups* = ["a", "b"] (body groups; force on b from a)
//   [[sensors]]    name* (unique), body*, points* = [[x, y], ...] (lengths)
//   [fault]        the paper's fault model generator (see FaultSpec and scenarios/README.md)
//   [numerics]     preset = "draft" | "standard" | "reference" (none): sets run.dt_safety and,
//                  in a [fault] scene, fault.particle_element and fault.plate_element_teeth
//                  where the scene and --set leave them out (engine/scene/presets.hpp)
//   [effects]      contact, friction, damping, loads, sensors, probes = "auto" | "on" | "off"
//                  ("auto"; engine/effects.hpp)
//   [[stage]]      name* (unique), duration* (time > 0), settle (bool), settle_ratio (0 < r < 1,
//                  1e-3), min_duration (time >= 0), interface, normal_force, force_tolerance,
//                  drag (rate >= 0, 1/s, 0), series_every (int >= 1), snapshot_every (int >= 0)
//                  (both: [output]'s); [[constraint]] and [[traction]] take stage = "name" (a
//                  [[stage]]) to start with that stage
// Overrides "section.key=value" / "section.NAME-or-INDEX.key=value" edit the TOML tree first.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/scene/presets.hpp"
#include "engine/scene/scene_spec.hpp"
#include "engine/scene/units.hpp"

namespace gouge {
namespace {

namespace fs = std::filesystem;
using Keys = std::vector<std::string_view>;

constexpr std::string_view kTableSections[] = {"run",     "model",      "output",  "contact",
                                               "fault",   "effects",    "checkpoint",
                                               "numerics"};
constexpr std::string_view kArraySections[] = {"material",    "body",        "constraint",
                                               "traction",    "probe",       "contact_law",
                                               "interface",   "sensors",     "stage"};

bool is_table_section(std::string_view s) {
  return std::find(std::begin(kTableSections), std::end(kTableSections), s) !=
         std::end(kTableSections);
}
bool is_array_section(std::string_view s) {
  return std::find(std::begin(kArraySections), std::end(kArraySections), s) !=
         std::end(kArraySections);
}

std::string join(const Keys& names, std::string_view sep = ", ") {
  std::string out;
  for (std::string_view n : names) out += (out.empty() ? "" : std::string(sep)) + std::string(n);
  return out;
}

std::string valid_sections() {
  std::string out;
  for (std::string_view s : kTableSections)
    out += (out.empty() ? "[" : ", [") + std::string(s) + "]";
  for (std::string_view s : kArraySections) out += ", [[" + std::string(s) + "]]";
  return out;
}

std::string quoted_list(const Keys& values) {
  std::string out;
  for (std::string_view v : values) out += (out.empty() ? "\"" : ", \"") + std::string(v) + "\"";
  return out;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  return std::string(s.substr(b, s.find_last_not_of(" \t") - b + 1));
}

// A value as written, for range messages: "-5 kg/m^3" (quoted), 0.5, [ 1, 2 ].
std::string value_text(const toml::node& n) {
  if (const auto* s = n.as_string()) return "\"" + clipped(s->get()) + "\"";
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) return format_number(f->get());
  if (const auto* a = n.as_array()) {
    std::ostringstream os;
    os << *a;
    return clipped(os.str());
  }
  return describe_node(n);
}

struct Context {
  std::string file;  // the path as given, for messages
  fs::path dir;      // directory relative paths are resolved against
  std::map<const toml::node*, std::string> override_of;  // nodes an override put in the tree

  // "scene.toml:12", "scene.toml: override 'run.steps=5'", or "scene.toml" when unknown.
  std::string at(const toml::node& n) const {
    if (auto it = override_of.find(&n); it != override_of.end())
      return file + ": override '" + it->second + "'";
    const auto line = n.source().begin.line;
    return line ? file + ":" + std::to_string(line) : file;
  }

  void mark(const toml::node& n, const std::string& override_text) {
    override_of[&n] = override_text;
    if (const auto* t = n.as_table())
      for (auto&& [k, v] : *t) mark(v, override_text);
    if (const auto* a = n.as_array())
      for (const toml::node& v : *a) mark(v, override_text);
  }
  void unmark(const toml::node& n) {
    override_of.erase(&n);
    if (const auto* t = n.as_table())
      for (auto&& [k, v] : *t) unmark(v);
    if (const auto* a = n.as_array())
      for (const toml::node& v : *a) unmark(v);
  }
};

// One section table ([run]) or array entry ([[material]] #0) with typed, checked accessors.
class Entry {
 public:
  Entry(const Context& ctx, const toml::table& table, std::string label, std::string prefix)
      : ctx_(ctx), table_(table), label_(std::move(label)), prefix_(std::move(prefix)) {}

  const std::string& label() const { return label_; }
  int line() const { return static_cast<int>(table_.source().begin.line); }
  std::string at() const { return ctx_.at(table_); }
  void rename(std::string label, std::string prefix) {
    label_ = std::move(label);
    prefix_ = std::move(prefix);
  }

  // Unknown keys are errors; `section` is how the message names the table ("[[material]]").
  void check_keys(std::string_view section, const Keys& valid) const {
    for (auto&& [k, v] : table_)
      if (std::find(valid.begin(), valid.end(), k.str()) == valid.end())
        throw InputError(ctx_.at(v) + ": unknown key '" + clipped(k.str()) + "' in " +
                         std::string(section) + "; valid keys: " + join(valid));
  }

  const toml::node* find(std::string_view key) const { return table_.get(key); }
  bool has(std::string_view key) const { return find(key) != nullptr; }

  std::string where(std::string_view key) const {
    return where(has(key) ? *find(key) : table_, key);
  }
  std::string where(const toml::node& n, std::string_view key) const {
    return ctx_.at(n) + ": key '" + prefix_ + "." + std::string(key) + "'";
  }

  [[noreturn]] void missing(std::string_view key) const {
    throw InputError(at() + ": " + label_ + " is missing required key '" + std::string(key) + "'");
  }
  const toml::node& required(std::string_view key) const {
    if (const auto* n = find(key)) return *n;
    missing(key);
  }

  // Throws unless `ok`: "<where>: <value> is out of range: <requirement>".
  void check(bool ok, std::string_view key, const std::string& requirement) const {
    if (ok) return;
    const auto* n = find(key);
    throw InputError(where(n ? *n : table_, key) + ": " + (n ? value_text(*n) : "the default") +
                     " is out of range: " + requirement);
  }

  std::optional<double> quantity(std::string_view key, Dimension dim) const {
    const auto* n = find(key);
    if (!n) return std::nullopt;
    return value_as(*n, dim, where(*n, key));
  }
  double quantity(std::string_view key, Dimension dim, double fallback) const {
    return quantity(key, dim).value_or(fallback);
  }
  double required_quantity(std::string_view key, Dimension dim) const {
    return value_as(required(key), dim, where(required(key), key));
  }

  std::optional<std::string> string(std::string_view key) const {
    const auto* n = find(key);
    if (!n) return std::nullopt;
    if (const auto* s = n->as_string()) return s->get();
    throw InputError(where(*n, key) + ": expected a string, got " + describe_node(*n));
  }
  std::string required_string(std::string_view key) const {
    required(key);
    std::string s = *string(key);
    if (s.empty()) throw InputError(where(key) + ": must not be empty");
    return s;
  }
  // One of `allowed`, else an error listing them.
  std::optional<std::string> choice(std::string_view key, const Keys& allowed) const {
    auto s = string(key);
    if (s && std::find(allowed.begin(), allowed.end(), *s) == allowed.end())
      throw InputError(where(key) + ": \"" + *s +
                       "\" is not allowed; allowed values: " + quoted_list(allowed));
    return s;
  }

  std::optional<bool> boolean(std::string_view key) const {
    const auto* n = find(key);
    if (!n) return std::nullopt;
    if (const auto* b = n->as_boolean()) return b->get();
    throw InputError(where(*n, key) + ": expected true or false, got " + describe_node(*n));
  }

  // An integer; a float with an integral value (1e3) is accepted.
  std::optional<std::int64_t> integer(std::string_view key) const {
    const auto* n = find(key);
    if (!n) return std::nullopt;
    if (const auto* i = n->as_integer()) return i->get();
    if (const auto* f = n->as_floating_point()) {
      const double v = f->get();
      if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9.0e15)
        return static_cast<std::int64_t>(v);
    }
    throw InputError(where(*n, key) + ": expected an integer, got " + describe_node(*n));
  }

  // [x, y], each of dimension `dim`.
  std::optional<std::array<double, 2>> pair(std::string_view key, Dimension dim) const {
    const auto* n = find(key);
    if (!n) return std::nullopt;
    const auto* a = n->as_array();
    if (!a || a->size() != 2)
      throw InputError(where(*n, key) + ": expected an array [x, y] of 2 values, each " +
                       describe(dim) + ", got " + describe_node(*n));
    std::array<double, 2> out{};
    for (std::size_t i = 0; i < 2; ++i)
      out[i] =
          value_as(*a->get(i), dim, where(*n, std::string(key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::array<double, 2> required_pair(std::string_view key, Dimension dim) const {
    required(key);
    return *pair(key, dim);
  }

 private:
  const Context& ctx_;
  const toml::table& table_;
  std::string label_;   // "[run]", "[[material]] 'rubber'", "[[constraint]] #0"
  std::string prefix_;  // "run", "material.rubber", "constraint.0"
};

// The entries of an array-of-tables section, each checked to be a table.
std::vector<Entry> entries(const Context& ctx, const toml::table& root, std::string_view section) {
  std::vector<Entry> out;
  const auto* n = root.get(section);
  if (!n) return out;
  const std::string s(section);
  const auto* a = n->as_array();
  if (!a)
    throw InputError(ctx.at(*n) + ": '" + s + "' must be an array of tables: write [[" + s +
                     "]] for each entry");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* t = a->get(i)->as_table();
    if (!t)
      throw InputError(ctx.at(*a->get(i)) + ": '" + s + "' must be an array of tables: write [[" +
                       s + "]] for each entry");
    out.emplace_back(ctx, *t, "[[" + s + "]] #" + std::to_string(i), s + "." + std::to_string(i));
  }
  return out;
}

// Reads the required, unique `name` and relabels the entry with it.
std::string entry_name(Entry& e, std::string_view section, std::map<std::string, int>& seen) {
  std::string name = e.required_string("name");
  if (auto [it, fresh] = seen.emplace(name, e.line()); !fresh)
    throw InputError(e.where("name") + ": duplicate " + std::string(section) + " name '" + name +
                     "' (first defined at line " + std::to_string(it->second) + ")");
  e.rename("[[" + std::string(section) + "]] '" + name + "'", std::string(section) + "." + name);
  return name;
}

// The body an entry refers to by its `body` key.
std::string body_ref(const Entry& e, const std::vector<BodySpec>& bodies) {
  std::string name = e.required_string("body");
  if (std::none_of(bodies.begin(), bodies.end(),
                   [&](const BodySpec& b) { return b.name == name; })) {
    std::string known;
    for (const BodySpec& b : bodies) known += (known.empty() ? "" : ", ") + b.name;
    throw InputError(e.where("body") + ": unknown body '" + name + "'; bodies: " + known);
  }
  return name;
}

void read_run(const Entry& e, RunSpec& run) {
  e.check_keys("[run]", {"dt", "dt_safety", "end_time", "steps", "allow_unstable_dt", "threads",
                         "progress_interval", "stop_on_balance_error", "max_speed", "guard_every"});
  run.dt = e.quantity("dt", kTime);
  if (run.dt) e.check(*run.dt > 0, "dt", "must be > 0");
  run.dt_safety = e.quantity("dt_safety", kDimensionless, run.dt_safety);
  e.check(run.dt_safety > 0 && run.dt_safety <= 1, "dt_safety", "must satisfy 0 < dt_safety <= 1");
  run.end_time = e.quantity("end_time", kTime);
  if (run.end_time) e.check(*run.end_time > 0, "end_time", "must be > 0");
  run.steps = e.integer("steps");
  if (run.steps) e.check(*run.steps > 0, "steps", "must be > 0");
  if (run.end_time && run.steps)
    throw InputError(e.where("steps") +
                     ": [run] has both 'end_time' and 'steps'; give exactly one");
  if (!run.end_time && !run.steps)
    throw InputError(e.at() +
                     ": [run] is missing required key 'end_time' or 'steps' (give "
                     "exactly one)");
  run.allow_unstable_dt = e.boolean("allow_unstable_dt").value_or(run.allow_unstable_dt);
  const auto threads = e.integer("threads").value_or(run.threads);
  e.check(threads >= 0 && threads <= 4096, "threads",
          "must satisfy 0 <= threads <= 4096 (0: all cores)");
  run.threads = static_cast<int>(threads);
  run.progress_interval = e.quantity("progress_interval", kTime, run.progress_interval);
  e.check(run.progress_interval >= 0, "progress_interval", "must be >= 0");
  run.stop_on_balance_error = e.quantity("stop_on_balance_error", kDimensionless);
  if (run.stop_on_balance_error)
    e.check(*run.stop_on_balance_error > 0, "stop_on_balance_error",
            "must be > 0 (a fraction of the largest energy term, e.g. 0.01)");
  run.max_speed = e.quantity("max_speed", kVelocity);
  if (run.max_speed) e.check(*run.max_speed > 0, "max_speed", "must be > 0");
  run.guard_every = e.integer("guard_every").value_or(run.guard_every);
  e.check(run.guard_every >= 1, "guard_every", "must be >= 1 (steps between guard checks)");
}

void read_model(const Entry& e, ModelSpec& model) {
  e.check_keys("[model]", {"plane", "gravity", "gravity_ramp"});
  const auto plane = e.choice("plane", {"strain", "stress"});
  if (plane) model.plane = *plane == "stress" ? PlaneMode::Stress : PlaneMode::Strain;
  model.gravity = e.pair("gravity", kAcceleration).value_or(model.gravity);
  model.gravity_ramp = e.quantity("gravity_ramp", kTime, model.gravity_ramp);
  e.check(model.gravity_ramp >= 0, "gravity_ramp", "must be >= 0");
}

void read_output(const Entry& e, OutputSpec& out) {
  e.check_keys("[output]", {"file", "series_every", "snapshot_every", "energy"});
  out.file = e.string("file").value_or(out.file);
  out.series_every = e.integer("series_every").value_or(out.series_every);
  e.check(out.series_every >= 1, "series_every", "must be >= 1");
  out.snapshot_every = e.integer("snapshot_every").value_or(out.snapshot_every);
  e.check(out.snapshot_every >= 0, "snapshot_every", "must be >= 0 (0: first and last step only)");
  out.energy = e.boolean("energy").value_or(out.energy);
}

void read_checkpoint(const Entry& e, CheckpointSpec& c) {
  e.check_keys("[checkpoint]", {"file", "every_steps", "every_wall"});
  c.file = e.string("file").value_or(c.file);
  c.every_steps = e.integer("every_steps").value_or(c.every_steps);
  e.check(c.every_steps >= 0, "every_steps", "must be >= 0 (0: no checkpoints by step count)");
  c.every_wall = e.quantity("every_wall", kTime, c.every_wall);
  e.check(c.every_wall >= 0 && c.every_wall <= 1e9, "every_wall",
          "must satisfy 0 <= every_wall <= 1e9 s (0: no checkpoints by wall-clock time)");
}

// `name` must be a [[material]] of the scene; the error lists the ones there are.
void require_material(const Entry& e, std::string_view key, const std::string& name,
                      const std::vector<MaterialSpec>& materials) {
  if (std::any_of(materials.begin(), materials.end(),
                  [&](const MaterialSpec& m) { return m.name == name; }))
    return;
  std::string known;
  for (const MaterialSpec& m : materials) known += (known.empty() ? "" : ", ") + m.name;
  throw InputError(e.where(key) + ": unknown material '" + name + "'; " +
                   (known.empty() ? "the scene defines no [[material]]" : "materials: " + known));
}

MaterialSpec read_material(Entry& e, std::map<std::string, int>& seen) {
  e.check_keys("[[material]]", {"name", "density", "young", "poisson", "damping"});
  MaterialSpec m;
  m.line = e.line();
  m.name = entry_name(e, "material", seen);
  m.density = e.required_quantity("density", kDensity);
  e.check(m.density > 0, "density", "must be > 0");
  m.young = e.required_quantity("young", kPressure);
  e.check(m.young > 0, "young", "must be > 0");
  m.poisson = e.required_quantity("poisson", kDimensionless);
  e.check(m.poisson < 0.5, "poisson",
          "must be < 0.5 (allowed range -1 < poisson < 0.5; 0.5 is incompressible, which the "
          "explicit solver cannot represent)");
  e.check(m.poisson > -1, "poisson", "must be > -1 (allowed range -1 < poisson < 0.5)");
  m.damping_ratio = e.quantity("damping", kDimensionless, 0.0);
  e.check(m.damping_ratio >= 0, "damping", "must be >= 0 (a damping ratio)");
  return m;
}

BodySpec read_body(Entry& e, const Context& ctx, const std::vector<MaterialSpec>& materials,
                   std::map<std::string, int>& seen) {
  static const Keys kRectangle = {"origin", "size", "element_size", "symmetric"};
  static const Keys kDisk = {"center", "radius", "element_size", "symmetric"};
  static const Keys kMesh = {"file", "scale"};
  e.check_keys("[[body]]",
               {"name", "material", "group", "kind", "shape", "velocity", "angular_velocity",
                "origin", "size", "center", "radius", "element_size", "symmetric", "file",
                "scale"});
  BodySpec b;
  b.line = e.line();
  b.name = entry_name(e, "body", seen);
  b.material = e.required_string("material");
  require_material(e, "material", b.material, materials);
  b.group = e.string("group").value_or(b.name);
  b.kind = e.choice("kind", {"deformable", "rigid", "fixed"}).value_or(b.kind);
  e.required("shape");
  const std::string shape = *e.choice("shape", {"rectangle", "disk", "mesh"});
  const Keys& own = shape == "rectangle" ? kRectangle : shape == "disk" ? kDisk : kMesh;
  for (const Keys* others : {&kRectangle, &kDisk, &kMesh})
    for (std::string_view k : *others)
      if (e.has(k) && std::find(own.begin(), own.end(), k) == own.end())
        throw InputError(e.where(k) + ": does not apply to shape = \"" + shape + "\" (keys for " +
                         shape + ": " + join(own) + ")");
  if (shape == "rectangle") {
    b.shape = ShapeKind::Rectangle;
    b.origin = e.pair("origin", kLength).value_or(b.origin);
    b.size = e.required_pair("size", kLength);
    e.check(b.size[0] > 0 && b.size[1] > 0, "size", "width and height must be > 0");
    b.element_size = e.required_quantity("element_size", kLength);
    const double side = std::min(b.size[0], b.size[1]);
    e.check(b.element_size > 0 && b.element_size < side, "element_size",
            "must satisfy 0 < element_size < " + format_number(side) +
                " m (the smaller side of the rectangle)");
  } else if (shape == "disk") {
    b.shape = ShapeKind::Disk;
    b.center = e.pair("center", kLength).value_or(b.center);
    b.radius = e.required_quantity("radius", kLength);
    e.check(b.radius > 0, "radius", "must be > 0");
    b.element_size = e.required_quantity("element_size", kLength);
    e.check(b.element_size > 0 && b.element_size < b.radius, "element_size",
            "must satisfy 0 < element_size < " + format_number(b.radius) + " m (the disk radius)");
  } else {
    b.shape = ShapeKind::MeshFile;
    const std::string file = e.required_string("file");
    const fs::path resolved = (ctx.dir / fs::path(file)).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec))
      throw InputError(
          e.where("file") + ": mesh file '" + resolved.string() +
          "' does not exist (relative paths are taken from the scene file's directory)");
    b.file = resolved.string();
    if (const auto* n = e.find("scale")) {
      std::optional<Quantity> q;
      if (const auto* s = n->as_string()) try {
          q = parse_quantity(s->get());
        } catch (const InputError&) {
        }
      b.scale = q && q->dim == kLength ? q->value : value_as(*n, kDimensionless, e.where("scale"));
      e.check(b.scale > 0, "scale", "must be > 0");
    }
  }
  b.symmetric = e.boolean("symmetric").value_or(false);
  b.velocity = e.pair("velocity", kVelocity).value_or(b.velocity);
  b.angular_velocity = e.quantity("angular_velocity", kAngularVelocity, 0.0);
  return b;
}

ConstraintSpec read_constraint(const Entry& e, const std::vector<BodySpec>& bodies) {
  e.check_keys("[[constraint]]", {"body", "set", "vx", "vy", "ramp", "start", "stage"});
  ConstraintSpec c;
  c.line = e.line();
  c.body = body_ref(e, bodies);
  c.set = e.required_string("set");
  c.vx = e.quantity("vx", kVelocity);
  c.vy = e.quantity("vy", kVelocity);
  if (!c.vx && !c.vy)
    throw InputError(e.at() + ": " + e.label() + " needs at least one of 'vx' or 'vy'");
  c.ramp = e.quantity("ramp", kTime, 0.0);
  e.check(c.ramp >= 0, "ramp", "must be >= 0");
  c.start = e.quantity("start", kTime, 0.0);
  e.check(c.start >= 0, "start", "must be >= 0");
  c.stage = e.string("stage").value_or("");
  return c;
}

TractionSpec read_traction(const Entry& e, const std::vector<BodySpec>& bodies) {
  e.check_keys("[[traction]]", {"body", "set", "traction", "pressure", "ramp", "stage"});
  TractionSpec t;
  t.line = e.line();
  t.body = body_ref(e, bodies);
  t.set = e.required_string("set");
  t.traction = e.pair("traction", kPressure);
  t.pressure = e.quantity("pressure", kPressure);
  if (t.traction.has_value() == t.pressure.has_value())
    throw InputError(e.at() + ": " + e.label() +
                     " needs exactly one of 'traction' = [tx, ty] or 'pressure'" +
                     (t.traction ? " (both are given)" : ""));
  t.ramp = e.quantity("ramp", kTime, 0.0);
  e.check(t.ramp >= 0, "ramp", "must be >= 0");
  t.stage = e.string("stage").value_or("");
  return t;
}

ProbeSpec read_probe(Entry& e, const std::vector<BodySpec>& bodies,
                     std::map<std::string, int>& seen) {
  e.check_keys("[[probe]]", {"name", "body", "point"});
  ProbeSpec p;
  p.line = e.line();
  p.name = entry_name(e, "probe", seen);
  p.body = body_ref(e, bodies);
  p.point = e.required_pair("point", kLength);
  return p;
}

void read_contact(const Entry& e, ContactSpec& c) {
  e.check_keys("[contact]", {"penalty", "friction", "tangential_penalty", "buffer", "check_every",
                             "max_penetration"});
  c.line = e.line();
  c.penalty = e.quantity("penalty", kPressure);
  if (c.penalty) e.check(*c.penalty > 0, "penalty", "must be > 0");
  c.friction = e.quantity("friction", kDimensionless, 0.0);
  e.check(c.friction >= 0, "friction", "must be >= 0 (a Coulomb coefficient)");
  c.tangential_penalty = e.quantity("tangential_penalty", kPressure);
  if (c.tangential_penalty) e.check(*c.tangential_penalty > 0, "tangential_penalty", "must be > 0");
  c.buffer = e.quantity("buffer", kLength);
  if (c.buffer) e.check(*c.buffer > 0, "buffer", "must be > 0");
  c.check_every = e.integer("check_every").value_or(c.check_every);
  e.check(c.check_every >= 1, "check_every", "must be >= 1 (steps between displacement checks)");
  c.max_penetration = e.quantity("max_penetration", kDimensionless, c.max_penetration);
  e.check(c.max_penetration > 0, "max_penetration",
          "must be > 0 (a fraction of the smaller element altitude of a pair, e.g. 0.5)");
}

void read_effects(const Entry& e, EffectsSpec& fx) {
  e.check_keys("[effects]", {"contact", "friction", "damping", "loads", "sensors", "probes"});
  auto one = [&](std::string_view key, EffectSwitch& sw) {
    const auto v = e.choice(key, {"auto", "on", "off"});
    if (!v) return;
    sw.value = *v == "on" ? Switch::On : *v == "off" ? Switch::Off : Switch::Auto;
    sw.where = e.where(key);
  };
  one("contact", fx.contact);
  one("friction", fx.friction);
  one("damping", fx.damping);
  one("loads", fx.loads);
  one("sensors", fx.sensors);
  one("probes", fx.probes);
}

// A ["a", "b"] pair of names.
std::array<std::string, 2> name_pair(const Entry& e, std::string_view key) {
  e.required(key);
  const auto* arr = e.find(key)->as_array();
  if (!arr || arr->size() != 2 || !arr->get(0)->is_string() || !arr->get(1)->is_string())
    throw InputError(e.where(key) + ": must be two names, e.g. [\"particle\", \"plate\"]");
  return {arr->get(0)->as_string()->get(), arr->get(1)->as_string()->get()};
}

ContactLawSpec read_contact_law(const Entry& e, const std::vector<MaterialSpec>& materials) {
  e.check_keys("[[contact_law]]", {"materials", "penalty", "friction", "tangential_penalty"});
  ContactLawSpec l;
  l.line = e.line();
  const auto names = name_pair(e, "materials");
  for (const auto& n : names) require_material(e, "materials", n, materials);
  l.material_a = names[0];
  l.material_b = names[1];
  l.penalty = e.required_quantity("penalty", kPressure);
  e.check(l.penalty > 0, "penalty", "must be > 0");
  l.friction = e.quantity("friction", kDimensionless, 0.0);
  e.check(l.friction >= 0, "friction", "must be >= 0 (a Coulomb coefficient)");
  l.tangential_penalty = e.quantity("tangential_penalty", kPressure);
  if (l.tangential_penalty) e.check(*l.tangential_penalty > 0, "tangential_penalty", "must be > 0");
  return l;
}

InterfaceSpec read_interface(Entry& e, const std::vector<BodySpec>& bodies,
                             std::map<std::string, int>& seen) {
  e.check_keys("[[interface]]", {"name", "groups"});
  InterfaceSpec i;
  i.line = e.line();
  i.name = entry_name(e, "interface", seen);
  const auto groups = name_pair(e, "groups");
  for (const auto& g : groups)
    if (std::none_of(bodies.begin(), bodies.end(), [&](const BodySpec& b) { return b.group == g; })) {
      std::string known;
      for (const BodySpec& b : bodies)
        if (known.find(b.group) == std::string::npos) known += (known.empty() ? "" : ", ") + b.group;
      throw InputError(e.where("groups") + ": no body is in group '" + g + "'; groups: " + known);
    }
  i.group_a = groups[0];
  i.group_b = groups[1];
  return i;
}

SensorSpec read_sensors(Entry& e, const std::vector<BodySpec>& bodies,
                        std::map<std::string, int>& seen) {
  e.check_keys("[[sensors]]", {"name", "body", "points"});
  SensorSpec s;
  s.line = e.line();
  s.name = entry_name(e, "sensors", seen);
  s.body = body_ref(e, bodies);
  e.required("points");
  const auto* arr = e.find("points")->as_array();
  if (!arr || arr->empty())
    throw InputError(e.where("points") + ": must be a non-empty array of [x, y] points");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* pt = arr->get(i)->as_array();
    if (!pt || pt->size() != 2)
      throw InputError(e.where("points") + ": point " + std::to_string(i) + " must be [x, y]");
    const std::string where = e.where("points") + " point " + std::to_string(i);
    s.points.push_back({value_as(*pt->get(0), kLength, where), value_as(*pt->get(1), kLength, where)});
  }
  return s;
}

void read_fault(const Entry& e, FaultSpec& f) {
  e.check_keys("[fault]",
               {"plate_size", "tooth_diameter", "tooth_gap", "plate_element_teeth",
                "plate_element_far", "plate_grading", "bar_height", "bar_element", "gouge_length",
                "gouge_height", "particles", "particle_diameters", "large_fraction",
                "particle_element", "min_gap", "seed", "sensor_margin", "normal_load",
                "shear_velocity", "load_ramp", "shear_start", "shear_ramp", "particle_material",
                "plate_material", "bar_material", "foam_material", "bar_friction",
                "consolidation_drag", "shear_drag", "foam_height", "bar_penalty", "particle_kind"});
  f.line = e.line();
  auto positive = [&](std::string_view key, double& v, Dimension dim) {
    v = e.quantity(key, dim, v);
    e.check(v > 0, key, "must be > 0");
  };
  f.plate_size = e.pair("plate_size", kLength).value_or(f.plate_size);
  e.check(f.plate_size[0] > 0 && f.plate_size[1] > 0, "plate_size", "width and height must be > 0");
  positive("tooth_diameter", f.tooth_diameter, kLength);
  f.tooth_gap = e.quantity("tooth_gap", kLength, f.tooth_gap);
  e.check(f.tooth_gap >= 0, "tooth_gap", "must be >= 0");
  positive("plate_element_teeth", f.plate_element_teeth, kLength);
  positive("plate_element_far", f.plate_element_far, kLength);
  positive("plate_grading", f.plate_grading, kLength);
  positive("bar_height", f.bar_height, kLength);
  positive("bar_element", f.bar_element, kLength);
  positive("gouge_length", f.gouge_length, kLength);
  e.check(f.gouge_length < f.plate_size[0], "gouge_length",
          "must be shorter than the plate width (the foam blocks fill the rest)");
  positive("gouge_height", f.gouge_height, kLength);
  if (const auto n = e.integer("particles")) {
    e.check(*n > 0, "particles", "must be > 0");
    f.particles = static_cast<std::size_t>(*n);
  }
  f.particle_diameters = e.pair("particle_diameters", kLength).value_or(f.particle_diameters);
  e.check(f.particle_diameters[0] > 0 && f.particle_diameters[1] >= f.particle_diameters[0],
          "particle_diameters", "must be [small, large] with 0 < small <= large");
  f.large_fraction = e.quantity("large_fraction", kDimensionless, f.large_fraction);
  e.check(f.large_fraction >= 0 && f.large_fraction <= 1, "large_fraction", "must be in [0, 1]");
  positive("particle_element", f.particle_element, kLength);
  e.check(f.particle_element < 0.5 * f.particle_diameters[0], "particle_element",
          "must be below the small particle radius");
  f.min_gap = e.quantity("min_gap", kLength, f.min_gap);
  e.check(f.min_gap >= 0, "min_gap", "must be >= 0");
  if (const auto n = e.integer("seed")) {
    e.check(*n >= 0, "seed", "must be >= 0");
    f.seed = static_cast<std::uint64_t>(*n);
  }
  f.sensor_margin = e.quantity("sensor_margin", kLength, f.sensor_margin);
  e.check(f.sensor_margin >= 0 && 2 * f.sensor_margin < f.gouge_length, "sensor_margin",
          "must be >= 0 and leave sensors: 2 x sensor_margin < gouge_length");
  f.normal_load = e.quantity("normal_load", kPressure, f.normal_load);
  e.check(f.normal_load > 0, "normal_load", "must be > 0 (a compressive normal load P)");
  f.shear_velocity = e.quantity("shear_velocity", kVelocity, f.shear_velocity);
  e.check(f.shear_velocity >= 0, "shear_velocity", "must be >= 0");
  f.load_ramp = e.quantity("load_ramp", kTime, f.load_ramp);
  e.check(f.load_ramp >= 0, "load_ramp", "must be >= 0");
  f.shear_start = e.quantity("shear_start", kTime, f.shear_start);
  e.check(f.shear_start >= 0, "shear_start", "must be >= 0");
  f.shear_ramp = e.quantity("shear_ramp", kTime, f.shear_ramp);
  e.check(f.shear_ramp >= 0, "shear_ramp", "must be >= 0");
  f.consolidation_drag = e.quantity("consolidation_drag", kAngularVelocity, f.consolidation_drag);
  e.check(f.consolidation_drag >= 0, "consolidation_drag", "must be >= 0 (1/s)");
  f.shear_drag = e.quantity("shear_drag", kAngularVelocity, f.shear_drag);
  e.check(f.shear_drag >= 0, "shear_drag", "must be >= 0 (1/s)");
  if (e.has("bar_penalty")) {
    f.bar_penalty = e.quantity("bar_penalty", kPressure, 0.0);
    e.check(*f.bar_penalty > 0, "bar_penalty", "must be > 0");
  }
  if (e.has("foam_height")) {
    f.foam_height = e.quantity("foam_height", kLength, 0.0);
    e.check(*f.foam_height > 0, "foam_height", "must be > 0");
  }
  f.particle_material = e.string("particle_material").value_or(f.particle_material);
  f.plate_material = e.string("plate_material").value_or(f.plate_material);
  f.bar_material = e.string("bar_material").value_or(f.bar_material);
  f.foam_material = e.string("foam_material").value_or(f.foam_material);
  f.bar_friction = e.quantity("bar_friction", kDimensionless, f.bar_friction);
  e.check(f.bar_friction >= 0, "bar_friction", "must be >= 0");
  f.particle_kind = e.choice("particle_kind", {"deformable", "rigid"}).value_or(f.particle_kind);
}

StageSpec read_stage(Entry& e, std::map<std::string, int>& seen) {
  e.check_keys("[[stage]]", {"name", "duration", "settle", "settle_ratio", "min_duration",
                             "interface", "normal_force", "force_tolerance", "drag",
                             "series_every", "snapshot_every"});
  StageSpec st;
  st.line = e.line();
  st.name = entry_name(e, "stage", seen);
  st.duration = e.required_quantity("duration", kTime);
  e.check(st.duration > 0, "duration", "must be > 0");
  st.settle = e.boolean("settle").value_or(false);
  st.settle_ratio = e.quantity("settle_ratio", kDimensionless, st.settle_ratio);
  e.check(st.settle_ratio > 0 && st.settle_ratio < 1, "settle_ratio", "must satisfy 0 < settle_ratio < 1");
  st.min_duration = e.quantity("min_duration", kTime, 0.0);
  e.check(st.min_duration >= 0 && st.min_duration <= st.duration, "min_duration",
          "must satisfy 0 <= min_duration <= duration");
  st.interface = e.string("interface").value_or("");
  if (!st.interface.empty()) {
    st.normal_force = e.required_quantity("normal_force", kForcePerLength);
    e.check(st.normal_force > 0, "normal_force", "must be > 0 (N/m)");
  }
  st.force_tolerance = e.quantity("force_tolerance", kDimensionless, st.force_tolerance);
  e.check(st.force_tolerance > 0 && st.force_tolerance < 1, "force_tolerance",
          "must satisfy 0 < force_tolerance < 1");
  st.drag = e.quantity("drag", kAngularVelocity, 0.0);
  e.check(st.drag >= 0, "drag", "must be >= 0 (1/s)");
  st.series_every = e.integer("series_every");
  if (st.series_every) e.check(*st.series_every >= 1, "series_every", "must be >= 1");
  st.snapshot_every = e.integer("snapshot_every");
  if (st.snapshot_every)
    e.check(*st.snapshot_every >= 0, "snapshot_every",
            "must be >= 0 (0: no snapshots during the stage)");
  return st;
}

// Applies one "section.key=value" or "section.SELECTOR.key=value" to the TOML tree.
void apply_override(toml::table& root, const std::string& text, Context& ctx) {
  auto bad = [&](const std::string& why) -> InputError {
    return InputError(ctx.file + ": override '" + text + "': " + why);
  };
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw bad("expected section.key=value");
  std::vector<std::string> parts;
  const std::string_view lhs = std::string_view(text).substr(0, eq);
  for (std::size_t b = 0;;) {
    const auto dot = lhs.find('.', b);
    parts.push_back(trim(lhs.substr(b, dot == std::string_view::npos ? dot : dot - b)));
    if (dot == std::string_view::npos) break;
    b = dot + 1;
  }
  if (parts.size() < 2 ||
      std::any_of(parts.begin(), parts.end(), [](auto& p) { return p.empty(); }))
    throw bad("expected section.key=value (or section.NAME.key=value for [[arrays]])");
  const std::string& section = parts.front();
  const std::string& key = parts.back();
  toml::table* target = nullptr;
  if (is_table_section(section)) {
    if (parts.size() != 2) throw bad("[" + section + "] keys are set as " + section + ".KEY=VALUE");
    if (!root.contains(section)) {
      root.insert(section, toml::table{});
      ctx.mark(*root.get(section), text);
    }
    target = root.get(section)->as_table();
    if (!target) throw bad("'" + section + "' in the scene is not a table [" + section + "]");
  } else if (is_array_section(section)) {
    if (parts.size() < 3)
      throw bad("[[" + section + "]] entries are selected by name or 0-based index: " + section +
                ".NAME." + key + "=VALUE or " + section + ".0." + key + "=VALUE");
    std::string selector = parts[1];
    for (std::size_t i = 2; i + 1 < parts.size(); ++i) selector += "." + parts[i];
    auto* node = root.get(section);
    auto* arr = node ? node->as_array() : nullptr;
    if (node && !arr)
      throw bad("'" + section + "' in the scene is not an array of tables [[" + section + "]]");
    std::string names;
    for (std::size_t i = 0; arr && i < arr->size() && !target; ++i) {
      auto* t = arr->get(i)->as_table();
      const auto name = t ? (*t)["name"].value<std::string>() : std::nullopt;
      if (name && *name == selector) target = t;
      if (name) names += (names.empty() ? "" : ", ") + *name;
    }
    const std::size_t count = arr ? arr->size() : 0;
    if (!target && std::all_of(selector.begin(), selector.end(),
                               [](char c) { return c >= '0' && c <= '9'; })) {
      const std::size_t index = selector.size() < 10 ? std::stoul(selector) : count;
      if (index >= count)
        throw bad("index " + selector + " is out of range: the scene has " + std::to_string(count) +
                  " [[" + section + "]] entries");
      target = arr->get(index)->as_table();
      if (!target) throw bad("[[" + section + "]] #" + selector + " is not a table");
    }
    if (!target)
      throw bad("no [[" + section + "]] entry named '" + selector + "'" +
                (names.empty() ? std::string(" (there are none)") : " (entries: " + names + ")"));
  } else {
    throw bad("unknown section '" + section + "'; valid sections: " + valid_sections());
  }

  const std::string value = trim(std::string_view(text).substr(eq + 1));
  if (auto* old = target->get(key)) ctx.unmark(*old);
  bool parsed = false;
  if (!value.empty()) {
    try {
      toml::table t = toml::parse("v = " + value);
      if (t.size() == 1 && t.contains("v")) {
        std::move(*t.get("v")).visit([&](auto&& v) {
          target->insert_or_assign(key, std::move(v));
        });
        parsed = true;
      }
    } catch (const toml::parse_error&) {
    }
  }
  if (!parsed) target->insert_or_assign(key, value);
  ctx.mark(*target->get(key), text);
}

// [numerics] preset: puts the preset's knobs into the TOML tree where the scene (with its
// overrides) has none, before the sections are read, so they are checked like any value and
// messages about them name the preset.
void apply_numerics_preset(const Entry& e, toml::table& root, Context& ctx, NumericsSpec& out) {
  e.check_keys("[numerics]", {"preset"});
  Keys names;
  for (const NumericsPreset& p : kNumericsPresets) names.push_back(p.name);
  const auto name = e.choice("preset", names);
  if (!name) return;
  out.preset = *name;
  const NumericsPreset& p = *find_numerics_preset(*name);
  auto fill = [&](const char* section, const char* key, double value, const std::string& shown) {
    auto* node = root.get(section);
    auto* t = node ? node->as_table() : nullptr;
    if (!t) return;
    const std::string full = std::string(section) + "." + key;
    // An explicit run.dt makes dt_safety moot: the scene chose its step.
    if (t->contains(key) || (full == "run.dt_safety" && t->contains("dt"))) {
      out.kept.push_back(full);
      return;
    }
    t->insert(key, value);
    ctx.mark(*t->get(key), "numerics.preset = \"" + *name + "\" sets " + full + " = " + shown);
    out.set.push_back(full + " = " + shown);
  };
  if (!root.contains("run")) root.insert("run", toml::table{});
  fill("run", "dt_safety", p.dt_safety, format_number(p.dt_safety));
  fill("fault", "particle_element", p.particle_element, format_number(p.particle_element * 1e3) + " mm");
  fill("fault", "plate_element_teeth", p.plate_element_teeth,
       format_number(p.plate_element_teeth * 1e3) + " mm");
}

// Top level: only known sections, each of the right kind.
void check_sections(const Context& ctx, const toml::table& root) {
  for (auto&& [k, v] : root) {
    const std::string name(k.str());
    if (is_table_section(name)) {
      if (!v.is_table())
        throw InputError(ctx.at(v) + ": '" + name + "' must be a table: write [" + name + "] once");
    } else if (!is_array_section(name)) {
      if (v.is_table() || v.is_array_of_tables())
        throw InputError(ctx.at(v) + ": unknown section [" + clipped(name) +
                         "]; valid sections: " + valid_sections());
      throw InputError(
          ctx.at(v) + ": unknown key '" + clipped(name) +
          "' at the top level (keys belong in a section); valid sections: " + valid_sections());
    }
  }
}

}  // namespace

SceneSpec parse_scene_text(const std::string& text, const std::string& path,
                           const std::vector<std::string>& overrides) {
  const bool from_string = path.size() >= 2 && path.front() == '<' && path.back() == '>';
  Context ctx{path, from_string ? fs::path() : fs::path(path).parent_path(), {}};
  SceneSpec spec;
  spec.path = path;
  spec.text = text;
  spec.overrides = overrides;
  spec.name =
      from_string || fs::path(path).stem().empty() ? "scene" : fs::path(path).stem().string();

  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
  for (const std::string& o : overrides) apply_override(root, o, ctx);
  check_sections(ctx, root);

  static const toml::table kEmpty;
  auto section = [&](const std::string& name) {
    const auto* t = root.get(name) ? root.get(name)->as_table() : nullptr;
    return Entry(ctx, t ? *t : kEmpty, "[" + name + "]", name);
  };
  apply_numerics_preset(section("numerics"), root, ctx, spec.numerics);
  read_run(section("run"), spec.run);
  read_model(section("model"), spec.model);
  read_output(section("output"), spec.output);
  read_checkpoint(section("checkpoint"), spec.checkpoint);
  spec.contact.present = root.contains("contact");
  read_contact(section("contact"), spec.contact);
  spec.fault.present = root.contains("fault");
  if (spec.fault.present) read_fault(section("fault"), spec.fault);
  read_effects(section("effects"), spec.effects);

  std::map<std::string, int> material_names, body_names, probe_names;
  for (Entry& e : entries(ctx, root, "material"))
    spec.materials.push_back(read_material(e, material_names));
  for (Entry& e : entries(ctx, root, "body"))
    spec.bodies.push_back(read_body(e, ctx, spec.materials, body_names));
  if (spec.bodies.empty() && !spec.fault.present)
    throw InputError(path + ": the scene has no [[body]] (and no [fault]); at least one is required");
  std::map<std::string, int> stage_names;
  for (Entry& e : entries(ctx, root, "stage")) spec.stages.push_back(read_stage(e, stage_names));
  auto check_stage = [&](const Entry& e, const std::string& stage) {
    if (stage.empty() || stage_names.count(stage)) return;
    std::string known;
    for (const auto& st : spec.stages) known += (known.empty() ? "" : ", ") + st.name;
    throw InputError(e.where("stage") + ": unknown stage '" + stage + "'; " +
                     (known.empty() ? "the scene has no [[stage]]" : "stages: " + known));
  };
  for (const Entry& e : entries(ctx, root, "constraint")) {
    spec.constraints.push_back(read_constraint(e, spec.bodies));
    check_stage(e, spec.constraints.back().stage);
  }
  for (const Entry& e : entries(ctx, root, "traction")) {
    spec.tractions.push_back(read_traction(e, spec.bodies));
    check_stage(e, spec.tractions.back().stage);
  }
  for (Entry& e : entries(ctx, root, "probe"))
    spec.probes.push_back(read_probe(e, spec.bodies, probe_names));
  for (const Entry& e : entries(ctx, root, "contact_law"))
    spec.contact_laws.push_back(read_contact_law(e, spec.materials));
  std::map<std::string, int> interface_names;
  for (Entry& e : entries(ctx, root, "interface"))
    spec.interfaces.push_back(read_interface(e, spec.bodies, interface_names));
  for (const auto& st : spec.stages)
    if (!st.interface.empty() &&
        std::none_of(spec.interfaces.begin(), spec.interfaces.end(),
                     [&](const InterfaceSpec& i) { return i.name == st.interface; }) &&
        !spec.fault.present)
      throw InputError(path + ":" + std::to_string(st.line) + ": [[stage]] '" + st.name +
                       "': unknown interface '" + st.interface + "'");
  std::map<std::string, int> sensor_names;
  for (Entry& e : entries(ctx, root, "sensors"))
    spec.sensors.push_back(read_sensors(e, spec.bodies, sensor_names));
  return spec;
}

SceneSpec parse_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError("scene file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) throw InputError("scene file '" + path + "' is a directory");
  // A scene is a few kB (meshes live in .msh files): refuse to read an enormous file whole.
  constexpr std::uintmax_t kMaxSceneBytes = 16u << 20;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxSceneBytes)
    throw InputError("scene file '" + path + "' is " + std::to_string(bytes) +
                     " bytes; scene files are limited to " + std::to_string(kMaxSceneBytes) +
                     " bytes (16 MiB)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("scene file '" + path + "' cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene_text(text.str(), path, overrides);
}

}  // namespace gouge
