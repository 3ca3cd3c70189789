// SPDX-License-Identifier: GPL-3.0-or-later
// A cheap test that two triangles are clearly apart, for the contact pass to settle a candidate
// pair before it loads the kernel's input (velocities, friction state). docs/physics.md 2.2.
#pragma once
#include <algorithm>
#include <cmath>

namespace gouge::contact {

// Share of an edge's length by which a gap must exceed zero before the triangles count as apart
// here: far above the rounding of the projections (about 1e-16 of the coordinates), so where
// this says apart the kernel's own separating-line test (node_bary, exact zero) says so too.
inline constexpr double kClearGap = 1e-8;

// The smallest and largest projection of a triangle's three nodes onto (nx, ny).
inline void projections(double nx, double ny, const double* px, const double* py, double& lo, double& hi) {
  lo = hi = nx * px[0] + ny * py[0];
  for (int j = 1; j < 3; ++j) {
    const double s = nx * px[j] + ny * py[j];
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
}

// Triangles (ax, ay) and (bx, by), three nodes each, in either orientation, are separated by a
// line through an edge of one of them with a gap of more than kClearGap x that edge's length
// (a separating-axis test on the six edge normals, unnormalised: no square roots). Their
// axis-aligned boxes are tested first. False means only "not clearly apart".
inline bool clearly_apart(const double* ax, const double* ay, const double* bx, const double* by) {
  const double ax0 = std::min(ax[0], std::min(ax[1], ax[2])), ax1 = std::max(ax[0], std::max(ax[1], ax[2]));
  const double bx0 = std::min(bx[0], std::min(bx[1], bx[2])), bx1 = std::max(bx[0], std::max(bx[1], bx[2]));
  if (ax0 > bx1 || bx0 > ax1) return true;
  const double ay0 = std::min(ay[0], std::min(ay[1], ay[2])), ay1 = std::max(ay[0], std::max(ay[1], ay[2]));
  const double by0 = std::min(by[0], std::min(by[1], by[2])), by1 = std::max(by[0], std::max(by[1], by[2]));
  if (ay0 > by1 || by0 > ay1) return true;
  // Edge normals of p (unnormalised, n = (dy, -dx)); projections of both triangles onto each.
  auto split_by = [](const double* px, const double* py, const double* qx, const double* qy) {
    for (int k = 0; k < 3; ++k) {
      const int k1 = k == 2 ? 0 : k + 1;
      const double nx = py[k1] - py[k], ny = px[k] - px[k1];
      const double gap = kClearGap * (nx * nx + ny * ny);  // kClearGap x |edge| in units of |n|
      double p0, p1, q0, q1;
      projections(nx, ny, px, py, p0, p1);
      projections(nx, ny, qx, qy, q0, q1);
      if (q0 > p1 + gap || p0 > q1 + gap) return true;
    }
    return false;
  };
  return split_by(ax, ay, bx, by) || split_by(bx, by, ax, ay);
}

// How far every node of both triangles may move (each by at most this distance, in any
// direction) while clearly_apart stays true, for a pair it is true for now; 0 when it is false
// or the gap is too thin to count on. A lower bound, from each test that separates them now:
//  - boxes apart by G along x or y: G / 2 (each box edge moves at most the distance);
//  - the separating line of edge (P0, P1) with unnormalised normal n (|n| = L): the test is
//    T = min over (i, j) of n . (Q_j - P_i) > kClearGap L^2 (or the same with the roles of the
//    sides swapped). Moving every point by at most d turns n by at most 2 d, so
//    n' . (Q'_j - P'_i) >= n . (Q_j - P_i) - 2 d (L + R) - 4 d^2 with R the diagonal of the
//    two triangles' common box, and |n'|^2 <= (L + 2 d)^2. With d <= L / 10 the test holds
//    while d < (T - 2 kClearGap L^2) / (2.4 L + 2 R), twice the test's own gap kept for the
//    rounding of the projections (about 1e-16 of the coordinates times L).
// The largest of these over the tests that separate.
inline double apart_budget(const double* ax, const double* ay, const double* bx, const double* by) {
  const double ax0 = std::min(ax[0], std::min(ax[1], ax[2])), ax1 = std::max(ax[0], std::max(ax[1], ax[2]));
  const double bx0 = std::min(bx[0], std::min(bx[1], bx[2])), bx1 = std::max(bx[0], std::max(bx[1], bx[2]));
  const double ay0 = std::min(ay[0], std::min(ay[1], ay[2])), ay1 = std::max(ay[0], std::max(ay[1], ay[2]));
  const double by0 = std::min(by[0], std::min(by[1], by[2])), by1 = std::max(by[0], std::max(by[1], by[2]));
  constexpr double kShrink = 1.0 - 1e-9;  // the halved gap's own rounding, and some
  double best = 0.0;
  for (const double g : {ax0 - bx1, bx0 - ax1, ay0 - by1, by0 - ay1})
    if (g > 0.0) best = std::max(best, 0.5 * g * kShrink);
  const double r = std::hypot(std::max(ax1, bx1) - std::min(ax0, bx0), std::max(ay1, by1) - std::min(ay0, by0));
  auto edges_of = [&](const double* px, const double* py, const double* qx, const double* qy) {
    for (int k = 0; k < 3; ++k) {
      const int k1 = k == 2 ? 0 : k + 1;
      const double nx = py[k1] - py[k], ny = px[k] - px[k1];
      const double l2 = nx * nx + ny * ny, l = std::sqrt(l2);
      double p0, p1, q0, q1;
      projections(nx, ny, px, py, p0, p1);
      projections(nx, ny, qx, qy, q0, q1);
      const double t = std::max(q0 - p1, p0 - q1) - 2.0 * kClearGap * l2;
      if (t > 0.0) best = std::max(best, std::min(0.1 * l, kShrink * t / (2.4 * l + 2.0 * r)));
    }
  };
  edges_of(ax, ay, bx, by);
  edges_of(bx, by, ax, ay);
  return best;
}

}  // namespace gouge::contact
