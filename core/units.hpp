// Physical units: parameter values like "1.1461 N/(km/h)" or "25 C" converted to SI,
// with dimension checks against a parameter's declared unit. Also used for CSV
// headers like "speed [km/h]".
//
// Unit grammar: factors joined by '*' or '.' (N*m, N.m) and '/' (left-associative,
// so a/b/c = a/(b*c)), '^' with an integer exponent (m^2, s^-1, s^(-2)),
// parentheses, and '1' as a factor (1/s). Symbols may carry one SI prefix
// (T G M k c m u µ n p) where that makes sense (km, ms, mOhm, kWh, but not kmin).
// Degree Celsius (C, degC, °C) is affine and only allowed as the whole unit.
#pragma once
#include <array>
#include <string>
#include <string_view>

namespace lever {

// Exponents of the seven SI base units.
struct Dimension {
  std::array<int, 7> exp{};  // m, kg, s, A, K, mol, cd

  bool operator==(const Dimension&) const = default;
  bool dimensionless() const;
  std::string to_string() const;  // e.g. "kg*m^2/s^2"; "1" when dimensionless
};

// A unit as an affine map to SI: si = value * scale + offset.
// The offset is nonzero only for degree Celsius.
struct Unit {
  double scale = 1.0;
  double offset = 0.0;
  Dimension dim;
};

// Parses a unit; "" and "1" are dimensionless.
// Throws InputError with SourceLoc{"", 0, column}: column is the 1-based byte column inside `text`.
Unit parse_unit(std::string_view text);

struct Quantity {
  // Not "si_value": glibc's <signal.h> defines that name as a macro.
  double value_si = 0.0;
  Dimension dim;
  bool has_unit = false;  // false for a bare number such as "12"
};

// Parses a number optionally followed by a unit: "12", "-3e-2 1/s", "0.1 kg*m^2", "25 C".
// Whitespace between number and unit is optional ("5%"). Throws InputError like parse_unit.
Quantity parse_quantity(std::string_view text);

// True iff parse_quantity accepts `text`: tells "0.1 kg*m^2" apart from expressions like "2*R" or "R".
bool looks_like_quantity(std::string_view text);

// The SI value of `text` for something declared in unit `declared`. A bare number is taken
// to be in `declared` (so "100" for a km/h parameter gives 27.78 m/s). A number with a unit
// must have declared's dimension, else InputError, e.g.
// "unit mismatch: '3 kg' is a mass (kg) but J needs kg*m^2" (what = "J").
double convert_quantity(std::string_view text, const Unit& declared, const std::string& what);

// True for units that need no conversion to SI: scale 1, offset 0.
bool is_coherent_si(const Unit& unit);

}  // namespace lever
