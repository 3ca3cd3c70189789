// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of the CST kernels: objectivity, patch test, small-strain limit, energy-force
// consistency. Analytic answers with stated tolerances.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "physics/stable_step.hpp"

using namespace gouge;
using namespace gouge::cst;

namespace {

Tri affine(const Tri& r, double a11, double a12, double a21, double a22, double cx, double cy) {
  auto m = [&](double x, double y, double& ox, double& oy) {
    ox = a11 * x + a12 * y + cx;
    oy = a21 * x + a22 * y + cy;
  };
  Tri t{};
  m(r.x0, r.y0, t.x0, t.y0);
  m(r.x1, r.y1, t.x1, t.y1);
  m(r.x2, r.y2, t.x2, t.y2);
  return t;
}

constexpr double kMu = 1.0e6, kLambda = 4.0e6;

}  // namespace

TEST_SUITE("internal_force") {
  TEST_CASE("rigid translation and rotation through 100 turns give zero stress (rel 1e-10)") {
    const Tri r{0.1, 0.2, 1.3, 0.25, 0.4, 1.1};
    Inv2 inv{};
    double a0 = 0;
    REQUIRE(invert_reference(r, inv, a0));
    double worst = 0;
    const int samples = 1000;
    for (int k = 0; k <= samples; ++k) {
      const double th = 200.0 * std::numbers::pi * k / samples + 0.123 * k;
      const Tri x = affine(r, std::cos(th), -std::sin(th), std::sin(th), std::cos(th), 7.5 * k, -3.0);
      const Gradient g = deformation_gradient(x, inv);
      const Stress s = elastic_stress(g, kMu, kLambda);
      worst = std::fmax(worst, std::fmax(std::fabs(s.xx), std::fmax(std::fabs(s.yy), std::fabs(s.xy))));
      CHECK(std::fabs(strain_energy_density(g, kMu, kLambda)) < 1e-10 * kMu);
    }
    CHECK(worst / kMu < 1e-10);
  }

  TEST_CASE("small-strain limit is Hooke's law (rel 1e-5 at strain 1e-6)") {
    const Tri r{0, 0, 1, 0, 0, 1};
    Inv2 inv{};
    double a0 = 0;
    REQUIRE(invert_reference(r, inv, a0));
    const double eps = 1e-6;
    const Stress s = elastic_stress(deformation_gradient(affine(r, 1 + eps, 0, 0, 1, 0, 0), inv), kMu, kLambda);
    CHECK(s.xx == doctest::Approx((kLambda + 2 * kMu) * eps).epsilon(1e-5));
    CHECK(s.yy == doctest::Approx(kLambda * eps).epsilon(1e-5));
    CHECK(std::fabs(s.xy) < 1e-12 * kMu);
    const double gam = 1e-6;
    const Stress t = elastic_stress(deformation_gradient(affine(r, 1, gam, 0, 1, 0, 0), inv), kMu, kLambda);
    CHECK(t.xy == doctest::Approx(kMu * gam).epsilon(1e-5));
  }

  TEST_CASE("nodal forces are minus the gradient of the strain energy (finite differences)") {
    const Tri r{0.0, 0.0, 1.0, 0.1, 0.2, 0.9};
    Inv2 inv{};
    double a0 = 0;
    REQUIRE(invert_reference(r, inv, a0));
    const Tri x = affine(r, 1.2, 0.3, -0.1, 0.8, 0.5, 0.2);  // large strain
    const NodalForces f = nodal_forces(x, elastic_stress(deformation_gradient(x, inv), kMu, kLambda));
    const double fa[6] = {f.fx0, f.fy0, f.fx1, f.fy1, f.fx2, f.fy2};
    const double h = 1e-7;
    for (int k = 0; k < 6; ++k) {
      Tri p = x, m = x;
      (&p.x0)[k] += h;
      (&m.x0)[k] -= h;
      const double dw = a0 * (strain_energy_density(deformation_gradient(p, inv), kMu, kLambda) -
                              strain_energy_density(deformation_gradient(m, inv), kMu, kLambda)) /
                        (2 * h);
      CHECK(fa[k] == doctest::Approx(-dw).epsilon(1e-6));
    }
    CHECK(std::fabs(f.fx0 + f.fx1 + f.fx2) < 1e-9 * kMu);
    CHECK(std::fabs(f.fy0 + f.fy1 + f.fy2) < 1e-9 * kMu);
  }

  TEST_CASE("rate of deformation of a rigid spin is zero and of a stretch rate is that rate") {
    const Tri x{0.0, 0.0, 1.0, 0.1, 0.2, 0.9};
    const double w = 3.0;
    const Tri spin{-w * x.y0, w * x.x0, -w * x.y1, w * x.x1, -w * x.y2, w * x.x2};
    const Stress d = rate_of_deformation(x, spin);
    CHECK(std::fabs(d.xx) + std::fabs(d.yy) + std::fabs(d.xy) < 1e-14);
    const Tri stretch{2 * x.x0, 0, 2 * x.x1, 0, 2 * x.x2, 0};
    CHECK(rate_of_deformation(x, stretch).xx == doctest::Approx(2.0));
  }

  TEST_CASE("critical step: altitude over wave speed lowered by damping") {
    // eta = 2 h xi sqrt(E rho) gives zeta = 2 xi sqrt(E / (rho c^2)): with c^2 = E / rho, 2 xi.
    CHECK(highest_mode_damping(2 * 0.1 * 0.5 * std::sqrt(4.0 * 1.0), 1.0, 2.0, 0.1) ==
          doctest::Approx(1.0));
    const Tri r{0, 0, 2, 0, 0, 1};  // altitude to the hypotenuse 2/sqrt(5)
    CHECK(min_altitude(r) == doctest::Approx(2.0 / std::sqrt(5.0)));
    CHECK(critical_step(r, 10.0, 0.0) == doctest::Approx(0.2 / std::sqrt(5.0)));
    CHECK(critical_step(r, 10.0, 0.5) < critical_step(r, 10.0, 0.0));
  }
}
