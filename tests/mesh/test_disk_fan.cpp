// SPDX-License-Identifier: GPL-3.0-or-later
// The fan disk (mesh_disk_fan, `disk_mesh = "fan"`, `fault.particle_mesh = "fan"`): the free
// disk's boundary polygon with one centre node, one triangle per edge, the polygon's exact area.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "engine/errors.hpp"
#include "engine/mesh/mesh.hpp"

using gouge::MeshData;

namespace {

double signed_area(const MeshData& m, const std::array<std::int32_t, 3>& t) {
  return 0.5 * ((m.x[t[1]] - m.x[t[0]]) * (m.y[t[2]] - m.y[t[0]]) -
                (m.x[t[2]] - m.x[t[0]]) * (m.y[t[1]] - m.y[t[0]]));
}

std::vector<std::pair<double, double>> boundary_points(const MeshData& m) {
  std::vector<std::pair<double, double>> p;
  for (const auto i : m.node_sets.at("boundary")) p.emplace_back(m.x[i], m.y[i]);
  std::sort(p.begin(), p.end());
  return p;
}

}  // namespace

TEST_SUITE("mesh") {
  TEST_CASE("fan disk: n triangles about one centre node on the free disk's boundary polygon") {
    struct Case { double r, size; int edges; };
    // The fault's particles at 0.3 mm (13 and 17 edges) and an octagon (the least count).
    for (const Case c : {Case{0.6e-3, 0.3e-3, 13}, Case{0.8e-3, 0.3e-3, 17}, Case{1.0, 0.9, 8}}) {
      CAPTURE(c.r);
      const double cx = 0.01, cy = -0.02;
      const MeshData fan = gouge::mesh_disk_fan(cx, cy, c.r, c.size);
      REQUIRE(static_cast<int>(fan.tri.size()) == c.edges);
      REQUIRE(static_cast<int>(fan.x.size()) == c.edges + 1);
      CHECK(static_cast<int>(fan.edge_sets.at("boundary").size()) == c.edges);
      CHECK(static_cast<int>(fan.node_sets.at("boundary").size()) == c.edges);
      // Every triangle counter-clockwise with the centre as its third corner; the total is the
      // inscribed polygon's area n r^2 sin(2 pi / n) / 2 to round-off.
      double area = 0;
      for (const auto& t : fan.tri) {
        CHECK(signed_area(fan, t) > 0);
        CHECK(fan.x[t[2]] == cx);
        CHECK(fan.y[t[2]] == cy);
        area += signed_area(fan, t);
      }
      const double polygon = 0.5 * c.edges * c.r * c.r * std::sin(2 * std::numbers::pi / c.edges);
      CHECK(std::abs(area - polygon) <= 1e-12 * polygon);
      // The same boundary corners as the free mesh (so the two differ only inside).
      const MeshData free = gouge::mesh_disk(cx, cy, c.r, c.size);
      const auto a = boundary_points(fan), b = boundary_points(free);
      REQUIRE(a.size() == b.size());
      for (std::size_t k = 0; k < a.size(); ++k) {
        CHECK(std::abs(a[k].first - b[k].first) <= 1e-12 * c.r);
        CHECK(std::abs(a[k].second - b[k].second) <= 1e-12 * c.r);
      }
      // Fewer triangles than the free mesh where the free mesh has interior nodes.
      if (c.edges > 8) CHECK(fan.tri.size() < free.tri.size());
    }
  }

  TEST_CASE("fan disk: bad arguments are refused like the free disk's") {
    CHECK_THROWS_AS(gouge::mesh_disk_fan(0, 0, -1, 0.1), gouge::InputError);
    CHECK_THROWS_AS(gouge::mesh_disk_fan(0, 0, 1, 0), gouge::InputError);
    CHECK_THROWS_AS(gouge::mesh_disk_fan(std::nan(""), 0, 1, 0.1), gouge::InputError);
  }
}
