// SPDX-License-Identifier: GPL-3.0-or-later
// Quantity strings to SI values: a number, then a product of units with optional exponents.
#include "engine/scene/units.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/input_file.hpp"

namespace gouge {
namespace {

struct Unit {
  std::string_view name;
  double factor;  // SI value of one unit
  Dimension dim;
};

constexpr Dimension kForce{1, 1, -2};
constexpr Dimension kEnergy{1, 2, -2};
constexpr Dimension kPower{1, 2, -3};

constexpr Unit kUnits[] = {
    {"m", 1.0, kLength},
    {"cm", 1e-2, kLength},
    {"mm", 1e-3, kLength},
    {"um", 1e-6, kLength},
    {"km", 1e3, kLength},
    {"s", 1.0, kTime},
    {"ms", 1e-3, kTime},
    {"us", 1e-6, kTime},
    {"ns", 1e-9, kTime},
    {"min", 60.0, kTime},
    {"h", 3600.0, kTime},
    {"kg", 1.0, kMass},
    {"g", 1e-3, kMass},
    {"N", 1.0, kForce},
    {"kN", 1e3, kForce},
    {"MN", 1e6, kForce},
    {"Pa", 1.0, kPressure},
    {"kPa", 1e3, kPressure},
    {"MPa", 1e6, kPressure},
    {"GPa", 1e9, kPressure},
    {"J", 1.0, kEnergy},
    {"kJ", 1e3, kEnergy},
    {"W", 1.0, kPower},
    {"Hz", 1.0, kAngularVelocity},
    {"kHz", 1e3, kAngularVelocity},
    {"rad", 1.0, kDimensionless},
    {"deg", std::numbers::pi / 180.0, kDimensionless},
    {"%", 0.01, kDimensionless},
    {"1", 1.0, kDimensionless},  // "1/s"
};

std::string unit_names() {
  std::string out;
  for (const Unit& u : kUnits) {
    if (u.name == "1") continue;
    if (!out.empty()) out += ' ';
    out += u.name;
  }
  return out;
}

[[noreturn]] void fail(std::string_view text, const std::string& what,
                       const std::string& detail = "") {
  throw InputError(clipped(what) + " in \"" + clipped(text) + "\"" + detail);
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

}  // namespace

std::string to_string(Dimension d) {
  std::string out;
  auto add = [&](const char* name, int e) {
    if (e == 0) return;
    if (!out.empty()) out += ' ';
    out += name;
    if (e != 1) out += '^' + std::to_string(e);
  };
  add("kg", d.kg);
  add("m", d.m);
  add("s", d.s);
  return out.empty() ? "1" : out;
}

namespace {

struct Named {
  Dimension dim;
  const char* article;
  const char* name;
  const char* example;
};
constexpr Named kNamed[] = {
    {kDimensionless, "a", "dimensionless number", "0.4"},
    {kLength, "a", "length", "\"2 mm\""},
    {kTime, "a", "time", "\"1e-4 ms\""},
    {kMass, "a", "mass", "\"2 kg\""},
    {kVelocity, "a", "velocity", "\"0.5 m/s\""},
    {kAcceleration, "an", "acceleration", "\"9.81 m/s^2\""},
    {kPressure, "a", "pressure", "\"2.5 MPa\""},
    {kDensity, "a", "density", "\"1150 kg/m^3\""},
    {kAngularVelocity, "an", "angular velocity", "\"10 rad/s\""},
    {kForcePerLength, "a", "force per length", "\"1.5e3 N/m\""},
    {kPressurePerLength, "a", "pressure per length", "\"4 GPa/mm\""},
};

const Named* named(Dimension d) {
  for (const Named& n : kNamed)
    if (n.dim == d) return &n;
  return nullptr;
}

}  // namespace

std::string dimension_name(Dimension d) {
  const Named* n = named(d);
  return n ? n->name : "quantity of dimension " + to_string(d);
}

std::string describe(Dimension d) {
  if (const Named* n = named(d))
    return std::string(n->article) + " " + n->name + " (" + to_string(d) + ", e.g. " + n->example +
           ")";
  return "a quantity of dimension " + to_string(d);
}

Quantity parse_quantity(std::string_view text) {
  if (text.size() > kMaxQuantityLength)
    fail(text, "quantity string too long",
         ": " + std::to_string(text.size()) + " characters, at most " +
             std::to_string(kMaxQuantityLength));
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n && is_space(text[i])) ++i;
  if (i == n) fail(text, "empty quantity");
  if (text[i] == '+') ++i;
  double number = 0.0;
  const auto [end, ec] = std::from_chars(text.data() + i, text.data() + n, number);
  if (ec != std::errc() || !std::isfinite(number))
    fail(text, "expected a finite number at '" + std::string(text.substr(i)) + "'");
  i = static_cast<std::size_t>(end - text.data());

