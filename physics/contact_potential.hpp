// SPDX-License-Identifier: GPL-3.0-or-later
// Pure kernels of Munjiza's distributed-potential contact between two triangles (docs/physics.md
// section 2; Munjiza, The Combined Finite-Discrete Element Method, Wiley 2004, sec. 2.3 and 2.5):
// triangle potential, exact integration of the potential along clipped edges, nodal distribution,
// Coulomb friction with a tangential spring per unit contact length and the exact pair energy. No stores, no threads, no
// allocation, no logging. Units: m, s, penalties Pa, forces per unit thickness N/m, energies J/m.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace gouge::contact {

struct P2 {
  double x, y;
};
struct Tri {  // three nodes, counter-clockwise; edge k runs from node k to node (k+1)%3
  P2 p[3];
};

// Tolerances are on dimensionless quantities (barycentric coordinates, edge parameters, areas
// over squared sizes), so they are relative to the triangle size.
inline constexpr double kDegenerateArea = 1.0e-14;  // 2A <= k * (longest edge)^2: no potential
inline constexpr double kParallel = 1.0e-14;        // |dw/ds| below this: edge parallel to a side

inline P2 sub(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
inline double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
inline double twice_area(const Tri& t) { return cross(sub(t.p[1], t.p[0]), sub(t.p[2], t.p[0])); }

// Squared longest edge, m^2.
inline double size2(const Tri& t) {
  double m = 0.0;
  for (int k = 0; k < 3; ++k) {
    const P2 e = sub(t.p[(k + 1) % 3], t.p[k]);
    m = std::max(m, e.x * e.x + e.y * e.y);
  }
  return m;
}

inline bool non_degenerate(const Tri& t) { return twice_area(t) > kDegenerateArea * size2(t); }

// Barycentric coordinates w_k = A_k / A, A_k the signed area of the sub-triangle of q and the
// edge opposite node k (Munjiza 2004, sec. 2.3): affine in q, sum to one, w_k(p_j) = delta_kj.
// Returns false (and w = 1/3) for a degenerate or inverted triangle.
inline bool barycentric(const Tri& t, P2 q, double w[3]) {
  const double a2 = twice_area(t);
  if (!(a2 > kDegenerateArea * size2(t))) {
    w[0] = w[1] = w[2] = 1.0 / 3.0;
    return false;
  }
  const double inv = 1.0 / a2;
  for (int k = 0; k < 3; ++k)
    w[k] = cross(sub(t.p[(k + 1) % 3], q), sub(t.p[(k + 2) % 3], q)) * inv;
  return true;
}

// Gradient of w_k, 1/m: the inward normal of the edge opposite k over the altitude (constant).
inline P2 barycentric_gradient(const Tri& t, int k) {
  const P2 a = t.p[(k + 1) % 3], b = t.p[(k + 2) % 3];
  const double inv = 1.0 / twice_area(t);
  return {(a.y - b.y) * inv, (b.x - a.x) * inv};
}

// Potential of a triangle (Munjiza 2004, sec. 2.3): phi = min(3 A_0/A, 3 A_1/A, 3 A_2/A)
// = 3 min_k w_k. One at the centroid, zero on the boundary, negative outside. Zero for a
// degenerate triangle.
inline double phi(const Tri& t, P2 q) {
  double w[3];
  if (!barycentric(t, q, w)) return 0.0;
  return 3.0 * std::min(w[0], std::min(w[1], w[2]));
}

// Barycentric coordinates of t along x(s) = a + s (b - a), s in [0, 1]: w_k(s) = w0[k] + s dw[k].
struct SegmentBary {
  double w0[3], dw[3];
  double at(int k, double s) const { return w0[k] + s * dw[k]; }
};

inline bool segment_bary(const Tri& t, P2 a, P2 b, SegmentBary& sb) {
  double wb[3];
  if (!barycentric(t, a, sb.w0) || !barycentric(t, b, wb)) return false;
  for (int k = 0; k < 3; ++k) sb.dw[k] = wb[k] - sb.w0[k];
  return true;
}

// Liang-Barsky clip of s in [0,1] against w_k(s) >= 0. True iff the interval has positive length.
inline bool clip_interval(const SegmentBary& sb, double& s0, double& s1) {
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double a = sb.w0[k], d = sb.dw[k];
    if (std::fabs(d) <= kParallel) {
      if (a < 0.0) {
        s0 = s1 = 0.0;
        return false;
      }
      continue;
    }
    const double s = -a / d;
    if (d > 0.0)
      lo = std::max(lo, s);
    else
      hi = std::min(hi, s);
  }
  if (!(hi > lo)) {
    s0 = s1 = 0.0;
    return false;
  }
  s0 = lo;
  s1 = hi;
  return true;
}

