// SPDX-License-Identifier: GPL-3.0-or-later
// The system registry: the standard rows in step order; a toy system registered from this file
// alone (no other file knows it) is planned, made, ordered by its declared data and run every
// step; a misspelt or immutable-written resource is refused naming the system; rows are unique.
#include <doctest/doctest.h>

#include <algorithm>
#include <stdexcept>

#include "components/resources.hpp"
#include "engine/registry.hpp"
#include "engine/step_graph.hpp"
#include "tests/support.hpp"

using namespace gouge;

namespace {

const std::string kScene = "[run]\nsteps = 12\n" + test::kSoftMaterial + R"(
[[body]]
name = "a"
material = "m"
shape = "rectangle"
size = [0.05, 0.05]
element_size = 0.0125
velocity = [0.1, 0]
)";

// A toy observer: the largest node speed it has seen, counted per call. It reads the node
// velocity, so it must run before integration writes it.
class FastestNode final : public System {
 public:
  FastestNode(const World& w, std::string read) : world_(w), read_(std::move(read)) {}
  std::string_view name() const override { return "fastest_node"; }
  Access access() const override { return {{read_}, {}}; }
  void run(const StepContext&) override {
    const auto& v = world_.nodes.velocity;
    for (std::size_t i = 0; i < v.size(); ++i) fastest = std::max(fastest, std::hypot(v.x[i], v.y[i]));
    ++calls;
  }
  double fastest = 0;
  int calls = 0;

 private:
  const World& world_;
  std::string read_;
};

// The toy's row: in when the scene asks for node velocities of some body (here: always, with a
// reason), made over the world; `made` lets the test reach the system the engine owns.
SystemRow toy_row(FastestNode** made, std::string read = res::node_velocity, bool in = true) {
  return {"fastest_node", 950, std::nullopt,
          [in](PlanInput& p) {
            return SystemPlan{in, in ? std::to_string(p.built.world->nodes.size()) + " nodes watched" : "not asked", ""};
          },
          [made, read](const MakeInput& m) {
            auto s = std::make_unique<FastestNode>(m.world, read);
            *made = s.get();
            return s;
          }};
}

std::size_t index_of(const std::vector<std::string>& v, const std::string& name) {
  return static_cast<std::size_t>(std::find(v.begin(), v.end(), name) - v.begin());
}

}  // namespace

