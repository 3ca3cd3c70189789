// SPDX-License-Identifier: GPL-3.0-or-later
// The scene key tables as Markdown, and the README's generated key tables rewritten from them.
#include "engine/scene/key_docs.hpp"

#include <algorithm>

#include "engine/errors.hpp"

namespace gouge {
namespace {

constexpr std::string_view kBegin = "<!-- BEGIN generated keys ";

std::string begin_marker(const Section& s) {
  return std::string(kBegin) + s.label() +
         " (gouge keys --markdown; edit engine/scene/scene_keys.hpp) -->";
}
std::string end_marker(const Section& s) { return "<!-- END generated keys " + s.label() + " -->"; }

// "a length": describe() without the units and the example.
std::string a_dimension(Dimension d) {
  const std::string s = describe(d);
  return s.substr(0, s.find(" ("));
}

std::string kind_text(const Key& k) {
  switch (k.type.kind) {
    case Kind::Quantity:
      return dimension_name(k.type.dim);
    case Kind::Pair:
      return "`[x, y]`, each " + a_dimension(k.type.dim);
    case Kind::Integer:
      return "integer";
    case Kind::Bool:
      return "bool";
    case Kind::String:
    case Kind::Choice:
      return "string";
    case Kind::NamePair:
      return "`[\"a\", \"b\"]`, names";
    case Kind::Points:
      return "`[[x, y], ...]`, each " + a_dimension(k.type.dim);
    case Kind::Scale:
      return "number or length";
  }
  return {};
}

std::string range_text(const Key& k) {
  if (k.choices.empty()) return std::string(k.range);
  std::string out;
  for (std::string_view c : k.choices)
    out += (out.empty() ? "`\"" : ", `\"") + std::string(c) + "\"`";
  return out;
}

std::string about_text(const Key& k) {
  std::string shapes;
  for (std::size_t b = 0; b < k.shapes.size();) {
    const auto end = std::min(k.shapes.find(' ', b), k.shapes.size());
    shapes += (shapes.empty() ? "" : " and ") + std::string(k.shapes.substr(b, end - b));
    b = end + 1;
  }
  return (shapes.empty() ? "" : shapes + ": ") + std::string(k.about);
}

// A table cell: '|' escaped.
std::string cell(std::string text) {
  for (std::size_t i = text.find('|'); i != std::string::npos; i = text.find('|', i + 2))
    text.replace(i, 1, "\\|");
  return text;
}

}  // namespace

std::string keys_markdown(const Section& section) {
  std::string out =
      "| key | kind | range or values | default | description |\n|---|---|---|---|---|\n";
  for (const Key& k : section.keys)
    out += "| `" + std::string(k.name) + "`" + (k.required() ? "*" : "") + " | " +
           cell(kind_text(k)) + " | " + cell(range_text(k)) + " | " +
           cell(k.required() ? "(required)" : std::string(k.fallback)) + " | " +
           cell(about_text(k)) + " |\n";
  return out;
}

std::string keys_markdown() {
  std::string out;
  for (const Section* s : kSections)
    out += begin_marker(*s) + "\n" + keys_markdown(*s) + end_marker(*s) + "\n\n";
  return out;
}

std::string with_key_tables(std::string readme) {
  std::size_t blocks = 0;
  for (auto at = readme.find(kBegin); at != std::string::npos; at = readme.find(kBegin, at + 1))
    ++blocks;
  if (blocks != std::size(kSections))
    throw InputError("the text has " + std::to_string(blocks) + " generated key tables; expected " +
                     std::to_string(std::size(kSections)) + ", one per section");
  for (const Section* s : kSections) {
    const std::string begin = begin_marker(*s), end = end_marker(*s);
    auto b = readme.find(begin);
    if (b == std::string::npos)
      throw InputError("no generated key table for " + s->label() + " (a line '" + begin + "')");
    b += begin.size();
    const auto e = readme.find(end, b);
    if (e == std::string::npos)
      throw InputError("the generated key table for " + s->label() + " has no end line '" + end +
                       "'");
    std::string table = "\n";  // (not "\n" + ...: GCC 12 warns, -Wrestrict, a false positive)
    table += keys_markdown(*s);
    readme.replace(b, e - b, table);
  }
  return readme;
}

}  // namespace gouge
