// SPDX-License-Identifier: GPL-3.0-or-later
// Nearly incompressible plates (docs/physics.md sections 1, 4 and 8): a nu = 0.49 block in confined
// compression and free vibration, compared with nu = 0.3 and with plane stress; then the
// locking of the constant-strain triangle at nu = 0.49, measured in bending.
//
// Locking, stated: uniaxial (confined) compression is a homogeneous strain, which the CST
// represents exactly, so the nu = 0.49 block's static displacement and its vertical vibration
// agree with the rod solution as well as for nu = 0.3; what nu = 0.49 costs there is the time
// step: in plane strain the constrained modulus is 17 E (lambda = 16.4 E), c_p is 3.6 x that of
// nu = 0.3, so dt is 3.6 x smaller and a given time needs 3.6 x the steps. Plane stress uses
// lambda* = 2 mu lambda / (lambda + 2 mu) and has neither the stiffness nor the locking. The
// locking shows where the deformation is not homogeneous: in bending, a CST mesh in plane strain
// at nu = 0.49 cannot deform at constant area element by element, and the cantilever below is
// much stiffer than beam theory (with E / (1 - nu^2)), far more than at nu = 0.3 (numbers in the
// test's MESSAGE and in tests/stability/README.md). The paper's plates (nu = 0.49, plane
// strain) are therefore too stiff in bending on coarse meshes; refine them, or model them in
// plane stress, when bending matters.
#include <doctest/doctest.h>

#include <numbers>

#include "tests/stability/stability_support.hpp"
#include "tests/verification/analytic_support.hpp"

using namespace gouge;

namespace {

struct BlockResult {
  test::RunStats stats;
  double dt = 0, limit = 0;
  double mean_top = 0, expected_top = 0;  // m, time-average of the top's displacement
  double period = 0, expected_period = 0; // s
};

// Runs scenarios/stability/confined_block.toml for `steps` with overrides. The top's mean
// displacement over the run (whole periods dominate) is compared with p H / M, the period (from
// the upward crossings of that mean) with 4 H / c.
BlockResult run_block(const std::vector<std::string>& overrides, Step steps) {
  auto sim = test::load_sim("stability/confined_block.toml", overrides);
  World& w = sim->world();
  const double H = 0.02, p = 10e3;
  const Material& m = w.materials.items[0];
  const double M = m.lame_lambda(w.plane) + 2 * m.shear_modulus();
  BlockResult r;
  r.dt = w.clock.dt;
  r.limit = sim->budget().limit;
  r.expected_top = -p * H / M;
  r.expected_period = 4 * H / std::sqrt(M / m.density);
  std::vector<std::size_t> top;
  for (std::size_t i = 0; i < w.nodes.size(); ++i)
    if (std::fabs(w.nodes.reference.y[i] - H) < 1e-9) top.push_back(i);
  std::vector<double> u;
  u.reserve(static_cast<std::size_t>(steps));
  r.stats = test::step_run(*sim, steps, [&](Step) {
    double s = 0;
    for (auto i : top) s += w.nodes.position.y[i] - H;
    u.push_back(s / static_cast<double>(top.size()));
  });
  double mean = 0;
  for (double v : u) mean += v / static_cast<double>(u.size());
  r.mean_top = mean;
  std::vector<double> up;  // times of upward crossings of the mean (linear interpolation)
  for (std::size_t k = 1; k < u.size(); ++k)
    if (u[k - 1] < mean && u[k] >= mean)
      up.push_back((static_cast<double>(k - 1) + (mean - u[k - 1]) / (u[k] - u[k - 1])) * r.dt);
  if (up.size() >= 2) r.period = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  return r;
}

void report_and_check(const char* name, const BlockResult& r) {
  MESSAGE(std::string(name) << ": " << r.stats.steps << " steps, dt " << r.dt << " s = "
              << r.dt / r.limit << " x limit; worst balance error " << r.stats.worst_balance
              << "; mean top displacement " << r.mean_top << " m (p H / M = " << r.expected_top
              << "); period " << r.period << " s (4 H / c = " << r.expected_period << ")");
  CHECK(r.stats.failure.empty());
  CHECK(r.stats.worst_balance < 0.01);
  CHECK(r.mean_top == doctest::Approx(r.expected_top).epsilon(0.02));
  CHECK(r.period == doctest::Approx(r.expected_period).epsilon(0.02));
}

// First bending period of the cantilever of scenarios/verification/cantilever.toml (200 x 10
// mm, 2.5 mm elements) against Euler-Bernoulli; returns the relative frequency error.
double cantilever_error(const std::string& plane, double nu) {
  const double L = 0.2, h = 0.01, E = 1e6, rho = 1000;
  const double e_beam = plane == "strain" ? E / (1 - nu * nu) : E;
  const double omega = 1.8751 * 1.8751 * std::sqrt(e_beam * h * h / (12.0 * rho * std::pow(L, 4)));
  auto sim = test::load_sim("verification/cantilever.toml",
                            {"model.plane=" + plane, "material.m.poisson=" + std::to_string(nu)});
  World& w = sim->world();
  test::set_first_bending_mode_velocity(w, L);
  const std::size_t tip = test::nearest_node(w, L, 0.0);
  const double y0 = w.nodes.position.y[tip];
  // Upward zero crossings of the tip deflection: the first after a full period.
  double prev = 0, t_cross = -1;
  int crossings = 0;
  const double period = 2 * std::numbers::pi / omega;
  const Step max_steps = static_cast<Step>(1.3 * period / w.clock.dt);
  for (Step n = 0; n < max_steps && t_cross < 0; ++n) {
    sim->step();
    const double y = w.nodes.position.y[tip] - y0;
    if (n > 0 && prev < 0 && y >= 0 && ++crossings == 1)
      t_cross = w.clock.time() - w.clock.dt * y / (y - prev);
    prev = y;
  }
  REQUIRE(t_cross > 0);
  return (2 * std::numbers::pi / t_cross) / omega - 1.0;
}

}  // namespace

TEST_SUITE("stability") {
  TEST_CASE("nu = 0.49 block in confined compression and free vibration for 1e5 steps: balance < 1 %") {
    report_and_check("nu 0.49 plane strain", run_block({}, 100000));
    report_and_check("nu 0.3 plane strain", run_block({"material.plate.poisson=0.3"}, 30000));
    report_and_check("nu 0.49 plane stress", run_block({"model.plane=stress"}, 30000));
  }

  TEST_CASE("CST locking at nu = 0.49: cantilever bending error in plane strain against nu 0.3 and plane stress") {
    const double e49 = cantilever_error("strain", 0.49), e30 = cantilever_error("strain", 0.3);
    const double s49 = cantilever_error("stress", 0.49);
    MESSAGE("first bending frequency error vs Euler-Bernoulli, 2.5 mm CST: plane strain nu 0.49 "
            << 100 * e49 << " %, plane strain nu 0.3 " << 100 * e30 << " %, plane stress nu 0.49 "
            << 100 * s49 << " %");
    // A regression pin of the locking, not an accuracy claim: at nu = 0.49 plane strain the
    // CST beam is clearly stiffer than at nu = 0.3; plane stress is not.
    CHECK(e49 > 2 * e30);
    CHECK(e49 > 0.1);
    CHECK(s49 < 0.5 * e49);
  }
}

TEST_SUITE("stability_slow") {
  TEST_CASE("nu = 0.49 block in confined compression and free vibration for 1e6 steps: balance < 1 %") {
    report_and_check("nu 0.49 plane strain, 1e6 steps", run_block({"run.steps=1000000"}, 1000000));
  }
}
