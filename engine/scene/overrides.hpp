// SPDX-License-Identifier: GPL-3.0-or-later
// Edits of the scene TOML tree before its sections are read: --set overrides, [numerics] preset.
#pragma once
#include <toml++/toml.h>

#include <string>

#include "engine/scene/scene_spec.hpp"
#include "engine/scene/toml_entry.hpp"

namespace gouge {

// Applies one "section.key=value" or "section.NAME-or-INDEX.key=value" (a [[section]] entry by
// its name or 0-based index) to the TOML tree, marking what it put there for messages. VALUE is
// TOML, or a string when it is not valid TOML.
void apply_override(toml::table& root, const std::string& text, Context& ctx);

// [numerics] preset: puts the preset's knobs into the TOML tree where the scene (with its
// overrides) has none, before the sections are read, so they are checked like any value and
// messages about them name the preset.
void apply_numerics_preset(const Entry& e, toml::table& root, Context& ctx, NumericsSpec& out);

}  // namespace gouge