TEST_SUITE("engine") {
  TEST_CASE("the standard registry lists every system once and in step order") {
    const Registry r = Registry::standard();
    std::vector<std::string> names;
    for (const auto& row : r.rows()) names.push_back(row.name);
    CHECK(names == std::vector<std::string>{"contact_search", "loads", "internal_force", "contact_force",
                                            "rigid_force", "energy", "probes", "sensors", "guards",
                                            "rigid_motion", "integration"});
    for (std::size_t k = 1; k < r.rows().size(); ++k) CHECK(r.rows()[k - 1].order < r.rows()[k].order);
  }

  TEST_CASE("a toy system registered from a test file alone is planned and ordered and runs every step") {
    Registry reg = Registry::standard();
    FastestNode* toy = nullptr;
    reg.add(toy_row(&toy));
    Simulation sim(parse_scene_text(kScene, "<toy>"), reg);
    REQUIRE(toy != nullptr);
    const auto names = sim.system_names();
    CHECK(names == std::vector<std::string>{"internal_force", "energy", "guards", "fastest_node", "integration"});
    const auto& choices = sim.choices();
    const auto c = std::find_if(choices.begin(), choices.end(), [](const SystemChoice& x) { return x.name == "fastest_node"; });
    REQUIRE(c != choices.end());
    CHECK(c->active);
    CHECK(c->reason == std::to_string(sim.world().nodes.size()) + " nodes watched");
    // Its read of node.velocity orders it before integration, which writes it.
    const auto specs = sim.graph_specs();
    const auto edges = derive_edges(specs);
    const int t = static_cast<int>(index_of(names, "fastest_node")), i = static_cast<int>(index_of(names, "integration"));
    CHECK(std::find(edges.begin(), edges.end(), std::make_pair(t, i)) != edges.end());
    for (int k = 0; k < 12; ++k) sim.step();
    CHECK(toy->calls == 12);
    CHECK(toy->fastest == doctest::Approx(0.1).epsilon(1e-9));  // the body's rigid translation
  }

  TEST_CASE("a toy row that plans itself out is not made and gouge check says why") {
    Registry reg = Registry::standard();
    FastestNode* toy = nullptr;
    reg.add(toy_row(&toy, res::node_velocity, false));
    Simulation sim(parse_scene_text(kScene, "<toy>"), reg);
    CHECK(toy == nullptr);
    const auto names = sim.system_names();
    CHECK(std::find(names.begin(), names.end(), "fastest_node") == names.end());
    const auto& choices = sim.choices();
    const auto c = std::find_if(choices.begin(), choices.end(), [](const SystemChoice& x) { return x.name == "fastest_node"; });
    REQUIRE(c != choices.end());
    CHECK_FALSE(c->active);
    CHECK(c->reason == "not asked");
  }

  TEST_CASE("a misspelt resource name is refused with a message naming the system") {
    Registry reg = Registry::standard();
    FastestNode* toy = nullptr;
    reg.add(toy_row(&toy, "node.positon"));
    try {
      Simulation sim(parse_scene_text(kScene, "<toy>"), reg);
      FAIL("a misspelt resource was accepted");
    } catch (const std::logic_error& e) {
      const std::string msg = e.what();
      CHECK(msg.find("system 'fastest_node'") != std::string::npos);
      CHECK(msg.find("'node.positon'") != std::string::npos);
      CHECK(msg.find("node.position") != std::string::npos);  // the catalogue is listed
    }
  }

  TEST_CASE("check_access refuses unknown names and writes of immutable resources and accepts the catalogue") {
    CHECK_NOTHROW(check_access({{"a", {{res::node_position, res::contact_laws}, {res::node_velocity}}}}));
    CHECK_THROWS_AS(check_access({{"a", {{}, {"energy.total"}}}}), std::logic_error);
    CHECK_THROWS_WITH_AS(check_access({{"b", {{}, {res::contact_laws}}}}),
                         doctest::Contains("system 'b' declares a write of 'contact.laws'"), std::logic_error);
    for (const auto& r : res::kCatalogue) CHECK(res::find(r.name) == &r);
  }

  TEST_CASE("the catalogue names are unique and the contact search declares its velocity read and slip writes") {
    for (const auto& a : res::kCatalogue) {
      int same = 0;
      for (const auto& b : res::kCatalogue) same += a.name == b.name;
      CHECK(same == 1);
    }
    // The demo fault has every force system, sensors, energy and guards; building it checks every
    // declaration against the catalogue. The search reads the velocity (its margin) and carries the
    // slip state into the new pair list: both were once undeclared.
    auto sim = test::load_sim("demo.toml", {"fault.particles=4"});
    const auto specs = sim->graph_specs();
    const auto search = std::find_if(specs.begin(), specs.end(), [](const GraphNodeSpec& s) { return s.name == "contact_search"; });
    REQUIRE(search != specs.end());
    const auto has = [](const std::vector<std::string>& v, const char* r) { return std::find(v.begin(), v.end(), r) != v.end(); };
    CHECK(has(search->access.reads, res::node_velocity));
    CHECK(has(search->access.writes, res::contact_slip));
    CHECK(has(search->access.writes, res::contact_slots));
  }

  TEST_CASE("rows are unique by name and order and need a plan and a factory") {
    Registry reg = Registry::standard();
    FastestNode* toy = nullptr;
    SystemRow dup = toy_row(&toy);
    dup.name = "guards";
    CHECK_THROWS_AS(reg.add(dup), std::invalid_argument);
    SystemRow same_order = toy_row(&toy);
    same_order.order = 900;  // guards'
    CHECK_THROWS_AS(reg.add(same_order), std::invalid_argument);
    SystemRow no_plan = toy_row(&toy);
    no_plan.plan = nullptr;
    CHECK_THROWS_AS(reg.add(no_plan), std::invalid_argument);
  }
}
