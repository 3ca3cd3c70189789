// SPDX-License-Identifier: GPL-3.0-or-later
// The scene's [fault] generator keys and the [[stage]]s of a run.
#include <algorithm>

#include "engine/errors.hpp"
#include "engine/scene/section_readers.hpp"
#include "engine/scene/value_ranges.hpp"

namespace gouge {

void read_fault(const Entry& e, FaultSpec& f) {
  constexpr const Section& k = kFaultSection;
  e.check_keys();
  f.line = e.line();
  auto positive = [&](const Key& key, double& v) {
    v = e.quantity(key, v);
    e.check(v > 0, key, "must be > 0");
  };
  auto non_negative = [&](const Key& key, double& v, const char* requirement = "must be >= 0") {
    v = e.quantity(key, v);
    e.check(v >= 0, key, requirement);
  };
  // Lengths: > 0, then within [kMinLength, kMaxCoordinate]; a gap may also be 0.
  auto length = [&](const Key& key, double& v) {
    positive(key, v);
    ranges::check_length(e, key, v);
  };
  auto gap_length = [&](const Key& key, double& v) {
    non_negative(key, v);
    if (v != 0) ranges::check_length(e, key, v);
  };
  f.plate_size = e.pair(k["plate_size"]).value_or(f.plate_size);
  e.check(f.plate_size[0] > 0 && f.plate_size[1] > 0, k["plate_size"],
          "width and height must be > 0");
  ranges::check_length(e, k["plate_size"], std::min(f.plate_size[0], f.plate_size[1]));
  ranges::check_length(e, k["plate_size"], std::max(f.plate_size[0], f.plate_size[1]));
  length(k["tooth_diameter"], f.tooth_diameter);
  gap_length(k["tooth_gap"], f.tooth_gap);
  length(k["plate_element_teeth"], f.plate_element_teeth);
  length(k["plate_element_far"], f.plate_element_far);
  length(k["plate_grading"], f.plate_grading);
  length(k["bar_height"], f.bar_height);
  length(k["bar_element"], f.bar_element);
  length(k["gouge_length"], f.gouge_length);
  e.check(f.gouge_length < f.plate_size[0], k["gouge_length"],
          "must be shorter than the plate width (the foam blocks fill the rest)");
  length(k["gouge_height"], f.gouge_height);
  if (const auto n = e.integer(k["particles"])) {
    e.check(*n > 0, k["particles"], "must be > 0");
    f.particles = static_cast<std::size_t>(*n);
  }
  f.particle_diameters = e.pair(k["particle_diameters"]).value_or(f.particle_diameters);
  e.check(f.particle_diameters[0] > 0 && f.particle_diameters[1] >= f.particle_diameters[0],
          k["particle_diameters"], "must be [small, large] with 0 < small <= large");
  ranges::check_length(e, k["particle_diameters"], f.particle_diameters[0]);
  ranges::check_length(e, k["particle_diameters"], f.particle_diameters[1]);
  f.large_fraction = e.quantity(k["large_fraction"], f.large_fraction);
  e.check(f.large_fraction >= 0 && f.large_fraction <= 1, k["large_fraction"], "must be in [0, 1]");
  length(k["particle_element"], f.particle_element);
  e.check(f.particle_element < 0.5 * f.particle_diameters[0], k["particle_element"],
          "must be below the small particle radius");
  gap_length(k["min_gap"], f.min_gap);
  if (const auto n = e.integer(k["seed"])) {
    e.check(*n >= 0, k["seed"], "must be >= 0");
    f.seed = static_cast<std::uint64_t>(*n);
  }
  f.sensor_margin = e.quantity(k["sensor_margin"], f.sensor_margin);
  e.check(f.sensor_margin >= 0 && 2 * f.sensor_margin < f.gouge_length, k["sensor_margin"],
          "must be >= 0 and leave sensors: 2 x sensor_margin < gouge_length");
  if (f.sensor_margin != 0) ranges::check_length(e, k["sensor_margin"], f.sensor_margin);
  f.normal_load = e.quantity(k["normal_load"], f.normal_load);
  e.check(f.normal_load > 0, k["normal_load"], "must be > 0 (a compressive normal load P)");
  non_negative(k["shear_velocity"], f.shear_velocity);
  non_negative(k["load_ramp"], f.load_ramp);
  non_negative(k["shear_start"], f.shear_start);
  non_negative(k["shear_ramp"], f.shear_ramp);
  non_negative(k["consolidation_drag"], f.consolidation_drag, "must be >= 0 (1/s)");
  non_negative(k["shear_drag"], f.shear_drag, "must be >= 0 (1/s)");
  if (e.has(k["bar_penalty"])) {
    f.bar_penalty = e.quantity(k["bar_penalty"], 0.0);
    e.check(*f.bar_penalty > 0, k["bar_penalty"], "must be > 0");
  }
  if (e.has(k["foam_height"])) {
    f.foam_height = e.quantity(k["foam_height"], 0.0);
    e.check(*f.foam_height > 0, k["foam_height"], "must be > 0");
    ranges::check_length(e, k["foam_height"], *f.foam_height);
  }
  f.particle_material = e.string(k["particle_material"]).value_or(f.particle_material);
  f.plate_material = e.string(k["plate_material"]).value_or(f.plate_material);
  f.bar_material = e.string(k["bar_material"]).value_or(f.bar_material);
  f.foam_material = e.string(k["foam_material"]).value_or(f.foam_material);
  // Material names (checked against the [[material]]s when the fault is built).
  check_name(e, k["particle_material"], f.particle_material);
  check_name(e, k["plate_material"], f.plate_material);
  check_name(e, k["bar_material"], f.bar_material);
  check_name(e, k["foam_material"], f.foam_material);
  non_negative(k["bar_friction"], f.bar_friction);
  f.particle_kind = e.choice(k["particle_kind"]).value_or(f.particle_kind);
  f.packing = e.choice(k["packing"]).value_or(f.packing);
  f.particle_fan = e.choice(k["particle_mesh"]).value_or("free") == "fan";
}

StageSpec read_stage(Entry& e, std::map<std::string, int>& seen) {
  constexpr const Section& k = kStageSection;
  e.check_keys();
  StageSpec st;
  st.line = e.line();
  st.name = entry_name(e, k["name"], seen);
  st.duration = e.required_quantity(k["duration"]);
  e.check(st.duration > 0, k["duration"], "must be > 0");
  st.settle = e.boolean(k["settle"]).value_or(false);
  st.settle_ratio = e.quantity(k["settle_ratio"], st.settle_ratio);
  e.check(st.settle_ratio > 0 && st.settle_ratio < 1, k["settle_ratio"],
          "must satisfy 0 < settle_ratio < 1");
  st.min_duration = e.quantity(k["min_duration"], 0.0);
  e.check(st.min_duration >= 0 && st.min_duration <= st.duration, k["min_duration"],
          "must satisfy 0 <= min_duration <= duration");
  st.interface = e.string(k["interface"]).value_or("");
  if (!st.interface.empty()) {
    st.normal_force = e.required_quantity(k["normal_force"]);
    e.check(st.normal_force > 0, k["normal_force"], "must be > 0 (N/m)");
  }
  st.force_tolerance = e.quantity(k["force_tolerance"], st.force_tolerance);
  e.check(st.force_tolerance > 0 && st.force_tolerance < 1, k["force_tolerance"],
          "must satisfy 0 < force_tolerance < 1");
  st.drag = e.quantity(k["drag"], 0.0);
  e.check(st.drag >= 0, k["drag"], "must be >= 0 (1/s)");
  st.series_every = e.integer(k["series_every"]);
  if (st.series_every) e.check(*st.series_every >= 1, k["series_every"], "must be >= 1");
  st.snapshot_every = e.integer(k["snapshot_every"]);
  if (st.snapshot_every)
    e.check(*st.snapshot_every >= 0, k["snapshot_every"],
            "must be >= 0 (0: no snapshots during the stage)");
  return st;
}

}  // namespace gouge
