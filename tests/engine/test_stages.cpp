// SPDX-License-Identifier: GPL-3.0-or-later
// Stages: staged constraints hold until their stage begins, then follow their prescription;
// a settling stage ends early once the kinetic energy has died down; each stage has its own
// output rates.
#include <doctest/doctest.h>

#include <hdf5.h>

#include <cmath>
#include <vector>

#include "engine/errors.hpp"
#include "tests/support.hpp"

using namespace gouge;

namespace {
const std::string kStagedScene = R"(
[run]
end_time = "0.3 s"
[model]
gravity = [0, -9.81]
[output]
series_every = 20
[[material]]
name = "m"
density = 1000
young = 1e6
poisson = 0.3
damping = 0.5
[[body]]
name = "block"
material = "m"
shape = "rectangle"
origin = [0, 0]
size = [0.1, 0.05]
element_size = 0.01
[[constraint]]
body = "block"
set = "bottom"
vx = 0
vy = 0
[[constraint]]
body = "block"
set = "top"
vx = "1 mm/s"
stage = "push"
[[stage]]
name = "settle"
duration = "0.25 s"
settle = true
settle_ratio = 1e-3
min_duration = "20 ms"
[[stage]]
name = "push"
duration = "10 ms"
)";
}  // namespace

TEST_SUITE("engine") {
  TEST_CASE("a settling stage ends early and a staged constraint starts with its stage") {
    auto sim = test::make_sim(kStagedScene);
    World& w = sim->world();
    RunOptions opt;
    opt.progress = false;
    const RunSummary s = sim->run(opt);
    REQUIRE(s.stage_begin.size() == 2);
    MESSAGE("settled after " << s.stage_begin[1] << " s; run ended at " << w.clock.time() << " s");
    CHECK(s.stage_begin[0] == 0.0);
    CHECK(s.stage_begin[1] >= 0.02);   // not before min_duration
    CHECK(s.stage_begin[1] < 0.25);    // settled before the stage's duration
    // The run ended with the last stage (10 ms after it began), not at run.end_time.
    CHECK(w.clock.time() == doctest::Approx(s.stage_begin[1] + 0.01).epsilon(1e-3));
    // The top nodes moved at 1 mm/s for the 10 ms of the push stage only: 10 um.
    const auto& top = w.sets.nodes.at("block/top");
    const auto i = static_cast<std::size_t>(top.front());
    CHECK(w.nodes.velocity.x[i] == doctest::Approx(1e-3));
    CHECK(w.nodes.position.x[i] - w.nodes.reference.x[i] == doctest::Approx(1e-5).epsilon(0.01));
  }

  TEST_CASE("a stage that settles needs the energy and an unknown stage name is an error") {
    CHECK_THROWS_AS(test::make_sim(kStagedScene, {"output.energy=false"}), InputError);
    CHECK_THROWS_WITH_AS(test::make_sim(kStagedScene, {"constraint.1.stage=\"shear\""}),
                         doctest::Contains("unknown stage 'shear'"), InputError);
  }
}

TEST_SUITE("engine") {
  TEST_CASE("a stage with a load criterion ends once the interface carries the load at rest") {
    auto sim = test::load_sim("verification/staged_block.toml");
    World& w = sim->world();
    RunOptions opt;
    opt.progress = false;
    const RunSummary s = sim->run(opt);
    REQUIRE(s.stage_begin.size() == 2);
    MESSAGE("the weight was carried at rest after " << s.stage_begin[1] << " s");
    CHECK(s.stage_begin[1] >= 0.005);
    CHECK(s.stage_begin[1] < 0.25);
    // During "push" the floor still carries the weight.
    CHECK(std::fabs(w.contact.interface_force[0][1]) == doctest::Approx(0.4905).epsilon(0.05));
  }

  TEST_CASE("a load criterion naming an unknown interface is an error") {
    CHECK_THROWS_WITH_AS(test::load_sim("verification/staged_block.toml", {"stage.load.interface=\"top\""}),
                         doctest::Contains("unknown interface 'top'"), InputError);
  }
}

