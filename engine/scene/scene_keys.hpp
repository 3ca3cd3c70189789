// SPDX-License-Identifier: GPL-3.0-or-later
// The keys of every scene section, each written once: name, kind, range, default and meaning.
// The section readers take their key names from these tables (Section::operator[] fails to
// compile for a key that is not in the table), an unknown key's message lists the table, and
// the key tables of scenarios/README.md are generated from it (key_docs.hpp, `gouge keys`).
#pragma once
#include <array>
#include <span>
#include <string>
#include <string_view>

#include "components/stores.hpp"
#include "engine/scene/presets.hpp"
#include "engine/scene/units.hpp"

namespace gouge {

// How a key's value is read.
enum class Kind {
  Quantity,  // a number or unit string of `dim`
  Pair,      // [x, y], each of `dim`
  Integer,   // an integer (an integral float such as 1e4 is accepted)
  Bool,
  String,
  Choice,    // a string, one of `choices`
  NamePair,  // ["a", "b"]
  Points,    // [[x, y], ...], each of `dim`
  Scale,     // a number, or a length
};

struct Type {
  Kind kind;
  Dimension dim = kDimensionless;
};

// The types of the tables below.
namespace type {
inline constexpr Type number{Kind::Quantity, kDimensionless};
inline constexpr Type time{Kind::Quantity, kTime};
inline constexpr Type length{Kind::Quantity, kLength};
inline constexpr Type pressure{Kind::Quantity, kPressure};
inline constexpr Type velocity{Kind::Quantity, kVelocity};
inline constexpr Type density{Kind::Quantity, kDensity};
inline constexpr Type rate{Kind::Quantity, kAngularVelocity};
inline constexpr Type force_per_length{Kind::Quantity, kForcePerLength};
inline constexpr Type pressure_per_length{Kind::Quantity, kPressurePerLength};
inline constexpr Type lengths{Kind::Pair, kLength};
inline constexpr Type velocities{Kind::Pair, kVelocity};
inline constexpr Type accelerations{Kind::Pair, kAcceleration};
inline constexpr Type pressures{Kind::Pair, kPressure};
inline constexpr Type integer{Kind::Integer};
inline constexpr Type boolean{Kind::Bool};
inline constexpr Type string{Kind::String};
inline constexpr Type choice{Kind::Choice};
inline constexpr Type names{Kind::NamePair};
inline constexpr Type points{Kind::Points, kLength};
inline constexpr Type scale{Kind::Scale};
}  // namespace type

// The default of a key that must be given.
inline constexpr std::string_view kRequired = "*";

struct Key {
  std::string_view name;
  Type type;
  std::string_view range;     // "> 0", "0 < x ≤ 1"; a choice's values come from `choices`
  std::string_view fallback;  // the default as the docs say it; kRequired: must be given
  std::string_view about;     // one line (Markdown)
  std::span<const std::string_view> choices = {};
  std::string_view shapes = {};  // [[body]]: the shapes the key belongs to ("" all)

  constexpr bool required() const { return fallback == kRequired; }
};

struct Section {
  std::string_view name;
  bool array;  // [[name]] entries, else one [name] table
  std::span<const Key> keys;

