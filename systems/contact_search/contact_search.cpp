// SPDX-License-Identifier: GPL-3.0-or-later
// ContactSearch: displacement check every step, grid search on demand, merge with the old pair
// list (both sorted by (a, b)) to carry friction state, CSR of pair slots per node.
#include "systems/contact_search/contact_search.hpp"

#include "components/resources.hpp"

#include <algorithm>
#include <cmath>

#include "physics/contact_potential.hpp"
#include "physics/world_queries.hpp"

namespace gouge {

ContactSearch::ContactSearch(World& world, Step check_every, bool friction_state)
    : world_(world), check_every_(std::max<Step>(1, check_every)) {
  const auto& el = world_.elements;
  candidates_ = contact_capable_elements(world_);
  // Search ids: the body, except that all fixed bodies share one (the first fixed body's), so
  // that two fixed bodies are never paired.
  std::int32_t fixed_id = -1;
  for (std::size_t b = 0; b < world_.bodies.size() && fixed_id < 0; ++b)
    if (world_.bodies.kind[b] == BodyKind::Fixed) fixed_id = static_cast<std::int32_t>(b);
  element_body_.resize(el.size());
  for (std::size_t e = 0; e < el.size(); ++e)
    element_body_[e] = world_.bodies.kind[el.body[e].index()] == BodyKind::Fixed ? fixed_id
                                                                                : el.body[e].value;
  world_.nodes.channel(ForceChannel::Contact).resize(world_.nodes.size());
  world_.contact.keeps_slip = friction_state;
  detect(0);
}

Access ContactSearch::access() const {
  Access a;
  // The velocity sets the search margin at a detection; the old pairs' slip is carried over to
  // the new list, whose node CSR of pair slots is rebuilt here.
  a.reads = {res::node_position, res::node_velocity, res::element_topology, res::element_boundary,
             res::contact_laws};
  a.writes = {res::contact_pairs, res::contact_slip, res::contact_slots, res::contact_search};
  return a;
}

void ContactSearch::run(const StepContext& ctx) {
  const auto& p = world_.nodes.position;
  const auto& c = world_.contact;
  // Checked every k steps, a node may move k - 1 steps past the threshold before the next check:
  // the threshold leaves room for that at the speed of the last detection.
  const double lag = static_cast<double>(check_every_ - 1) * ctx.dt * c.detection_speed;
  if (max_displacement_since(p.x, p.y, c.ref_x, c.ref_y) > 0.5 * c.margin - lag) detect(ctx.step);
}

namespace {

contact::Tri tri_of(const World& w, std::int32_t e) {
  const auto& p = w.nodes.position;
  contact::Tri t{};
  for (int k = 0; k < 3; ++k) {
    const auto n = w.elements.node[k][static_cast<std::size_t>(e)];
    t.p[k] = {p.x[n], p.y[n]};
  }
  return t;
}

}  // namespace

void ContactSearch::detect(Step step) {
  World& w = world_;
  const auto& el = w.elements;
  const auto& pos = w.nodes.position;
  // The margin is the buffer, widened so that no node can cross half of it between two checks
  // at the current speeds: a fast impact re-detects every few checks instead of tunnelling.
  const auto& vel = w.nodes.velocity;
  double vmax = 0;
  for (std::size_t i = 0; i < vel.size(); ++i)
    vmax = std::max(vmax, std::hypot(vel.x[i], vel.y[i]));
  w.contact.margin =
      std::max(w.contact.buffer, 4.0 * static_cast<double>(check_every_) * vmax * w.clock.dt);
  w.contact.detection_speed = vmax;
  SearchInput in{pos.x, pos.y, el.node[0], el.node[1], el.node[2], element_body_, candidates_,
                 w.contact.margin};
  find_pairs(in, scratch_, found_);
  const ContactPairs& old = w.pairs;
  ContactPairs& next = next_;
  const std::size_t n = found_.size();
  next.a.resize(n);
  next.b.resize(n);
  const bool keeps_slip = w.contact.keeps_slip;
  next.slip.resize(keeps_slip ? n : 0);
  next.law.resize(n);
  next.interface.resize(n);
  next.b_side.resize(n);
  std::size_t j = 0;
  Step late = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [a, b] = found_[i];
    next.a[i] = a;
    next.b[i] = b;
    while (j < old.size() && (old.a[j] < a || (old.a[j] == a && old.b[j] < b))) ++j;
    const bool kept = j < old.size() && old.a[j] == a && old.b[j] == b;
    if (keeps_slip) next.slip[i] = kept ? old.slip[j] : FrictionState{};
    if (!kept && w.contact.detections > 0) {
      // A pair that is new but already overlapping was missed by the previous detection.
      contact::PairInput pin{};
      pin.a = tri_of(w, a);
      pin.b = tri_of(w, b);
      pin.edges_a = el.boundary[static_cast<std::size_t>(a)];
      pin.edges_b = el.boundary[static_cast<std::size_t>(b)];
      pin.penalty = 1.0;
      if (contact::pair_forces_frictionless(pin).overlap) ++late;
    }
    const MaterialId ma = el.material[static_cast<std::size_t>(a)];
    const MaterialId mb = el.material[static_cast<std::size_t>(b)];
    next.law[i] = static_cast<std::int32_t>(w.contact_laws.index(ma, mb));
    next.interface[i] = -1;
    next.b_side[i] = 0;
    const std::string& ga = w.bodies.group[el.body[static_cast<std::size_t>(a)].index()];
    const std::string& gb = w.bodies.group[el.body[static_cast<std::size_t>(b)].index()];
    for (std::size_t k = 0; k < w.interfaces.size(); ++k) {
      const Interface& f = w.interfaces[k];
      if (f.group_a == ga && f.group_b == gb) next.interface[i] = std::int16_t(k), next.b_side[i] = 1;
      else if (f.group_a == gb && f.group_b == ga) next.interface[i] = std::int16_t(k), next.b_side[i] = 0;
      else continue;
      break;
    }
  }
  // Pair slots per node: 6 slots per pair, nodes of a then of b; counting sort by node.
  next.slot_fx.assign(6 * n, 0.0);
  next.slot_fy.assign(6 * n, 0.0);
  auto& csr = next.node_slots;
  const std::size_t nn = w.nodes.size();
  csr.offset.assign(nn + 1, 0);
  auto node_of = [&](std::size_t slot) {
    const std::size_t p = slot / 6, k = slot % 6;
    const auto e = static_cast<std::size_t>(k < 3 ? next.a[p] : next.b[p]);
    return static_cast<std::size_t>(el.node[k % 3][e]);
  };
  for (std::size_t s = 0; s < 6 * n; ++s) ++csr.offset[node_of(s) + 1];
  for (std::size_t i = 0; i < nn; ++i) csr.offset[i + 1] += csr.offset[i];
  csr.slot.resize(6 * n);
  std::vector<std::int32_t> cursor(csr.offset.begin(), csr.offset.end() - 1);
  for (std::size_t s = 0; s < 6 * n; ++s)
    csr.slot[static_cast<std::size_t>(cursor[node_of(s)]++)] = static_cast<std::int32_t>(s);
  std::swap(w.pairs, next_);
  w.contact.ref_x = pos.x;
  w.contact.ref_y = pos.y;
  ++w.contact.detections;
  w.contact.late_detections += late;
  w.contact.last_detection_step = step;
}

}  // namespace gouge
