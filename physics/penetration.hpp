// SPDX-License-Identifier: GPL-3.0-or-later
// Pure kernels of the run guards (docs/physics.md section 8): how deep one triangle's boundary edges
// reach into another's body. No stores, no threads, no allocation. Units: m.
#pragma once
#include <cmath>
#include <cstdint>

#include "physics/contact_potential.hpp"

namespace gouge::guard {

using contact::P2;
using contact::Tri;

// Penetration of contactor c into target t, m: the largest depth, below the lines of t's
// boundary edges (bits of t_mask; edge k runs from node k to node (k+1)%3), of a point of c's
// boundary edges (bits of c_mask) inside t. The depth of a point is its distance to the nearest
// of those lines, min_j d_j(x), d_j(x) = cross(e_j, x - t_j) / |e_j| (positive inside, t
// counter-clockwise). Along a clipped edge piece this is the minimum of at most three affine
// functions of s, so its largest value is at an end of the piece or where two of them cross.
// A target without boundary edges (it touches its boundary only at a node) gives 0: a point
// deep inside it has first passed through the neighbouring boundary triangles.
inline double penetration_depth(const Tri& c, std::uint8_t c_mask, const Tri& t,
                                std::uint8_t t_mask) {
  if (c_mask == 0 || t_mask == 0 || !contact::non_degenerate(t)) return 0.0;
  P2 o[3], n[3];  // line origin and unit inward normal of each flagged edge of t
  int lines = 0;
  for (int j = 0; j < 3; ++j) {
    if (!((t_mask >> j) & 1u)) continue;
    const P2 e = contact::sub(t.p[(j + 1) % 3], t.p[j]);
    const double len = std::hypot(e.x, e.y);
    if (!(len > 0.0)) continue;
    o[lines] = t.p[j];
    n[lines] = {-e.y / len, e.x / len};
    ++lines;
  }
  double deepest = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (!((c_mask >> k) & 1u)) continue;
    const P2 a = c.p[k], b = c.p[(k + 1) % 3];
    double s0 = 0.0, s1 = 0.0;
    if (!contact::clip_segment(t, a, b, s0, s1)) continue;
    const P2 e = contact::sub(b, a);
    // d_j(s) = d0[j] + s dd[j]
    double d0[3], dd[3];
    for (int j = 0; j < lines; ++j) {
      d0[j] = (a.x - o[j].x) * n[j].x + (a.y - o[j].y) * n[j].y;
      dd[j] = e.x * n[j].x + e.y * n[j].y;
    }
    auto depth = [&](double s) {
      double m = INFINITY;
      for (int j = 0; j < lines; ++j) m = std::fmin(m, d0[j] + s * dd[j]);
      return m;
    };
    double best = std::fmax(depth(s0), depth(s1));
    for (int i = 0; i < lines; ++i)
      for (int j = i + 1; j < lines; ++j) {
        const double den = dd[i] - dd[j];
        if (den == 0.0) continue;
        const double s = (d0[j] - d0[i]) / den;
        if (s > s0 && s < s1) best = std::fmax(best, depth(s));
      }
    deepest = std::fmax(deepest, best);
  }
  return deepest;
}

}  // namespace gouge::guard
