// SPDX-License-Identifier: GPL-3.0-or-later
// Rigid-body kernels (pure functions of plain values): the planar rigid motion of a body's
// points, and the central-difference update of its centre of mass and angle.
#pragma once
#include <cmath>

namespace gouge::rigid {

struct Motion {
  double cx, cy, angle;  // centre of mass (m) and rotation from the reference (rad) at step n
  double vx, vy, omega;  // v_{n-1/2}, omega_{n-1/2} (m/s, rad/s)
};

// Central differences on the planar rigid body (docs/physics.md section 4, with the body's mass m
// and polar inertia i; in 2D the rotation is one angle, so there is no gyroscopic term):
// v += dt F / m, omega += dt T / i, c += dt v, angle += dt omega.
inline Motion step(const Motion& s, double fx, double fy, double torque, double m, double i,
                   double dt) {
  Motion n = s;
  n.vx = s.vx + dt * fx / m;
  n.vy = s.vy + dt * fy / m;
  n.omega = s.omega + dt * torque / i;
  n.cx = s.cx + dt * n.vx;
  n.cy = s.cy + dt * n.vy;
  n.angle = s.angle + dt * n.omega;
  return n;
}

// Current position of the material point whose offset from the centre of mass in the
// reference configuration is (rx, ry): x = c + R(angle) r.
inline void place(double cx, double cy, double c, double s, double rx, double ry, double& x,
                  double& y) {
  x = cx + (c * rx - s * ry);
  y = cy + (s * rx + c * ry);
}

// Velocity of a point over the step, (x_{n+1} - x_n) / dt, written without the cancellation of
// that difference: v + (2 sin(omega dt / 2) / dt) J R(angle_{n+1/2}) r, with J the rotation by
// +90 degrees. `c_mid`, `s_mid`: cos and sin of angle_n + omega dt / 2; `chord` the factor
// 2 sin(omega dt / 2) / dt (omega when dt -> 0).
inline void chord_velocity(double vx, double vy, double chord, double c_mid, double s_mid,
                           double rx, double ry, double& ux, double& uy) {
  const double qx = c_mid * rx - s_mid * ry, qy = s_mid * rx + c_mid * ry;
  ux = vx - chord * qy;
  uy = vy + chord * qx;
}

inline double chord_factor(double omega, double dt) {
  const double h = 0.5 * omega * dt;
  return std::fabs(h) < 1e-8 ? omega : 2.0 * std::sin(h) / dt;
}

}  // namespace gouge::rigid
