// Rigid bodies: per-body reductions in node order (deterministic), one parallel task per body.
#include "systems/rigid_body/rigid_body.hpp"

#include <tbb/parallel_for.h>

#include <cmath>

#include "systems/rigid_body/rigid_kernels.hpp"

namespace gouge {

void init_rigid_bodies(World& w) {
  RigidStore& r = w.rigid;
  r = RigidStore{};
  r.of_body.assign(w.bodies.size(), -1);
  const auto& n = w.nodes;
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    if (w.bodies.kind[b] != BodyKind::Rigid) continue;
    const auto i0 = w.bodies.node_begin[b], i1 = w.bodies.node_end[b];
    double m = 0, mx = 0, my = 0;
    for (auto i = i0; i < i1; ++i) {
      m += n.mass[i];
      mx += n.mass[i] * n.reference.x[i];
      my += n.mass[i] * n.reference.y[i];
    }
    const double cx = mx / m, cy = my / m;
    double inertia = 0, px = 0, py = 0, l = 0;
    for (auto i = i0; i < i1; ++i) {
      const double rx = n.reference.x[i] - cx, ry = n.reference.y[i] - cy;
      inertia += n.mass[i] * (rx * rx + ry * ry);
      px += n.mass[i] * n.velocity.x[i];
      py += n.mass[i] * n.velocity.y[i];
      l += n.mass[i] * (rx * n.velocity.y[i] - ry * n.velocity.x[i]);
    }
    r.of_body[b] = static_cast<std::int32_t>(r.size());
    r.body.push_back(BodyId(b));
    r.node_begin.push_back(i0);
    r.node_end.push_back(i1);
    r.mass.push_back(m);
    r.inertia.push_back(inertia);
    r.ref_cx.push_back(cx);
    r.ref_cy.push_back(cy);
    r.cx.push_back(cx);
    r.cy.push_back(cy);
    r.angle.push_back(0.0);
    // The builder gives a body's nodes v0 + omega0 x (X - c): the mass-weighted fit returns
    // v0 and omega0 (c is the area centroid, the centre of mass of a one-material body).
    r.vx.push_back(px / m);
    r.vy.push_back(py / m);
    r.omega.push_back(l / inertia);
    r.fx.push_back(0.0);
    r.fy.push_back(0.0);
    r.torque.push_back(0.0);
  }
}

RigidForce::RigidForce(World& world, std::vector<ForceChannel> channels) : world_(world) {
  for (auto c : channels)
    if (c != ForceChannel::Internal) channels_.push_back(c);
}

Access RigidForce::access() const {
  Access a;
  a.reads = {"node.position", "rigid.state"};
  for (auto c : channels_) a.reads.push_back(kForceChannelResource[static_cast<std::size_t>(c)]);
  a.writes = {"rigid.wrench"};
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
  a.reads = {"rigid.wrench", "node.reference"};
  a.writes = {"node.position", "node.velocity", "rigid.state"};
  if (track_work_) {
    a.reads.push_back("node.force_external");
    a.writes.push_back("node.work");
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

void rigid_point_velocity(const RigidStore& r, std::size_t k, double px, double py, double dt,
                          double& vx, double& vy) {
  const double om = r.omega[k] + 0.5 * dt * r.torque[k] / r.inertia[k];
  vx = r.vx[k] + 0.5 * dt * r.fx[k] / r.mass[k] - om * (py - r.cy[k]);
  vy = r.vy[k] + 0.5 * dt * r.fy[k] / r.mass[k] + om * (px - r.cx[k]);
}

double rigid_kinetic_energy(const RigidStore& r, double dt) {
  double ke = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double m = r.mass[k], i = r.inertia[k];
    ke += 0.5 * m * (r.vx[k] * (r.vx[k] + dt * r.fx[k] / m) + r.vy[k] * (r.vy[k] + dt * r.fy[k] / m));
    ke += 0.5 * i * r.omega[k] * (r.omega[k] + dt * r.torque[k] / i);
  }
  return ke;
}

}  // namespace gouge
