// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of the step-graph builder: edges from declared access, order, no redundant edges.
#include <doctest/doctest.h>

#include <algorithm>

#include "engine/step_graph.hpp"

using namespace gouge;

namespace {
bool has(const std::vector<std::pair<int, int>>& e, int a, int b) {
  return std::find(e.begin(), e.end(), std::make_pair(a, b)) != e.end();
}
}  // namespace

TEST_SUITE("graph") {
  TEST_CASE("independent force systems run in parallel and integration waits for both") {
    std::vector<GraphNodeSpec> s = {
        {"loads", {{"node.mass"}, {"node.force_external"}}},
        {"internal_force", {{"node.position"}, {"node.force_internal"}}},
        {"integration",
         {{"node.mass", "node.force_external", "node.force_internal"}, {"node.position", "node.velocity"}}},
    };
    const auto e = derive_edges(s);
    CHECK(e.size() == 2);
    CHECK(has(e, 0, 2));
    CHECK(has(e, 1, 2));
    CHECK_FALSE(has(e, 0, 1));
  }

  TEST_CASE("write-after-read orders a reader before a later writer and implied edges are dropped") {
    std::vector<GraphNodeSpec> s = {
        {"a", {{}, {"x"}}},
        {"b", {{"x"}, {"y"}}},
        {"c", {{"y", "x"}, {"x"}}},  // c writes x: must follow b's read of x; a->c is implied
    };
    const auto e = derive_edges(s);
    CHECK(has(e, 0, 1));
    CHECK(has(e, 1, 2));
    CHECK_FALSE(has(e, 0, 2));
    CHECK(e.size() == 2);
  }

  TEST_CASE("edges always point forward in registry order (no cycles)") {
    std::vector<GraphNodeSpec> s;
    const std::string names[] = {"s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7"};
    const std::string res[] = {"r0", "r1", "r2"};
    for (int i = 0; i < 8; ++i) s.push_back({names[i], {{res[i % 3]}, {res[(i + 1) % 3]}}});
    for (const auto& [a, b] : derive_edges(s)) CHECK(a < b);
  }

  TEST_CASE("dot output names every node and labels edges with resources") {
    std::vector<GraphNodeSpec> s = {{"a", {{}, {"x"}}}, {"b", {{"x"}, {}}}};
    const std::string dot = to_dot(s);
    CHECK(dot.find("digraph") != std::string::npos);
    CHECK(dot.find("a -> b [label=\"x\"]") != std::string::npos);
    CHECK(dot.find("start -> a") != std::string::npos);
  }
}
