// SPDX-License-Identifier: GPL-3.0-or-later
// ContactForce: pair pass (kernels, slots, exact per-thread sums), then node gather pass. A pair whose
// triangles are clearly apart (physics/separation.hpp) and that carries no friction state is
// settled before the kernel's input is loaded: the kernel would give it the zero result (its own
// box and separating-line tests), so its slots are zeroed (its zero sums add nothing), bitwise
// as the kernel would. Such a pair also gets a distance its nodes may move while it stays clearly
// apart (apart_budget); until the nodes have moved that far (a bound summed over the steps from
// the largest node speed) it is skipped without reading its nodes: its slots are still zero and
// so the results are bitwise those of testing every pair.
#include "systems/contact_force/contact_force.hpp"

#include "components/resources.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <tbb/enumerable_thread_specific.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>

#include "physics/contact_potential.hpp"
#include "physics/exact_sum.hpp"
#include "physics/gather.hpp"
#include "physics/separation.hpp"
#include "physics/world_queries.hpp"

namespace gouge {

namespace {

// Pairs per block: fixed (so the lists of tested pairs, taken in block order, never depend on
// the thread count) and small, since a pair costs far more than a node.
constexpr std::size_t kPairBlock = 256;

// Pair p's triangles are clearly apart (physics/separation.hpp): boxes apart, or a separating
// line through an edge with a gap the kernel's exact test cannot miss. Then `budget` is how far
// their nodes may move while that stays so.
bool clearly_apart(const World& w, std::size_t p, double& budget) {
  const auto& el = w.elements;
  const double* x = w.nodes.position.x.data();
  const double* y = w.nodes.position.y.data();
  const auto ea = static_cast<std::size_t>(w.pairs.a[p]), eb = static_cast<std::size_t>(w.pairs.b[p]);
  double ax[3], ay[3], bx[3], by[3];
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(el.node[k][ea]), j = static_cast<std::size_t>(el.node[k][eb]);
    ax[k] = x[i];
    ay[k] = y[i];
    bx[k] = x[j];
    by[k] = y[j];
  }
  if (!contact::clearly_apart(ax, ay, bx, by)) return false;
  budget = contact::apart_budget(ax, ay, bx, by);
  return true;
}

bool no_state(const FrictionState& s) {
  bool zero = true;
  for (double v : s) zero = zero && v == 0.0;
  return zero;
}

// How far the nodes of pair p's two bodies may have moved since the list of pairs was found.
struct Travel {
  const double* body;
  const std::array<std::int32_t, 2>* pair_body;
  double of(std::size_t p) const { return body[pair_body[p][0]] + body[pair_body[p][1]]; }
};

static_assert(sizeof(contact::PairState) == sizeof(FrictionState) &&
                  std::is_trivially_copyable_v<contact::PairState> &&
                  std::is_standard_layout_v<contact::PairState> &&
                  offsetof(contact::PairState, length) == 6 * sizeof(double) &&
                  offsetof(contact::PairState, force_a) == 12 * sizeof(double) &&
                  offsetof(contact::PairState, force_b) == 18 * sizeof(double),
              "FrictionState (components/contact.hpp) and contact::PairState must share a layout");

template <bool kFriction>
void pair_pass(World& w, std::size_t begin, std::size_t end, double dt, const Travel& travel,
               double* expires, ExactSum* sums, std::int64_t* counts,
               std::vector<std::int32_t>& tested) {
  auto& pairs = w.pairs;
  const std::size_t ni = w.interfaces.size();
  contact::PairInput in{};
  in.dt = dt;
  // A pair that is apart gets the kernel's result, no force and no dissipation (its state stays
  // zero); its zeros would add nothing to the exact sums.
  for (std::size_t p = begin; p < end; ++p) {
    const double travelled = travel.of(p);
    if (travelled < expires[p]) {  // still apart: its slots hold the zeros written below
      ++counts[0];
      continue;
    }
    double budget = 0.0;
    // (The state first: a pair that carries one is touching, and the geometric test is dearer.)
    if ((!kFriction || no_state(pairs.slip[p])) && clearly_apart(w, p, budget)) {
      for (int k = 0; k < 6; ++k) pairs.slot_fx[6 * p + k] = pairs.slot_fy[6 * p + k] = 0.0;
      expires[p] = budget > 0.0 ? travelled + budget : -1.0;
      if (!(budget > 0.0)) tested.push_back(static_cast<std::int32_t>(p));
      continue;
    }
    expires[p] = -1.0;
    ++counts[1];
    tested.push_back(static_cast<std::int32_t>(p));
    load_pair(w, p, in);
    contact::PairResult r;
    if constexpr (kFriction) {
      // FrictionState holds the six slips, the six lengths, then the forces on a's and b's nodes
      // as x, y: PairState's layout, so one copy each way.
      contact::PairState st;
      std::memcpy(&st, pairs.slip[p].data(), sizeof st);
      r = contact::pair_forces(in, st);
      std::memcpy(pairs.slip[p].data(), &st, sizeof st);
      sums[0].add(r.dissipation);
    } else {
      r = contact::pair_forces_frictionless(in);
    }
    for (int k = 0; k < 3; ++k) {
      pairs.slot_fx[6 * p + k] = r.fa[k].x;
      pairs.slot_fy[6 * p + k] = r.fa[k].y;
      pairs.slot_fx[6 * p + 3 + k] = r.fb[k].x;
      pairs.slot_fy[6 * p + 3 + k] = r.fb[k].y;
    }
    const auto f = pairs.interface[p];
    if (f >= 0 && ni > 0) {
      const contact::P2* on = pairs.b_side[p] ? r.fb : r.fa;  // force on the group_b element
      sums[1 + 2 * f].add(on[0].x + on[1].x + on[2].x);
      sums[2 + 2 * f].add(on[0].y + on[1].y + on[2].y);
    }
  }
}

}  // namespace

