// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of the component stores: strong ids, column sizing, CSR adjacency, materials.
#include <doctest/doctest.h>

#include <type_traits>

#include "components/adjacency.hpp"
#include "components/materials.hpp"
#include "components/stores.hpp"

using namespace gouge;

TEST_SUITE("components") {
  TEST_CASE("strong ids do not convert into each other") {
    static_assert(!std::is_convertible_v<NodeId, ElementId>);
    static_assert(!std::is_convertible_v<int, NodeId>);
    CHECK(NodeId(3).index() == 3);
    CHECK_FALSE(NodeId{}.valid());
    CHECK(NodeId(2) < NodeId(5));
  }

  TEST_CASE("stores resize every column together and optional columns stay unallocated") {
    NodeStore n;
    n.resize(7);
    CHECK(n.position.size() == 7);
    CHECK(n.velocity.size() == 7);
    CHECK(n.fixed.size() == 7);
    CHECK_FALSE(n.channel(ForceChannel::Contact).allocated());
    CHECK(n.work.empty());
    ElementStore e;
    e.resize(4);
    CHECK(e.slot_fx.empty());  // allocated by InternalForce only
    CHECK(e.dissipated.empty());
  }

  TEST_CASE("CSR adjacency lists each node's slots in ascending element order") {
    ElementStore e;
    e.resize(2);  // two triangles sharing the edge 1-2: (0,1,2) and (1,3,2)
    const int tris[2][3] = {{0, 1, 2}, {1, 3, 2}};
    for (int t = 0; t < 2; ++t)
      for (int k = 0; k < 3; ++k) e.node[k][t] = tris[t][k];
    const auto adj = build_adjacency(e, 4);
    REQUIRE(adj.offset.size() == 5);
    CHECK(adj.offset[4] == 6);
    CHECK(adj.offset[1] - adj.offset[0] == 1);
    CHECK(adj.offset[2] - adj.offset[1] == 2);
    CHECK(adj.slot[adj.offset[1]] == 1);      // element 0, local 1
    CHECK(adj.slot[adj.offset[1] + 1] == 3);  // element 1, local 0
    CHECK(adj.slot[adj.offset[3]] == 4);      // element 1, local 1
  }

  TEST_CASE("material constants: Lame lambda in plane strain and plane stress") {
    Material m{"m", 1000, 1e6, 0.25, 0};
    CHECK(m.shear_modulus() == doctest::Approx(4e5));
    CHECK(m.lame_lambda(PlaneMode::Strain) == doctest::Approx(4e5));
    // plane stress: lambda* = 2 mu lambda / (lambda + 2 mu) = E nu / (1 - nu^2)
    CHECK(m.lame_lambda(PlaneMode::Stress) == doctest::Approx(1e6 * 0.25 / (1 - 0.0625)));
    CHECK(m.p_wave_speed(PlaneMode::Stress) ==
          doctest::Approx(std::sqrt(1e6 / (1000 * (1 - 0.0625)))));
  }
}