// Part of the segment a->b inside triangle t as the parameter interval [s0, s1] of
// x(s) = a + s (b - a). False (s0 = s1 = 0) if it misses t, only touches it (zero length), if the
// segment has zero length or t is degenerate.
inline bool clip_segment(const Tri& t, P2 a, P2 b, double& s0, double& s1) {
  SegmentBary sb;
  if ((a.x == b.x && a.y == b.y) || !segment_bary(t, a, b, sb)) {
    s0 = s1 = 0.0;
    return false;
  }
  return clip_interval(sb, s0, s1);
}

// Exact integrals of the target potential along the clipped part of an edge (dimensionless,
// per unit edge parameter s; multiply by the edge length for per-metre values):
//   i0 = int phi_t ds, i1 = int s phi_t ds, j[k] = int w_k(s) phi_t ds  over [s0, s1].
// phi_t = 3 min_k w_k(s) is linear between the breakpoints s where two w_k are equal (the segment
// crosses a median of t), so each piece is integrated by Simpson's rule, exact for the quadratic
// products (linear phi times linear weight). kFull = false computes s0, s1 and i0 only (the
// trapezoid rule, exact for the linear pieces), for edges that carry no force.
struct EdgeIntegrals {
  SegmentBary bary;  // barycentric coordinates of t along the edge
  double s0, s1;
  double i0, i1, j[3];
};

