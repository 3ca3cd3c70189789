// SPDX-License-Identifier: GPL-3.0-or-later
// The exact penalty energy of a contact pair (docs/physics.md section 2.4): the overlap of two
// triangles cut into the pieces where each potential is linear, integrated exactly. Split from
// physics/contact_potential.hpp (the forces), whose primitives it uses. No stores, no threads.
#pragma once
#include "physics/contact_potential.hpp"

namespace gouge::contact {

// ---- Pair energy --------------------------------------------------------------------------

// Convex polygon with a fixed capacity (a triangle cut by 7 lines has at most 10 vertices).
struct Poly {
  static constexpr int kMax = 24;
  P2 v[kMax];
  int n = 0;
};

// Sutherland-Hodgman clip of a polygon by the half-plane g(x) >= 0, g affine.
template <class G>
inline Poly clip_polygon(const Poly& in, G g) {
  Poly out;
  for (int i = 0; i < in.n; ++i) {
    const P2 cur = in.v[i], nxt = in.v[(i + 1) % in.n];
    const double gc = g(cur), gn = g(nxt);
    if (gc >= 0.0 && out.n < Poly::kMax) out.v[out.n++] = cur;
    if (((gc > 0.0 && gn < 0.0) || (gc < 0.0 && gn > 0.0)) && out.n < Poly::kMax) {
      const double r = gc / (gc - gn);
      out.v[out.n++] = {cur.x + r * (nxt.x - cur.x), cur.y + r * (nxt.y - cur.y)};
    }
  }
  return out;
}

// Exact overlap integrals ia = int_S phi_a dA and ib = int_S phi_b dA, m^2, S = a ∩ b.
// S is cut into the at most nine convex pieces where the minimising barycentric coordinate of
// each triangle is fixed (the sub-triangles centroid-edge of each), on which phi_a + phi_b is
// linear; each piece is integrated by the centroid rule on a fan triangulation (exact for
// linear functions).
inline void overlap_integrals(const Tri& a, const Tri& b, double& ia, double& ib) {
  ia = ib = 0.0;
  if (!non_degenerate(a) || !non_degenerate(b)) return;
  auto wk = [](const Tri& t, int k) {
    return [tp = &t, k](P2 q) {
      double w[3];
      barycentric(*tp, q, w);
      return w[k];
    };
  };
  auto diff = [](const Tri& t, int j, int i) {  // w_j - w_i >= 0
    return [tp = &t, j, i](P2 q) {
      double w[3];
      barycentric(*tp, q, w);
      return w[j] - w[i];
    };
  };
  Poly s;
  s.n = 3;
  for (int k = 0; k < 3; ++k) s.v[k] = a.p[k];
  for (int k = 0; k < 3; ++k) s = clip_polygon(s, wk(b, k));
  if (s.n < 3) return;
  for (int i = 0; i < 3; ++i) {
    const Poly si = clip_polygon(clip_polygon(s, diff(a, (i + 1) % 3, i)), diff(a, (i + 2) % 3, i));
    if (si.n < 3) continue;
    for (int j = 0; j < 3; ++j) {
      const Poly sij =
          clip_polygon(clip_polygon(si, diff(b, (j + 1) % 3, j)), diff(b, (j + 2) % 3, j));
      for (int m = 1; m + 1 < sij.n; ++m) {
        const P2 p0 = sij.v[0], p1 = sij.v[m], p2 = sij.v[m + 1];
        const double area = 0.5 * cross(sub(p1, p0), sub(p2, p0));
        const P2 g{(p0.x + p1.x + p2.x) / 3.0, (p0.y + p1.y + p2.y) / 3.0};
        double w[3];
        barycentric(a, g, w);
        ia += area * 3.0 * w[i];  // phi_a = 3 w_i on this piece
        barycentric(b, g, w);
        ib += area * 3.0 * w[j];  // phi_b = 3 w_j on this piece
      }
    }
  }
}

// Penalty energy of a pair, J/m: E = p int_S (phi_a + phi_b) dA over the overlap S.
// Consistency with the forces above (all edges flagged): translate a rigidly by u. Then
//   dE/du = -p int_S grad phi_a dA + p int_{da ∩ b} (phi_a + phi_b) n_a dGamma
// (the first term from phi_a(x - u), the second from the moving part of dS, where phi_a = 0), and
// int_S grad phi_a dA = int_{db ∩ a} phi_a n_b dGamma (phi_a = 0 on da), so
//   dE/du = p int_{da ∩ b} phi_b n_a dGamma - p int_{db ∩ a} phi_a n_b dGamma = -sum_k fa_k,
// the sum of both orderings' boundary terms on a's nodes. The same holds for rigid rotations.
// For a deformation moving node j of a alone, the boundary terms give -dE/dx_j only up to
// -p (int_S phi_a dA) grad w_j^a (phi_a is fixed in material coordinates, d phi_a/dx_j =
// -w_j grad phi_a, then the divergence theorem); the kernel adds that term (add_area_terms),
// so its forces are -dE/dx for any motion of the six nodes. Summed over the pairs of two
// bodies, the terms of edges inside a body cancel between the two triangles that share them,
// which is why only boundary edges are integrated for the forces, and why every triangle with
// a boundary node must take part (contact_capable_elements).
inline double pair_energy(const Tri& a, const Tri& b, double penalty) {
  double ia = 0.0, ib = 0.0;
  overlap_integrals(a, b, ia, ib);
  return penalty * (ia + ib);
}

}  // namespace gouge::contact
