// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's 12 runs (scenarios/fault/runs.csv, run by tools/sweep): every row's overrides are
// accepted by the paper scene and land in the parsed values; the groups are the paper's.
#include <doctest/doctest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "engine/scene/scene_spec.hpp"

TEST_SUITE("fault") {
  TEST_CASE("the 12 runs of the three parameter groups parse with their overrides") {
    std::ifstream in(std::string(GOUGE_SOURCE_DIR) + "/scenarios/fault/runs.csv");
    std::string line;
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      rows.push_back(cells);
    }
    REQUIRE(rows.size() == 13);  // header + 12 runs
    std::set<double> loads, speeds, moduli;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const auto& c = rows[r];
      REQUIRE(c.size() == 5);
      const auto spec = gouge::parse_scene_file(
          std::string(GOUGE_SOURCE_DIR) + "/scenarios/fault/paper.toml",
          {"fault.normal_load=\"" + c[2] + "\"", "fault.shear_velocity=\"" + c[3] + "\"",
           "material.plate.young=\"" + c[4] + "\""});
      loads.insert(spec.fault.normal_load);
      speeds.insert(spec.fault.shear_velocity);
      for (const auto& m : spec.materials)
        if (m.name == "plate") moduli.insert(m.young);
    }
    CHECK(loads == std::set<double>{12e3, 20e3, 28e3, 36e3, 44e3});
    CHECK(speeds.size() == 4);
    CHECK(speeds.count(1e-4 * 1e-3 / 1e-3) == 1);  // 1e-4 mm/ms = 1e-4 m/s
    CHECK(moduli == std::set<double>{2.5e6, 5e6, 10e6, 50e6, 200e6});
  }
}
