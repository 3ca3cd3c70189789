// SPDX-License-Identifier: GPL-3.0-or-later
// Edits of the scene TOML tree before its sections are read: --set overrides, [numerics] preset.
#include "engine/scene/overrides.hpp"

#include <algorithm>

#include "engine/errors.hpp"
#include "engine/input_file.hpp"
#include "engine/scene/presets.hpp"
#include "engine/scene/units.hpp"

namespace gouge {

void apply_override(toml::table& root, const std::string& text, Context& ctx) {
  auto bad = [&](const std::string& why) -> InputError {
    return InputError(ctx.file + ": override " + quote_cut(text) + ": " + why);
  };
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw bad("expected section.key=value");
  // At most section.NAME.key: names have no '.' (is_name), so a deeper key is a mistake, and
  // thousands of parts would be thousands of table levels.
  if (std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(eq), '.') > 2)
    throw bad("expected section.key=value or section.NAME.key=value (at most 3 parts; names "
              "have no '.')");
  std::vector<std::string> parts;
  const std::string_view lhs = std::string_view(text).substr(0, eq);
  for (std::size_t b = 0;;) {
    const auto dot = lhs.find('.', b);
    parts.push_back(trim(lhs.substr(b, dot == std::string_view::npos ? dot : dot - b)));
    if (dot == std::string_view::npos) break;
    b = dot + 1;
  }
  if (parts.size() < 2 ||
      std::any_of(parts.begin(), parts.end(), [](auto& p) { return p.empty(); }))
    throw bad("expected section.key=value (or section.NAME.key=value for [[arrays]])");
  const std::string& section = parts.front();
  const std::string& key = parts.back();
  const Section* known = find_section(section);
  toml::table* target = nullptr;
  if (known && !known->array) {
    if (parts.size() != 2) throw bad("[" + section + "] keys are set as " + section + ".KEY=VALUE");
    if (!root.contains(section)) {
      root.insert(section, toml::table{});
      ctx.mark(*root.get(section), text);
    }
    target = root.get(section)->as_table();
    if (!target) throw bad("'" + section + "' in the scene is not a table [" + section + "]");
  } else if (known) {
    if (parts.size() < 3)
      throw bad("[[" + section + "]] entries are selected by name or 0-based index: " + section +
                ".NAME." + cut(key, 60) + "=VALUE or " + section + ".0." + cut(key, 60) + "=VALUE");
    const std::string& selector = parts[1];
    auto* node = root.get(section);
    auto* arr = node ? node->as_array() : nullptr;
    if (node && !arr)
      throw bad("'" + section + "' in the scene is not an array of tables [[" + section + "]]");
    std::string names;
    for (std::size_t i = 0; arr && i < arr->size() && !target; ++i) {
      auto* t = arr->get(i)->as_table();
      const auto name = t ? (*t)["name"].value<std::string>() : std::nullopt;
      if (name && *name == selector) target = t;
      if (name) names += (names.empty() ? "" : ", ") + *name;
    }
    const std::size_t count = arr ? arr->size() : 0;
    if (!target && std::all_of(selector.begin(), selector.end(),
                               [](char c) { return c >= '0' && c <= '9'; })) {
      const std::size_t index = selector.size() < 10 ? std::stoul(selector) : count;
      if (index >= count)
        throw bad("index " + cut(selector, 40) + " is out of range: the scene has " + std::to_string(count) +
                  " [[" + section + "]] entries");
      target = arr->get(index)->as_table();
      if (!target) throw bad("[[" + section + "]] #" + selector + " is not a table");
    }
    if (!target)
      throw bad("no [[" + section + "]] entry named " + quote_cut(selector, 80) +
                (names.empty() ? std::string(" (there are none)") : " (entries: " + cut(names, 300) + ")"));
  } else {
    throw bad("unknown section " + quote_cut(section, 80) + "; valid sections: " + valid_sections());
  }

  const std::string value = trim(std::string_view(text).substr(eq + 1));
  if (nesting_too_deep("v = " + value)) throw bad("the value is too deeply nested: " + nesting_rule());
  if (auto* old = target->get(key)) ctx.unmark(*old);
  bool parsed = false;
  if (!value.empty()) {
    try {
      toml::table t = toml::parse("v = " + value);
      if (t.size() == 1 && t.contains("v")) {
        std::move(*t.get("v")).visit([&](auto&& v) {
          target->insert_or_assign(key, std::move(v));
        });
        parsed = true;
      }
    } catch (const toml::parse_error&) {
    }
  }
  if (!parsed) target->insert_or_assign(key, value);
  ctx.mark(*target->get(key), text);
}

void apply_numerics_preset(const Entry& e, toml::table& root, Context& ctx, NumericsSpec& out) {
  e.check_keys();
  const auto name = e.choice(kNumericsSection["preset"]);
  if (!name) return;
  out.preset = *name;
  const NumericsPreset& p = *find_numerics_preset(*name);
  // `unless`: a key whose presence makes the knob moot (an explicit run.dt: the scene chose
  // its step).
  auto fill = [&](const Section& section, const Key& key, const auto& value, const std::string& shown,
                  const Key* unless = nullptr) {
    auto* node = root.get(section.name);
    auto* t = node ? node->as_table() : nullptr;
    if (!t) return;
    const std::string full = std::string(section.name) + "." + std::string(key.name);
    if (t->contains(key.name) || (unless && t->contains(unless->name))) {
      out.kept.push_back(full);
      return;
    }
    t->insert(key.name, value);
    ctx.mark(*t->get(key.name), "numerics.preset = \"" + *name + "\" sets " + full + " = " + shown);
    out.set.push_back(full + " = " + shown);
  };
  if (!root.contains(kRunSection.name)) root.insert(kRunSection.name, toml::table{});
  const Key& dt = kRunSection["dt"];
  if (p.dt_safety > 0)
    fill(kRunSection, kRunSection["dt_safety"], p.dt_safety, format_number(p.dt_safety), &dt);
  // The flag first: once the preset's dt is in, it would count as the scene's own.
  if (p.allow_unstable_dt) fill(kRunSection, kRunSection["allow_unstable_dt"], true, "true", &dt);
  if (p.dt > 0) fill(kRunSection, dt, p.dt, format_number(p.dt) + " s");
  if (p.particle_element > 0)
    fill(kFaultSection, kFaultSection["particle_element"], p.particle_element,
         format_number(p.particle_element * 1e3) + " mm");
  if (p.plate_element_teeth > 0)
    fill(kFaultSection, kFaultSection["plate_element_teeth"], p.plate_element_teeth,
         format_number(p.plate_element_teeth * 1e3) + " mm");
  if (!p.particle_mesh.empty()) {
    std::string shown = "\"";
    shown.append(p.particle_mesh).push_back('"');
    fill(kFaultSection, kFaultSection["particle_mesh"], std::string(p.particle_mesh), shown);
  }
}

}  // namespace gouge
