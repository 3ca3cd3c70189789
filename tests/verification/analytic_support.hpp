// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the verification and stability cases that compare with the same analytic
// solutions: the rotating disc's polar stresses and the cantilever's first bending mode.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "components/world.hpp"
#include "physics/world_sums.hpp"
#include "tests/support.hpp"

namespace gouge::test {

// Adds each triangle's radial and hoop Cauchy stress, resolved about the origin at its current
// centroid, to srr[e] and stt[e] (for averaging over samples).
inline void add_polar_stresses(const World& w, std::vector<double>& srr, std::vector<double>& stt) {
  for (std::size_t e = 0; e < w.elements.size(); ++e) {
    double cx = 0, cy = 0;
    for (int k = 0; k < 3; ++k) {
      cx += w.nodes.position.x[w.elements.node[k][e]] / 3;
      cy += w.nodes.position.y[w.elements.node[k][e]] / 3;
    }
    const double r = std::hypot(cx, cy), c = cx / r, s = cy / r;
    const auto st = element_stress(w, ElementId(e));
    srr[e] += c * c * st.xx + s * s * st.yy + 2 * c * s * st.xy;
    stt[e] += s * s * st.xx + c * c * st.yy - 2 * c * s * st.xy;
  }
}

// Gives a cantilever clamped at x = 0 (length L along x) the shape of its first bending mode
// as a y velocity, 1e-3 m/s at the tip.
inline void set_first_bending_mode_velocity(World& w, double L) {
  const double bl = 1.8751;
  const double sg = (std::cosh(bl) + std::cos(bl)) / (std::sinh(bl) + std::sin(bl));
  auto phi = [&](double x) {
    const double z = bl * x / L;
    return std::cosh(z) - std::cos(z) - sg * (std::sinh(z) - std::sin(z));
  };
  for (std::size_t i = 0; i < w.nodes.size(); ++i)
    w.nodes.velocity.y[i] = 1e-3 * phi(w.nodes.reference.x[i]) / phi(L);
}

}  // namespace gouge::test
