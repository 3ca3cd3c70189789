// SPDX-License-Identifier: GPL-3.0-or-later
// Scene TOML to a validated SceneSpec in SI units; every message names file, line, key and range.
// Quantities are TOML numbers (SI) or unit strings ("2 mm", see units.hpp). The sections and
// their keys are the tables of scene_keys.hpp (scenarios/README.md shows them); --set overrides
// edit the TOML tree first (overrides.hpp), then section_readers.hpp reads each section.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/input_file.hpp"
#include "engine/scene/overrides.hpp"
#include "engine/scene/scene_spec.hpp"
#include "engine/scene/section_readers.hpp"
#include "engine/scene/units.hpp"
#include "engine/scene/value_ranges.hpp"

namespace gouge {
namespace {

namespace fs = std::filesystem;

// Top level: only known sections, each of the right kind.
void check_sections(const Context& ctx, const toml::table& root) {
  for (auto&& [k, v] : root) {
    const std::string name(k.str());
    const Section* known = find_section(name);
    if (known && !known->array) {
      if (!v.is_table())
        throw InputError(ctx.at(v) + ": '" + name + "' must be a table: write [" + name + "] once");
    } else if (!known) {
      if (v.is_table() || v.is_array_of_tables())
        throw InputError(ctx.at(v) + ": unknown section [" + clipped(name) +
                         "]; valid sections: " + valid_sections());
      throw InputError(
          ctx.at(v) + ": unknown key '" + clipped(name) +
          "' at the top level (keys belong in a section); valid sections: " + valid_sections());
    }
  }
}

}  // namespace

SceneSpec parse_scene_text(const std::string& text, const std::string& path,
                           const std::vector<std::string>& overrides) {
  const bool from_string = path.size() >= 2 && path.front() == '<' && path.back() == '>';
  // Messages name the file as given, cut (a path of thousands of characters would repeat in
  // every message).
  Context ctx{cut(path, 300), from_string ? fs::path() : fs::path(path).parent_path(), {}};
  SceneSpec spec;
  spec.path = path;
  spec.text = text;
  spec.overrides = overrides;
  spec.name =
      from_string || fs::path(path).stem().empty() ? "scene" : fs::path(path).stem().string();

  // toml++ recurses per level of nesting: a few thousand levels would overflow the stack.
  if (const std::size_t line = nesting_too_deep(text))
    throw InputError(ctx.file + ":" + std::to_string(line) + ": too deeply nested: " + nesting_rule());
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(ctx.file + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) +
                     ": TOML syntax error: " + cut(e.description(), 300));
  }
  for (const std::string& o : overrides) apply_override(root, o, ctx);
  check_sections(ctx, root);
  ranges::check_entry_counts(ctx, root);  // before any per-entry work

  static const toml::table kEmpty;
  auto section = [&](const Section& s) {
    const auto* t = root.get(s.name) ? root.get(s.name)->as_table() : nullptr;
    return Entry(ctx, t ? *t : kEmpty, s, s.label(), std::string(s.name));
  };
  apply_numerics_preset(section(kNumericsSection), root, ctx, spec.numerics);
  read_run(section(kRunSection), spec.run);
  read_model(section(kModelSection), spec.model);
  read_output(section(kOutputSection), spec.output);
  read_checkpoint(section(kCheckpointSection), spec.checkpoint);
  spec.contact.present = root.contains(kContactSection.name);
  read_contact(section(kContactSection), spec.contact);
  spec.fault.present = root.contains(kFaultSection.name);
  if (spec.fault.present) read_fault(section(kFaultSection), spec.fault);
  read_effects(section(kEffectsSection), spec.effects);

  std::map<std::string, int> material_names, body_names, probe_names;
  for (Entry& e : entries(ctx, root, kMaterialSection))
    spec.materials.push_back(read_material(e, material_names));
  for (Entry& e : entries(ctx, root, kBodySection))
    spec.bodies.push_back(read_body(e, ctx, spec.materials, body_names));
  if (spec.bodies.empty() && !spec.fault.present)
    throw InputError(ctx.file + ": the scene has no [[body]] (and no [fault]); at least one is required");
  std::map<std::string, int> stage_names;
  for (Entry& e : entries(ctx, root, kStageSection))
    spec.stages.push_back(read_stage(e, stage_names));
  auto check_stage = [&](const Entry& e, const Key& key, const std::string& stage) {
    if (stage.empty() || stage_names.count(stage)) return;
    std::string known;
    for (const auto& st : spec.stages) known += (known.empty() ? "" : ", ") + st.name;
    throw InputError(e.where(key) + ": unknown stage " + quote_cut(stage) + "; " +
                     (known.empty() ? "the scene has no [[stage]]" : "stages: " + cut(known, 300)));
  };
  for (const Entry& e : entries(ctx, root, kConstraintSection)) {
    spec.constraints.push_back(read_constraint(e, spec.bodies));
    check_stage(e, kConstraintSection["stage"], spec.constraints.back().stage);
  }
  for (const Entry& e : entries(ctx, root, kTractionSection)) {
    spec.tractions.push_back(read_traction(e, spec.bodies));
    check_stage(e, kTractionSection["stage"], spec.tractions.back().stage);
  }
  for (Entry& e : entries(ctx, root, kProbeSection))
    spec.probes.push_back(read_probe(e, spec.bodies, probe_names));
  for (const Entry& e : entries(ctx, root, kContactLawSection))
    spec.contact_laws.push_back(read_contact_law(e, spec.materials));
  std::map<std::string, int> interface_names;
  for (Entry& e : entries(ctx, root, kInterfaceSection))
    spec.interfaces.push_back(read_interface(e, spec.bodies, interface_names));
  for (const auto& st : spec.stages)
    if (!st.interface.empty() &&
        std::none_of(spec.interfaces.begin(), spec.interfaces.end(),
                     [&](const InterfaceSpec& i) { return i.name == st.interface; }) &&
        !spec.fault.present)
      throw InputError(ctx.file + ":" + std::to_string(st.line) + ": [[stage]] '" + st.name +
                       "': unknown interface " + quote_cut(st.interface));
  std::map<std::string, int> sensor_names;
  for (Entry& e : entries(ctx, root, kSensorsSection))
    spec.sensors.push_back(read_sensors(e, spec.bodies, sensor_names));
  return spec;
}

SceneSpec parse_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  // Before reading: /dev/zero, a pipe or a directory (or a link to one) is refused unread.
  if (const auto problem = regular_file_problem(path))
    throw InputError("scene file " + quote_cut(path) + " " + *problem);
  std::error_code ec;
  // A scene is a few kB (meshes live in .msh files): refuse to read an enormous file whole.
  constexpr std::uintmax_t kMaxSceneBytes = 16u << 20;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxSceneBytes)
    throw InputError("scene file " + quote_cut(path) + " is " + std::to_string(bytes) +
                     " bytes; scene files are limited to " + std::to_string(kMaxSceneBytes) +
                     " bytes (16 MiB)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("scene file " + quote_cut(path) + " cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene_text(text.str(), path, overrides);
}

}  // namespace gouge
