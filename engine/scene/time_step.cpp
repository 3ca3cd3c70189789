// SPDX-License-Identifier: GPL-3.0-or-later
// The time step of a built scene: the dt budget of the undeformed mesh (element, damping and
// contact limits, docs/physics.md section 4.7), the step chosen from it or from run.dt, the
// ranges a step must keep (engine/scene/value_ranges.hpp) and the number of steps.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/scene/scene_builder.hpp"
#include "engine/input_file.hpp"
#include "engine/scene/value_ranges.hpp"
#include "physics/stable_step.hpp"
#include "physics/world_queries.hpp"

namespace gouge {

DtBudget compute_dt_budget(const World& w, bool contact, bool friction) {
  DtBudget b;
  const double inf = std::numeric_limits<double>::infinity();
  auto limit_of = [&](const char* kind) {
    DtLimit l;
    l.kind = kind;
    l.limit = inf;
    return l;
  };
  DtLimit elem = limit_of("element"), damp = limit_of("damping"), cont = limit_of("contact");
  bool damped = false;
  const auto& el = w.elements;
  const auto& p = w.nodes.reference;
  auto tri = [&](std::size_t e) {
    return cst::Tri{p.x[el.node[0][e]], p.y[el.node[0][e]], p.x[el.node[1][e]],
                    p.y[el.node[1][e]], p.x[el.node[2][e]], p.y[el.node[2][e]]};
  };
  auto take = [&](DtLimit& l, double dt, std::size_t e, const std::string& material, double h,
                  double c, double zeta) {
    if (!(dt < l.limit)) return;
    l.limit = dt;
    l.element = static_cast<std::int64_t>(e);
    l.body = w.bodies.name[el.body[e].index()];
    l.material = material;
    l.altitude = h;
    l.wave_speed = c;
    l.damping_ratio = zeta;
  };
  // The element limit of deformable triangles only: rigid and fixed bodies have no elastic waves.
  for (std::size_t e = 0; e < el.size(); ++e) {
    if (w.bodies.kind[el.body[e].index()] != BodyKind::Deformable) continue;
    const Material& mat = w.materials[el.material[e]];
    const cst::Tri r = tri(e);
    const double c = mat.p_wave_speed(w.plane), h = cst::min_altitude(r);
    const double zeta = cst::highest_mode_damping(el.eta[e], mat.density, c, h);
    take(elem, cst::critical_step(r, c, 0.0), e, mat.name, h, c, 0.0);
    if (zeta > 0) damped = true;
    take(damp, cst::critical_step(r, c, zeta), e, mat.name, h, c, zeta);
  }
  // Contact limit (docs/physics.md section 4, cst::contact_step: h sqrt(rho / p) / 3), with the
  // largest penalty the material meets. Rigid bodies keep the limit of their boundary
  // triangles' own lumped masses: conservative, since a rigid body's effective mass at a
  // contact point is far larger.
  // With friction, the tangential spring's rule too (cst::tangential_step: sqrt(rho h / (3 kt))),
  // with the largest tangential stiffness the material meets where mu > 0.
  if (w.contact_laws.materials > 0 && contact) {
    const MaterialPenalty pmax = largest_penalty_per_material(w);
    std::vector<double> kmax = largest_tangential_stiffness_per_material(w);
    if (!friction) std::fill(kmax.begin(), kmax.end(), 0.0);
    for (const auto ei : contact_capable_elements(w)) {
      const auto e = static_cast<std::size_t>(ei);
      const Material& mat = w.materials[el.material[e]];
      const double pen = pmax.penalty[el.material[e].index()];
      if (!(pen > 0)) continue;
      const double kt = kmax[el.material[e].index()];
      const double h = cst::min_altitude(tri(e));
      const double before = cont.limit;
      bool tangential = false;
      take(cont, cst::contact_step(h, mat.density, pen, kt, 1.0, tangential), e,
           mat.name + "' against '" + pmax.partner[el.material[e].index()], h,
           std::sqrt(pen / mat.density), 0.0);
      if (cont.limit < before) {
        cont.penalty = pen;
        cont.tangential_stiffness = kt;
        cont.tangential = tangential;
      }
    }
  }
  b.limits.push_back(elem);
  if (damped) b.limits.push_back(damp);
  if (cont.element >= 0) b.limits.push_back(cont);
  const DtLimit* best = nullptr;
  for (const auto& l : b.limits)
    if (l.element >= 0 && (!best || l.limit < best->limit)) best = &l;
  b.limit = inf;
  if (!best) return b;
  b.limit = best->limit;
  b.element = best->element;
  b.body = best->body;
  b.material = best->material;
  b.altitude = best->altitude;
  b.wave_speed = best->wave_speed;
  b.damping_ratio = best->damping_ratio;
  b.limited_by = best->kind == "contact" ? "contact" : "element";
  return b;
}

namespace {

// The keys that set a stable-step limit, for messages.
std::string limit_keys(const DtLimit& l) {
  if (l.kind == "contact" && l.tangential)
    return "the tangential stiffness of materials '" + l.material +
           "' (contact.tangential_stiffness or a [[contact_law]] tangential_stiffness) and "
           "material density";
  if (l.kind == "contact")
    return "the penalty of materials '" + l.material +
           "' (contact.penalty or a [[contact_law]] penalty) and material density";
  if (l.kind == "damping") return "material." + l.material + ".damping";
  return "material." + l.material + ".density and material." + l.material + ".young";
}

// The chosen dt must be a step a run can take: a normal double within [kMinDt, kMaxDt]; and
// damping must not shrink the element limit past use.
void check_step_range(const SceneSpec& spec, const DtBudget& bud) {
  const DtLimit* element = nullptr;
  const DtLimit* damping = nullptr;
  for (const DtLimit& l : bud.limits) {
    if (l.kind == "element" && l.element >= 0) element = &l;
    if (l.kind == "damping" && l.element >= 0) damping = &l;
  }
  if (element && damping && !(damping->limit >= ranges::kMinDampedStepRatio * element->limit)) {
    std::ostringstream msg;
    msg << spec.path << ": key 'material." << damping->material << ".damping': the damping of "
        << "material '" << damping->material << "' gives element " << damping->element
        << " a highest-mode damping ratio of " << num4(damping->damping_ratio)
        << " and lowers its stable step from " << num4(element->limit) << " s to "
        << num4(damping->limit) << " s, below "
        << num4(ranges::kMinDampedStepRatio)
        << " of it: the step vanishes; lower the damping ratio";
    throw InputError(msg.str());
  }
  if (spec.run.dt) return;  // checked by the reader, and against the limit above
  if (std::isnormal(bud.dt) && bud.dt >= ranges::kMinDt && bud.dt <= ranges::kMaxDt) return;
  const DtLimit* by = nullptr;
  for (const DtLimit& l : bud.limits)
    if (l.element >= 0 && (!by || l.limit < by->limit)) by = &l;
  std::ostringstream msg;
  msg << spec.path << ": the time step dt = run.dt_safety x the stable limit = "
      << num4(bud.dt) << " s is out of range: " << num4(ranges::kMinDt)
      << " s <= dt <= " << num4(ranges::kMaxDt) << " s";
  if (by)
    msg << "; the limit " << num4(bud.limit) << " s is the " << by->kind
        << " limit of element " << by->element << " of body '" << by->body
        << "' (smallest altitude " << num4(by->altitude) << " m, wave speed "
        << num4(by->wave_speed) << " m/s), set by " << limit_keys(*by);
  msg << "; give values that make a step in range, or run.dt";
  throw InputError(msg.str());
}

// Every material of a deformable body has a P-wave speed sqrt(M / rho) that is a normal,
// finite number (else its stable step is zero or infinite, and the run meaningless).
void check_wave_speeds(const SceneSpec& spec, const World& w) {
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    if (w.bodies.kind[i] != BodyKind::Deformable) continue;
    const Material& mat = w.materials[w.bodies.material[i]];
    const double c = mat.p_wave_speed(w.plane);
    if (std::isnormal(c) && std::isfinite(c)) continue;
    throw InputError(spec.path + ": keys 'material." + mat.name + ".density' and 'material." +
                     mat.name + ".young': density " + num4(mat.density) +
                     " kg/m^3 and Young's modulus " + num4(mat.young) +
                     " Pa give the P-wave speed " + num4(c) +
                     " m/s, out of range (a normal, finite number), so the time step dt "
                     "would be zero or unbounded");
  }
}

}  // namespace

