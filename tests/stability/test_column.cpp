// SPDX-License-Identifier: GPL-3.0-or-later
// A column of soft particles under a slowly growing load until the elements distort strongly
// (docs/physics.md section 8): the run either stays valid or stops with NumericalError (exit 3)
// naming the step and the element or pair, and the results file never holds a non-finite
// value. scenarios/stability/soft_column.toml: five 1 MPa disks in a clamped tube under a
// platen loaded to 20 MPa over 20 ms. Measured: at 11.5 ms (about 11 MPa) a triangle of the top
// particle, flattened to J = 0.09, has a contact stable step (its altitude now, as a target)
// below 2/3 of dt and the guards stop the run, naming it, while the balance error is still
// 1e-4. Without that check the run went on to 17 ms, where the energy began to grow (balance
// error 1e-3, then 7e-3 at 18.8 ms when the triangle's own stable step fell below dt); with no
// guard at all it reached 53 %. No triangle turned inside out: the law's lambda/2 (J - 1/J)
// stiffens without bound as J -> 0.
#include <doctest/doctest.h>

#include "physics/cst.hpp"
#include "tests/stability/stability_support.hpp"

using namespace gouge;

namespace {

// Smallest area ratio J = A / A0 over the particles' triangles.
double smallest_j(const World& w) {
  double jmin = 1e300;
  for (std::size_t e = 0; e < w.elements.size(); ++e) {
    if (w.bodies.group[w.elements.body[e].index()] != "particles") continue;
    const auto& p = w.nodes.position;
    const auto n0 = w.elements.node[0][e], n1 = w.elements.node[1][e], n2 = w.elements.node[2][e];
    const cst::Tri x{p.x[n0], p.y[n0], p.x[n1], p.y[n1], p.x[n2], p.y[n2]};
    const cst::Inv2 r{w.elements.inv_f0_a[e], w.elements.inv_f0_b[e], w.elements.inv_f0_c[e],
                      w.elements.inv_f0_d[e]};
    jmin = std::fmin(jmin, cst::deformation_gradient(x, r).j);
  }
  return jmin;
}

}  // namespace

TEST_SUITE("stability") {
  TEST_CASE("soft particle column loaded to 20 x E: valid or stopped naming the element and never a NaN") {
    test::TempDir tmp("column");
    const std::string out = (tmp.path / "column.h5").string();
    auto sim = test::load_sim("stability/soft_column.toml");
    RunOptions opt;
    opt.output_path = out;
    opt.progress = false;
    std::string failure;
    RunSummary s;
    try {
      s = sim->run(opt);
    } catch (const NumericalError& e) {
      failure = e.what();
    }
    const World& w = sim->world();
    const double jmin = smallest_j(w);
    const auto scan = test::scan_non_finite(out);
    MESSAGE(w.clock.step << " of " << sim->planned_steps() << " steps at dt " << w.clock.dt
                         << " s = " << sim->budget().safety() << " x limit; smallest J of the "
                         << "particles " << jmin << "; balance error at the end "
                         << sim->balance_error() << "; worst penetration "
                         << w.guard.worst_penetration << " x altitude; "
                         << (failure.empty() ? "ran to the end" : "stopped: " + failure)
                         << "; " << scan.datasets << " datasets, " << scan.non_finite
                         << " non-finite values");
    if (failure.empty()) {
      CHECK(w.clock.step == sim->planned_steps());
      CHECK(jmin > 0);
      CHECK(jmin < 0.3);  // the load did distort the particles strongly
      CHECK(s.worst_balance_error < 0.01);
    } else {
      CHECK(failure.find("step ") == 0);
      CHECK(failure.find("element ") != std::string::npos);
      CHECK(sim->balance_error() < 0.01);  // stopped before the energy went wrong
    }
    CHECK(scan.datasets > 10);
    CHECK(scan.non_finite == 0);
  }
}
