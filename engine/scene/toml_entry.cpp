// SPDX-License-Identifier: GPL-3.0-or-later
// Typed, checked reads of one scene section's keys: types, units, ranges and choices.
#include "engine/scene/toml_entry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "engine/errors.hpp"
#include "engine/input_file.hpp"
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
    return file + ": override " + quote_cut(it->second);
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
    throw InputError(where(key) + ": \"" + clipped(*s) +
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

bool is_name(std::string_view s) {
  if (s.empty() || s.size() > kMaxNameLength) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-';
  });
}

void check_name(const Entry& e, const Key& key, std::string_view name) {
  if (is_name(name)) return;
  // Control characters (a NUL, a newline) shown as \xNN, so that the message stays one line.
  std::string shown;
  for (char c : name.substr(0, 80)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      shown += "\\x";
      shown += kHex[u >> 4];
      shown += kHex[u & 15];
    } else {
      shown += c;
    }
  }
  if (name.size() > 80) shown += "... (" + std::to_string(name.size()) + " characters)";
  throw InputError(e.where(key) + ": \"" + shown + "\" is not a valid name: names are " +
                   std::string(kNameRule) +
                   " (they become HDF5 group and dataset names such as /probes/NAME)");
}

std::string nesting_rule() {
  return "scenes may nest at most " + std::to_string(kMaxNesting) +
         " levels (each [table] header part, dotted key part, array and inline table is one "
         "level; a scene needs about 4)";
}

std::size_t nesting_too_deep(std::string_view t, int max) {
  // A container open in a value: its closing bracket and its own depth (its elements are one
  // deeper; an inline table's key of k dotted parts is k deeper).
  struct Frame {
    char close;
    int depth;
  };
  std::vector<Frame> stack;
  enum class Mode { LineStart, Key, Value, After };
  Mode mode = Mode::LineStart;
  std::size_t line = 1, i = 0;
  const std::size_t n = t.size();
  int table = 0;      // depth of the current [table] (its parts)
  int parts = 1;      // parts of the key being read
  int value = 0;      // depth of the value about to be read
  auto base = [&] { return stack.empty() ? table : stack.back().depth; };
  // Skips the string that starts at i (any of the four kinds), counting its newlines. A
  // single-line string ends at a newline too (toml++ stops there with an error).
  auto skip_string = [&] {
    const char q = t[i];
    const bool multi = i + 2 < n && t[i + 1] == q && t[i + 2] == q;
    i += multi ? 3 : 1;
    while (i < n) {
      const char c = t[i];
      if (c == '\\' && q == '"') {
        if (i + 1 < n && t[i + 1] == '\n') ++line;
        i += 2;
        continue;
      }
      if (c == '\n') {
        if (!multi) return;
        ++line;
      }
      if (c == q) {
        if (!multi) {
          ++i;
          return;
        }
        if (i + 2 < n && t[i + 1] == q && t[i + 2] == q) {
          i += 3;
          for (int extra = 0; extra < 2 && i < n && t[i] == q; ++extra) ++i;  // """a"""""
          return;
        }
      }
      ++i;
    }
  };
  while (i < n) {
    const char c = t[i];
    if (c == '\n') {
      ++line;
      ++i;
      if (stack.empty()) mode = Mode::LineStart;
      continue;
    }
    if (c == '#') {
      while (i < n && t[i] != '\n') ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      skip_string();
      if (mode == Mode::LineStart) mode = Mode::Key;
      if (mode == Mode::Value) mode = Mode::After;
      continue;
    }
    if (mode == Mode::LineStart && c == '[') {  // [a.b.c] or [[a.b.c]]
      ++i;
      if (i < n && t[i] == '[') ++i;
      table = 1;
      while (i < n && t[i] != ']' && t[i] != '\n') {
        if (t[i] == '"' || t[i] == '\'') {
          skip_string();
          continue;
        }
        if (t[i] == '.' && ++table > max) return line;
        ++i;
      }
      mode = Mode::After;
      continue;
    }
    if (c == '[' || c == '{') {
      const int depth = mode == Mode::Value ? value : base() + (mode == Mode::After ? 1 : parts);
      if (depth + 1 > max) return line;
      stack.push_back({c == '[' ? ']' : '}', depth});
      mode = c == '[' ? Mode::Value : Mode::Key;
      value = depth + 1;
      parts = 1;
      ++i;
      continue;
    }
    if (c == ']' || c == '}') {
      if (!stack.empty()) stack.pop_back();
      mode = Mode::After;
      ++i;
      continue;
    }
    if (c == ',' && !stack.empty()) {
      mode = stack.back().close == ']' ? Mode::Value : Mode::Key;
      value = stack.back().depth + 1;
      parts = 1;
      ++i;
      continue;
    }
    if (mode == Mode::LineStart || mode == Mode::Key) {
      mode = Mode::Key;
      if (c == '.' && base() + ++parts > max) return line;
      if (c == '=') {
        value = base() + parts;
        if (value > max) return line;
        mode = Mode::Value;
        parts = 1;
      }
    } else if (mode == Mode::Value) {
      mode = Mode::After;  // a number, boolean or date
    }
    ++i;
  }
  return 0;
}

std::string entry_name(Entry& e, const Key& name_key, std::map<std::string, int>& seen) {
  e.required(name_key);
  std::string name = *e.string(name_key);
  check_name(e, name_key, name);
  const std::string section(e.section().name);
  if (auto [it, fresh] = seen.emplace(name, e.line()); !fresh)
    throw InputError(e.where(name_key) + ": duplicate " + section + " name '" + name +
                     "' (first defined at line " + std::to_string(it->second) + ")");
  e.rename("[[" + section + "]] '" + name + "'", section + "." + name);
  return name;
}

}  // namespace gouge