void choose_time_step(const SceneSpec& spec, BuiltScene& out, bool contact, bool friction) {
  World& w = *out.world;
  check_wave_speeds(spec, w);
  // Time step (docs/physics.md section 4).
  out.budget = compute_dt_budget(w, contact, friction);
  DtBudget& bud = out.budget;
  if (!std::isfinite(bud.limit) && !spec.run.dt)
    throw InputError(spec.path + ": the scene has no stable-step limit (no deformable body" +
                     std::string(contact ? " and no contact" : " and contact is off") +
                     "), so run.dt_safety cannot set the step: give run.dt");
  if (spec.run.dt) {
    bud.dt = *spec.run.dt;
    bud.dt_from_scene = true;
    if (bud.dt > bud.limit && !spec.run.allow_unstable_dt) {
      std::ostringstream msg;
      msg << spec.path << ": run.dt = " << bud.dt << " s is above the stable limit " << bud.limit
          << " s set by element " << bud.element << " of body '" << bud.body << "' (material '"
          << bud.material << "', smallest altitude " << bud.altitude << " m, P-wave speed "
          << bud.wave_speed << " m/s); lower run.dt, use run.dt_safety instead, or set "
          << "run.allow_unstable_dt = true";
      throw InputError(msg.str());
    }
  } else {
    bud.dt = spec.run.dt_safety * bud.limit;
  }
  check_step_range(spec, bud);
  for (const auto& st : out.stages)
    if (st.drag * bud.dt > 1.0)  // explicit drag is stable for rate dt < 2; keep a margin
      throw InputError(spec.path + ":" + std::to_string(st.line) + ": [[stage]] '" + st.name +
                       "': drag = " + std::to_string(st.drag) + " 1/s times dt = " +
                       std::to_string(bud.dt) + " s is above 1 (unstable); lower the drag");
  w.clock.dt = bud.dt;
  if (spec.run.steps) {
    out.steps = *spec.run.steps;
  } else {
    const double steps = std::ceil(*spec.run.end_time / bud.dt - 1e-9);
    std::ostringstream msg;
    msg << spec.path << ": key 'run.end_time': " << num4(*spec.run.end_time) << " s is ";
    if (!(*spec.run.end_time / bud.dt >= 1 - 1e-9)) {
      msg << "shorter than one step (dt = " << num4(bud.dt)
          << " s): give an end time of at least one step, or run.steps";
      throw InputError(msg.str());
    }
    if (!(steps <= ranges::kMaxSteps)) {
      msg << "about " << num4(steps) << " steps of dt = " << num4(bud.dt)
          << " s, above the " << num4(ranges::kMaxSteps)
          << " steps a run may plan: shorten it or coarsen what limits dt";
      throw InputError(msg.str());
    }
    out.steps = static_cast<Step>(steps);
  }
}

}  // namespace gouge
