// SPDX-License-Identifier: GPL-3.0-or-later
// Physical quantities in scene files: "2.5 MPa", "1150 kg/m^3", "5e-4 mm/ms" parsed to SI values
// with their dimension, and the checked read of a TOML value of an expected dimension.
#pragma once
#include <toml++/toml.h>

#include <cstddef>
#include <string>
#include <string_view>

namespace gouge {

// Exponents of the SI base units the engine needs; angles are dimensionless.
struct Dimension {
  int kg = 0, m = 0, s = 0;
  friend constexpr bool operator==(const Dimension&, const Dimension&) = default;
};

struct Quantity {
  double value = 0.0;  // SI
  Dimension dim;
};

inline constexpr Dimension kDimensionless{0, 0, 0};
inline constexpr Dimension kLength{0, 1, 0};
inline constexpr Dimension kTime{0, 0, 1};
inline constexpr Dimension kMass{1, 0, 0};
inline constexpr Dimension kVelocity{0, 1, -1};
inline constexpr Dimension kAcceleration{0, 1, -2};
inline constexpr Dimension kPressure{1, -1, -2};  // also stress, traction
inline constexpr Dimension kDensity{1, -3, 0};
inline constexpr Dimension kAngularVelocity{0, 0, -1};  // also frequency
inline constexpr Dimension kForcePerLength{1, 0, -2};
inline constexpr Dimension kPressurePerLength{1, -2, -2};  // also a stiffness per area

// "kg m^-1 s^-2"; "1" for a dimensionless quantity.
std::string to_string(Dimension d);

// What a value of this dimension is, for messages: `a pressure (kg m^-1 s^-2, e.g. "2.5 MPa")`;
// and its name alone: "pressure".
std::string describe(Dimension d);
std::string dimension_name(Dimension d);

// Parses "NUMBER [UNITS]". The number is a decimal or scientific literal, optionally directly
// followed by the units ("5MPa"). UNITS is a product of factors separated by '*' or spaces, each
// a unit name, "1" or '%', optionally with an integer exponent "^N" (N may be negative). Every
// factor after the first '/' is in the denominator: "kg/m/s^2" = "kg/m s^2" = kg m^-1 s^-2.
// Units: m cm mm um km, s ms us ns min h, kg g, N kN MN, Pa kPa MPa GPa, J kJ, W, Hz kHz,
// rad, deg (pi/180), % (0.01). No units: dimensionless. Throws InputError naming the bad token.
// Bounds (a hostile string must neither wrap the exponents around nor take long): at most
// kMaxQuantityLength characters, each exponent and the summed exponent of each base unit
// within +-kMaxExponent (a pressure is kg m^-1 s^-2).
inline constexpr std::size_t kMaxQuantityLength = 64;
inline constexpr int kMaxExponent = 12;
Quantity parse_quantity(std::string_view text);

// A TOML number (taken as SI as is) or quantity string of dimension `expected`, as an SI value.
// `where` prefixes messages, e.g. "scene.toml:12: key 'material.rubber.young'". Throws
// InputError for other types, unparseable strings, other dimensions and non-finite values.
double value_as(const toml::node& node, Dimension expected, std::string_view where);

// Message helpers: the shortest decimal that reads back as `v` ("0.5", "2.5e+06"), and a TOML
// value as its type and text (`string "2.5 m"`, `boolean true`, `array [ 1, 2 ]`, `a table`).
std::string format_number(double v);
std::string describe_node(const toml::node& node);
// `text` for a message: as it is up to `max` characters, else its start and how long it is, so
// an enormous value in a hostile scene does not make an enormous message.
std::string clipped(std::string_view text, std::size_t max = 120);

}  // namespace gouge