// The same from the barycentric coordinates of t along the edge, already in e.bary.
template <bool kFull = true>
inline bool integrate_segment(EdgeIntegrals& e) {
  e.i0 = e.i1 = e.j[0] = e.j[1] = e.j[2] = 0.0;
  e.s0 = e.s1 = 0.0;
  if (!clip_interval(e.bary, e.s0, e.s1)) return false;
  const SegmentBary& w = e.bary;
  double cut[5];
  int n = 0;
  cut[n++] = e.s0;
  constexpr int kPairs[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  for (const auto& pr : kPairs) {
    const double den = w.dw[pr[0]] - w.dw[pr[1]];
    if (std::fabs(den) <= kParallel) continue;
    const double s = (w.w0[pr[1]] - w.w0[pr[0]]) / den;
    if (s > e.s0 && s < e.s1) cut[n++] = s;
  }
  cut[n++] = e.s1;
  for (int i = 2; i < n - 1; ++i)  // insertion sort of the (at most 3) interior breakpoints
    for (int k = i; k > 1 && cut[k] < cut[k - 1]; --k) {
      const double tmp = cut[k];
      cut[k] = cut[k - 1];
      cut[k - 1] = tmp;
    }
  auto phi_at = [&](double s) {
    const double m = std::min(w.at(0, s), std::min(w.at(1, s), w.at(2, s)));
    return std::max(0.0, 3.0 * m);  // clamp the round-off below zero at the clip ends
  };
  double fa = phi_at(cut[0]);
  for (int i = 0; i + 1 < n; ++i) {
    const double sa = cut[i], sb = cut[i + 1], h = sb - sa;
    const double fb = phi_at(sb);
    if (h > 0.0) {
      e.i0 += 0.5 * h * (fa + fb);
      if constexpr (kFull) {
        const double sm = 0.5 * (sa + sb), fm = 0.5 * (fa + fb);
        const double c = h / 6.0;
        e.i1 += c * (sa * fa + 4.0 * sm * fm + sb * fb);
        for (int k = 0; k < 3; ++k)
          e.j[k] += c * (w.at(k, sa) * fa + 4.0 * w.at(k, sm) * fm + w.at(k, sb) * fb);
      }
    }
    fa = fb;
  }
  return true;
}

template <bool kFull = true>
inline bool integrate_edge(const Tri& t, P2 a, P2 b, EdgeIntegrals& e) {
  e.i0 = e.i1 = e.j[0] = e.j[1] = e.j[2] = 0.0;
  e.s0 = e.s1 = 0.0;
  if ((a.x == b.x && a.y == b.y) || !segment_bary(t, a, b, e.bary)) return false;
  return integrate_segment<kFull>(e);
}

// Overlap integrals from the boundary of the overlap S = c ∩ t (both convex). With c_t the
// centroid of t, the field Psi_t = (x - c_t)(1 + 2 phi_t)/6 has div Psi_t = phi_t: 1 - phi_t is
// positively homogeneous of degree one about c_t (phi_t falls linearly along every ray from the
// centroid, 1 there, 0 on the boundary), so (x - c_t).grad phi_t = phi_t - 1, and Psi_t is
// continuous (no terms on the medians). Hence, by the divergence theorem,
//   int_S phi_t dA = |S| / 3 + (1/3) sum over the edges x(s) = p + s e of c inside t of
//                    cross(p - c_t, e) int phi_t ds,
// since (x - c_t) . L n = cross(p - c_t, e) is constant along an edge (L n = (e_y, -e_x)) and
// phi_t = 0 on t's own edges. The area |S| comes from clipping c by t (robust where edges
// nearly coincide, unlike a boundary sum of O(A) terms that must cancel).
inline P2 centroid_of(const Tri& t) {
  return {(t.p[0].x + t.p[1].x + t.p[2].x) / 3.0, (t.p[0].y + t.p[1].y + t.p[2].y) / 3.0};
}

// Area of a ∩ b, m^2: a clipped by the three inner half-planes of b (Sutherland-Hodgman with
// the edge functions cross(b_{k+1} - b_k, x - b_k) >= 0), then the shoelace formula.
inline double overlap_area(const Tri& a, const Tri& b) {
  P2 buf[2][9];
  int n = 3;
  for (int k = 0; k < 3; ++k) buf[0][k] = a.p[k];
  int cur = 0;
  for (int k = 0; k < 3 && n > 0; ++k) {
    const P2 o = b.p[k], e = sub(b.p[(k + 1) % 3], o);
    const P2* in = buf[cur];
    P2* out = buf[1 - cur];
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const P2 p = in[i], q = in[(i + 1) % n];
      const double gp = cross(e, sub(p, o)), gq = cross(e, sub(q, o));
      if (gp >= 0.0) out[m++] = p;
      if ((gp > 0.0 && gq < 0.0) || (gp < 0.0 && gq > 0.0)) {
        const double r = gp / (gp - gq);
        out[m++] = {p.x + r * (q.x - p.x), p.y + r * (q.y - p.y)};
      }
    }
    n = m;
    cur = 1 - cur;
  }
  double a2 = 0.0;
  const P2* v = buf[cur];
  for (int i = 1; i + 1 < n; ++i) a2 += cross(sub(v[i], v[0]), sub(v[i + 1], v[0]));
  return std::max(0.0, 0.5 * a2);
}

// Input of one triangle pair. Each pair is evaluated once (both orderings inside).
struct PairInput {
  Tri a, b;              // current node positions, m, counter-clockwise
  P2 va[3], vb[3];       // node velocities, m/s (friction only)
  std::uint8_t edges_a;  // bit k set: edge k of a (node k -> (k+1)%3) lies on a body boundary
  std::uint8_t edges_b;
  double penalty;             // normal penalty p, Pa
  double mu;                  // Coulomb friction coefficient, -
  // kt, Pa/m: tangential stiffness per unit contact length; the spring of an edge whose part
  // inside the target has length l is kt l (N/m per m of slip).
  double tangential_stiffness;
  double dt;  // time step, s
};

// Friction state of the pair: slip[k], m, the mean tangential slip of contactor edge k
// ([0..2] the edges of a in b, [3..5] those of b in a) along its unit tangent (node k ->
// (k+1)%3); length[k], m, the length of that edge's part inside the target at the step that
// set the slip (0: not in contact); force_a, force_b, N/m, the friction forces that step put on
// the nodes of a and b (for the exact work over the next step). Stored as one FrictionState
// (components/contact.hpp): slip, length, then force_a and force_b as x, y per node.
struct PairState {
  double slip[6];
  double length[6];
  P2 force_a[3], force_b[3];
};

// Elastic energy of the tangential springs of a pair, J/m: kt l slip^2 / 2 per edge (the
// friction force of an edge is kt l slip, N/m). `state` holds the six slips then the six
// lengths (PairState, FrictionState).
inline double tangential_energy(const double* state, double tangential_stiffness) {
  double e = 0.0;
  for (int k = 0; k < 6; ++k) e += state[6 + k] * state[k] * state[k];
  return 0.5 * tangential_stiffness * e;
}

