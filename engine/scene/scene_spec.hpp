// SPDX-License-Identifier: GPL-3.0-or-later
// A scene as plain, validated values in SI units: what parse_scene() makes of a TOML file.
// The scene builder turns it into a World; nothing here knows about stores or systems.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "components/materials.hpp"

namespace gouge {

struct RunSpec {
  std::optional<double> dt;            // s; when absent dt = dt_safety * critical step
  double dt_safety = 0.5;              // (0, 1]
  std::optional<double> end_time;      // s   (exactly one of end_time / steps)
  std::optional<std::int64_t> steps;
  bool allow_unstable_dt = false;
  int threads = 0;                     // 0: all cores
  double progress_interval = 2.0;      // wall seconds between progress lines
  // Guards (docs/physics.md section 8): stop with exit 3 when the energy balance error passes this
  // (needs output.energy), or when a node is faster than max_speed (m/s). The guards system
  // checks speeds and contact penetration every guard_every steps.
  std::optional<double> stop_on_balance_error;
  std::optional<double> max_speed;
  std::int64_t guard_every = 50;
  // The most triangles the scene may have, estimated from areas and element sizes before
  // meshing (engine/scene/scene_builder.cpp) and counted after.
  std::int64_t max_elements = 2'000'000;
  // Selective mass scaling (docs/physics.md section 4.8): the step to take, reached by adding
  // lumped mass to the nodes whose limit is below target_dt / dt_safety; refused above
  // max_added_mass (a fraction of the deformable bodies' mass).
  std::optional<double> target_dt;     // s
  double max_added_mass = 0.01;
};

struct ModelSpec {
  PlaneMode plane = PlaneMode::Strain;
  std::array<double, 2> gravity = {0.0, 0.0};  // m/s^2
  double gravity_ramp = 0.0;                   // s
};

struct OutputSpec {
  std::string file;                    // empty: derived from the scene name (SCENE.h5)
  std::int64_t series_every = 1;       // steps between time-series samples (>= 1)
  std::int64_t snapshot_every = 0;     // steps between mesh snapshots (0: first and last only)
  bool energy = true;                  // track the energy balance
};

// Checkpoints: the complete state for a bitwise continuation (engine/checkpoint), written every
// `every_steps` steps and/or every `every_wall` seconds of wall-clock time (0: off), and always
// on SIGINT/SIGTERM. Each write replaces FILE atomically and keeps the one before as the
// "previous" checkpoint (FILE's stem + ".prev").
struct CheckpointSpec {
  std::string file;                    // empty: beside the results file, RESULTS.checkpoint.h5
  std::int64_t every_steps = 0;        // steps between checkpoints (0: off)
  double every_wall = 0;               // wall-clock seconds between checkpoints (0: off)
};

struct MaterialSpec {
  std::string name;
  double density = 0, young = 0, poisson = 0, damping_ratio = 0;
  int line = 0;
};

enum class ShapeKind { Rectangle, Disk, MeshFile, Generated };

struct MeshData;

struct BodySpec {
  std::string name;
  std::string material;
  std::string group;                   // defaults to name
  std::string kind = "deformable";     // "deformable" | "rigid" | "fixed"
  ShapeKind shape = ShapeKind::Rectangle;
  std::array<double, 2> origin = {0, 0};   // rectangle lower-left corner, m
  std::array<double, 2> size = {0, 0};     // rectangle width, height, m
  std::array<double, 2> center = {0, 0};   // disk centre, m
  double radius = 0;                       // disk radius, m
  double element_size = 0;                 // target element size, m (shapes)
  bool fan = false;                        // disk: disk_mesh = "fan" (mesh_disk_fan)
  bool symmetric = false;                  // shapes: mesh mirror-symmetric about the vertical
                                           // line through the centre
  std::string file;                        // .msh path, resolved relative to the scene file
  double scale = 1.0;                      // .msh coordinates times scale = metres
  std::array<double, 2> velocity = {0, 0}; // initial velocity, m/s
  double angular_velocity = 0;             // initial spin about the body centroid, rad/s
  // Generated: a mesh made by a scene generator (the fault), shared between bodies, placed by
  // rotating it about the origin by mesh_rotation (rad) and translating by mesh_offset (m).
  std::shared_ptr<const MeshData> mesh;
  std::array<double, 2> mesh_offset = {0, 0};
  double mesh_rotation = 0;
  int line = 0;
};

struct ConstraintSpec {
  std::string body, set;
  std::optional<double> vx, vy;        // prescribed velocity components, m/s
  double ramp = 0;                     // s
  double start = 0;                    // s: zero before, then ramped over `ramp`
  std::string stage;                   // if set, `start` counts from that stage's beginning
  int line = 0;
};

struct TractionSpec {
  std::string body, set;
  std::optional<std::array<double, 2>> traction;  // Pa
  std::optional<double> pressure;                  // Pa, positive pushes inward
  double ramp = 0;                                 // s
  std::string stage;                               // if set, the load starts with that stage
  int line = 0;
};

// A stage of the run (consolidation, shearing, ...). Stages run in order; each ends after
// `duration`, or earlier, past `min_duration`, when its criteria hold: `settle` (the kinetic
// energy below settle_ratio x its largest value in the stage) and/or a load criterion. Staged constraints hold their
// component at zero until their stage begins; staged loads are off until then.
struct StageSpec {
  std::string name;
  double duration = 0;        // s
  bool settle = false;
  double settle_ratio = 1e-3;
  double min_duration = 0;    // s
  // Optional load criterion for ending early: the normal (y) force of [[interface]]
  // `interface` is within force_tolerance of normal_force (N/m), together with `settle`.
  std::string interface;
  double normal_force = 0;
  double force_tolerance = 0.05;
  double drag = 0;            // 1/s, mass-proportional drag on every node during the stage
  int line = 0;
  // Output rates while the stage runs, counted from its first step; absent: [output]'s.
  std::optional<std::int64_t> series_every = std::nullopt;    // >= 1
  std::optional<std::int64_t> snapshot_every = std::nullopt;  // >= 0 (0: none in the stage)
};

// A probe records one node's channels in the time series (/probes/NAME/{x,y,vx,vy}).
struct ProbeSpec {
  std::string name, body;
  std::array<double, 2> point = {0, 0};  // the node nearest this reference point is taken
  int line = 0;
};

// Contact between bodies (docs/physics.md sections 2-4). Defaults apply to every material pair
// without its own [[contact_law]].
struct ContactSpec {
  bool present = false;                         // a [contact] section was given
  std::optional<double> penalty;                // Pa, default normal penalty
  double friction = 0;                          // default Coulomb coefficient
  std::optional<double> tangential_stiffness;   // Pa/m, default: p / mean boundary edge
  std::optional<double> buffer;                 // m, detection buffer (default: derived)
  std::int64_t check_every = 1;                 // steps between displacement checks (>= 1)
  // Guard: stop when a pair's penetration exceeds this fraction of the smaller smallest
  // altitude of its two triangles (reference configuration).
  double max_penetration = 0.5;
  bool allow_initial_overlap = false;           // bodies may start inside each other
  int line = 0;
};

struct ContactLawSpec {
  std::string material_a, material_b;
  double penalty = 0;                           // Pa
  double friction = 0;
  std::optional<double> tangential_stiffness;   // Pa/m, default: p / mean boundary edge
  int line = 0;
};

// The contact force between two body groups, summed every step (/interface/NAME/{fx,fy}).
struct InterfaceSpec {
  std::string name, group_a, group_b;           // force on group_b from group_a
  int line = 0;
};

// The sheared granular fault of the paper (section 2.2, Table 1; docs/physics.md section 5) as one
// generator: toothed plates, stiff bars, foam blocks at the gouge ends, a packed gouge of
// bi-disperse disks, sensors on the tooth centres, interfaces and loading.
struct FaultSpec {
  bool present = false;
  int line = 0;
  std::array<double, 2> plate_size = {0.570, 0.250};  // m
  double tooth_diameter = 1.6e-3, tooth_gap = 0.8e-3;  // m
  double plate_element_teeth = 0.4e-3, plate_element_far = 10e-3, plate_grading = 20e-3;  // m
  double bar_height = 10e-3, bar_element = 5e-3;       // m
  double gouge_length = 0.500, gouge_height = 25e-3;   // m: packing region (a ceiling for
                                                       // "deposit", filled by "random")
  bool particle_fan = false;                           // particle_mesh = "fan"
  std::string packing = "deposit";                     // "deposit" or "random" (packing.hpp)
  std::size_t particles = 2817;
  std::array<double, 2> particle_diameters = {1.2e-3, 1.6e-3};  // m
  double large_fraction = 0.5;
  double particle_element = 0.3e-3;                    // m
  double min_gap = 0.02e-3;                            // m
  std::uint64_t seed = 1;
  double sensor_margin = 80e-3;                        // m from each gouge end
  double normal_load = 28e3;                           // Pa (P)
  double shear_velocity = 5e-4;                        // m/s (V = 5e-4 mm/ms)
  double load_ramp = 20e-3;                            // s: P ramps up (consolidation)
  double shear_start = 40e-3;                          // s: the top bar starts at V
  double shear_ramp = 1e-3;                            // s
  double consolidation_drag = 0;                       // 1/s: drag of the consolidation stage
  double shear_drag = 0;                               // 1/s: drag of the shearing stage
  // m; default: a little under the consolidated gouge (the disks at packing fraction 0.9
  // plus the teeth), so the foam confines the gouge ends without carrying the load P.
  std::optional<double> foam_height;
  std::string particle_material = "particle", plate_material = "plate";
  std::string bar_material = "bar", foam_material = "foam";
  double bar_friction = 10.0;  // the bars are attached: a contact that does not slide
  std::optional<double> bar_penalty;  // Pa, of that contact; default [contact] penalty
  std::string particle_kind = "deformable";  // body kind of the gouge particles
};

// [effects]: each effect is "auto" (follow the scene), "on" (an error if its prerequisites are
// missing) or "off" (left out even if the scene calls for it). See engine/registry.cpp.
enum class Switch { Auto, On, Off };
struct EffectSwitch {
  Switch value = Switch::Auto;
  std::string where;  // "scene.toml:7: key 'effects.contact'" (for messages), "" when not given
};
struct EffectsSpec {
  EffectSwitch contact;   // contact_search + contact_force
  EffectSwitch friction;  // the frictional variant of contact_force
  EffectSwitch damping;   // the viscous variant of internal_force
  EffectSwitch loads;     // gravity and tractions
  EffectSwitch sensors;
  EffectSwitch probes;
};

// A row of sensors fixed in a body's material (/sensors/NAME/{ux,uy,vx,vy}, time x sensor).
struct SensorSpec {
  std::string name, body;
  std::vector<std::array<double, 2>> points;   // reference positions, m
  int line = 0;
};

// [numerics]: an accuracy preset (engine/scene/presets.hpp, docs/accuracy-cost.md) that fills in
// the knobs the scene leaves out; values in the scene or from --set win.
struct NumericsSpec {
  std::string preset;              // "" (none), "draft", "standard" or "reference"
  std::vector<std::string> set;    // what the preset set: "run.dt_safety = 0.9", ...
  std::vector<std::string> kept;   // knobs the scene set itself: "run.dt_safety", ...
};

struct SceneSpec {
  std::string path;      // file the scene came from ("<string>" for text)
  std::string text;      // the scene text as read (stored in the output metadata)
  std::vector<std::string> overrides;  // the --set overrides applied to it, in order
  std::string name;      // file stem
  RunSpec run;
  ModelSpec model;
  OutputSpec output;
  CheckpointSpec checkpoint;
  std::vector<MaterialSpec> materials;
  std::vector<BodySpec> bodies;
  std::vector<ConstraintSpec> constraints;
  std::vector<TractionSpec> tractions;
  std::vector<ProbeSpec> probes;
  ContactSpec contact;
  std::vector<ContactLawSpec> contact_laws;
  std::vector<InterfaceSpec> interfaces;
  std::vector<SensorSpec> sensors;
  FaultSpec fault;
  std::vector<StageSpec> stages;
  EffectsSpec effects;
  NumericsSpec numerics;
};

// Parses and validates a scene. `overrides` are "section.key=value" strings (value in TOML
// syntax, strings may omit quotes); for arrays of tables the second part names the entry:
// "body.block.element_size=1mm" or by index "body.0.element_size=1mm".
// Throws InputError naming the file, line, key and allowed values.
SceneSpec parse_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});
SceneSpec parse_scene_text(const std::string& text, const std::string& path = "<string>",
                           const std::vector<std::string>& overrides = {});

}  // namespace gouge
