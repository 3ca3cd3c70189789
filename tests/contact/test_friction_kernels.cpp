// SPDX-License-Identifier: GPL-3.0-or-later
// The friction kernel's state and energy (docs/physics.md section 2.8): the overlap length's
// rules (material entering brings no slip, material leaving takes its spring's energy) and the
// recorded dissipation against the leapfrog work of the friction forces of a turning contactor.
#include <doctest/doctest.h>

#include <cmath>

#include "physics/contact_potential.hpp"

using namespace gouge::contact;

namespace {

// As in test_contact_kernels.cpp: a's edge 0 along y = h from x = -1 to 2, flagged, inside the
// unit right triangle b for x in [0, 1 - h].
PairInput hand_pair(double h) {
  PairInput in{};
  in.a = Tri{{{-1.0, h}, {2.0, h}, {0.5, h + 3.0}}};
  in.b = Tri{{{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}}};
  in.penalty = 1e9;
  in.edges_a = 1;
  in.edges_b = 0;
  return in;
}

}  // namespace

TEST_SUITE("contact_kernels") {
  TEST_CASE("friction: material entering the overlap brings no slip and material leaving takes its spring energy (rel 1e-12)") {
    const double h = 0.2, l = 1.0 - h;  // a's edge 0 lies in b over x in [0, 0.8]
    PairInput in = hand_pair(h);
    in.mu = 10.0;  // never at the cap here
    in.tangential_stiffness = 1e10;
    in.dt = 1e-3;  // both at rest: du = 0
    const double kt = in.tangential_stiffness, s0 = 1e-3;
    auto friction_x = [](const PairResult& r, const PairResult& r0) {
      return r.fa[0].x + r.fa[1].x + r.fa[2].x - (r0.fa[0].x + r0.fa[1].x + r0.fa[2].x);
    };
    const PairResult r0 = pair_forces_frictionless(in);
    {  // the overlap grew from 0.4 to 0.8: the slip integral 0.4 s0 is kept, the force too
      PairState st{};
      st.slip[0] = s0;
      st.length[0] = 0.4;
      const PairResult r = pair_forces(in, st);
      CHECK(st.slip[0] == doctest::Approx(s0 * 0.4 / l).epsilon(1e-12));
      CHECK(st.length[0] == doctest::Approx(l).epsilon(1e-12));
      CHECK(friction_x(r, r0) == doctest::Approx(-kt * 0.4 * s0).epsilon(1e-12));
      // Energy kt 0.4 s0^2 / 2 before, kt (0.4 s0)^2 / (2 l) after, the rest dissipated.
      CHECK(r.dissipation == doctest::Approx(0.5 * kt * s0 * s0 * 0.4 * (1.0 - 0.4 / l)).epsilon(1e-12));
    }
    {  // the overlap shrank from 1.6 to 0.8: the mean slip stays, the force halves
      PairState st{};
      st.slip[0] = s0;
      st.length[0] = 1.6;
      const PairResult r = pair_forces(in, st);
      CHECK(st.slip[0] == doctest::Approx(s0).epsilon(1e-12));
      CHECK(friction_x(r, r0) == doctest::Approx(-kt * l * s0).epsilon(1e-12));
      CHECK(r.dissipation == doctest::Approx(0.5 * kt * s0 * s0 * (1.6 - l)).epsilon(1e-12));
    }
  }

  TEST_CASE("friction: the recorded dissipation plus the spring energy is the leapfrog work of the friction forces (rel 1e-12)") {
    // A contactor turning, sliding and pressing over a fixed target for 1 s, its edge 0 in
    // contact: the trapezoid work sum (F_{n-1} + F_n) / 2 . (x_n - x_{n-1}) of the friction part
    // of its nodal forces equals the dissipation recorded plus the energy left in the springs,
    // at any step (the one-sided rule was off by O(dt) where the bodies turn).
    for (const double dt : {4e-3, 1e-3}) {
      CAPTURE(dt);
      const Tri b{{{-2.0, -1.0}, {4.0, 0.0}, {-2.0, 0.0}}};  // fixed; its edge 1 is the surface
      auto at = [](double t) {
        const double cx = -0.5 + t, cy = 0.8 - 0.05 * std::sin(3 * t) - 0.02 * t, th = 0.3 * t;
        const double px[3] = {-1.0, 1.0, 0.0}, py[3] = {-0.78, -0.78, 1.5};
        Tri a;
        for (int q = 0; q < 3; ++q)
          a.p[q] = {cx + px[q] * std::cos(th) - py[q] * std::sin(th),
                    cy + px[q] * std::sin(th) + py[q] * std::cos(th)};
        return a;
      };
      PairInput in{};
      in.b = b;
      in.penalty = 1.0;
      in.mu = 0.3;
      in.tangential_stiffness = 50.0;
      in.dt = dt;
      in.edges_a = 1;
      in.edges_b = 7;
      PairState st{};
      double dissipated = 0.0, work = 0.0;
      P2 f_prev[3] = {};
      Tri prev = at(-dt);
      const int n = static_cast<int>(std::lround(1.0 / dt));
      int capped = 0;
      for (int step = 0; step <= n; ++step) {
        const Tri a = at(step * dt);
        in.a = a;
        for (int q = 0; q < 3; ++q)
          in.va[q] = {(a.p[q].x - prev.p[q].x) / dt, (a.p[q].y - prev.p[q].y) / dt};
        const PairResult r = pair_forces(in, st), r0 = pair_forces_frictionless(in);
        for (int q = 0; q < 3; ++q) {
          const P2 f = sub(r.fa[q], r0.fa[q]);
          if (step > 0)
            work += 0.5 * ((f_prev[q].x + f.x) * (a.p[q].x - prev.p[q].x) +
                           (f_prev[q].y + f.y) * (a.p[q].y - prev.p[q].y));
          f_prev[q] = f;
        }
        dissipated += r.dissipation;
        if (r.dissipation > 0.0) ++capped;
        prev = a;
      }
      double state[12];
      for (int k = 0; k < 6; ++k) state[k] = st.slip[k], state[6 + k] = st.length[k];
      const double stored = tangential_energy(state, in.tangential_stiffness);
      CHECK(capped > n / 2);  // it slides most of the time
      CHECK(-work == doctest::Approx(dissipated + stored).epsilon(1e-12));
    }
  }

}
