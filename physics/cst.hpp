// SPDX-License-Identifier: GPL-3.0-or-later
// Pure kernels of the large-strain constant-strain triangle (docs/physics.md section 1; Munjiza 2004,
// ch. 4 and Munjiza, Knight & Rougier 2011): deformation gradient from edge matrices, the
// Y-family stress law, nodal forces and the strain energy. No stores, no threads, no allocation.
#pragma once
#include <cmath>

namespace gouge::cst {

struct Tri {  // three nodes, counter-clockwise
  double x0, y0, x1, y1, x2, y2;
};
struct Inv2 {  // inverse reference edge matrix F0^-1, row-major
  double a, b, c, d;
};
struct Stress {
  double xx, yy, xy;
};
struct NodalForces {
  double fx0, fy0, fx1, fy1, fx2, fy2;
};

// Reference edge matrix F0 = [X1-X0, X2-X0] inverted; returns false if degenerate.
inline bool invert_reference(const Tri& r, Inv2& out, double& area0) {
  const double e1x = r.x1 - r.x0, e1y = r.y1 - r.y0, e2x = r.x2 - r.x0, e2y = r.y2 - r.y0;
  const double det = e1x * e2y - e2x * e1y;  // 2 A0
  area0 = 0.5 * det;
  if (!(det > 0.0)) return false;
  const double inv = 1.0 / det;
  out = {e2y * inv, -e2x * inv, -e1y * inv, e1x * inv};
  return true;
}

// F = Fx F0^-1 with Fx = [x1-x0, x2-x0].
struct Gradient {
  double f11, f12, f21, f22, j;
};
inline Gradient deformation_gradient(const Tri& x, const Inv2& r) {
  const double e1x = x.x1 - x.x0, e1y = x.y1 - x.y0, e2x = x.x2 - x.x0, e2y = x.y2 - x.y0;
  Gradient g;
  g.f11 = e1x * r.a + e2x * r.c;
  g.f12 = e1x * r.b + e2x * r.d;
  g.f21 = e1y * r.a + e2y * r.c;
  g.f22 = e1y * r.b + e2y * r.d;
  g.j = g.f11 * g.f22 - g.f12 * g.f21;
  return g;
}

// Elastic part: T = (mu/J)(B - I) + (lambda/2)(J - 1/J) I with B = F F^T.
inline Stress elastic_stress(const Gradient& g, double mu, double lambda) {
  const double b11 = g.f11 * g.f11 + g.f12 * g.f12;
  const double b22 = g.f21 * g.f21 + g.f22 * g.f22;
  const double b12 = g.f11 * g.f21 + g.f12 * g.f22;
  const double mj = mu / g.j;
  const double vol = 0.5 * lambda * (g.j - 1.0 / g.j);
  return {mj * (b11 - 1.0) + vol, mj * (b22 - 1.0) + vol, mj * b12};
}

// Rate of deformation D = sym(L), L = Lx Fx^-1, Lx = [v1-v0, v2-v0].
inline Stress rate_of_deformation(const Tri& x, const Tri& v) {
  const double e1x = x.x1 - x.x0, e1y = x.y1 - x.y0, e2x = x.x2 - x.x0, e2y = x.y2 - x.y0;
  const double w1x = v.x1 - v.x0, w1y = v.y1 - v.y0, w2x = v.x2 - v.x0, w2y = v.y2 - v.y0;
  const double inv = 1.0 / (e1x * e2y - e2x * e1y);
  const double l11 = (w1x * e2y - w2x * e1y) * inv;
  const double l12 = (w2x * e1x - w1x * e2x) * inv;
  const double l21 = (w1y * e2y - w2y * e1y) * inv;
  const double l22 = (w2y * e1x - w1y * e2x) * inv;
  return {l11, l22, 0.5 * (l12 + l21)};
}

// Nodal forces of a constant stress: node a receives (1/2) T n_a, n_a the outward normal of the
// edge opposite a scaled by its length (equivalently -A T grad N_a). The three sum to zero.
inline NodalForces nodal_forces(const Tri& x, const Stress& s) {
  const double n0x = x.y2 - x.y1, n0y = x.x1 - x.x2;
  const double n1x = x.y0 - x.y2, n1y = x.x2 - x.x0;
  const double n2x = x.y1 - x.y0, n2y = x.x0 - x.x1;
  return {0.5 * (s.xx * n0x + s.xy * n0y), 0.5 * (s.xy * n0x + s.yy * n0y),
          0.5 * (s.xx * n1x + s.xy * n1y), 0.5 * (s.xy * n1x + s.yy * n1y),
          0.5 * (s.xx * n2x + s.xy * n2y), 0.5 * (s.xy * n2x + s.yy * n2y)};
}

// Strain energy per reference area of the law above (it is hyperelastic):
// W = mu/2 (tr B - 2) - mu ln J + lambda/4 (J^2 - 1 - 2 ln J), evaluated without cancellation:
// tr B - 2 J = (F11 - F22)^2 + (F12 + F21)^2 in 2D, so with d = J - 1 and
// q = d - ln(1 + d) (>= 0, about d^2 / 2)
// W = mu/2 ((F11 - F22)^2 + (F12 + F21)^2) + mu q + lambda/4 (d^2 + 2 q).
// The naive form loses mu eps per unit area to round-off (1e-11 J/m for a steel disc at rest,
// which made the relative balance error of a body at rest meaningless); this one is exactly
// zero for any rigid rotation.
inline double strain_energy_density(const Gradient& g, double mu, double lambda) {
  const double a = g.f11 - g.f22, b = g.f12 + g.f21;
  const double d = (g.f11 * g.f22 - 1.0) - g.f12 * g.f21;
  const double q = d - std::log1p(d);
  return 0.5 * mu * (a * a + b * b) + mu * q + 0.25 * lambda * (d * d + 2.0 * q);
}

// Viscous stress power per current area: eta D:D.
inline double viscous_power_density(const Stress& d, double eta) {
  return eta * (d.xx * d.xx + d.yy * d.yy + 2.0 * d.xy * d.xy);
}

// Smallest altitude of a triangle, m: twice the area over the longest edge.
inline double min_altitude(const Tri& r) {
  const double l01 = std::hypot(r.x1 - r.x0, r.y1 - r.y0);
  const double l12 = std::hypot(r.x2 - r.x1, r.y2 - r.y1);
  const double l20 = std::hypot(r.x0 - r.x2, r.y0 - r.y2);
  const double twice_area = (r.x1 - r.x0) * (r.y2 - r.y0) - (r.x2 - r.x0) * (r.y1 - r.y0);
  return twice_area / std::fmax(l01, std::fmax(l12, l20));
}

}  // namespace gouge::cst
