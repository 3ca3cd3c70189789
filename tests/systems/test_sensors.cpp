// SPDX-License-Identifier: GPL-3.0-or-later
// Sensors: on a body moving rigidly at a known velocity every sensor reads that velocity and
// the displacement v t (round-off); points outside the body are refused.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "physics/sensor_location.hpp"
#include "systems/sensors/sensors.hpp"
#include "tests/support.hpp"

using namespace gouge;

namespace {
const std::string kPlate = R"(
[run]
steps = 200
[output]
energy = false
[[material]]
name = "m"
density = 1000
young = 1e6
poisson = 0.3
[[body]]
name = "plate"
material = "m"
shape = "rectangle"
origin = [0, 0]
size = [0.1, 0.02]
element_size = 0.004
velocity = [0.3, -0.1]
[[sensors]]
name = "row"
body = "plate"
points = [[0.0123, 0.0101], [0.05, 0.019], [0.0999, 0.0001], [0.07, 0.01]]
)";
}  // namespace

TEST_SUITE("sensors") {
  TEST_CASE("a plate in rigid translation: every sensor reads v and v t (round-off)") {
    auto sim = test::make_sim(kPlate);
    World& w = sim->world();
    const auto names = sim->system_names();
    REQUIRE(std::find(names.begin(), names.end(), "sensors") != names.end());
    SensorRow row;
    row.name = "direct";
    for (double x : {0.0123, 0.05, 0.0999})
      REQUIRE(locate_sensor(w, BodyId(0), x, 0.01, row));
    Sensors s(w, {row}, {ForceChannel::Internal});
    double worst = 0;
    for (Step n = 0; n < 200; ++n) {
      s.run({w.clock.step, w.clock.time(), w.clock.dt});
      const double t = w.clock.time();
      const auto& v = s.values(0);
      for (std::size_t k = 0; k < 3; ++k) {
        worst = std::fmax(worst, std::fabs(v[k] - 0.3 * t) + std::fabs(v[3 + k] + 0.1 * t));
        worst = std::fmax(worst, std::fabs(v[6 + k] - 0.3) + std::fabs(v[9 + k] + 0.1));
      }
      sim->step();
    }
    CHECK(worst < 1e-12);
  }

  TEST_CASE("a sensor outside its body is an input error naming the row") {
    try {
      test::make_sim(kPlate, {"sensors.row.points=[[0.2, 0.01]]"});
      FAIL("expected an InputError");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("sensors 'row'") != std::string::npos);
      CHECK(std::string(e.what()).find("outside body 'plate'") != std::string::npos);
    }
  }
}