struct PairResult {
  P2 fa[3], fb[3];      // total nodal forces on a and b, N/m (normal + friction)
  double normal_force;  // sum over contributing edges of fn = p L int phi ds, N/m (diagnostic)
  // Frictional dissipation this step, J/m: the work of the friction forces over the last step
  // in the leapfrog (trapezoid) form, less the change of the springs' energy (docs/physics.md
  // section 2.8), plus the energy kt l slip^2 / 2 of a spring whose edge leaves the overlap.
  double dissipation;
  bool overlap;         // some edge segment of one triangle lies inside the other
  double ia, ib;        // int_S phi_a dA, int_S phi_b dA over the overlap S, m^2 (energy
                        // p (ia + ib), J/m)
};

namespace detail {

struct Friction {
  const P2* vc;  // contactor node velocities
  const P2* vt;  // target node velocities
  double mu, kt, dt;
  double* slip;    // three mean slips, one per contactor edge, m
  double* length;  // their overlap lengths at the last step, m
  P2* fc;          // the friction part of the forces on the contactor's nodes (accumulated)
  P2* ft;          // and on the target's
  double* old_work;  // accumulates f_{n-1} du over the edges (the per-edge trapezoid's half)
};

// The elastic-plastic update of one edge's tangential spring (docs/physics.md section 2.8).
// s0, l0: the edge's slip and overlap length of the last step (its force then was -kt l0 s0);
// l: its overlap length now; du: the relative tangential displacement over the last step at
// the friction point, v_rel(v_{n-1/2}) dt = the displacement x_n - x_{n-1} the leapfrog kinetic
// energy sees. Material entering the overlap (l > l0) brings no slip, so the slip integral
// l0 s0 is kept (the mean falls to s0 l0 / l); material leaving it (l < l0) takes its share of
// it, so the mean stays. Returns the force on the contactor (along the tangent), updates s0 to
// the new slip and adds to `diss` the step's dissipation: the trapezoid work of the friction
// force over the step, -(f_{n-1} + f_n) du / 2, less the change of the spring energy
// kt l s^2 / 2, which makes the energy balance of a frictional contact as exact as leapfrog's
// (written without cancellation where the spring sticks).
inline double tangential_update(double kt, double cap, double l0, double l, double du,
                                double& s, double& diss) {
  const double s0 = s;
  const double kept = l > l0 ? s0 * (l0 / l) : s0;  // l > 0 here, l0 >= 0
  const double trial = kept + du;
  const double k = kt * l;
  double f = -k * trial;
  if (std::fabs(f) > cap) {
    f = std::copysign(cap, f);
    s = -f / k;  // the slip consistent with the capped force
    diss += 0.5 * (kt * l0 * s0 - f) * du - 0.5 * (k * s * s - kt * l0 * s0 * s0);
  } else {
    s = trial;
    // Sticking: the work equals the spring's energy change except for the material that
    // entered (l > l0: its share of the old slip, spread over it, stores less energy) or left
    // (l < l0: its spring energy is lost).
    diss += l > l0 ? 0.5 * kt * s0 * s0 * l0 * (1.0 - l0 / l) : 0.5 * kt * s0 * s * (l0 - l);
  }
  return f;
}

// One ordering: flagged edges of contactor c integrated against the potential of target t.
// Normal force (Munjiza 2004, sec. 2.5, boundary form, on the part of the overlap boundary
// formed by c's edges where phi_c = 0): dF_c = -p n_c phi_t(x) dGamma, n_c the outward normal.
// With x(s) = a + s e, dGamma = L ds and L n_c = (e_y, -e_x):
//   node a: -p (e_y, -e_x) int (1-s) phi_t ds,  node b: -p (e_y, -e_x) int s phi_t ds,
//   target node k: +p (e_y, -e_x) int w_k(s) phi_t ds  (reaction at the same material point).
// Both distributions keep the moment of every point force (sum N_k x_k = x), so linear and
// angular momentum are conserved exactly.
// Also adds (1/3) cross(p - c_t, e) int phi_t ds of every edge of c inside t (flagged or not)
// to `it` (see the overlap integrals above). wc[j] are the barycentric coordinates in t of c's
// node j (the edge from node k to k + 1 runs from wc[k] to wc[k + 1], affinely).
template <bool kFriction>
inline void contactor_pass(const Tri& c, const double (*wc)[3], P2 ct, std::uint8_t mask,
                           double p, const Friction& fr, P2* fc, P2* ft, double& fn_sum,
                           double& diss, bool& overlap, double& it) {
  for (int k = 0; k < 3; ++k) {
    EdgeIntegrals e;
    const int ka = k, kb = (k + 1) % 3;
    const P2 a = c.p[ka], b = c.p[kb];
    const bool flagged = (mask >> k) & 1u;
    // Both ends outside one side of t: the edge misses t (integrate_segment would find that
    // after its divisions; for finite coordinates this is the same verdict, exactly: see the
    // clip's cases).
    bool inside = !(a.x == b.x && a.y == b.y) &&
                  !((wc[ka][0] < 0.0 && wc[kb][0] < 0.0) || (wc[ka][1] < 0.0 && wc[kb][1] < 0.0) ||
                    (wc[ka][2] < 0.0 && wc[kb][2] < 0.0));
    if (inside) {
      for (int m = 0; m < 3; ++m) {
        e.bary.w0[m] = wc[ka][m];
        e.bary.dw[m] = wc[kb][m] - wc[ka][m];
      }
      inside = flagged ? integrate_segment<true>(e) : integrate_segment<false>(e);
    }
    if (!inside || !flagged) {
      if constexpr (kFriction) {  // no force on this edge: the slip resets and the energy of
        // its spring is lost (the work of its last force is in the pair's correction)
        diss += 0.5 * fr.kt * fr.length[k] * fr.slip[k] * fr.slip[k];
        fr.slip[k] = 0.0;
        fr.length[k] = 0.0;
      }
      if (inside) {
        overlap = true;
        it += cross(sub(a, ct), sub(b, a)) * e.i0 / 3.0;
      }
      continue;
    }
    overlap = true;
    it += cross(sub(a, ct), sub(b, a)) * e.i0 / 3.0;
    const double ex = b.x - a.x, ey = b.y - a.y;
    const double gx = p * ey, gy = -p * ex;  // p L n_c
    fc[ka].x -= gx * (e.i0 - e.i1);
    fc[ka].y -= gy * (e.i0 - e.i1);
    fc[kb].x -= gx * e.i1;
    fc[kb].y -= gy * e.i1;
    for (int m = 0; m < 3; ++m) {
      ft[m].x += gx * e.j[m];
      ft[m].y += gy * e.j[m];
    }
    const double len = std::sqrt(ex * ex + ey * ey);
    const double fn = p * len * e.i0;
    fn_sum += fn;
    if constexpr (kFriction) {
      // Coulomb friction with a tangential penalty (docs/physics.md section 2), applied at the
      // first-moment centroid s* = int s phi ds / int phi ds of the normal force.
      double ss = e.i0 > 0.0 ? e.i1 / e.i0 : 0.5 * (e.s0 + e.s1);
      ss = std::min(e.s1, std::max(e.s0, ss));
      const double tx = ex / len, ty = ey / len;
      double wt[3], vtx = 0.0, vty = 0.0;
      for (int m = 0; m < 3; ++m) {
        wt[m] = e.bary.at(m, ss);
        vtx += wt[m] * fr.vt[m].x;
        vty += wt[m] * fr.vt[m].y;
      }
      const double vcx = (1.0 - ss) * fr.vc[ka].x + ss * fr.vc[kb].x;
      const double vcy = (1.0 - ss) * fr.vc[ka].y + ss * fr.vc[kb].y;
      const double vrel = (vcx - vtx) * tx + (vcy - vty) * ty;
      const double l = len * (e.s1 - e.s0);  // the edge's length inside the target
      const double du = vrel * fr.dt;
      *fr.old_work -= fr.kt * fr.length[k] * fr.slip[k] * du;  // f_{n-1} du
      const double f = tangential_update(fr.kt, fr.mu * fn, fr.length[k], l, du, fr.slip[k], diss);
      fr.length[k] = l;
      fc[ka].x += (1.0 - ss) * f * tx;
      fc[ka].y += (1.0 - ss) * f * ty;
      fc[kb].x += ss * f * tx;
      fc[kb].y += ss * f * ty;
      fr.fc[ka].x += (1.0 - ss) * f * tx;
      fr.fc[ka].y += (1.0 - ss) * f * ty;
      fr.fc[kb].x += ss * f * tx;
      fr.fc[kb].y += ss * f * ty;
      for (int m = 0; m < 3; ++m) {
        ft[m].x -= wt[m] * f * tx;
        ft[m].y -= wt[m] * f * ty;
        fr.ft[m].x -= wt[m] * f * tx;
        fr.ft[m].y -= wt[m] * f * ty;
      }
    }
  }
}

// The part of -dE/dx (E = p int_S (phi_a + phi_b) dA) that the boundary integrals above miss
// when a triangle changes area: phi is fixed in material coordinates, so moving node j of a
// changes int_S phi_a dA also through the area element, d(dA)/dx_j = grad w_j^a dA (tr L).
// -dE/dx_j therefore has the extra term -p (int_S phi_a dA) grad w_j^a, an isotropic stress
// p ia / A_a in a (zero net force and moment, so momentum is untouched). Without it the contact
// does work p ia tr L_a that its energy does not account for.
inline void add_area_terms(const Tri& t, double p, double it, P2* ft) {
  const double inv = 1.0 / twice_area(t);
  for (int k = 0; k < 3; ++k) {
    const P2 a = t.p[(k + 1) % 3], b = t.p[(k + 2) % 3];
    ft[k].x -= p * it * (a.y - b.y) * inv;
    ft[k].y -= p * it * (b.x - a.x) * inv;
  }
}

// Axis-aligned boxes of the two triangles overlap (touching counts).
inline bool boxes_touch(const Tri& a, const Tri& b) {
  const double ax0 = std::min(a.p[0].x, std::min(a.p[1].x, a.p[2].x));
  const double ax1 = std::max(a.p[0].x, std::max(a.p[1].x, a.p[2].x));
  const double bx0 = std::min(b.p[0].x, std::min(b.p[1].x, b.p[2].x));
  const double bx1 = std::max(b.p[0].x, std::max(b.p[1].x, b.p[2].x));
  if (ax0 > bx1 || bx0 > ax1) return false;
  const double ay0 = std::min(a.p[0].y, std::min(a.p[1].y, a.p[2].y));
  const double ay1 = std::max(a.p[0].y, std::max(a.p[1].y, a.p[2].y));
  const double by0 = std::min(b.p[0].y, std::min(b.p[1].y, b.p[2].y));
  const double by1 = std::max(b.p[0].y, std::max(b.p[1].y, b.p[2].y));
  return !(ay0 > by1 || by0 > ay1);
}

// Barycentric coordinates in t of the three nodes of c; false if all of them lie strictly
// outside one edge of t (then no edge of c enters t: a separating line).
// The same arithmetic as barycentric() (bitwise), with t's area inverted once; t must be
// non-degenerate.
inline bool node_bary(const Tri& t, const Tri& c, double (*w)[3]) {
  const double inv = 1.0 / twice_area(t);
  bool sep[3] = {true, true, true};
  for (int j = 0; j < 3; ++j) {
    const P2 q = c.p[j];
    for (int k = 0; k < 3; ++k) {
      w[j][k] = cross(sub(t.p[(k + 1) % 3], q), sub(t.p[(k + 2) % 3], q)) * inv;
      sep[k] = sep[k] && w[j][k] < 0.0;
    }
  }
  return !(sep[0] || sep[1] || sep[2]);
}

template <bool kFriction>
inline PairResult pair_forces_impl(const PairInput& in, PairState* state) {
  PairResult r{};
  // The exact work of last step's friction forces over the step just made, F_{n-1} . (x_n -
  // x_{n-1}) with x_n - x_{n-1} = v_{n-1/2} dt (the leapfrog's first half of the trapezoid; the
  // edges' own f_{n-1} du measures it with this step's contact points and tangents, O(dt) off
  // where the bodies turn): the dissipation is corrected by the difference below.
  double old_exact = 0.0, old_edges = 0.0;
  if constexpr (kFriction) {
    for (int k = 0; k < 3; ++k)
      old_exact += (state->force_a[k].x * in.va[k].x + state->force_a[k].y * in.va[k].y +
                    state->force_b[k].x * in.vb[k].x + state->force_b[k].y * in.vb[k].y) *
                   in.dt;
    for (int k = 0; k < 3; ++k) state->force_a[k] = state->force_b[k] = P2{0.0, 0.0};
  }
  double wab[3][3], wba[3][3];  // nodes of a in b, nodes of b in a
  // A collapsed triangle has no potential; triangles whose boxes are apart or that are
  // separated by an edge line of either do not overlap.
  if (!non_degenerate(in.a) || !non_degenerate(in.b) || !boxes_touch(in.a, in.b) ||
      !node_bary(in.b, in.a, wab) || !node_bary(in.a, in.b, wba)) {
    if constexpr (kFriction) {
      for (int k = 0; k < 6; ++k) {
        r.dissipation += 0.5 * in.tangential_stiffness * state->length[k] * state->slip[k] *
                         state->slip[k];
        state->slip[k] = state->length[k] = 0.0;
      }
      r.dissipation -= 0.5 * old_exact;
    }
    return r;
  }
  const P2 ca = centroid_of(in.a), cb = centroid_of(in.b);
  double* const slip = kFriction ? state->slip : nullptr;
  double* const length = kFriction ? state->length : nullptr;
  P2* const ffa = kFriction ? state->force_a : nullptr;
  P2* const ffb = kFriction ? state->force_b : nullptr;
  const Friction fab{in.va, in.vb, in.mu, in.tangential_stiffness, in.dt, slip, length,
                     ffa, ffb, &old_edges};
  const Friction fba{in.vb, in.va, in.mu, in.tangential_stiffness, in.dt,
                     kFriction ? slip + 3 : nullptr, kFriction ? length + 3 : nullptr,
                     ffb, ffa, &old_edges};
  contactor_pass<kFriction>(in.a, wab, cb, in.edges_a, in.penalty, fab, r.fa, r.fb,
                            r.normal_force, r.dissipation, r.overlap, r.ib);
  contactor_pass<kFriction>(in.b, wba, ca, in.edges_b, in.penalty, fba, r.fb, r.fa,
                            r.normal_force, r.dissipation, r.overlap, r.ia);
  // The edges counted -(f_{n-1} du) / 2 of the trapezoid; the exact half is -F_{n-1} . dx / 2.
  if constexpr (kFriction) r.dissipation += 0.5 * (old_edges - old_exact);
  if (r.overlap) {
    const double third = overlap_area(in.a, in.b) / 3.0;
    r.ia = std::max(0.0, r.ia + third);  // round-off of a vanishing overlap
    r.ib = std::max(0.0, r.ib + third);
    add_area_terms(in.a, in.penalty, r.ia, r.fa);
    add_area_terms(in.b, in.penalty, r.ib, r.fb);
  }
  return r;
}

}  // namespace detail

