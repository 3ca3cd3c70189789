// SPDX-License-Identifier: GPL-3.0-or-later
// Rigid store set-up, point velocity and kinetic energy.
#include "physics/rigid_state.hpp"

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

void rigid_point_velocity(const RigidStore& r, std::size_t k, double px, double py, double dt,
                          double& vx, double& vy) {
  const double om = r.omega[k] + 0.5 * dt * r.torque[k] / r.inertia[k];
  vx = r.vx[k] + 0.5 * dt * r.fx[k] / r.mass[k] - om * (py - r.cy[k]);
  vy = r.vy[k] + 0.5 * dt * r.fy[k] / r.mass[k] + om * (px - r.cx[k]);
}

void add_rigid_kinetic_energy(const RigidStore& r, double dt, ExactSum& ke) {
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double m = r.mass[k], i = r.inertia[k];
    ke.add(0.5 * m * (r.vx[k] * (r.vx[k] + dt * r.fx[k] / m) + r.vy[k] * (r.vy[k] + dt * r.fy[k] / m)));
    ke.add(0.5 * i * r.omega[k] * (r.omega[k] + dt * r.torque[k] / i));
  }
}

}  // namespace gouge