// Adds to each body's travelled_ an upper bound on how far its nodes moved in the last step
// (x_n - x_{n-1}): dt times its largest node speed (deformable nodes move by dt v_{n-1/2}) or,
// for a rigid body, dt (|v| + |omega| r), each with a relative and an absolute allowance for
// rounding (4 ulps of 1e6 m, the largest coordinate a scene may have: 4.7e-10 m, far below any
// budget that matters). Fixed bodies do not move.
void ContactForce::add_step_travel(double dt) {
  const auto& v = world_.nodes.velocity;
  const auto& bodies = world_.bodies;
  const auto& rb = world_.rigid;
  constexpr double kUlps = 4.0 * std::numeric_limits<double>::epsilon() * 1e6;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bodies.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t b = r.begin(); b < r.end(); ++b) {
      if (bodies.kind[b] == BodyKind::Fixed) continue;
      double speed;
      if (const auto k = rb.of_body.empty() ? -1 : rb.of_body[b]; k >= 0) {
        const auto q = static_cast<std::size_t>(k);
        speed = std::hypot(rb.vx[q], rb.vy[q]) + std::fabs(rb.omega[q]) * rigid_reach_[q];
      } else {
        double v2 = 0.0;
        for (auto i = static_cast<std::size_t>(bodies.node_begin[b]); i < static_cast<std::size_t>(bodies.node_end[b]); ++i)
          v2 = std::max(v2, v.x[i] * v.x[i] + v.y[i] * v.y[i]);
        speed = std::sqrt(v2);
      }
      travelled_[b] += dt * speed * (1.0 + 1e-9) + kUlps;
    }
  });
}

ContactForce::ContactForce(World& world, bool friction) : world_(world), friction_(friction) {
  const auto& rb = world_.rigid;
  const auto& pos = world_.nodes.position;
  rigid_reach_.assign(rb.size(), 0.0);
  for (std::size_t k = 0; k < rb.size(); ++k)
    for (auto i = static_cast<std::size_t>(rb.node_begin[k]); i < static_cast<std::size_t>(rb.node_end[k]); ++i)
      rigid_reach_[k] = std::max(rigid_reach_[k], std::hypot(pos.x[i] - rb.cx[k], pos.y[i] - rb.cy[k]));
  world_.nodes.channel(ForceChannel::Contact).resize(world_.nodes.size());
  // Pairs join contact-capable triangles only (ContactSearch's candidates), so only their nodes
  // ever have slots: the gather visits those, the other nodes' contact force stays zero.
  std::vector<char> capable(world_.nodes.size(), 0);
  for (const auto e : contact_capable_elements(world_))
    for (int k = 0; k < 3; ++k) capable[static_cast<std::size_t>(world_.elements.node[k][static_cast<std::size_t>(e)])] = 1;
  for (std::size_t i = 0; i < capable.size(); ++i)
    if (capable[i]) nodes_.push_back(static_cast<std::int32_t>(i));
}

Access ContactForce::access() const {
  Access a;
  a.reads = {res::node_position, res::node_velocity, res::contact_pairs, res::element_topology,
             res::element_boundary, res::contact_laws};
  a.writes = {res::node_force_contact, res::contact_slots, res::contact_totals};
  if (friction_) a.writes.push_back(res::contact_slip);
  if (!rigid_reach_.empty()) a.reads.push_back(res::rigid_state);  // how far rigid nodes move
  return a;
}

