// SPDX-License-Identifier: GPL-3.0-or-later
// The build-time check of bodies that start inside each other (initial_overlap.hpp).
#include "engine/initial_overlap.hpp"

#include <algorithm>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/input_file.hpp"
#include "physics/initial_overlap.hpp"

namespace gouge {

void refuse_initial_overlap(const SceneSpec& spec, const World& w, bool contact) {
  if (!contact || spec.contact.allow_initial_overlap) return;
  const ElementOverlap o = first_body_overlap(w);
  if (!o.found()) return;
  const auto& el = w.elements;
  const auto body = [&](std::int32_t e) { return el.body[static_cast<std::size_t>(e)].index(); };
  const auto area = [&](std::int32_t e) {  // current area (rigid elements have no area0)
    const auto& p = w.nodes.position;
    const auto i = static_cast<std::size_t>(e);
    const auto a = el.node[0][i], b = el.node[1][i], c = el.node[2][i];
    return 0.5 * ((p.x[b] - p.x[a]) * (p.y[c] - p.y[a]) - (p.x[c] - p.x[a]) * (p.y[b] - p.y[a]));
  };
  const std::size_t ba = body(o.a), bb = body(o.b);
  const auto element = [&](std::int32_t e, std::size_t b) {
    return "element " + std::to_string(e) + " (triangle " +
           std::to_string(e - w.bodies.element_begin[b]) + " of " + quote_cut(w.bodies.name[b]) +
           ")";
  };
  std::ostringstream msg;
  msg.precision(3);
  msg << spec.path << ": bodies " << quote_cut(w.bodies.name[ba]) << " and "
      << quote_cut(w.bodies.name[bb]) << " overlap at the start: " << element(o.a, ba) << " and "
      << element(o.b, bb) << " intersect over " << o.area << " m^2 ("
      << 100.0 * o.area / std::min(area(o.a), area(o.b)) << " % of the smaller; the tolerance is "
      << kOverlapAreaFraction * 100.0
      << " %). Move the bodies apart (touching along an edge is fine), or set "
         "[contact] allow_initial_overlap = true to start with the overlap";
  throw InputError(msg.str());
}

}  // namespace gouge