  // The key of that name; a compile-time error when the table has none.
  consteval const Key& operator[](std::string_view key) const {
    for (const Key& k : keys)
      if (k.name == key) return k;
    throw "no such key in this section's table";
  }
  bool contains(const Key& k) const { return &k >= keys.data() && &k < keys.data() + keys.size(); }
  std::string label() const {  // "[run]", "[[material]]"
    std::string out(array ? "[[" : "[");
    out += name;
    out += array ? "]]" : "]";
    return out;
  }
};

namespace keys {

// The range of every name key (scenarios/README.md, "Names"; is_name in toml_entry.hpp).
inline constexpr std::string_view kNameRange = "unique; a [name](#names)";

inline constexpr std::string_view kPlanes[] = {"strain", "stress"};
inline constexpr const auto& kBodyKinds = kBodyKindNames;
inline constexpr std::string_view kShapes[] = {"rectangle", "disk", "mesh"};
inline constexpr std::string_view kParticleKinds[] = {"deformable", "rigid"};
inline constexpr std::string_view kPackings[] = {"deposit", "random"};
inline constexpr std::string_view kDiskMeshes[] = {"free", "fan"};
inline constexpr std::string_view kSwitches[] = {"auto", "on", "off"};
inline constexpr auto kPresets = [] {
  std::array<std::string_view, kNumericsPresets.size()> out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = kNumericsPresets[i].name;
  return out;
}();

inline constexpr Key kRun[] = {
    {"dt", type::time, "1e-15 s ≤ x ≤ 1e6 s", "`dt_safety` × the critical step",
     "the time step; a step chosen from `dt_safety` must lie in the same range (a material so "
     "stiff, light, soft or heavy, or a damping so large, that it does not, is refused naming "
     "the material and the limit)"},
    {"dt_safety", type::number, "1e-6 ≤ x ≤ 1", "0.5",
     "the fraction of the critical step taken when `dt` is absent"},
    {"end_time", type::time, "> 0, at least one step", "exactly one of `end_time` and `steps`*",
     "the simulated time; `end_time / dt` must be at least 1 and at most 1e12 steps"},
    {"steps", type::integer, "1 ≤ x ≤ 1e12", "exactly one of `end_time` and `steps`*",
     "the number of steps"},
    {"allow_unstable_dt", type::boolean, "", "false",
     "accept a `dt` above the critical step"},
    {"threads", type::integer, "≥ 0", "0 (all cores)",
     "worker threads, at most 4 x the machine's hardware threads (checked when the run starts); "
     "`gouge run --threads N` wins over it"},
    {"progress_interval", type::time, "≥ 0", "2 s", "wall-clock time between progress lines"},
    {"stop_on_balance_error", type::number, "> 0", "off",
     "stop with exit 3 when the energy balance error (`/energy/balance_error`, checked on the "
     "series samples) passes it, e.g. `0.01`; needs `output.energy = true`"},
    {"max_speed", type::velocity, "> 0", "off",
     "stop with exit 3 when a node moves faster (checked by the guards every `guard_every` "
     "steps)"},
    {"max_elements", type::integer, "1 ≤ x ≤ 1e9", "2000000",
     "the most triangles the scene may have: estimated before meshing from each shape's area "
     "over its element size squared (`2.31 A / s^2`, and the same for the fault's plates, bars, "
     "foam and particles), and counted after reading mesh files; a larger scene is refused with "
     "the estimate and its memory (about 1 kB a triangle while meshing). Raise it with "
     "`--set run.max_elements=N`"},
    {"target_dt", type::time, "1e-15 s ≤ x ≤ 1e6 s", "off",
     "selective mass scaling (docs/physics.md section 4.8): the step to take; lumped mass is added "
     "to the deformable nodes whose own stable limit (element or contact) is below "
     "`target_dt / dt_safety`, enough to bring each to it; `gouge check` and the results' `/meta` "
     "report the added mass; not with `dt`"},
    {"max_added_mass", type::number, "0 ≤ x ≤ 10", "0.01",
     "the most mass `target_dt` may add, as a fraction of the deformable bodies' mass; above it "
     "the scene is refused naming the fraction needed"},
    {"guard_every", type::integer, "≥ 1", "50",
     "steps between the guards' checks of node speed, contact penetration and each triangle's "
     "stable step in its current shape (non-finite state and inverted triangles are checked "
     "every step)"},
};

inline constexpr Key kModel[] = {
    {"plane", type::choice, "", "`\"strain\"`", "plane strain or plane stress", kPlanes},
    {"gravity", type::accelerations, "", "`[0, 0]`", "gravity `[gx, gy]`"},
    {"gravity_ramp", type::time, "≥ 0", "0", "gravity ramps up over this time"},
};

inline constexpr Key kOutput[] = {
    {"file", type::string, "", "`SCENE.h5` from the scene name", "the results file"},
    {"series_every", type::integer, "≥ 1", "1", "steps between time-series samples"},
    {"snapshot_every", type::integer, "≥ 0", "0",
     "steps between mesh snapshots (0: first and last step only)"},
    {"energy", type::boolean, "", "true", "track the energy balance"},
};

inline constexpr Key kCheckpoint[] = {
    {"file", type::string, "", "beside the results file, `RESULTS.checkpoint.h5`",
     "the checkpoint file (the previous one is kept as `RESULTS.checkpoint.prev.h5`)"},
    {"every_steps", type::integer, "≥ 0", "0 (off)", "a checkpoint every this many steps"},
    {"every_wall", type::time, "0 ≤ x ≤ 1e9 s", "0 (off)",
     "wall-clock time (e.g. `\"30 min\"`): a checkpoint when this long has passed since the "
     "last"},
};

inline constexpr Key kMaterial[] = {
    {"name", type::string, keys::kNameRange, kRequired, "the name bodies and contact laws use"},
    {"density", type::density, "> 0", kRequired, "mass density"},
    {"young", type::pressure, "> 0", kRequired, "Young's modulus"},
    {"poisson", type::number, "−1 < ν < 0.5", kRequired,
     "Poisson's ratio (0.5, incompressible, is rejected)"},
    {"damping", type::number, "≥ 0", "0", "damping ratio, dimensionless"},
};

inline constexpr Key kBody[] = {
    {"name", type::string, keys::kNameRange, kRequired, "the body's name"},
    {"material", type::string, "", kRequired, "the name of a `[[material]]`"},
    {"group", type::string, "a [name](#names)", "the body name", "the body group (`[[interface]]`)"},
    {"kind", type::choice, "", "`\"deformable\"`", "see the body kinds below", kBodyKinds},
    {"shape", type::choice, "", kRequired,
     "which shape keys apply (a key of another shape is an error)", kShapes},
    {"velocity", type::velocities, "", "`[0, 0]`", "initial velocity `[vx, vy]`"},
    {"angular_velocity", type::rate, "", "0",
     "initial spin about the body centroid (`\"10 rad/s\"`)"},
    {"origin", type::lengths, "|x|, |y| ≤ 1e6 m", "`[0, 0]`", "lower-left corner `[x, y]`", {},
     "rectangle"},
    {"size", type::lengths, "1e-9 m ≤ w, h; far corner within 1e6 m", kRequired, "`[w, h]`", {},
     "rectangle"},
    {"center", type::lengths, "|x|, |y| ≤ 1e6 m", "`[0, 0]`", "centre `[x, y]`", {}, "disk"},
    {"radius", type::length, "1e-9 m ≤ r; the disk within 1e6 m", kRequired, "radius", {}, "disk"},
    {"element_size", type::length,
     "rectangle: 0 < e < min(w, h); disk: 0 < e < radius; e ≥ 1e-9 m and ≥ 1e-9 × the body's "
     "largest coordinate",
     kRequired,
     "target element size (the scene's triangles are also bounded by `run.max_elements`)", {},
     "rectangle disk"},
    {"symmetric", type::boolean, "", "false",
     "mesh the right half and mirror it about the vertical centre line, so a symmetric scene "
     "stays symmetric to round-off",
     {}, "rectangle disk"},
    {"disk_mesh", type::choice, "", "`\"free\"`",
     "`\"free\"`: the boundary polygon meshed inside at `element_size` by Gmsh; `\"fan\"`: one "
     "node at the centre and one triangle per boundary edge (a coarse particle whose boundary "
     "nodes carry most of the mass: a higher contact limit, docs/physics.md 4.7); not with "
     "`symmetric`",
     kDiskMeshes, "disk"},
    {"file", type::string, "", kRequired,
     "a Gmsh `.msh` file, relative to the scene file's directory; it must exist", {}, "mesh"},
    {"scale", type::scale, "1e-12 ≤ x ≤ 1e12; coordinates within 1e6 m", "1",
     "the file's coordinates times it are metres: a number, or a length such as `\"1 mm\"` "
     "when they are in millimetres",
     {}, "mesh"},
};

inline constexpr Key kConstraint[] = {
    {"body", type::string, "", kRequired, "a `[[body]]` name"},
    {"set", type::string, "", kRequired,
     "a node or edge set of that body; checked when the scene is built"},
    {"vx", type::velocity, "", "free", "prescribed x velocity; at least one of `vx` and `vy`"},
    {"vy", type::velocity, "", "free", "prescribed y velocity"},
    {"ramp", type::time, "≥ 0", "0", "the velocity ramps up over this time"},
    {"start", type::time, "≥ 0", "0",
     "the velocity is zero before it, then ramps up over `ramp`"},
    {"stage", type::string, "", "none", "a `[[stage]]` name: start with that stage"},
};

inline constexpr Key kTraction[] = {
    {"body", type::string, "", kRequired, "a `[[body]]` name"},
    {"set", type::string, "", kRequired, "an edge set of that body"},
    {"traction", type::pressures, "", "none",
     "`[tx, ty]`; exactly one of `traction` and `pressure`"},
    {"pressure", type::pressure, "", "none", "normal load, positive pushes inward"},
    {"ramp", type::time, "≥ 0", "0", "the load ramps up over this time"},
    {"stage", type::string, "", "none", "a `[[stage]]` name: the load is off until that stage"},
};

inline constexpr Key kProbe[] = {
    {"name", type::string, keys::kNameRange, kRequired, "the probe's name in `/probes/NAME`"},
    {"body", type::string, "", kRequired, "a `[[body]]` name"},
    {"point", type::lengths, "|x|, |y| ≤ 1e6 m", kRequired,
     "`[x, y]`; the nearest node of the body is taken (a scene has at most 1000 probes)"},
};

inline constexpr Key kContact[] = {
    {"penalty", type::pressure, "> 0", "none",
     "the default normal penalty for every material pair"},
    {"friction", type::number, "≥ 0", "0",
     "Coulomb coefficient (0 everywhere selects the frictionless variant)"},
    {"tangential_stiffness", type::pressure_per_length, "> 0",
     "the penalty over the mean length of the boundary edges of the pair's two materials",
     "tangential (stick) stiffness per unit contact length: an edge whose part inside the other "
     "body has length l carries a spring `kt l` (docs/physics.md section 2.8)"},
    {"buffer", type::length, "> 0",
     "a quarter of the smallest altitude of the boundary triangles, widened to 4 v_max dt at "
     "high speed",
     "detection buffer; pairs are re-detected when a node has moved half of it"},
    {"check_every", type::integer, "≥ 1", "1",
     "steps between the displacement checks that decide a re-detection. Between checks a node "
     "may travel up to `check_every − 1` steps past the threshold, so the threshold is lowered "
     "by that many steps at the speed of the last detection and the margin is widened to "
     "`4 check_every v_max dt`; a contact found already overlapping is counted in "
     "`/contact/late_detections`"},
    {"max_penetration", type::number, "> 0", "0.5",
     "stop with exit 3 when a contact penetrates deeper than this fraction of the smaller "
     "smallest altitude of the pair's two triangles (reference configuration). The penetration "
     "of a pair is the largest depth, below the boundary edges of one triangle, of a point of "
     "the other's boundary edges inside it; it is checked every `run.guard_every` steps, and "
     "the run's worst value is logged and stored in `/meta` (`worst_penetration`)"},
    {"allow_initial_overlap", type::boolean, "", "false",
     "accept bodies that overlap at the start. Without it, when contact is in, the build exits "
     "2 naming the first two bodies (and triangles) whose triangles intersect by more than "
     "1e-6 of the smaller triangle's area (bodies that touch along an edge or at a point "
     "intersect by zero area and are accepted; two fixed bodies are never checked); with it "
     "the run starts with the overlap and the contact pushes the bodies apart"},
};

inline constexpr Key kContactLaw[] = {
    {"materials", type::names, "", kRequired, "the pair's two `[[material]]` names"},
    {"penalty", type::pressure, "> 0", kRequired, "normal penalty"},
    {"friction", type::number, "≥ 0", "0", "Coulomb coefficient"},
    {"tangential_stiffness", type::pressure_per_length, "> 0",
     "the penalty over the mean length of the boundary edges of the two materials",
     "tangential (stick) stiffness per unit contact length"},
};

inline constexpr Key kInterface[] = {
    {"name", type::string, keys::kNameRange, kRequired, "the interface's name in `/interface/NAME`"},
    {"groups", type::names, "", kRequired,
     "body groups a and b: the contact force on the bodies of group b exerted by those of "
     "group a, summed every step and written to `/interface/NAME/{fx,fy}` (N/m)"},
};

inline constexpr Key kSensors[] = {
    {"name", type::string, keys::kNameRange, kRequired,
     "the row's name in `/sensors/NAME/{ux,uy,vx,vy}`"},
    {"body", type::string, "", kRequired, "a `[[body]]` name"},
    {"points", type::points, "1 to 100000 points, |x|, |y| ≤ 1e6 m", kRequired,
     "reference positions; each must lie inside the body (a scene has at most 100 rows)"},
};

inline constexpr Key kNumerics[] = {
    {"preset", type::choice, "", "none", "the accuracy preset (below)", kPresets},
};

inline constexpr Key kEffects[] = {
    {"contact", type::choice, "", "`\"auto\"`",
     "auto: `contact_search` + `contact_force` when two bodies can meet (below); `\"on\"` "
     "needs two or more bodies, not all fixed",
     kSwitches},
    {"friction", type::choice, "", "`\"auto\"`",
     "auto: the frictional `contact_force` when a contact law has friction > 0, else "
     "`contact_force_frictionless`; `\"on\"` needs contact (with friction 0 it runs the "
     "frictional kernel, which gives the same numbers)",
     kSwitches},
    {"damping", type::choice, "", "`\"auto\"`",
     "auto: the viscous term of `internal_force` when a deformable body's material has "
     "`damping` > 0; `\"on\"` needs such a material (`\"off\"` sets every viscous coefficient "
     "to 0)",
     kSwitches},
    {"loads", type::choice, "", "`\"auto\"`",
     "auto: `loads` when there is gravity or a `[[traction]]`; `\"on\"` needs one of them",
     kSwitches},
    {"sensors", type::choice, "", "`\"auto\"`",
     "auto: `sensors` when there are `[[sensors]]` (the fault has them); `\"on\"` needs them",
     kSwitches},
    {"probes", type::choice, "", "`\"auto\"`",
     "auto: `probes` when there are `[[probe]]`s; `\"on\"` needs them", kSwitches},
};

inline constexpr Key kStage[] = {
    {"name", type::string, keys::kNameRange, kRequired, "the stage's name (`stage_begin_NAME` in `/meta`)"},
    {"duration", type::time, "> 0", kRequired, "the stage ends after this long at the latest"},
    {"settle", type::boolean, "", "false",
     "end the stage early when, past `min_duration`, the kinetic energy has fallen below "
     "`settle_ratio` times its largest value in the stage; needs `output.energy = true`"},
    {"settle_ratio", type::number, "0 < r < 1", "1e-3", "the settling criterion's ratio"},
    {"min_duration", type::time, "0 ≤ x ≤ `duration`", "0",
     "no criterion ends the stage before this"},
    {"interface", type::string, "", "none",
     "an `[[interface]]` name: the load criterion (below)"},
    {"normal_force", type::force_per_length, "> 0", "* with `interface`",
     "the load criterion's normal (y) force"},
    {"force_tolerance", type::number, "0 < x < 1", "0.05",
     "the load criterion's relative tolerance"},
    {"drag", type::rate, "≥ 0", "0",
     "mass-proportional drag `-drag m v` on every node during the stage (e.g. `\"1000 Hz\"`)"},
    {"series_every", type::integer, "≥ 1", "`[output]`'s",
     "steps between time-series samples during the stage"},
    {"snapshot_every", type::integer, "≥ 0", "`[output]`'s",
     "steps between snapshots during the stage (0: none)"},
};

inline constexpr Key kFault[] = {
    {"plate_size", type::lengths, "1e-9 m ≤ x ≤ 1e6 m", "570 x 250 mm", "plate width and height"},
    {"tooth_diameter", type::length, "1e-9 m ≤ x ≤ 1e6 m", "1.6 mm", "tooth diameter"},
    {"tooth_gap", type::length, "0 or 1e-9 m ≤ x ≤ 1e6 m", "0.8 mm", "gap between teeth"},
    {"plate_element_teeth", type::length, "1e-9 m ≤ x ≤ 1e6 m", "0.4 mm", "plate element size at the teeth"},
    {"plate_element_far", type::length, "1e-9 m ≤ x ≤ 1e6 m", "10 mm", "plate element size far from the teeth"},
    {"plate_grading", type::length, "1e-9 m ≤ x ≤ 1e6 m", "20 mm",
     "distance over which the plate element size grows from the teeth's to the far one"},
    {"bar_height", type::length, "1e-9 m ≤ x ≤ 1e6 m", "10 mm", "height of the loading bars"},
    {"bar_element", type::length, "1e-9 m ≤ x ≤ 1e6 m", "5 mm", "bar element size"},
    {"gouge_length", type::length, "1e-9 m ≤ x < plate width", "500 mm",
     "gouge length (the foam blocks fill the rest)"},
    {"gouge_height", type::length, "1e-9 m ≤ x ≤ 1e6 m", "25 mm",
     "height of the packing region above the lower teeth: with `packing = \"deposit\"` a "
     "ceiling the deposit must stay under (the pack's own height, about its area / 0.8, sets "
     "the initial gap), with `\"random\"` the region filled (the initial gap)"},
    {"packing", type::choice, "", "`\"deposit\"`",
     "`\"deposit\"`: disks dropped and rolled down onto the lower teeth (area fraction about "
     "0.8, near the consolidated density), the upper plate just above them; `\"random\"`: "
     "random sequential addition in the `gouge_height` region (fraction at most 0.5, the "
     "packing before issue 16)", kPackings},
    {"particle_mesh", type::choice, "", "`\"free\"`",
     "the particles' meshes, as `[[body]] disk_mesh`: `\"free\"` (Gmsh, triangles of about "
     "`particle_element`) or `\"fan\"` (a centre node and one triangle per boundary edge)",
     kDiskMeshes},
    {"particles", type::integer, "> 0", "2817", "number of particles"},
    {"particle_diameters", type::lengths, "1e-9 m ≤ small ≤ large ≤ 1e6 m", "`[1.2, 1.6]` mm",
     "`[small, large]` particle diameters"},
    {"large_fraction", type::number, "0 ≤ x ≤ 1", "0.5", "fraction of large particles"},
    {"particle_element", type::length, "1e-9 m ≤ x < the small particle radius", "0.3 mm",
     "particle element size (the particles' triangles, about `2.31 pi r^2 / x^2` each, count "
     "towards `run.max_elements`)"},
    {"min_gap", type::length, "0 or 1e-9 m ≤ x ≤ 1e6 m", "0.02 mm",
     "clearance between packed disks and to the packing region's edges"},
    {"seed", type::integer, "≥ 0", "1", "seed of the particle packing"},
    {"sensor_margin", type::length, "0 or ≥ 1e-9 m, 2 x margin < `gouge_length`", "80 mm",
     "sensor-free margin at each gouge end"},
    {"normal_load", type::pressure, "> 0", "28 kPa", "P, the compressive normal load"},
    {"shear_velocity", type::velocity, "≥ 0", "5e-4 mm/ms", "V, the top bar's velocity"},
    {"load_ramp", type::time, "≥ 0", "20 ms", "P ramps up over this time (consolidation)"},
    {"shear_start", type::time, "≥ 0", "40 ms", "the top bar starts at V"},
    {"shear_ramp", type::time, "≥ 0", "1 ms", "V ramps up over this time"},
    {"particle_material", type::string, "", "`\"particle\"`", "a `[[material]]` name"},
    {"plate_material", type::string, "", "`\"plate\"`", "a `[[material]]` name"},
    {"bar_material", type::string, "", "`\"bar\"`", "a `[[material]]` name"},
    {"foam_material", type::string, "", "`\"foam\"`", "a `[[material]]` name"},
    {"bar_friction", type::number, "≥ 0", "10",
     "friction of the bars on the plates: they are attached by a contact that does not slide"},
    {"consolidation_drag", type::rate, "≥ 0", "0",
     "the `drag` of the generated consolidation stage"},
    {"shear_drag", type::rate, "≥ 0", "0",
     "the `drag` of the generated shearing stage, a mass-proportional damping C = c M of the "
     "paper's Eq. 1 that calms the plates' ringing; it also resists the sheared bodies' "
     "absolute motion by c m V, so keep c m V well below mu P L"},
    {"foam_height", type::length, "1e-9 m ≤ x ≤ 1e6 m", "a little under the consolidated gouge (below)",
     "height of the foam blocks at the gouge ends"},
    {"bar_penalty", type::pressure, "> 0", "the `[contact]` penalty",
     "penalty of the contact of the bars on the plates"},
    {"particle_kind", type::choice, "", "`\"deformable\"`",
     "rigid particles for cheap exploratory runs (see the README's numbers)", kParticleKinds},
};

}  // namespace keys

// Every section, in the order messages list them: tables, then arrays of tables.
inline constexpr Section kRunSection{"run", false, keys::kRun};
inline constexpr Section kModelSection{"model", false, keys::kModel};
inline constexpr Section kOutputSection{"output", false, keys::kOutput};
inline constexpr Section kContactSection{"contact", false, keys::kContact};
inline constexpr Section kFaultSection{"fault", false, keys::kFault};
inline constexpr Section kEffectsSection{"effects", false, keys::kEffects};
inline constexpr Section kCheckpointSection{"checkpoint", false, keys::kCheckpoint};
inline constexpr Section kNumericsSection{"numerics", false, keys::kNumerics};
inline constexpr Section kMaterialSection{"material", true, keys::kMaterial};
inline constexpr Section kBodySection{"body", true, keys::kBody};
inline constexpr Section kConstraintSection{"constraint", true, keys::kConstraint};
inline constexpr Section kTractionSection{"traction", true, keys::kTraction};
inline constexpr Section kProbeSection{"probe", true, keys::kProbe};
inline constexpr Section kContactLawSection{"contact_law", true, keys::kContactLaw};
inline constexpr Section kInterfaceSection{"interface", true, keys::kInterface};
inline constexpr Section kSensorsSection{"sensors", true, keys::kSensors};
inline constexpr Section kStageSection{"stage", true, keys::kStage};

inline constexpr const Section* kSections[] = {
    &kRunSection,        &kModelSection,       &kOutputSection,     &kContactSection,
    &kFaultSection,      &kEffectsSection,     &kCheckpointSection, &kNumericsSection,
    &kMaterialSection,   &kBodySection,        &kConstraintSection, &kTractionSection,
    &kProbeSection,      &kContactLawSection,  &kInterfaceSection,  &kSensorsSection,
    &kStageSection};

// The section of that name, or nullptr.
inline const Section* find_section(std::string_view name) {
  for (const Section* s : kSections)
    if (s->name == name) return s;
  return nullptr;
}

// "[run], [model], ..., [[stage]]" for messages.
inline std::string valid_sections() {
  std::string out;
  for (const Section* s : kSections) out += (out.empty() ? "" : ", ") + s->label();
  return out;
}

}  // namespace gouge
