// SPDX-License-Identifier: GPL-3.0-or-later
// Contact reach: whether the bodies of a built scene can ever meet (the contact row's automatic
// rule), from the energy bound on every node's speed.
#include "engine/contact_reach.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>


namespace gouge {

namespace {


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

std::string counted(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

ContactReach contact_reach(const SceneSpec& spec, const BuiltScene& built, double duration) {
  const World& w = *built.world;
  const auto& bodies = w.bodies;
  const std::size_t nb = bodies.size(), fixed = bodies.count(BodyKind::Fixed);
  if (nb < 2 || w.contact_laws.materials == 0) return {false, "fewer than two bodies"};
  if (fixed == nb) return {false, "every body is fixed"};
  const std::string src = energy_source(w);
  const std::string scene_counts =
      counted(nb, "body", "bodies") + (fixed ? " (" + std::to_string(fixed) + " fixed)" : "");
  if (!src.empty()) return {true, scene_counts + "; " + src + " drives the scene, so they may meet"};
  if (spec.run.allow_unstable_dt) return {true, scene_counts + "; run.allow_unstable_dt: no motion bound"};
  // The initial kinetic energy bounds every speed (see contact_reach.hpp).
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

}  // namespace gouge
