// SPDX-License-Identifier: GPL-3.0-or-later
// Rigid bodies: per-body reductions in node order (deterministic), one parallel task per body.
#include "systems/rigid_body/rigid_body.hpp"

#include "components/resources.hpp"

#include <tbb/parallel_for.h>

#include <cmath>

#include "physics/rigid.hpp"

namespace gouge {

RigidForce::RigidForce(World& world, std::vector<ForceChannel> channels) : world_(world) {
  for (auto c : channels)
    if (c != ForceChannel::Internal) channels_.push_back(c);
}

Access RigidForce::access() const {
  Access a;
  a.reads = {res::node_position, res::rigid_state};
  for (auto c : channels_) a.reads.push_back(kForceChannelResource[static_cast<std::size_t>(c)]);
  a.writes = {res::rigid_wrench};
  return a;
}

namespace {

// Force and moment about (cx, cy) of nodes [b, e) from N force columns.
template <std::size_t N>
void wrench(const double* const* fx, const double* const* fy, const double* px, const double* py,
            std::int32_t b, std::int32_t e, double cx, double cy, double& sx, double& sy, double& st) {
  double ax = 0, ay = 0, t = 0;
  for (auto i = b; i < e; ++i) {
    double gx = fx[0][i], gy = fy[0][i];
    for (std::size_t c = 1; c < N; ++c) {
      gx += fx[c][i];
      gy += fy[c][i];
    }
    ax += gx;
    ay += gy;
    t += (px[i] - cx) * gy - (py[i] - cy) * gx;
  }
  sx = ax;
  sy = ay;
  st = t;
}

}  // namespace

void RigidForce::run(const StepContext&) {
  World& w = world_;
  RigidStore& r = w.rigid;
  const auto& p = w.nodes.position;
  const double* fx[kForceChannelCount] = {};
  const double* fy[kForceChannelCount] = {};
  const std::size_t nc = channels_.size();
  for (std::size_t c = 0; c < nc; ++c) {
    fx[c] = w.nodes.channel(channels_[c]).x.data();
    fy[c] = w.nodes.channel(channels_[c]).y.data();
  }
  tbb::parallel_for(std::size_t{0}, r.size(), [&](std::size_t k) {
    const auto b = r.node_begin[k], e = r.node_end[k];
    double& sx = r.fx[k];
    double& sy = r.fy[k];
    double& st = r.torque[k];
    switch (nc) {
      case 0: sx = sy = st = 0; break;  // free flight: nothing acts on the body
      case 1: wrench<1>(fx, fy, p.x.data(), p.y.data(), b, e, r.cx[k], r.cy[k], sx, sy, st); break;
      default: wrench<2>(fx, fy, p.x.data(), p.y.data(), b, e, r.cx[k], r.cy[k], sx, sy, st); break;
    }
  });
}

RigidMotion::RigidMotion(World& world, bool track_work) : world_(world), track_work_(track_work) {
  if (track_work_ && world_.nodes.work.empty()) world_.nodes.work.assign(world_.nodes.size(), 0.0);
}

Access RigidMotion::access() const {
  Access a;
  a.reads = {res::rigid_wrench, res::node_reference};
  a.writes = {res::node_position, res::node_velocity, res::rigid_state};
  if (track_work_) {
    a.reads.push_back(res::node_force_external);
    a.writes.push_back(res::node_work);
  }
  return a;
}

void RigidMotion::run(const StepContext& ctx) {
  World& w = world_;
  RigidStore& r = w.rigid;
  auto& p = w.nodes.position;
  auto& v = w.nodes.velocity;
  const auto& ref = w.nodes.reference;
  const auto& ext = w.nodes.channel(ForceChannel::External);
  const bool work = track_work_ && ext.allocated();
  const double dt = ctx.dt;
  tbb::parallel_for(std::size_t{0}, r.size(), [&](std::size_t k) {
    const rigid::Motion s{r.cx[k], r.cy[k], r.angle[k], r.vx[k], r.vy[k], r.omega[k]};
    const rigid::Motion n =
        rigid::step(s, r.fx[k], r.fy[k], r.torque[k], r.mass[k], r.inertia[k], dt);
    const double c = std::cos(n.angle), sn = std::sin(n.angle);
    const double mid = s.angle + 0.5 * dt * n.omega;
    const double cm = std::cos(mid), sm = std::sin(mid);
    const double chord = rigid::chord_factor(n.omega, dt);
    double check = 0;
    for (auto i = r.node_begin[k]; i < r.node_end[k]; ++i) {
      const double rx = ref.x[i] - r.ref_cx[k], ry = ref.y[i] - r.ref_cy[k];
      double ux, uy;
      rigid::chord_velocity(n.vx, n.vy, chord, cm, sm, rx, ry, ux, uy);
      if (work) w.nodes.work[i] += 0.5 * dt * (ext.x[i] * (v.x[i] + ux) + ext.y[i] * (v.y[i] + uy));
      rigid::place(n.cx, n.cy, c, sn, rx, ry, p.x[i], p.y[i]);
      v.x[i] = ux;
      v.y[i] = uy;
    }
    check = n.cx + n.cy + n.angle + n.vx + n.vy + n.omega;
    if (!std::isfinite(check)) w.guard.note_node(r.node_begin[k]);
    r.cx[k] = n.cx;
    r.cy[k] = n.cy;
    r.angle[k] = n.angle;
    r.vx[k] = n.vx;
    r.vy[k] = n.vy;
    r.omega[k] = n.omega;
  });
}

}  // namespace gouge
