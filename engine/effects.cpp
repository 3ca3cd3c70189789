// Effects: the scene's systems and the reasons, from the built world and the [effects] switches.
#include "engine/effects.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/errors.hpp"
#include "systems/contact_search/contact_search.hpp"
#include "systems/internal_force/internal_force.hpp"
#include "systems/loads/loads.hpp"

namespace gouge {

namespace {

std::string count(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string number(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v;
  return o.str();
}

// Energy enters through gravity, tractions and constraints that move.
std::string energy_source(const World& w) {
  if (w.gravity.active()) return "gravity";
  if (w.tractions.size() > 0) return "a traction";
  for (std::size_t k = 0; k < w.constraints.size(); ++k)
    if (w.constraints.value[k] != 0.0) return "a constraint with a non-zero velocity";
  return "";
}

}  // namespace

ContactReach contact_reach(const SceneSpec& spec, const BuiltScene& built, double duration) {
  const World& w = *built.world;
  const auto& bodies = w.bodies;
  const std::size_t nb = bodies.size(), fixed = bodies.count(BodyKind::Fixed);
  if (nb < 2 || w.contact_laws.materials == 0) return {false, "fewer than two bodies"};
  if (fixed == nb) return {false, "every body is fixed"};
  const std::string src = energy_source(w);
  const std::string scene_counts =
      count(nb, "body", "bodies") + (fixed ? " (" + std::to_string(fixed) + " fixed)" : "");
  if (!src.empty()) return {true, scene_counts + "; " + src + " drives the scene, so they may meet"};
  if (spec.run.allow_unstable_dt) return {true, scene_counts + "; run.allow_unstable_dt: no motion bound"};
  // The initial kinetic energy bounds every speed (see effects.hpp).
  const auto& n = w.nodes;
  double e0 = 0;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (bodies.kind[n.body[i].index()] == BodyKind::Deformable)
      e0 += 0.5 * n.mass[i] * (n.velocity.x[i] * n.velocity.x[i] + n.velocity.y[i] * n.velocity.y[i]);
  const auto& r = w.rigid;
  for (std::size_t k = 0; k < r.size(); ++k)
    e0 += 0.5 * r.mass[k] * (r.vx[k] * r.vx[k] + r.vy[k] * r.vy[k]) + 0.5 * r.inertia[k] * r.omega[k] * r.omega[k];
  const double bound = 2.0 * e0;  // factor 2: the bounded energy error of central differences
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> box(nb);
  double reach_max = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    Box bx{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    double mmin = std::numeric_limits<double>::infinity();
    for (auto i = bodies.node_begin[b]; i < bodies.node_end[b]; ++i) {
      bx.x0 = std::min(bx.x0, n.position.x[i]);
      bx.x1 = std::max(bx.x1, n.position.x[i]);
      bx.y0 = std::min(bx.y0, n.position.y[i]);
      bx.y1 = std::max(bx.y1, n.position.y[i]);
      if (n.mass[i] > 0) mmin = std::min(mmin, n.mass[i]);
    }
    double speed = 0;
    if (bound > 0 && bodies.kind[b] == BodyKind::Deformable) {
      speed = std::sqrt(2.0 * bound / mmin);
    } else if (bound > 0 && bodies.kind[b] == BodyKind::Rigid) {
      const auto k = static_cast<std::size_t>(r.of_body[b]);
      double rmax = 0;
      for (auto i = bodies.node_begin[b]; i < bodies.node_end[b]; ++i)
        rmax = std::max(rmax, std::hypot(n.position.x[i] - r.cx[k], n.position.y[i] - r.cy[k]));
      speed = std::sqrt(2.0 * bound / r.mass[k]) + std::sqrt(2.0 * bound / r.inertia[k]) * rmax;
    }
    const double reach = speed > 0 ? speed * duration : 0.0;
    if (!std::isfinite(reach)) return {true, scene_counts + "; the run has no end time to bound motion"};
    reach_max = std::max(reach_max, reach);
    box[b] = {bx.x0 - reach, bx.y0 - reach, bx.x1 + reach, bx.y1 + reach};
  }
  const double gap = w.contact.buffer;
  for (std::size_t i = 0; i < nb; ++i)
    for (std::size_t j = i + 1; j < nb; ++j) {
      if (bodies.kind[i] == BodyKind::Fixed && bodies.kind[j] == BodyKind::Fixed) continue;
      if (box[i].x0 <= box[j].x1 + gap && box[j].x0 <= box[i].x1 + gap &&
          box[i].y0 <= box[j].y1 + gap && box[j].y0 <= box[i].y1 + gap)
        return {true, scene_counts + "; bodies '" + bodies.name[i] + "' and '" + bodies.name[j] +
                          "' can meet"};
    }
  return {false, "no two bodies can meet: nothing drives the scene (no gravity, traction or "
                 "moving constraint) and their bounding boxes, grown by the furthest the initial "
                 "kinetic energy lets any node travel in " + number(duration) + " s (" +
                     number(reach_max) + " m), stay apart"};
}

EffectPlan plan_effects(const SceneSpec& spec, const BuiltScene& built) {
  const World& w = *built.world;
  const EffectsSpec& fx = spec.effects;
  EffectPlan p;
  auto forced = [](const EffectSwitch& s, const char* key) {
    return std::string("effects.") + key + (s.value == Switch::On ? " = \"on\"" : " = \"off\"");
  };
  auto missing = [](const EffectSwitch& s, const std::string& what) {
    return InputError(s.where + ": \"on\" needs " + what);
  };
  const std::size_t nb = w.bodies.size();
  const std::size_t n_rigid = w.bodies.count(BodyKind::Rigid), n_fixed = w.bodies.count(BodyKind::Fixed);
  const std::size_t n_deformable = nb - n_rigid - n_fixed;

  // contact_search + contact_force
  std::string contact_reason;
  if (fx.contact.value == Switch::Off) {
    contact_reason = forced(fx.contact, "contact");
  } else if (fx.contact.value == Switch::On) {
    if (!needs_contact(w))
      throw missing(fx.contact, "two or more bodies, not all of them fixed; the scene has " +
                                    count(nb, "body", "bodies") + " (" + std::to_string(n_fixed) +
                                    " fixed)");
    p.contact = true;
    contact_reason = forced(fx.contact, "contact");
  } else {
    // Duration of the run: its end time, or its steps at the largest dt it could have.
    double duration = std::numeric_limits<double>::infinity();
    if (spec.run.end_time) {
      duration = *spec.run.end_time;
    } else if (spec.run.dt) {
      duration = static_cast<double>(*spec.run.steps) * *spec.run.dt;
    } else {
      const DtBudget b = compute_dt_budget(w, false);
      duration = static_cast<double>(*spec.run.steps) * spec.run.dt_safety * b.limit;
    }
    const ContactReach reach = contact_reach(spec, built, duration);
    p.contact = reach.possible;
    contact_reason = reach.reason;
  }
  if (p.contact) contact_reason += "; " + std::to_string(std::count_if(
                                              w.elements.boundary.begin(), w.elements.boundary.end(),
                                              [](std::uint8_t b) { return b != 0; })) +
                                   " contact-capable triangles";
  p.choices.push_back({"contact_search", p.contact, contact_reason});

  // loads
  if (fx.loads.value == Switch::Off) {
    p.choices.push_back({"loads", false, forced(fx.loads, "loads")});
  } else if (fx.loads.value == Switch::On && !needs_loads(w)) {
    throw missing(fx.loads, "gravity ([model] gravity), a [[traction]] or a [[stage]] drag; the scene has none");
  } else {
    p.loads = needs_loads(w);
    p.choices.push_back({"loads", p.loads,
                         p.loads ? (w.gravity.active()        ? "the scene has gravity"
                                    : w.tractions.size() > 0 ? "the scene has tractions"
                                                             : "a [[stage]] has drag")
                                 : "no gravity, tractions or stage drag"});
  }

  // internal_force (damped or undamped variant)
  p.internal_force = n_deformable > 0;
  const bool damping_available = any_damping(w);
  if (fx.damping.value == Switch::On && !damping_available)
    throw missing(fx.damping, "a deformable body whose material has damping > 0");
  p.damping = p.internal_force && fx.damping.value != Switch::Off && damping_available;
  if (p.internal_force) {
    std::size_t ne = 0;
    for (const auto& r : w.bodies.element_ranges(BodyKind::Deformable)) ne += r.size();
    std::string why = std::to_string(ne) + " deformable triangles";
    if (n_rigid + n_fixed > 0)
      why += " (none for " + count(n_rigid + n_fixed, "rigid or fixed body", "rigid or fixed bodies") + ")";
    why += p.damping ? ", with viscous damping"
           : fx.damping.value == Switch::Off ? ", undamped (" + forced(fx.damping, "damping") + ")"
                                              : ", undamped (no material has damping)";
    p.choices.push_back({"internal_force", true, why});
  } else {
    p.choices.push_back({"internal_force", false,
                         "no deformable body (" + std::to_string(n_rigid) + " rigid, " +
                             std::to_string(n_fixed) + " fixed)"});
  }

  // contact_force (frictional or frictionless variant)
  if (fx.friction.value == Switch::On && !p.contact)
    throw missing(fx.friction, "contact, which is out: " + contact_reason);
  if (p.contact) {
    if (fx.friction.value == Switch::Auto) {
      p.friction = w.contact_laws.any_friction();
      p.choices.push_back({p.friction ? "contact_force" : "contact_force_frictionless", true,
                           p.friction ? "a contact law has friction > 0"
                                      : "every contact law has friction 0"});
    } else {
      p.friction = fx.friction.value == Switch::On;
      p.choices.push_back({p.friction ? "contact_force" : "contact_force_frictionless", true,
                           forced(fx.friction, "friction")});
    }
  } else {
    p.choices.push_back({"contact_force", false, contact_reason});
  }

  // rigid_force (before energy, probes and sensors, which read the wrench)
  p.rigid = n_rigid > 0;
  p.choices.push_back({"rigid_force", p.rigid,
                       p.rigid ? count(n_rigid, "rigid body", "rigid bodies") : "no rigid body"});

  p.energy = spec.output.energy;
  p.choices.push_back({"energy", p.energy,
                       p.energy ? "output.energy = true, every " + std::to_string(spec.output.series_every) + " steps"
                                : "output.energy = false"});

  auto optional = [&](const EffectSwitch& s, const char* key, const char* name, bool have,
                      const std::string& what, const std::string& none, bool& on) {
    if (s.value == Switch::Off) {
      p.choices.push_back({name, false, forced(s, key)});
      return;
    }
    if (s.value == Switch::On && !have) throw missing(s, none);
    on = have;
    p.choices.push_back({name, on, on ? what + ", every " + std::to_string(spec.output.series_every) + " steps"
                                      : "no " + none});
  };
  std::size_t sensor_count = 0;
  for (const auto& r : built.sensors) sensor_count += r.nodes.size();
  optional(fx.probes, "probes", "probes", !built.probes.empty(),
           count(built.probes.size(), "probe", "probes"), "[[probe]] in the scene", p.probes);
  optional(fx.sensors, "sensors", "sensors", !built.sensors.empty(),
           count(built.sensors.size(), "sensor row", "sensor rows") + ", " +
               count(sensor_count, "sensor", "sensors"),
           "[[sensors]] in the scene", p.sensors);

  p.choices.push_back({"rigid_motion", p.rigid,
                       p.rigid ? count(n_rigid, "rigid body", "rigid bodies") : "no rigid body"});
  p.integration = n_deformable > 0;
  std::size_t nodes = 0;
  for (const auto& r : w.bodies.node_ranges(BodyKind::Deformable)) nodes += r.size();
  p.choices.push_back({"integration", p.integration,
                       p.integration ? std::to_string(nodes) + " nodes of " +
                                           count(n_deformable, "deformable body", "deformable bodies")
                                     : "no deformable body"});
  return p;
}

}  // namespace gouge
