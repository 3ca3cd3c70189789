// SPDX-License-Identifier: GPL-3.0-or-later
// Typed, checked reads of one scene section's keys: types, units, ranges and choices.
#pragma once
#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene/scene_keys.hpp"

namespace gouge {

using Keys = std::vector<std::string_view>;

std::string join(const Keys& names, std::string_view sep = ", ");
std::string quoted_list(std::span<const std::string_view> values);
std::string trim(std::string_view s);

// The scene file being read and the TOML nodes that overrides (or a preset) put in its tree.
struct Context {
  std::string file;           // the path as given, for messages
  std::filesystem::path dir;  // directory relative paths are resolved against
  std::map<const toml::node*, std::string> override_of;  // nodes an override put in the tree

  // "scene.toml:12", "scene.toml: override 'run.steps=5'", or "scene.toml" when unknown.
  std::string at(const toml::node& n) const;
  void mark(const toml::node& n, const std::string& override_text);
  void unmark(const toml::node& n);
};

// One section table ([run]) or array entry ([[material]] #0) with typed, checked accessors.
// Each accessor takes a key of the entry's section table (scene_keys.hpp) of the kind it reads.
class Entry {
 public:
  Entry(const Context& ctx, const toml::table& table, const Section& section, std::string label,
        std::string prefix)
      : ctx_(ctx),
        table_(table),
        section_(section),
        label_(std::move(label)),
        prefix_(std::move(prefix)) {}

  const Section& section() const { return section_; }
  const std::string& label() const { return label_; }
  int line() const { return static_cast<int>(table_.source().begin.line); }
  std::string at() const { return ctx_.at(table_); }
  void rename(std::string label, std::string prefix) {
    label_ = std::move(label);
    prefix_ = std::move(prefix);
  }

  // Keys not in the section's table are errors listing the table.
  void check_keys() const;

  const toml::node* find(const Key& key) const;
  bool has(const Key& key) const { return find(key) != nullptr; }

  std::string where(const Key& key) const;
  std::string where(const toml::node& n, std::string_view key) const {
    return ctx_.at(n) + ": key '" + prefix_ + "." + std::string(key) + "'";
  }

  [[noreturn]] void missing(const Key& key) const;
  const toml::node& required(const Key& key) const;

  // Throws unless `ok`: "<where>: <value> is out of range: <requirement>".
  void check(bool ok, const Key& key, const std::string& requirement) const;

  std::optional<double> quantity(const Key& key) const;
  double quantity(const Key& key, double fallback) const {
    return quantity(key).value_or(fallback);
  }
  double required_quantity(const Key& key) const;

  std::optional<std::string> string(const Key& key) const;
  std::string required_string(const Key& key) const;
  // One of the key's choices, else an error listing them.
  std::optional<std::string> choice(const Key& key) const;

  std::optional<bool> boolean(const Key& key) const;
  // An integer; a float with an integral value (1e3) is accepted.
  std::optional<std::int64_t> integer(const Key& key) const;

  // [x, y], each of the key's dimension.
  std::optional<std::array<double, 2>> pair(const Key& key) const;
  std::array<double, 2> required_pair(const Key& key) const;
  // A required ["a", "b"] pair of names.
  std::array<std::string, 2> names(const Key& key) const;

 private:
  // The key, checked to be of this section and of `kind` (a reader's slip, not the scene's).
  std::string_view use(const Key& key, Kind kind) const;
  const toml::node* find(std::string_view key) const { return table_.get(key); }
  std::optional<std::string> read_string(std::string_view key) const;

  const Context& ctx_;
  const toml::table& table_;
  const Section& section_;
  std::string label_;   // "[run]", "[[material]] 'rubber'", "[[constraint]] #0"
  std::string prefix_;  // "run", "material.rubber", "constraint.0"
};

// The entries of an array-of-tables section, each checked to be a table.
std::vector<Entry> entries(const Context& ctx, const toml::table& root, const Section& section);

// Reads the required, unique `name` key, checks it is a name (is_name) and relabels the entry
// with it.
std::string entry_name(Entry& e, const Key& name_key, std::map<std::string, int>& seen);

// Names of materials, bodies, groups, probes, sensor rows, interfaces and stages become HDF5
// group and dataset names (/probes/NAME/x), /meta attribute names and message text: 1 to
// kMaxNameLength characters, each a letter, digit, '_' or '-' (so no '/', '.', '..', NUL,
// control character or space can make a nested group or a path).
inline constexpr std::size_t kMaxNameLength = 64;
inline constexpr std::string_view kNameRule =
    "1 to 64 characters, each a letter (A-Z, a-z), digit (0-9), '_' or '-'";
bool is_name(std::string_view s);
// Throws unless `name` (the value of `key` in `e`) is a name: "<where>: 'x/y' is not a valid
// name: names are 1 to 64 characters, ...".
void check_name(const Entry& e, const Key& key, std::string_view name);

// The deepest nesting a scene may have. Each [table] header part, dotted key part, array and
// inline table counts one level: `[[sensors]] points = [[0, 1]]` is 4 deep, the deepest any
// scene of scenarios/ or the tests reaches is 4; toml++ parses nesting recursively and a few
// thousand levels overflow its stack.
inline constexpr int kMaxNesting = 32;
// The line (from 1) at which `text` first nests deeper than `max`, or 0 when it does not: a
// linear scan before toml++ parses the text that skips comments and every kind of string.
std::size_t nesting_too_deep(std::string_view text, int max = kMaxNesting);
// "... nests deeper than 32 levels ..." for messages.
std::string nesting_rule();

}  // namespace gouge
