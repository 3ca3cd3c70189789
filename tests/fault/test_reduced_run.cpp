// SPDX-License-Identifier: GPL-3.0-or-later
// A short run of the reduced fault model through the CLI: it completes and writes the sensor,
// interface, friction and thickness datasets, all finite, with the thickness of the packed gouge.
#include <doctest/doctest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "tests/h5_read.hpp"
#include "tests/support.hpp"

namespace fs = std::filesystem;

using gouge::test::read_all;

TEST_SUITE("fault") {
  TEST_CASE("reduced fault model: a short run writes every dataset and all are finite") {
    gouge::test::TempDir tmp("reduced_run");
    const fs::path out = tmp.path / "reduced.h5";
    const std::string scene = std::string(GOUGE_SOURCE_DIR) + "/scenarios/fault/reduced.toml";
    REQUIRE(gouge::test::run_gouge("run '" + scene + "' -q -o '" + out.string() +
                                       "' --set run.end_time=3e-6 --set output.series_every=50",
                                   tmp.path / "run.log") == 0);
    const hid_t f = H5Fopen(out.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const auto time = read_all(f, "/time");
    REQUIRE(time.size() >= 5);
    for (const char* name : {"/sensors/upper/vx", "/sensors/lower/vx", "/sensors/upper/ux",
                             "/sensors/lower/uy", "/interface/upper/fx", "/interface/lower/fy",
                             "/interface/upper/mu", "/fault/thickness", "/energy/total"}) {
      const auto v = read_all(f, name);
      INFO(name);
      CHECK(v.size() % time.size() == 0);
      for (double x : v) CHECK(std::isfinite(x));
    }
    CHECK(read_all(f, "/sensors/upper/vx").size() == 20 * time.size());
    // Tooth line to tooth line: the 20 mm packing region plus a tooth radius and a gap each side.
    const auto thickness = read_all(f, "/fault/thickness");
    CHECK(thickness.front() == doctest::Approx(0.0216).epsilon(0.01));
    // The generator's stages run: consolidation began at t = 0 (recorded in /meta).
    const hid_t meta = H5Gopen2(f, "/meta", H5P_DEFAULT);
    CHECK(H5Aexists(meta, "stage_begin_consolidation") > 0);
    CHECK(H5Aexists(meta, "stage_begin_shearing") == 0);
    H5Gclose(meta);
    H5Fclose(f);
  }
}