void ContactForce::run(const StepContext& ctx) {
  World& w = world_;
  const std::size_t np = w.pairs.size();
  const std::size_t blocks = (np + kPairBlock - 1) / kPairBlock;
  const std::size_t width = 1 + 2 * w.interfaces.size();
  for (auto& local : thread_sums_) local.assign(width, ExactSum{});
  block_counts_.assign(2 * blocks, 0);
  block_live_.resize(blocks);
  const bool reset = w.contact.detections != detections_seen_ || expires_.size() != np;
  if (reset) {
    // A new list of pairs (or the first step): every pair is tested.
    expires_.assign(np, -1.0);
    travelled_.assign(w.bodies.size(), 0.0);
    pair_body_.resize(np);
    for (std::size_t p = 0; p < np; ++p)
      pair_body_[p] = {w.elements.body[static_cast<std::size_t>(w.pairs.a[p])].value,
                       w.elements.body[static_cast<std::size_t>(w.pairs.b[p])].value};
    detections_seen_ = w.contact.detections;
  } else {
    add_step_travel(ctx.dt);
  }
  const Travel travel{travelled_.data(), pair_body_.data()};
  double* expires = expires_.data();
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const std::size_t begin = b * kPairBlock, end = std::min(np, begin + kPairBlock);
    auto& local = thread_sums_.local();  // exact sums: any split of the pairs gives the same
    if (local.size() != width) local.assign(width, ExactSum{});
    ExactSum* sums = local.data();
    auto& tested = block_live_[b];
    tested.clear();
    if (friction_) pair_pass<true>(w, begin, end, ctx.dt, travel, expires, sums, block_counts_.data() + 2 * b, tested);
    else pair_pass<false>(w, begin, end, ctx.dt, travel, expires, sums, block_counts_.data() + 2 * b, tested);
  });
  w.contact.pair_steps += static_cast<Step>(np);
  for (std::size_t b = 0; b < blocks; ++b) {
    w.contact.skipped_pairs += block_counts_[2 * b];
    w.contact.kernel_pairs += block_counts_[2 * b + 1];
  }
  std::vector<ExactSum> total(width);
  for (const auto& local : thread_sums_)
    for (std::size_t k = 0; k < local.size(); ++k) total[k].add(local[k]);
  w.contact.friction_dissipated += total[0].value();
  for (std::size_t i = 0; i < w.interfaces.size(); ++i)
    w.contact.interface_force[i] = {total[1 + 2 * i].value(), total[2 + 2 * i].value()};
  auto& f = w.nodes.channel(ForceChannel::Contact);
  // The gather. Only the pairs tested this step (block_live_, in pair order) can have a slot
  // that is not +0.0, and adding +0.0 to a sum begun at +0.0 changes no bit (rounding to
  // nearest, such a sum is never -0.0): so each of their nodes gets the sum of its slots of
  // those pairs, in ascending slot order, bitwise the sum over its whole CSR row; every other
  // node's force is +0.0. The slots are bucketed by node (a counting sort that keeps the slot
  // order): a fan particle's centre node has a few hundred slots, mostly of pairs apart.
  if (full_gather_) {  // the first step: the channel may hold a restored or stale force
    full_gather_ = false;
    live_before_ = nodes_;
  }
  const auto& el = w.elements;
  const auto node_of = [&](std::int32_t q, int k) {
    const auto e = static_cast<std::size_t>(k < 3 ? w.pairs.a[static_cast<std::size_t>(q)] : w.pairs.b[static_cast<std::size_t>(q)]);
    return static_cast<std::size_t>(el.node[k % 3][e]);
  };
  live_index_.resize(w.nodes.size(), 0);
  live_.clear();
  live_offset_.assign(1, 0);
  for (std::size_t b = 0; b < blocks; ++b)
    for (const auto q : block_live_[b])
      for (int k = 0; k < 6; ++k) {
        auto& id = live_index_[node_of(q, k)];
        if (id == 0) {
          live_.push_back(static_cast<std::int32_t>(node_of(q, k)));
          live_offset_.push_back(0);
          id = static_cast<std::int32_t>(live_.size());
        }
        ++live_offset_[static_cast<std::size_t>(id)];
      }
  for (std::size_t k = 1; k < live_offset_.size(); ++k) live_offset_[k] += live_offset_[k - 1];
  live_cursor_.assign(live_offset_.begin(), live_offset_.end() - 1);
  live_slot_.resize(static_cast<std::size_t>(live_offset_.back()));
  for (std::size_t b = 0; b < blocks; ++b)
    for (const auto q : block_live_[b])
      for (int k = 0; k < 6; ++k) {
        const auto id = static_cast<std::size_t>(live_index_[node_of(q, k)] - 1);
        live_slot_[static_cast<std::size_t>(live_cursor_[id]++)] = 6 * q + k;
      }
  for (const auto i : live_before_)
    if (live_index_[static_cast<std::size_t>(i)] == 0) f.x[static_cast<std::size_t>(i)] = f.y[static_cast<std::size_t>(i)] = 0.0;
  const double* sx = w.pairs.slot_fx.data();
  const double* sy = w.pairs.slot_fy.data();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, live_.size(), kBlock),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k < r.end(); ++k) {
                        double fx = 0.0, fy = 0.0;
                        for (auto q = live_offset_[k]; q < live_offset_[k + 1]; ++q) {
                          fx += sx[live_slot_[static_cast<std::size_t>(q)]];
                          fy += sy[live_slot_[static_cast<std::size_t>(q)]];
                        }
                        const auto i = static_cast<std::size_t>(live_[k]);
                        f.x[i] = fx;
                        f.y[i] = fy;
                      }
                    });
  for (const auto i : live_) live_index_[static_cast<std::size_t>(i)] = 0;
  live_before_.swap(live_);  // live_ is cleared before its next use
}

}  // namespace gouge
