// SPDX-License-Identifier: GPL-3.0-or-later
// The contact pass's pre-kernel test (physics/separation.hpp): where it says two triangles are
// clearly apart, the kernel gives exactly the zero result; touching and overlapping triangles,
// and gaps within its margin, are never called apart; and it settles pairs whose boxes overlap.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "physics/contact_energy.hpp"
#include "tests/contact/splitmix_rng.hpp"
#include "physics/separation.hpp"

using namespace gouge::contact;

namespace {

using Rng = gouge::test::SplitMixRng;

// A counter-clockwise triangle of size about `size` around (cx, cy).
Tri random_tri(Rng& r, double cx, double cy, double size) {
  const double th = r.uniform(0.0, 2.0 * std::numbers::pi);
  Tri t{};
  for (int k = 0; k < 3; ++k) {
    const double a = th + k * 2.0 * std::numbers::pi / 3.0 + r.uniform(-0.5, 0.5);
    const double rad = size * r.uniform(0.5, 1.5);
    t.p[k] = {cx + rad * std::cos(a), cy + rad * std::sin(a)};
  }
  return t;
}

// f(ax, ay, bx, by) on the corner coordinates of a and b.
template <class F>
auto on_corners(const Tri& a, const Tri& b, F f) {
  double ax[3], ay[3], bx[3], by[3];
  for (int k = 0; k < 3; ++k) {
    ax[k] = a.p[k].x;
    ay[k] = a.p[k].y;
    bx[k] = b.p[k].x;
    by[k] = b.p[k].y;
  }
  return f(ax, ay, bx, by);
}

bool apart(const Tri& a, const Tri& b) { return on_corners(a, b, clearly_apart); }

double budget(const Tri& a, const Tri& b) { return on_corners(a, b, apart_budget); }

// The distance between two triangles that do not overlap: the least distance from a corner of
// one to an edge of the other.
double distance(const Tri& a, const Tri& b) {
  auto to_segment = [](P2 p, P2 u, P2 v) {
    const double ex = v.x - u.x, ey = v.y - u.y;
    const double t = std::fmax(0.0, std::fmin(1.0, ((p.x - u.x) * ex + (p.y - u.y) * ey) / (ex * ex + ey * ey)));
    return std::hypot(p.x - u.x - t * ex, p.y - u.y - t * ey);
  };
  double d = INFINITY;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j) {
      d = std::fmin(d, to_segment(a.p[k], b.p[j], b.p[(j + 1) % 3]));
      d = std::fmin(d, to_segment(b.p[k], a.p[j], a.p[(j + 1) % 3]));
    }
  return d;
}

bool boxes_overlap(const Tri& a, const Tri& b) {
  double lo[2][2], hi[2][2];
  const Tri* t[2] = {&a, &b};
  for (int i = 0; i < 2; ++i) {
    lo[i][0] = hi[i][0] = t[i]->p[0].x;
    lo[i][1] = hi[i][1] = t[i]->p[0].y;
    for (int k = 1; k < 3; ++k) {
      lo[i][0] = std::fmin(lo[i][0], t[i]->p[k].x);
      hi[i][0] = std::fmax(hi[i][0], t[i]->p[k].x);
      lo[i][1] = std::fmin(lo[i][1], t[i]->p[k].y);
      hi[i][1] = std::fmax(hi[i][1], t[i]->p[k].y);
    }
  }
  return !(lo[0][0] > hi[1][0] || lo[1][0] > hi[0][0] || lo[0][1] > hi[1][1] || lo[1][1] > hi[0][1]);
}

}  // namespace