// Normal contact forces only (no friction branch, no state): both orderings, a's flagged edges
// into b and b's flagged edges into a. Velocities, mu, tangential_stiffness and dt are ignored.
// A degenerate (or inverted) triangle in the pair gives no force.
// Not inlined: the frictionless system and pair_forces with mu = 0 then run the same machine
// code, so they agree bit for bit (inlined, the compiler may fuse multiply-adds differently in
// each caller; tests/effects checks the equality).
[[gnu::noipa]] inline PairResult pair_forces_frictionless(const PairInput& in) {
  return detail::pair_forces_impl<false>(in, nullptr);
}

// Normal forces plus Coulomb friction, updating the slip state. With mu <= 0 or kt <= 0 there is
// no tangential force: the result equals pair_forces_frictionless and the state resets to zero.
// Not inlined either, for the same reason: inlined, its rounding (which products GCC fuses
// into multiply-adds) could change with any edit of the code around a caller; out of line it
// is one machine code for every caller (a call costs a few ns of the kernel's few hundred).
// noipa rather than noinline: GCC may otherwise make specialised clones for some callers.
[[gnu::noipa]] inline PairResult pair_forces(const PairInput& in, PairState& state) {
  if (in.mu > 0.0 && in.tangential_stiffness > 0.0)
    return detail::pair_forces_impl<true>(in, &state);
  for (int k = 0; k < 6; ++k) state.slip[k] = state.length[k] = 0.0;
  for (int k = 0; k < 3; ++k) state.force_a[k] = state.force_b[k] = P2{0.0, 0.0};
  return pair_forces_frictionless(in);
}

}  // namespace gouge::contact
