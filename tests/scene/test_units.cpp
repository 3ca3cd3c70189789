// SPDX-License-Identifier: GPL-3.0-or-later
// Quantity strings: values in SI, dimensions, error messages, and value_as on TOML nodes.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "engine/errors.hpp"
#include "engine/scene/units.hpp"

using namespace gouge;

namespace {

bool close(double a, double b, double rel = 1e-15) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

std::string error_of(std::string_view text) {
  try {
    parse_quantity(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

// value_as on the value of `v = <toml>`.
double value_of(const std::string& toml_value, Dimension dim) {
  const toml::table t = toml::parse("v = " + toml_value);
  return value_as(*t.get("v"), dim, "scene.toml:12: key 'material.young'");
}

std::string value_error(const std::string& toml_value, Dimension dim) {
  try {
    value_of(toml_value, dim);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_SUITE("scene") {
  TEST_CASE("quantities parse to SI values with their dimension") {
    struct Case {
      const char* text;
      double value;
      Dimension dim;
    };
    const Case cases[] = {
        {"2.5 MPa", 2.5e6, kPressure},
        {"1150 kg/m^3", 1150.0, kDensity},
        {"5e-4 mm/ms", 5e-4, kVelocity},
        {"1e-4 ms", 1e-7, kTime},
        {"9.81 m/s^2", 9.81, kAcceleration},
        {"-9.81 m/s^2", -9.81, kAcceleration},
        {"10 rad/s", 10.0, kAngularVelocity},
        {"30 deg", 30.0 * std::numbers::pi / 180.0, kDimensionless},
        {"2 mm", 2e-3, kLength},
        {"+2 mm", 2e-3, kLength},
        {"1.5e3 N/m", 1.5e3, kForcePerLength},
        {"0.4", 0.4, kDimensionless},
        {"3 1/s", 3.0, kAngularVelocity},
        {"1 Hz", 1.0, kAngularVelocity},
        {"2 kHz", 2e3, kAngularVelocity},
        {"40 %", 0.4, kDimensionless},
        {"40%", 0.4, kDimensionless},
        {"5MPa", 5e6, kPressure},
        {"1mm", 1e-3, kLength},
        {"3 N m", 3.0, Dimension{1, 2, -2}},
        {"2 kg*m/s^2", 2.0, Dimension{1, 1, -2}},
        {"7 kg/m/s^2", 7.0, kPressure},
        {"7 kg/m s^2", 7.0, kPressure},
        {"7 kg m^-1 s^-2", 7.0, kPressure},
        {"2 m^-3", 2.0, Dimension{0, -3, 0}},
        {"1 g/cm^3", 1000.0, kDensity},
        {"2 min", 120.0, kTime},
        {"1 h", 3600.0, kTime},
        {"3 us", 3e-6, kTime},
        {"4 ns", 4e-9, kTime},
        {"5 um", 5e-6, kLength},
        {"2 km", 2e3, kLength},
        {"3 cm", 3e-2, kLength},
        {"4 kN", 4e3, Dimension{1, 1, -2}},
        {"2 MN", 2e6, Dimension{1, 1, -2}},
        {"3 kPa", 3e3, kPressure},
        {"200 GPa", 2e11, kPressure},
        {"5 kJ", 5e3, Dimension{1, 2, -2}},
        {"6 W", 6.0, Dimension{1, 2, -3}},
        {"  12  kg  ", 12.0, kMass},
        {"1 m^+2", 1.0, Dimension{0, 2, 0}},
    };
    for (const Case& c : cases) {
      CAPTURE(c.text);
      const Quantity q = parse_quantity(c.text);
      CHECK(close(q.value, c.value, 1e-14));
      CHECK(q.dim == c.dim);
    }
    // Numerator and denominator scale factors cancel exactly.
    CHECK(parse_quantity("5e-4 mm/ms").value == 5e-4);
    CHECK(close(parse_quantity("2.5 MPa").value, 2.5e6));
    CHECK(parse_quantity("1150 kg/m^3").value == 1150.0);
  }

  TEST_CASE("bad quantity strings name the bad token") {
    CHECK(error_of("2.5 MPascal").find("unknown unit 'MPascal'") != std::string::npos);
    CHECK(error_of("2.5 MPascal")
              .find("unknown unit 'MPascal' in \"2.5 MPascal\" (known units: m cm mm") == 0);
    CHECK(error_of("").find("empty") != std::string::npos);
    CHECK(error_of("MPa").find("expected a finite number at 'MPa'") != std::string::npos);
    CHECK(error_of("nan m").find("finite number") != std::string::npos);
    CHECK(error_of("inf").find("finite number") != std::string::npos);
    CHECK(error_of("2 m^x").find("bad exponent in 'm^x'") != std::string::npos);
    CHECK(error_of("2 m^").find("bad exponent") != std::string::npos);
    CHECK(error_of("2 m^2.5").find("bad exponent in 'm^2.5'") != std::string::npos);
    CHECK(error_of("2 m/").find("expected a unit after '/'") != std::string::npos);
    CHECK(error_of("2 m**s").find("expected a unit after '*'") != std::string::npos);
    CHECK(error_of("2 m ^2").find("expected a unit before '^'") != std::string::npos);
    CHECK(error_of("2 2/s").find("unknown unit '2'") != std::string::npos);
    CHECK(error_of("5em").find("unknown unit 'em'") != std::string::npos);
  }

  TEST_CASE("unit strings are bounded in length and exponents so none wraps around or takes long") {
    // Within the bounds: exponents of +-12, also summed, and 64 characters.
    CHECK(parse_quantity("1 m^12").dim == Dimension{0, 12, 0});
    CHECK(parse_quantity("1 m^-12").dim == Dimension{0, -12, 0});
    CHECK(parse_quantity("2 m^6 m^6").dim == Dimension{0, 12, 0});
    CHECK(parse_quantity("1 m^12 m^-12 m^12 m^-12").dim == kDimensionless);  // sums stay in bound
    CHECK(parse_quantity("1 kg m^-1 s^-2 " + std::string(49, ' ')).dim == kPressure);
    // Each exponent: the one whose wrapped sum was a pressure (m^-1 after 2^32) and took 4e9
    // multiplications, one past the int range, and one just past the bound.
    const std::string bound = "|e| <= 12";
    for (const char* s : {"1 Pa m^2147483647 m^2147483647 m^2", "1 m^2147483648", "1 m^13",
                          "1 m^-13", "1 /m^13", "1 m^99999999999999999999"}) {
      CAPTURE(s);
      const std::string e = error_of(s);
      CHECK(e.find("exponent out of range") != std::string::npos);
      CHECK(e.find(bound) != std::string::npos);
    }
    CHECK(error_of("1 m^13").find("exponent out of range in 'm^13'") != std::string::npos);
    // Summed: each factor within the bound, a base unit past it.
    for (const char* s : {"1 m^12 m", "1 s^12 s^12 s^-24", "1 kg^7 kg^6 kg^-13", "1 N^7 N^6",
                          "1 Pa^7 Pa^6", "1 /s^12/s"}) {
      CAPTURE(s);
      const std::string e = error_of(s);
      CHECK(e.find("summed exponent out of range") != std::string::npos);
      CHECK(e.find(bound) != std::string::npos);
    }
    CHECK(error_of("1 m^12 m").find("(m^13 after 'm')") != std::string::npos);
    // Length: 65 characters, and a few hundred characters of ^N (minutes before the fix).
    const std::string long_ok = "1 kg m^-1 s^-2 " + std::string(49, ' ');
    REQUIRE(long_ok.size() == kMaxQuantityLength);
    CHECK(error_of(long_ok + " ").find("too long") != std::string::npos);
    std::string many = "1 MPa";
    while (many.size() < 400) many += " m^999999999 m^-999999999";
    CHECK(error_of(many).find("quantity string too long") != std::string::npos);
    CHECK(error_of(many).find(std::to_string(many.size()) + " characters, at most 64") !=
          std::string::npos);
    CHECK(error_of(std::string(200000, '1')).size() < 400);
    // The key names the bound through value_as.
    CHECK(value_error("\"1 m^13\"", kLength).find("scene.toml:12: key 'material.young': exponent") ==
          0);
  }

  TEST_CASE("dimensions print and describe themselves") {
    CHECK(to_string(kPressure) == "kg m^-1 s^-2");
    CHECK(to_string(kVelocity) == "m s^-1");
    CHECK(to_string(kLength) == "m");
    CHECK(to_string(kDimensionless) == "1");
    CHECK(describe(kPressure) == "a pressure (kg m^-1 s^-2, e.g. \"2.5 MPa\")");
    CHECK(describe(Dimension{2, 0, 0}) == "a quantity of dimension kg^2");
    CHECK(kAngularVelocity == parse_quantity("1 Hz").dim);
  }

  TEST_CASE("value_as takes numbers as SI and checks the dimension of strings") {
    CHECK(value_of("2500000", kPressure) == 2.5e6);
    CHECK(value_of("2.5e6", kPressure) == 2.5e6);
    CHECK(value_of("\"2.5 MPa\"", kPressure) == 2.5e6);
    CHECK(value_of("\"0.4\"", kDimensionless) == 0.4);
    CHECK(value_error("\"2.5 m\"", kPressure) ==
          "scene.toml:12: key 'material.young': \"2.5 m\" has dimension m but a pressure "
          "(kg m^-1 s^-2, e.g. \"2.5 MPa\") is expected");
    CHECK(value_error("\"2.5e6\"", kPressure).find("write it without quotes") != std::string::npos);
    CHECK(value_error("true", kPressure) ==
          "scene.toml:12: key 'material.young': expected a pressure (kg m^-1 s^-2, e.g. "
          "\"2.5 MPa\"), got boolean true");
    CHECK(value_error("[1, 2]", kLength).find("got array") != std::string::npos);
    CHECK(value_error("\"2 parsecs\"", kLength)
              .find("scene.toml:12: key 'material.young': unknown unit 'parsecs'") == 0);
    CHECK(value_error("nan", kLength).find("not a finite number") != std::string::npos);
  }
}
