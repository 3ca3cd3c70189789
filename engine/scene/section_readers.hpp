// SPDX-License-Identifier: GPL-3.0-or-later
// The scene section readers: each reads its section's keys into its part of a SceneSpec.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "engine/scene/scene_spec.hpp"
#include "engine/scene/toml_entry.hpp"

namespace gouge {

// Settings (read_settings.cpp).
void read_run(const Entry& e, RunSpec& run);
void read_model(const Entry& e, ModelSpec& model);
void read_output(const Entry& e, OutputSpec& out);
void read_checkpoint(const Entry& e, CheckpointSpec& c);
void read_contact(const Entry& e, ContactSpec& c);
void read_effects(const Entry& e, EffectsSpec& fx);
MaterialSpec read_material(Entry& e, std::map<std::string, int>& seen);
ContactLawSpec read_contact_law(const Entry& e, const std::vector<MaterialSpec>& materials);
// `name` (of key `key`) must be a [[material]] of the scene; the error lists the ones there are.
void require_material(const Entry& e, const Key& key, const std::string& name,
                      const std::vector<MaterialSpec>& materials);

// Bodies and what refers to them (read_bodies.cpp). `seen` holds the names so far, with lines.
BodySpec read_body(Entry& e, const Context& ctx, const std::vector<MaterialSpec>& materials,
                   std::map<std::string, int>& seen);
ConstraintSpec read_constraint(const Entry& e, const std::vector<BodySpec>& bodies);
TractionSpec read_traction(const Entry& e, const std::vector<BodySpec>& bodies);
ProbeSpec read_probe(Entry& e, const std::vector<BodySpec>& bodies,
                     std::map<std::string, int>& seen);
InterfaceSpec read_interface(Entry& e, const std::vector<BodySpec>& bodies,
                             std::map<std::string, int>& seen);
SensorSpec read_sensors(Entry& e, const std::vector<BodySpec>& bodies,
                        std::map<std::string, int>& seen);

// The fault generator and the stages of a run (read_fault.cpp).
void read_fault(const Entry& e, FaultSpec& f);
StageSpec read_stage(Entry& e, std::map<std::string, int>& seen);

}  // namespace gouge
