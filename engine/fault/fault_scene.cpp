// SPDX-License-Identifier: GPL-3.0-or-later
// Fault generator: two toothed plates, two stiff bars, two foam blocks and the packed gouge,
// with the loading of the paper: P on the bottom bar (ramped: consolidation), then V on the
// top bar (shearing). The bars are "attached" by a contact law that does not slide.
#include "engine/fault/fault_scene.hpp"

#include <cmath>
#include <numbers>

#include "engine/errors.hpp"
#include "engine/fault/packing.hpp"
#include "engine/fault/toothed_plate.hpp"
#include "engine/mesh/mesh.hpp"

namespace gouge {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {  // Steele, Lea & Flood 2014: a seed -> a hash
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

BodySpec generated(const std::string& name, const std::string& group, const std::string& material,
                   std::shared_ptr<const MeshData> mesh, double dx, double dy, double angle,
                   int line) {
  BodySpec b;
  b.name = name;
  b.group = group;
  b.material = material;
  b.shape = ShapeKind::Generated;
  b.mesh = std::move(mesh);
  b.mesh_offset = {dx, dy};
  b.mesh_rotation = angle;
  b.line = line;
  return b;
}

}  // namespace

FaultEstimate estimate_fault_elements(const FaultSpec& f) {
  FaultEstimate est;
  if (!f.present) return est;
  constexpr double kPerArea = 2.31;  // triangles of side s per s^2 of area
  const double w = f.plate_size[0], h = f.plate_size[1];
  const double gx0 = 0.5 * (w - f.gouge_length);
  const double rt = 0.5 * f.tooth_diameter, gap = std::max(f.min_gap, 1e-6 * f.tooth_diameter);
  est.plates = 2 * estimate_toothed_plate_triangles(
                       {0.0, w, -h, h, true, f.tooth_diameter, f.tooth_gap,
                        std::max(0.0, gx0 - f.tooth_gap), f.plate_element_teeth,
                        f.plate_element_far, f.plate_grading});
  est.bars = 2 * kPerArea * w * f.bar_height / (f.bar_element * f.bar_element);
  // The foam blocks: at most the gouge ends' width and the space between the plates.
  const double foam_w = std::max(gx0, 0.0), foam_h = f.gouge_height + 2 * (rt + gap);
  const double foam_size = std::min(2 * f.plate_element_teeth, 0.2 * foam_w);
  if (foam_size > 0) est.foam = 2 * kPerArea * foam_w * foam_h / (foam_size * foam_size);
  const double n = static_cast<double>(f.particles);
  const double large = std::round(n * f.large_fraction);
  const double rs = 0.5 * f.particle_diameters[0], rl = 0.5 * f.particle_diameters[1];
  // Small disks have relatively many boundary triangles: 2 perimeter / s more (the paper's
  // 2,817 disks: estimate 196,000, Gmsh 211,286 with four arcs a disk, 132,415 with the even
  // boundary of issue 16: an over-estimate now, which only makes the element cap safer).
  const double pe = f.particle_element;
  est.particles = kPerArea * std::numbers::pi * ((n - large) * rs * rs + large * rl * rl) / (pe * pe) +
                  4 * std::numbers::pi * ((n - large) * rs + large * rl) / pe;
  return est;
}

FaultSummary expand_fault(SceneSpec& spec) {
  FaultSummary sum;
  const FaultSpec& f = spec.fault;
  if (!f.present) return sum;
  sum.present = true;
  const std::string at = spec.path + ":" + std::to_string(f.line) + ": [fault]";
  for (const auto* m : {&f.particle_material, &f.plate_material, &f.bar_material, &f.foam_material}) {
    bool found = false;
    for (const auto& mat : spec.materials) found = found || mat.name == *m;
    if (!found) throw InputError(at + ": material '" + *m + "' is not a [[material]] of the scene");
  }
  const double w = f.plate_size[0], h = f.plate_size[1];
  const double gx0 = 0.5 * (w - f.gouge_length), gx1 = gx0 + f.gouge_length;
  const double rt = 0.5 * f.tooth_diameter, gap = std::max(f.min_gap, 1e-6 * f.tooth_diameter);
  const double pack_y0 = rt + gap, pack_y1 = pack_y0 + f.gouge_height;
  const bool deposit = f.packing != "random";
  sum.plate_width = w;
  sum.plate_height = h;

  // The tooth row covers the gouge (a margin of one gap less than the foam width, so that a
  // 500 mm gouge holds an odd number of teeth, 209, centred on the plate); the foam blocks
  // end a gap before the outermost teeth. The lower plate is meshed first: its teeth are the
  // floor of a deposit, and the pack's top places the upper plate.
  ToothedPlateSpec plate{0.0, w, -h, h, true, f.tooth_diameter, f.tooth_gap,
                         std::max(0.0, gx0 - f.tooth_gap), f.plate_element_teeth,
                         f.plate_element_far, f.plate_grading};
  std::shared_ptr<MeshData> lower, upper;
  auto mesh_plate = [&]() {
    try {
      return std::make_shared<MeshData>(mesh_toothed_plate(plate));
    } catch (const InputError& e) {
      throw InputError(at + " (plate_size, tooth_diameter, tooth_gap, plate_element_*): " + e.what());
    }
  };
  lower = mesh_plate();
  if (lower->markers.empty()) throw InputError(at + ": the plates hold no tooth");
  const double teeth_x0 = lower->markers.front()[0] - rt, teeth_x1 = lower->markers.back()[0] + rt;
  PackingSpec ps;
  ps.count = f.particles;
  ps.diameter_small = f.particle_diameters[0];
  ps.diameter_large = f.particle_diameters[1];
  ps.fraction_large = f.large_fraction;
  ps.x0 = std::max(gx0, teeth_x0) + gap;
  ps.x1 = std::min(gx1, teeth_x1) - gap;
  ps.y0 = deposit ? 0.0 : pack_y0;  // a deposit's floor is the lower plate's edge line
  ps.y1 = pack_y1;                  // its ceiling; the region of a random packing
  ps.min_gap = deposit ? gap : f.min_gap;  // a deposit never touches: no initial overlap
  ps.seed = f.seed;
  Packing pack;
  double disks = 0;  // their area
  try {
    if (deposit) {
      DepositionSpec ds{ps, {}, {}, {}};
      for (const auto& m : lower->markers) {
        ds.fixed_x.push_back(m[0]);
        ds.fixed_y.push_back(m[1]);
        ds.fixed_radius.push_back(rt);
      }
      pack = deposit_disks(ds);
    } else {
      pack = pack_disks(ps);
    }
    disks = packing_area_fraction(ps) * (ps.x1 - ps.x0) * (ps.y1 - ps.y0);
  } catch (const InputError& e) {
    throw InputError(at + ": " + e.what());
  }
  // The upper plate's tooth line: a random packing's region plus a gap and a tooth; above a
  // deposit, as low as its teeth (at the lower teeth's x) and flat edge clear every disk by the
  // gap, so that the upper plate rests almost on the pack.
  double upper_edge = pack_y1 + rt + gap;
  if (deposit) {
    upper_edge = 0;
    double top = 0;
    for (std::size_t i = 0; i < pack.x.size(); ++i) {
      const double ri = pack.radius[i];
      top = std::max(top, pack.y[i] + ri);
      upper_edge = std::max(upper_edge, pack.y[i] + ri + gap);
      const double reach = ri + rt + gap;
      for (const auto& m : lower->markers) {
        const double dx = pack.x[i] - m[0];
        if (std::fabs(dx) < reach)
          upper_edge = std::max(upper_edge, pack.y[i] + std::sqrt(std::fma(-dx, dx, reach * reach)));
      }
    }
    // Disk area over the area between the lower plate (its teeth taken out) and the pack's top.
    const double teeth = static_cast<double>(lower->markers.size()) * 0.5 * std::numbers::pi * rt * rt;
    sum.packing_fraction = disks / ((ps.x1 - ps.x0) * top - teeth);
    sum.gouge_height = upper_edge - 2 * (rt + gap);
  } else {
    sum.packing_fraction = disks / ((ps.x1 - ps.x0) * (ps.y1 - ps.y0));
    sum.gouge_height = f.gouge_height;
  }
  sum.upper_edge = upper_edge;
  plate.y_base = upper_edge;
  plate.teeth_up = false;
  upper = mesh_plate();
  sum.teeth_lower = lower->markers.size();
  sum.teeth_upper = upper->markers.size();
  spec.bodies.push_back(generated("lower_plate", "lower_plate", f.plate_material, lower, 0, 0, 0, f.line));
  spec.bodies.push_back(generated("upper_plate", "upper_plate", f.plate_material, upper, 0, 0, 0, f.line));
  auto bar = std::make_shared<MeshData>(mesh_rectangle(0, 0, w, f.bar_height, f.bar_element));
  spec.bodies.push_back(generated("lower_bar", "bars", f.bar_material, bar, 0, -h - f.bar_height, 0, f.line));
  spec.bodies.push_back(generated("upper_bar", "bars", f.bar_material, bar, 0, upper_edge + h, 0, f.line));
  // Foam height: by default a little under the consolidated gouge, whose plate-to-plate
  // distance is the disks' area over a packing fraction of 0.9 (denser than a sheared gouge
  // gets: 0.85 measured) per unit length between the foam blocks, plus the teeth of both rows
  // (pi rt^2 per tooth period). The foam then confines the gouge ends without carrying P.
  const double period = f.tooth_diameter + f.tooth_gap;
  const double consolidated = disks / (0.9 * (teeth_x1 - teeth_x0)) +
                              std::numbers::pi * rt * rt / period;
  const double foam_h = std::min(upper_edge, f.foam_height.value_or(consolidated)) - 2 * gap;
  const double foam_w = teeth_x0 - gap;
  sum.foam_height = foam_h;
  if (!(foam_w > 0 && w - teeth_x1 - gap > 0))
    throw InputError(at + ": gouge_length leaves no room for the foam blocks at the gouge ends");
  const double foam_size = std::min(2 * f.plate_element_teeth, 0.2 * foam_w);
  auto foam_l = std::make_shared<MeshData>(mesh_rectangle(0, 0, foam_w, foam_h, foam_size));
  auto foam_r = std::make_shared<MeshData>(mesh_rectangle(0, 0, w - teeth_x1 - gap, foam_h, foam_size));
  spec.bodies.push_back(generated("foam_left", "foam", f.foam_material, foam_l, 0, gap, 0, f.line));
  spec.bodies.push_back(generated("foam_right", "foam", f.foam_material, foam_r, teeth_x1 + gap, gap, 0, f.line));

  // One template mesh per diameter, placed by translation and a seeded random rotation.
  const auto disk = f.particle_fan ? mesh_disk_fan : mesh_disk;
  auto small = std::make_shared<MeshData>(disk(0, 0, 0.5 * ps.diameter_small, f.particle_element));
  auto large = std::make_shared<MeshData>(disk(0, 0, 0.5 * ps.diameter_large, f.particle_element));
  for (std::size_t i = 0; i < pack.x.size(); ++i) {
    const bool is_large = pack.radius[i] > 0.5 * (0.5 * ps.diameter_small + 0.5 * ps.diameter_large);
    sum.large_particles += is_large;
    const double angle = 2 * std::numbers::pi *
                         static_cast<double>(splitmix64(f.seed * 0x100000001b3ull + i) >> 11) * 0x1p-53;
    spec.bodies.push_back(generated("particle" + std::to_string(i), "particles", f.particle_material,
                                    is_large ? large : small, pack.x[i], pack.y[i], angle, f.line));
    spec.bodies.back().kind = f.particle_kind;
  }
  sum.particles = pack.x.size();

  // Loading: P on the bottom bar ramps up (consolidation), the top bar is held, then sheared
  // at V; the bottom bar moves only in y, the top bar only in x.
  // Two stages: consolidation (P ramps up over load_ramp; it ends when the kinetic energy has
  // settled and the gouge carries P, after the ramp, or at shear_start at the latest), then
  // shearing.
  if (spec.stages.empty()) {
    // Loaded: the particles press on the lower plate with the whole load, P over the plate
    // width (the foam is shorter than the gouge and carries none), within 10 %.
    spec.stages.push_back({"consolidation", std::max(f.shear_start, f.load_ramp), true, 1e-3,
                           f.load_ramp, "lower", f.normal_load * w, 0.1,
                           f.consolidation_drag, f.line});
    spec.stages.push_back({"shearing", 1e30, false, 1e-3, 0.0, "", 0.0, 0.05, f.shear_drag, f.line});
  }
  spec.constraints.push_back(
      {"upper_bar", "top", f.shear_velocity, 0.0, f.shear_ramp, 0.0, "shearing", f.line});
  spec.constraints.push_back({"lower_bar", "bottom", 0.0, std::nullopt, 0.0, 0.0, "", f.line});
  TractionSpec load;
  load.body = "lower_bar";
  load.set = "bottom";
  load.pressure = f.normal_load;
  load.ramp = f.load_ramp;
  load.line = f.line;
  spec.tractions.push_back(load);
  // The bars are attached to the plates: a contact law that does not slide.
  const double bar_penalty = f.bar_penalty.value_or(spec.contact.penalty.value_or(4e9));
  spec.contact_laws.push_back({f.bar_material, f.plate_material, bar_penalty, f.bar_friction, std::nullopt, f.line});
  spec.interfaces.push_back({"upper", "particles", "upper_plate", f.line});
  spec.interfaces.push_back({"lower", "particles", "lower_plate", f.line});

  // Sensors on the tooth centres over the middle of the gouge (paper: about 80 mm skipped at
  // each end, 143 pairs over 340 mm).
  const double sx0 = gx0 + f.sensor_margin, sx1 = gx1 - f.sensor_margin;
  for (const auto& [name, mesh] : {std::pair{"upper", upper}, std::pair{"lower", lower}}) {
    SensorSpec row;
    row.name = name;
    row.body = std::string(name) + "_plate";
    row.line = f.line;
    for (const auto& m : mesh->markers)
      if (m[0] >= sx0 && m[0] <= sx1) row.points.push_back(m);
    if (row.points.empty())
      throw InputError(at + ": sensor_margin = " + std::to_string(f.sensor_margin) +
                       " m leaves no tooth between x = " + std::to_string(sx0) + " and " +
                       std::to_string(sx1) + " m: no sensors");
    (std::string(name) == "upper" ? sum.sensors_upper : sum.sensors_lower) = row.points.size();
    spec.sensors.push_back(std::move(row));
  }
  return sum;
}

}  // namespace gouge
