// SPDX-License-Identifier: GPL-3.0-or-later
// The scene key tables as Markdown: the generated key tables of scenarios/README.md.
#pragma once
#include <string>

#include "engine/scene/scene_keys.hpp"

namespace gouge {

// One section's keys as a Markdown table: key (* required), kind, range or values, default,
// description.
std::string keys_markdown(const Section& section);

// Every section's table, each between its README markers (what `gouge keys --markdown` prints).
std::string keys_markdown();

// `readme` with the text between each section's markers
//   <!-- BEGIN generated keys [run] ... -->  ...  <!-- END generated keys [run] -->
// replaced by that section's table. Throws InputError unless every section has exactly one
// such block.
std::string with_key_tables(std::string readme);

}  // namespace gouge
