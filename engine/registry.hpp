// SPDX-License-Identifier: GPL-3.0-or-later
// The system registry: one row per system, with its name, its place in the step, how it decides
// from the scene whether it runs (and why), and how it is made. The engine plans every row once,
// before the time step is chosen, then makes the systems that are in; `gouge check` and `gouge
// graph` read the same rows. Adding a system: its folder under systems/ and its row here
// (docs/architecture.md, "How to add a system").
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "components/world.hpp"
#include "engine/scene/scene_builder.hpp"
#include "engine/scene/scene_spec.hpp"
#include "systems/system.hpp"

namespace gouge {

// One row of `gouge check`: a system and why it is in or out of the graph.
struct SystemChoice {
  std::string name;
  bool active = false;
  std::string reason;
};

// What rows decide that later rows, the time step and the factories read. Rows are planned in
// order, so a row sees what the rows before it set.
struct PlanFacts {
  bool contact = false;   // contact pairs are searched and their forces computed; the contact
                          // stable step counts in dt (contact_search)
  std::string contact_reason;  // why contact is in or out
  bool friction = false;  // the frictional contact variant, with its slip column (contact_force)
  bool damping = false;   // the viscous internal-force variant; without it every element's
                          // viscosity is zeroed before dt is chosen (internal_force)
};

// A row's decision: in or out, the reason `gouge check` prints, and (optionally) the name the
// system runs under when it is not the row's (a variant: contact_force_frictionless).
struct SystemPlan {
  bool in = false;
  std::string reason;
  std::string label;
};

struct PlanInput {
  const SceneSpec& spec;
  const BuiltScene& built;  // the world as built; dt is not chosen yet
  PlanFacts& facts;         // a row may set what it decides for the rows after it
};

struct MakeInput {
  World& world;
  const SceneSpec& spec;
  const BuiltScene& built;  // dt chosen (built.budget)
  const PlanFacts& facts;
  const std::vector<ForceChannel>& channels;  // the node force columns of the systems that are in
};

struct SystemRow {
  std::string name;
  int order = 0;  // place in the step: rows run in this order wherever their data allow
  std::optional<ForceChannel> channel;  // the node force column the system fills, if any
  std::function<SystemPlan(PlanInput&)> plan;  // may throw InputError (an [effects] key "on"
                                               // whose prerequisites are missing, say)
  std::function<std::unique_ptr<System>(const MakeInput&)> make;
};

// The outcome of planning every row, in row order.
struct Plan {
  std::vector<SystemChoice> choices;  // one per row, in row order (active: the row is in)
  PlanFacts facts;
  std::vector<ForceChannel> channels;  // of the rows that are in, in row order
};

class Registry {
 public:
  // The engine's systems (engine/registry.cpp).
  static Registry standard();

  // Adds a row at its order. Throws std::invalid_argument for a name or order already taken,
  // a row without a plan or a factory.
  void add(SystemRow row);
  const std::vector<SystemRow>& rows() const { return rows_; }

  Plan plan(const SceneSpec& spec, const BuiltScene& built) const;
  // The systems that are in, in row order, over the world whose dt is chosen.
  std::vector<std::unique_ptr<System>> make(const Plan& plan, World& world, const SceneSpec& spec,
                                            const BuiltScene& built) const;

 private:
  std::vector<SystemRow> rows_;  // ascending order
};

}  // namespace gouge