namespace {
// A free block moving at 1 m/s; a 10 ms "drag" stage (rate 100 1/s) then a 10 ms free stage.
const std::string kDragScene = R"(
[run]
end_time = "1 s"
[[material]]
name = "m"
density = 1000
young = 1e6
poisson = 0.3
[[body]]
name = "block"
material = "m"
shape = "rectangle"
origin = [0, 0]
size = [0.1, 0.05]
element_size = 0.025
velocity = [1, 0]
[[stage]]
name = "brake"
duration = "10 ms"
drag = "100 Hz"
[[stage]]
name = "coast"
duration = "10 ms"
)";
}  // namespace

TEST_SUITE("engine") {
  TEST_CASE("stage drag: velocity decays as (1 - c dt)^n and its work closes the energy balance") {
    auto sim = test::make_sim(kDragScene);
    World& w = sim->world();
    REQUIRE(w.drag.present);
    const auto names = sim->system_names();
    CHECK(std::find(names.begin(), names.end(), "loads") != names.end());  // drag is a load
    RunOptions opt;
    opt.progress = false;
    const RunSummary s = sim->run(opt);
    REQUIRE(s.stage_begin.size() == 2);
    const double dt = w.clock.dt;
    // Explicit drag on a rigidly translating block: v_{k+1/2} = (1 - c dt) v_{k-1/2} for
    // every step of the brake stage, then constant. Exact to round-off (1e-12).
    const auto brake_steps = static_cast<double>(std::llround(s.stage_begin[1] / dt));
    const double expected = std::pow(1.0 - 100.0 * dt, brake_steps);
    CHECK(test::body_mean(w, "block", w.nodes.velocity.x) == doctest::Approx(expected).epsilon(1e-12));
    CHECK(expected == doctest::Approx(std::exp(-1.0)).epsilon(0.01));  // 10 ms at 100 1/s
    // The drag's (negative) work is counted with the external work: the balance closes.
    CHECK(w.energy.external_work < 0);
    CHECK(s.worst_balance_error < 1e-9);
  }

  TEST_CASE("stage drag: negative or too large for the time step is an input error") {
    CHECK_THROWS_WITH_AS(test::make_sim(kDragScene, {"stage.brake.drag=-1"}),
                         doctest::Contains("drag"), InputError);
    CHECK_THROWS_WITH_AS(test::make_sim(kDragScene, {"stage.brake.drag=1e9"}),
                         doctest::Contains("unstable"), InputError);
  }
}

TEST_SUITE("engine") {
  TEST_CASE("per-stage output rates: each stage samples and snapshots at its own rate from its first step") {
    test::TempDir tmp("stage_rates");
    const std::string out = (tmp.path / "rates.h5").string();
    auto sim = test::load_sim("verification/staged_block.toml",
                              {"output.series_every=1000", "stage.push.series_every=37",
                               "stage.load.snapshot_every=5000", "stage.push.snapshot_every=0"});
    RunOptions opt;
    opt.progress = false;
    opt.output_path = out;
    const RunSummary s = sim->run(opt);
    REQUIRE(s.stage_begin.size() == 2);
    const auto push = static_cast<Step>(std::llround(s.stage_begin[1] / sim->world().clock.dt));
    const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const hid_t d = H5Dopen2(f, "/step", H5P_DEFAULT);
    const hid_t sp = H5Dget_space(d);
    std::vector<std::int64_t> steps(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
    H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, steps.data());
    H5Sclose(sp);
    H5Dclose(d);
    std::size_t in_load = 0, in_push = 0;
    for (const auto step : steps) {
      if (step < push) {
        CHECK(step % 1000 == 0);  // "load" has no rate of its own: [output]'s
        ++in_load;
      } else {
        CHECK((step - push) % 37 == 0);  // "push": 37, counted from its first step
        ++in_push;
      }
    }
    CHECK(in_load == static_cast<std::size_t>((push + 999) / 1000));
    CHECK(in_push == static_cast<std::size_t>((s.steps - push + 36) / 37));
    // Snapshots: the first, every 5000 steps of "load", none during "push", and the last.
    H5G_info_t info{};
    const hid_t g = H5Gopen2(f, "/snapshots", H5P_DEFAULT);
    H5Gget_info(g, &info);
    H5Gclose(g);
    H5Fclose(f);
    CHECK(info.nlinks == static_cast<hsize_t>(1 + push / 5000 + 1));
  }
}