TEST_SUITE("contact_kernels") {
  TEST_CASE("clearly apart triangles get the kernel's exact zero result") {
    // Triangles 0.3 mm across at 0.2 m from the origin (the fault's scale), their centres 0.3-1
    // mm apart: some overlap, some are apart with overlapping boxes, some have boxes apart.
    Rng r{7};
    int said_apart = 0, apart_boxes_overlap = 0, overlapping = 0;
    for (int n = 0; n < 20000; ++n) {
      const double cx = 0.2 + r.uniform(-1e-3, 1e-3), cy = 0.01 + r.uniform(-1e-3, 1e-3);
      const double d = r.uniform(0.3e-3, 1.0e-3), th = r.uniform(0.0, 2.0 * std::numbers::pi);
      PairInput in{};
      in.a = random_tri(r, cx, cy, 0.3e-3);
      in.b = random_tri(r, cx + d * std::cos(th), cy + d * std::sin(th), 0.3e-3);
      in.edges_a = in.edges_b = 7;
      in.penalty = 4e9;
      const PairResult res = pair_forces_frictionless(in);
      const bool overlap = overlap_area(in.a, in.b) > 0.0;
      overlapping += overlap ? 1 : 0;
      if (!apart(in.a, in.b)) continue;
      ++said_apart;
      apart_boxes_overlap += boxes_overlap(in.a, in.b) ? 1 : 0;
      CHECK_FALSE(overlap);
      bool zero = !res.overlap && res.normal_force == 0.0 && res.ia == 0.0 && res.ib == 0.0;
      for (int k = 0; k < 3; ++k)
        zero = zero && res.fa[k].x == 0.0 && res.fa[k].y == 0.0 && res.fb[k].x == 0.0 && res.fb[k].y == 0.0;
      CHECK(zero);
    }
    MESSAGE("apart " << said_apart << " (boxes overlapping " << apart_boxes_overlap << "), overlapping "
                     << overlapping << " of 20000");
    CHECK(said_apart > 5000);
    CHECK(apart_boxes_overlap > 1000);  // the edge-normal test does more than the boxes
    CHECK(overlapping > 1000);          // and the sample has real contacts too
  }

  TEST_CASE("touching overlapping and barely separated triangles are not called apart") {
    const double h = 0.3e-3, x0 = 0.25;
    const Tri a{{{x0, 0.0}, {x0 + h, 0.0}, {x0, h}}};
    // b's edge lies on a's hypotenuse line x + y = x0 + h shifted by g along its normal.
    auto b_at = [&](double g) {
      const double s = g / std::sqrt(2.0);
      return Tri{{{x0 + h + s, s}, {x0 + h + s, h + s}, {x0 + s, h + s}}};
    };
    CHECK_FALSE(apart(a, b_at(0.0)));            // edge on edge
    CHECK_FALSE(apart(a, b_at(-0.1 * h)));       // overlapping
    CHECK_FALSE(apart(a, b_at(1e-9 * h)));       // within the margin (1e-8 of the edge)
    CHECK(apart(a, b_at(1e-6 * h)));             // a gap of 0.3 nm
    CHECK(apart(a, b_at(0.05 * h)));             // boxes overlap, the hypotenuse separates
    const Tri corner{{{x0 + h, h}, {x0 + 2 * h, h}, {x0 + h, 2 * h}}};
    CHECK_FALSE(apart(a, Tri{{{x0 + h, 0.0}, {x0 + 2 * h, 0.0}, {x0 + h, h}}}));  // a shared node
    CHECK(apart(a, corner));  // the corner (h, h) lies beyond a's hypotenuse
  }

  TEST_CASE("apart triangles stay clearly apart while every node moves less than their budget") {
    // Pairs as above; each node then moves by just under the budget, in a random direction or
    // straight at the other triangle's centroid (the worst case for a separating line), and
    // the pair must still be clearly apart: the contact pass skips it on that promise.
    Rng r{11};
    int budgeted = 0, tight = 0;
    for (int n = 0; n < 20000; ++n) {
      const double cx = 0.2 + r.uniform(-1e-3, 1e-3), cy = 0.01 + r.uniform(-1e-3, 1e-3);
      const double d = r.uniform(0.3e-3, 1.0e-3), th = r.uniform(0.0, 2.0 * std::numbers::pi);
      const Tri a = random_tri(r, cx, cy, 0.3e-3);
      const Tri b = random_tri(r, cx + d * std::cos(th), cy + d * std::sin(th), 0.3e-3);
      const double g = budget(a, b);
      CHECK(g >= 0.0);
      if (!apart(a, b)) {
        CHECK(g == 0.0);  // no promise for a pair that is not clearly apart
        continue;
      }
      if (g == 0.0) continue;
      ++budgeted;
      P2 ca{0, 0}, cb{0, 0};
      for (int k = 0; k < 3; ++k) {
        ca = {ca.x + a.p[k].x / 3, ca.y + a.p[k].y / 3};
        cb = {cb.x + b.p[k].x / 3, cb.y + b.p[k].y / 3};
      }
      for (int trial = 0; trial < 4; ++trial) {
        Tri a2 = a, b2 = b;
        const double step = 0.999 * g;
        auto push = [&](P2& p, P2 toward) {
          double ux, uy;
          if (trial < 2) {
            ux = toward.x - p.x;
            uy = toward.y - p.y;
          } else {
            const double phi = r.uniform(0.0, 2.0 * std::numbers::pi);
            ux = std::cos(phi);
            uy = std::sin(phi);
          }
          const double len = std::hypot(ux, uy);
          p = {p.x + step * ux / len, p.y + step * uy / len};
        };
        for (int k = 0; k < 3; ++k) {
          push(a2.p[k], cb);
          push(b2.p[k], ca);
        }
        CHECK(apart(a2, b2));
      }
      // The budget is at most half the distance between the triangles (both moving by that
      // could make them touch) and above a tenth of it (measured: all 16,366 pairs).
      const double half = 0.5 * distance(a, b);
      CHECK(g <= half);
      tight += g > half / 10 ? 1 : 0;
    }
    MESSAGE(budgeted << " pairs with a budget, " << tight << " of them above 1/10 of half their distance");
    CHECK(budgeted > 4000);
    CHECK(tight >= budgeted * 99 / 100);
  }
}

