// SPDX-License-Identifier: GPL-3.0-or-later
// Typed, checked reads of one scene section's keys: types, units, ranges and choices.
#include "engine/scene/toml_entry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "engine/errors.hpp"
#include "engine/scene/units.hpp"

namespace gouge {
namespace {

// A value as written, for range messages: "-5 kg/m^3" (quoted), 0.5, [ 1, 2 ].
std::string value_text(const toml::node& n) {
  if (const auto* s = n.as_string()) {
    std::string out = "\"";  // (not "\"" + ...: GCC 12 warns, -Wrestrict, a false positive)
    out += clipped(s->get());
    return out += '"';
  }
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) return format_number(f->get());
  if (const auto* a = n.as_array()) {
    std::ostringstream os;
    os << *a;
    return clipped(os.str());
  }
  return describe_node(n);
}

}  // namespace

std::string join(const Keys& names, std::string_view sep) {
  std::string out;
  for (std::string_view n : names) out += (out.empty() ? "" : std::string(sep)) + std::string(n);
  return out;
}

std::string quoted_list(std::span<const std::string_view> values) {
  std::string out;
  for (std::string_view v : values) out += (out.empty() ? "\"" : ", \"") + std::string(v) + "\"";
  return out;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  return std::string(s.substr(b, s.find_last_not_of(" \t") - b + 1));
}

std::string Context::at(const toml::node& n) const {
  if (auto it = override_of.find(&n); it != override_of.end())
    return file + ": override '" + it->second + "'";
  const auto line = n.source().begin.line;
  return line ? file + ":" + std::to_string(line) : file;
}

void Context::mark(const toml::node& n, const std::string& override_text) {
  override_of[&n] = override_text;
  if (const auto* t = n.as_table())
    for (auto&& [k, v] : *t) mark(v, override_text);
  if (const auto* a = n.as_array())
    for (const toml::node& v : *a) mark(v, override_text);
}

void Context::unmark(const toml::node& n) {
  override_of.erase(&n);
  if (const auto* t = n.as_table())
    for (auto&& [k, v] : *t) unmark(v);
  if (const auto* a = n.as_array())
    for (const toml::node& v : *a) unmark(v);
}

std::string_view Entry::use(const Key& key, Kind kind) const {
  if (!section_.contains(key) || key.type.kind != kind)
    throw std::logic_error("the reader of " + section_.label() + " reads key '" +
                           std::string(key.name) + "' not as its table says");
  return key.name;
}

void Entry::check_keys() const {
  Keys valid;
  for (const Key& k : section_.keys) valid.push_back(k.name);
  for (auto&& [k, v] : table_)
    if (std::find(valid.begin(), valid.end(), k.str()) == valid.end())
      throw InputError(ctx_.at(v) + ": unknown key '" + clipped(k.str()) + "' in " +
                       section_.label() + "; valid keys: " + join(valid));
}

const toml::node* Entry::find(const Key& key) const {
  if (!section_.contains(key))
    throw std::logic_error("key '" + std::string(key.name) + "' is not in " + section_.label());
  return find(key.name);
}

std::string Entry::where(const Key& key) const {
  return where(has(key) ? *find(key) : table_, key.name);
}

void Entry::missing(const Key& key) const {
  throw InputError(at() + ": " + label_ + " is missing required key '" + std::string(key.name) +
                   "'");
}

const toml::node& Entry::required(const Key& key) const {
  if (const auto* n = find(key)) return *n;
  missing(key);
}

void Entry::check(bool ok, const Key& key, const std::string& requirement) const {
  if (ok) return;
  const auto* n = find(key);
  throw InputError(where(n ? *n : table_, key.name) + ": " + (n ? value_text(*n) : "the default") +
                   " is out of range: " + requirement);
}

std::optional<double> Entry::quantity(const Key& key) const {
  const auto name = use(key, Kind::Quantity);
  const auto* n = find(name);
  if (!n) return std::nullopt;
  return value_as(*n, key.type.dim, where(*n, name));
}

double Entry::required_quantity(const Key& key) const {
  const auto name = use(key, Kind::Quantity);
  return value_as(required(key), key.type.dim, where(required(key), name));
}