  Dimension dim;
  double num = 1.0, den = 1.0;
  bool denominator = false, want_factor = false;
  std::string_view last_op;
  while (true) {
    while (i < n && is_space(text[i])) ++i;
    if (i == n) break;
    if (text[i] == '/' || text[i] == '*') {
      if (want_factor) fail(text, "expected a unit after '" + std::string(last_op) + "'");
      last_op = text.substr(i, 1);
      denominator = denominator || text[i] == '/';
      want_factor = true;
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && !is_space(text[j]) && text[j] != '*' && text[j] != '/' && text[j] != '^') ++j;
    const std::string_view name = text.substr(i, j - i);
    if (name.empty()) fail(text, "expected a unit before '^'");
    const Unit* unit = nullptr;
    for (const Unit& u : kUnits)
      if (u.name == name) unit = &u;
    if (!unit)
      fail(text, "unknown unit '" + std::string(name) + "'",
           " (known units: " + unit_names() + ")");
    int exponent = 1;
    if (j < n && text[j] == '^') {
      std::size_t k = j + 1;
      if (k < n && text[k] == '+') ++k;
      const auto [e_end, e_ec] = std::from_chars(text.data() + k, text.data() + n, exponent);
      const std::size_t stop = static_cast<std::size_t>(e_end - text.data());
      std::size_t tok_end = j + 1;
      while (tok_end < n && !is_space(text[tok_end]) && text[tok_end] != '*' &&
             text[tok_end] != '/')
        ++tok_end;
      if (e_ec == std::errc::result_out_of_range && stop == tok_end) exponent = kMaxExponent + 1;
      else if (e_ec != std::errc() || stop != tok_end)
        fail(text, "bad exponent in '" + std::string(text.substr(i, tok_end - i)) +
                       "' (expected an integer, e.g. m^-3)");
      j = stop;
      if (std::abs(exponent) > kMaxExponent)
        fail(text, "exponent out of range in '" + std::string(text.substr(i, tok_end - i)) + "'",
             " (each exponent and each base unit's summed exponent must satisfy |e| <= " +
                 std::to_string(kMaxExponent) + ")");
    }
    if (denominator) exponent = -exponent;
    dim.kg += unit->dim.kg * exponent;
    dim.m += unit->dim.m * exponent;
    dim.s += unit->dim.s * exponent;
    if (std::abs(dim.kg) > kMaxExponent || std::abs(dim.m) > kMaxExponent ||
        std::abs(dim.s) > kMaxExponent)
      fail(text, "summed exponent out of range (" + to_string(dim) + " after '" +
                     std::string(text.substr(i, j - i)) + "')",
           " (each exponent and each base unit's summed exponent must satisfy |e| <= " +
               std::to_string(kMaxExponent) + ")");
    for (int k = 0; k < std::abs(exponent); ++k) (exponent > 0 ? num : den) *= unit->factor;
    want_factor = false;
    i = j;
  }
  if (want_factor) fail(text, "expected a unit after '" + std::string(last_op) + "'");
  return Quantity{number * (num / den), dim};
}

double value_as(const toml::node& node, Dimension expected, std::string_view where) {
  const std::string at(where);
  double v = 0.0;
  if (const auto* i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    v = f->get();
  } else if (const auto* s = node.as_string()) {
    Quantity q;
    try {
      q = parse_quantity(s->get());
    } catch (const InputError& e) {
      throw InputError(at + ": " + e.what() + "; " + describe(expected) + " is expected");
    }
    if (q.dim != expected) {
      std::string msg = at + ": \"" + clipped(s->get()) + "\" has dimension " + to_string(q.dim) + " but " +
                        describe(expected) + " is expected";
      if (q.dim == kDimensionless)
        msg += " (a plain number is SI: write it without quotes, or give units)";
      throw InputError(msg);
    }
    v = q.value;
  } else {
    throw InputError(at + ": expected " + describe(expected) + ", got " + describe_node(node));
  }
  if (!std::isfinite(v)) throw InputError(at + ": " + format_number(v) + " is not a finite number");
  return v;
}

std::string format_number(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

std::string describe_node(const toml::node& node) {
  std::ostringstream os;
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      os << "array " << *node.as_array();
      break;
    case toml::node_type::string:
      os << "string \"" << node.as_string()->get() << '"';
      break;
    case toml::node_type::integer:
      os << "integer " << node.as_integer()->get();
      break;
    case toml::node_type::floating_point:
      os << "number " << format_number(node.as_floating_point()->get());
      break;
    case toml::node_type::boolean:
      os << "boolean " << (node.as_boolean()->get() ? "true" : "false");
      break;
    case toml::node_type::date:
      os << "date " << *node.as_date();
      break;
    case toml::node_type::time:
      os << "time " << *node.as_time();
      break;
    case toml::node_type::date_time:
      os << "date-time " << *node.as_date_time();
      break;
    default:
      os << "nothing";
      break;
  }
  return clipped(os.str());
}

std::string clipped(std::string_view text, std::size_t max) { return cut(text, max); }

}  // namespace gouge
