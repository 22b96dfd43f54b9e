#include "core/units.hpp"
#include "core/close_names.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <optional>

#include "core/error.hpp"

namespace lever {
namespace {

constexpr Dimension dim(int m, int kg = 0, int s = 0, int A = 0, int K = 0, int mol = 0, int cd = 0) {
  return Dimension{{m, kg, s, A, K, mol, cd}};
}

constexpr Dimension kDimensionless{};
constexpr Dimension kLength = dim(1);
constexpr Dimension kMass = dim(0, 1);
constexpr Dimension kTime = dim(0, 0, 1);
constexpr Dimension kCurrent = dim(0, 0, 0, 1);
constexpr Dimension kTemperature = dim(0, 0, 0, 0, 1);
constexpr Dimension kAmount = dim(0, 0, 0, 0, 0, 1);
constexpr Dimension kLuminousIntensity = dim(0, 0, 0, 0, 0, 0, 1);
constexpr Dimension kArea = dim(2);
constexpr Dimension kVolume = dim(3);
constexpr Dimension kVelocity = dim(1, 0, -1);
constexpr Dimension kAcceleration = dim(1, 0, -2);
constexpr Dimension kFrequency = dim(0, 0, -1);
constexpr Dimension kMomentOfInertia = dim(2, 1);
constexpr Dimension kForce = dim(1, 1, -2);
constexpr Dimension kEnergy = dim(2, 1, -2);
constexpr Dimension kPower = dim(2, 1, -3);
constexpr Dimension kPressure = dim(-1, 1, -2);
constexpr Dimension kCharge = dim(0, 0, 1, 1);
constexpr Dimension kVoltage = dim(2, 1, -3, -1);
constexpr Dimension kResistance = dim(2, 1, -3, -2);
constexpr Dimension kConductance = dim(-2, -1, 3, 2);
constexpr Dimension kCapacitance = dim(-2, -1, 4, 2);
constexpr Dimension kInductance = dim(2, 1, -2, -2);
constexpr Dimension kMagneticFlux = dim(2, 1, -2, -1);
constexpr Dimension kFluxDensity = dim(0, 1, -2, -1);

// Names for error messages ("'3 kg' is a mass (kg) ...").
struct DimensionName {
  Dimension dim;
  std::string_view name;  // with its article
};

constexpr DimensionName kDimensionNames[] = {
    {kLength, "a length"},
    {kMass, "a mass"},
    {kTime, "a time"},
    {kCurrent, "a current"},
    {kTemperature, "a temperature"},
    {kAmount, "an amount of substance"},
    {kLuminousIntensity, "a luminous intensity"},
    {kArea, "an area"},
    {kVolume, "a volume"},
    {kVelocity, "a velocity"},
    {kAcceleration, "an acceleration"},
    {kFrequency, "a frequency or angular velocity"},
    {kMomentOfInertia, "a moment of inertia"},
    {kForce, "a force"},
    {kEnergy, "an energy or torque"},
    {kPower, "a power"},
    {kPressure, "a pressure"},
    {kCharge, "a charge"},
    {kVoltage, "a voltage"},
    {kResistance, "a resistance"},
    {kConductance, "a conductance"},
    {kCapacitance, "a capacitance"},
    {kInductance, "an inductance"},
    {kMagneticFlux, "a magnetic flux"},
    {kFluxDensity, "a magnetic flux density"},
};

struct Symbol {
  std::string_view name;
  double scale;
  Dimension dim;
  bool prefixable;
};

constexpr double kPi = std::numbers::pi;

// There is no coulomb symbol: "C" means degree Celsius (see kCelsiusNames). Write charge as A*s or As.
constexpr Symbol kSymbols[] = {
    {"m", 1.0, kLength, true},
    {"g", 1e-3, kMass, true},  // so kg is k + g; 1e3 * 1e-3 is exactly 1.0 in double
    {"s", 1.0, kTime, true},
    {"A", 1.0, kCurrent, true},
    {"K", 1.0, kTemperature, true},
    {"mol", 1.0, kAmount, true},
    {"cd", 1.0, kLuminousIntensity, true},
    {"rad", 1.0, kDimensionless, true},
    {"sr", 1.0, kDimensionless, false},
    {"deg", kPi / 180.0, kDimensionless, false},
    {"rev", 2.0 * kPi, kDimensionless, false},
    {"rpm", 2.0 * kPi / 60.0, kFrequency, false},
    {"Hz", 1.0, kFrequency, true},
    {"N", 1.0, kForce, true},
    {"J", 1.0, kEnergy, true},
    {"W", 1.0, kPower, true},
    {"V", 1.0, kVoltage, true},
    {"Ohm", 1.0, kResistance, true},
    {"ohm", 1.0, kResistance, true},
    {"Ω", 1.0, kResistance, true},       // U+03A9 Greek capital omega
    {"\u2126", 1.0, kResistance, true},  // the ohm sign, which looks the same
    {"S", 1.0, kConductance, true},
    {"F", 1.0, kCapacitance, true},
    {"H", 1.0, kInductance, true},
    {"Wb", 1.0, kMagneticFlux, true},
    {"T", 1.0, kFluxDensity, true},
    {"Pa", 1.0, kPressure, true},
    {"bar", 1e5, kPressure, true},
    {"L", 1e-3, kVolume, true},
    {"l", 1e-3, kVolume, true},
    {"min", 60.0, kTime, false},
    {"h", 3600.0, kTime, false},
    {"d", 86400.0, kTime, false},
    {"mph", 0.44704, kVelocity, false},
    {"Nm", 1.0, kEnergy, true},
    {"Ah", 3600.0, kCharge, true},
    {"As", 1.0, kCharge, true},
    {"Wh", 3600.0, kEnergy, true},
    {"percent", 0.01, kDimensionless, false},
    {"%", 0.01, kDimensionless, false},
};

struct Prefix {
  std::string_view name;
  double factor;
};

constexpr Prefix kPrefixes[] = {
    {"T", 1e12}, {"G", 1e9}, {"M", 1e6}, {"k", 1e3}, {"c", 1e-2}, {"m", 1e-3},
    {"u", 1e-6}, {"µ", 1e-6},  // U+00B5 micro sign
    {"\u03BC", 1e-6},          // Greek small mu, which looks the same
    {"n", 1e-9}, {"p", 1e-12},
};

constexpr std::string_view kCelsiusNames[] = {"C", "degC", "°C"};
constexpr double kCelsiusOffset = 273.15;

// Powers beyond this are surely typos; the bound also keeps exponent arithmetic from overflowing.
constexpr int kMaxExponent = 64;

bool is_celsius(std::string_view token) {
  for (std::string_view name : kCelsiusNames) {
    if (token == name) return true;
  }
  return false;
}

const Symbol* find_exact_symbol(std::string_view name) {
  for (const Symbol& symbol : kSymbols) {
    if (symbol.name == name) return &symbol;
  }
  return nullptr;
}

// An exact symbol wins over prefix + symbol, so "min" is minutes and "cd" candela.
std::optional<Unit> find_unit_symbol(std::string_view token) {
  if (const Symbol* symbol = find_exact_symbol(token)) return Unit{symbol->scale, 0.0, symbol->dim};
  for (const Prefix& prefix : kPrefixes) {
    if (!token.starts_with(prefix.name)) continue;
    const Symbol* symbol = find_exact_symbol(token.substr(prefix.name.size()));
    if (symbol && symbol->prefixable) return Unit{prefix.factor * symbol->scale, 0.0, symbol->dim};
  }
  return std::nullopt;
}

// a*b, or a/b when divide is set.
Unit combine(const Unit& a, const Unit& b, bool divide) {
  const int sign = divide ? -1 : 1;
  Unit out{divide ? a.scale / b.scale : a.scale * b.scale, 0.0, a.dim};
  for (std::size_t i = 0; i < out.dim.exp.size(); ++i) out.dim.exp[i] += sign * b.dim.exp[i];
  return out;
}

// Letters, '%' and any non-ASCII byte (µ, Ω, °) make up unit symbols.
bool is_symbol_char(char c) {
  const auto byte = static_cast<unsigned char>(c);
  return (byte >= 'a' && byte <= 'z') || (byte >= 'A' && byte <= 'Z') || c == '%' || byte >= 0x80;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::size_t skip_spaces(std::string_view text, std::size_t pos) {
  while (pos < text.size() && is_space(text[pos])) ++pos;
  return pos;
}

std::string_view trim(std::string_view text) {
  text.remove_prefix(skip_spaces(text, 0));
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

[[noreturn]] void fail(const std::string& message, std::size_t pos) {
  throw InputError(message, SourceLoc{"", 0, static_cast<int>(pos) + 1});
}

// Recursive descent over `text` starting at a byte offset, so error columns count from the
// start of the whole text (the number in front of a unit included).
class UnitParser {
 public:
  UnitParser(std::string_view text, std::size_t start) : text_(text), pos_(start) {}

  Unit parse_to_end() {
    Unit unit = product("");
    skip();
    if (pos_ < text_.size()) fail("unexpected '" + std::string(1, text_[pos_]) + "' in unit", pos_);
    return unit;
  }

 private:
  // context says what came before, for "expected a unit after '/'".
  Unit product(std::string_view context) {
    Unit result = power(context);
    for (;;) {
      skip();
      if (pos_ >= text_.size()) return result;
      const char op = text_[pos_];
      if (op != '*' && op != '.' && op != '/') return result;
      ++pos_;
      const std::string after = std::string(" after '") + op + "'";
      result = combine(result, power(after), op == '/');
    }
  }

  Unit power(std::string_view context) {
    Unit base = primary(context);
    skip();
    if (pos_ >= text_.size() || text_[pos_] != '^') return base;
    const std::size_t caret = pos_++;
    const int n = exponent();
    Unit out{std::pow(base.scale, n), 0.0, base.dim};
    for (int& e : out.dim.exp) {
      const std::int64_t raised = std::int64_t{e} * n;
      if (std::abs(raised) > kMaxExponent) fail("exponent too large in unit", caret);
      e = static_cast<int>(raised);
    }
    return out;
  }

  // An integer, optionally negative and optionally in parentheses: 2, -1, (-2).
  int exponent() {
    skip();
    const std::size_t start = pos_;
    const bool parenthesized = consume('(');
    skip();
    int n = 0;
    const char* first = text_.data() + pos_;
    const auto [end, error] = std::from_chars(first, text_.data() + text_.size(), n);
    if (error != std::errc{} || std::abs(n) > kMaxExponent) {
      fail("expected an integer exponent (at most " + std::to_string(kMaxExponent) + ") after '^'", start);
    }
    pos_ += static_cast<std::size_t>(end - first);
    skip();
    if (parenthesized && !consume(')')) fail("expected ')' after the exponent", pos_);
    return n;
  }

  Unit primary(std::string_view context) {
    skip();
    const std::string expected = "expected a unit" + std::string(context);
    if (pos_ >= text_.size()) fail(expected, pos_);
    const std::size_t start = pos_;
    if (consume('(')) {
      Unit inner = product(" after '('");
      skip();
      if (!consume(')')) fail("expected ')' to close the '(' at column " + std::to_string(start + 1), pos_);
      return inner;
    }
    if (consume('1')) return Unit{};
    if (!is_symbol_char(text_[pos_])) fail(expected + ", found '" + text_[pos_] + "'", pos_);
    while (pos_ < text_.size() && is_symbol_char(text_[pos_])) ++pos_;
    const std::string_view token = text_.substr(start, pos_ - start);
    if (is_celsius(token)) {
      fail("'" + std::string(token) +
               "' is degree Celsius, which cannot be combined with other units or powers; "
               "use K for temperature differences",
           start);
    }
    const std::optional<Unit> unit = find_unit_symbol(token);
    if (!unit) {
      std::vector<std::string> known;
      for (const Symbol& symbol : kSymbols) known.emplace_back(symbol.name);
      fail("unknown unit '" + std::string(token) + "'" + did_you_mean(std::string(token), known), start);
    }
    return *unit;
  }

  void skip() { pos_ = skip_spaces(text_, pos_); }

  bool consume(char c) {
    if (pos_ >= text_.size() || text_[pos_] != c) return false;
    ++pos_;
    return true;
  }

  std::string_view text_;
  std::size_t pos_;
};

// The unit in text[start..]; Celsius is accepted here because only the whole unit may be affine.
Unit parse_unit_from(std::string_view text, std::size_t start) {
  const std::string_view body = trim(text.substr(start));
  if (body.empty()) return Unit{};
  if (is_celsius(body)) return Unit{1.0, kCelsiusOffset, kTemperature};
  return UnitParser(text, start).parse_to_end();
}

struct ParsedQuantity {
  Quantity quantity;
  std::size_t unit_start;  // byte offset of the unit in the text (text size when there is none)
};

// A decimal number (optional sign, digits with optional '.', optional exponent), then maybe a unit.
ParsedQuantity parse_quantity_with_position(std::string_view text) {
  std::size_t pos = skip_spaces(text, 0);
  const std::size_t number_start = pos;
  double sign = 1.0;
  if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) {
    if (text[pos] == '-') sign = -1.0;
    ++pos;
  }
  // from_chars would also take "inf" and "nan"; a number here starts with a digit or '.'.
  const bool starts_numeric = pos < text.size() && (std::isdigit(static_cast<unsigned char>(text[pos])) ||
                                                    text[pos] == '.');
  double value = 0.0;
  const char* first = text.data() + pos;
  const auto [end, error] = std::from_chars(first, text.data() + text.size(), value);
  if (!starts_numeric || error == std::errc::invalid_argument) {
    fail("expected a number at the start of '" + std::string(trim(text)) + "'", number_start);
  }
  if (error == std::errc::result_out_of_range) {
    fail("number out of range in '" + std::string(trim(text)) + "'", number_start);
  }
  pos = skip_spaces(text, pos + static_cast<std::size_t>(end - first));
  value *= sign;
  if (pos >= text.size()) return {Quantity{value, kDimensionless, false}, pos};
  const Unit unit = parse_unit_from(text, pos);
  return {Quantity{value * unit.scale + unit.offset, unit.dim, true}, pos};
}

// "is a mass (kg)", "is dimensionless", or "has dimension kg*m/s^3" when it has no name.
std::string describe(const Dimension& d) {
  if (d.dimensionless()) return "is dimensionless";
  for (const DimensionName& entry : kDimensionNames) {
    if (entry.dim == d) return "is " + std::string(entry.name) + " (" + d.to_string() + ")";
  }
  return "has dimension " + d.to_string();
}

}  // namespace

bool Dimension::dimensionless() const { return *this == kDimensionless; }

std::string Dimension::to_string() const {
  // Mass first, as in "kg*m^2/s^2"; indices into exp.
  static constexpr std::size_t kOrder[] = {1, 0, 2, 3, 4, 5, 6};
  static constexpr std::string_view kBaseSymbols[] = {"m", "kg", "s", "A", "K", "mol", "cd"};
  std::string numerator, denominator;
  int denominator_factors = 0;
  for (std::size_t i : kOrder) {
    const int e = exp[i];
    if (e == 0) continue;
    std::string& side = e > 0 ? numerator : denominator;
    if (!side.empty()) side += '*';
    side += kBaseSymbols[i];
    if (std::abs(e) != 1) side += "^" + std::to_string(std::abs(e));
    if (e < 0) ++denominator_factors;
  }
  if (numerator.empty()) numerator = "1";
  if (denominator.empty()) return numerator;
  return numerator + "/" + (denominator_factors > 1 ? "(" + denominator + ")" : denominator);
}

Unit parse_unit(std::string_view text) { return parse_unit_from(text, 0); }

Quantity parse_quantity(std::string_view text) { return parse_quantity_with_position(text).quantity; }

bool looks_like_quantity(std::string_view text) {
  try {
    parse_quantity(text);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

double convert_quantity(std::string_view text, const Unit& declared, const std::string& what) {
  const auto [quantity, unit_start] = parse_quantity_with_position(text);
  if (!quantity.has_unit) return quantity.value_si * declared.scale + declared.offset;
  if (quantity.dim != declared.dim) {
    const std::string needed =
        declared.dim.dimensionless() ? "a dimensionless value" : declared.dim.to_string();
    fail("unit mismatch: '" + std::string(trim(text)) + "' " + describe(quantity.dim) + " but " + what +
             " needs " + needed,
         unit_start);
  }
  return quantity.value_si;
}

bool is_coherent_si(const Unit& unit) { return unit.scale == 1.0 && unit.offset == 0.0; }

}  // namespace lever