std::optional<std::string> Entry::read_string(std::string_view key) const {
  const auto* n = find(key);
  if (!n) return std::nullopt;
  if (const auto* s = n->as_string()) return s->get();
  throw InputError(where(*n, key) + ": expected a string, got " + describe_node(*n));
}

std::optional<std::string> Entry::string(const Key& key) const {
  return read_string(use(key, Kind::String));
}

std::string Entry::required_string(const Key& key) const {
  required(key);
  std::string s = *string(key);
  if (s.empty()) throw InputError(where(key) + ": must not be empty");
  return s;
}

std::optional<std::string> Entry::choice(const Key& key) const {
  auto s = read_string(use(key, Kind::Choice));
  if (s && std::find(key.choices.begin(), key.choices.end(), *s) == key.choices.end())
    throw InputError(where(key) + ": \"" + *s +
                     "\" is not allowed; allowed values: " + quoted_list(key.choices));
  return s;
}

std::optional<bool> Entry::boolean(const Key& key) const {
  const auto name = use(key, Kind::Bool);
  const auto* n = find(name);
  if (!n) return std::nullopt;
  if (const auto* b = n->as_boolean()) return b->get();
  throw InputError(where(*n, name) + ": expected true or false, got " + describe_node(*n));
}

std::optional<std::int64_t> Entry::integer(const Key& key) const {
  const auto name = use(key, Kind::Integer);
  const auto* n = find(name);
  if (!n) return std::nullopt;
  if (const auto* i = n->as_integer()) return i->get();
  if (const auto* f = n->as_floating_point()) {
    const double v = f->get();
    if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9.0e15)
      return static_cast<std::int64_t>(v);
  }
  throw InputError(where(*n, name) + ": expected an integer, got " + describe_node(*n));
}

std::optional<std::array<double, 2>> Entry::pair(const Key& key) const {
  const auto name = use(key, Kind::Pair);
  const auto* n = find(name);
  if (!n) return std::nullopt;
  const auto* a = n->as_array();
  if (!a || a->size() != 2)
    throw InputError(where(*n, name) + ": expected an array [x, y] of 2 values, each " +
                     describe(key.type.dim) + ", got " + describe_node(*n));
  std::array<double, 2> out{};
  for (std::size_t i = 0; i < 2; ++i)
    out[i] = value_as(*a->get(i), key.type.dim,
                      where(*n, std::string(name) + "[" + std::to_string(i) + "]"));
  return out;
}

std::array<double, 2> Entry::required_pair(const Key& key) const {
  required(key);
  return *pair(key);
}

std::array<std::string, 2> Entry::names(const Key& key) const {
  use(key, Kind::NamePair);
  const auto* arr = required(key).as_array();
  if (!arr || arr->size() != 2 || !arr->get(0)->is_string() || !arr->get(1)->is_string())
    throw InputError(where(key) + ": must be two names, e.g. [\"particle\", \"plate\"]");
  return {arr->get(0)->as_string()->get(), arr->get(1)->as_string()->get()};
}

std::vector<Entry> entries(const Context& ctx, const toml::table& root, const Section& section) {
  std::vector<Entry> out;
  const auto* n = root.get(section.name);
  if (!n) return out;
  const std::string s(section.name);
  const auto* a = n->as_array();
  if (!a)
    throw InputError(ctx.at(*n) + ": '" + s + "' must be an array of tables: write [[" + s +
                     "]] for each entry");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* t = a->get(i)->as_table();
    if (!t)
      throw InputError(ctx.at(*a->get(i)) + ": '" + s + "' must be an array of tables: write [[" +
                       s + "]] for each entry");
    out.emplace_back(ctx, *t, section, "[[" + s + "]] #" + std::to_string(i),
                     s + "." + std::to_string(i));
  }
  return out;
}

std::string entry_name(Entry& e, const Key& name_key, std::map<std::string, int>& seen) {
  std::string name = e.required_string(name_key);
  const std::string section(e.section().name);
  if (auto [it, fresh] = seen.emplace(name, e.line()); !fresh)
    throw InputError(e.where(name_key) + ": duplicate " + section + " name '" + name +
                     "' (first defined at line " + std::to_string(it->second) + ")");
  e.rename("[[" + section + "]] '" + name + "'", section + "." + name);
  return name;
}

}  // namespace gouge
