// SPDX-License-Identifier: GPL-3.0-or-later
// Hertz line contact of a disc pressed on a flat (scenarios/verification/hertz.toml): the
// contact half-width against b = sqrt(4 P R / (pi E*)), on meshes refined towards the contact.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "tests/support.hpp"

using namespace gouge;

namespace {

// Half-width from the second moment of the disc's nodal contact forces: for Hertz's elliptic
// pressure p0 sqrt(1 - x^2 / b^2), the mean of x^2 weighted by pressure is b^2 / 4.
double half_width(const World& w, double& load) {
  const BodyId d = w.bodies.find("disc");
  const auto& f = w.nodes.channel(ForceChannel::Contact);
  double s0 = 0, s2 = 0;
  for (auto i = w.bodies.node_begin[d.index()]; i < w.bodies.node_end[d.index()]; ++i) {
    s0 += f.y[i];
    s2 += f.y[i] * w.nodes.position.x[i] * w.nodes.position.x[i];
  }
  load = s0;
  return 2.0 * std::sqrt(s2 / s0);
}

}  // namespace

TEST_SUITE("contact") {
  TEST_CASE("Hertz line contact: half-width within 10 % at the finest mesh and the error falls") {
    const double R = 0.01, E = 10e6, nu = 0.3, rho = 1000, g = 1372;
    const double P = rho * std::numbers::pi * R * R * g;
    const double e_star = E / (2 * (1 - nu * nu));
    const double b_exact = std::sqrt(4 * P * R / (std::numbers::pi * e_star));
    std::vector<double> errors;
    for (const std::string hc : {"1.0", "0.5", "0.2"}) {
      auto sim = test::load_sim(
          "verification/hertz.toml",
          {"body.disc.file=\"meshes/hertz_disc_" + hc + ".msh\"",
           "body.flat.file=\"meshes/hertz_flat_" + hc + ".msh\"",
           "contact.penalty=\"100 MPa\"", "run.end_time=\"25 ms\""});
      // Average over the last 5 ms (after the 15 ms ramp the disc still rocks on its contact).
      const Step steps = sim->planned_steps(), from = steps - steps / 5;
      double b = 0, load = 0;
      int samples = 0;
      for (Step n = 0; n < steps; ++n) {
        sim->step();
        if (n >= from && n % 50 == 0) {
          double l = 0;
          b += half_width(sim->world(), l);
          load += l;
          ++samples;
        }
      }
      b /= samples;
      load /= samples;
      const double err = std::fabs(b / b_exact - 1);
      MESSAGE("contact size " << hc << " mm: b = " << b * 1e3 << " mm (Hertz " << b_exact * 1e3
                              << " mm), error " << 100 * err << " %; load " << load << " N/m of "
                              << P);
      CHECK(load == doctest::Approx(P).epsilon(0.02));
      errors.push_back(err);
    }
    // The error falls from the 1 mm mesh (one element per half-width) and then levels off near
    // 1.3 %, the part set by the penalty's compliance (p = 10 E) and the finite flat, not the mesh.
    CHECK(errors[1] < errors[0]);
    CHECK(errors[2] < errors[0]);
    CHECK(errors[2] < errors[1] + 0.005);
    CHECK(errors.back() < 0.10);
  }
}
