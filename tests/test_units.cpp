// Units: expected SI values are derived by hand in the comments next to them.
#include "core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "core/error.hpp"

namespace lever {
namespace {

constexpr double kPi = std::numbers::pi;

Dimension dims(int m, int kg = 0, int s = 0, int A = 0, int K = 0, int mol = 0, int cd = 0) {
  return Dimension{{m, kg, s, A, K, mol, cd}};
}

double si(std::string_view text) { return parse_quantity(text).value_si; }

// Runs `action`, which must throw InputError whose message contains `fragment` at `column`.
void expect_input_error(const std::function<void()>& action, const std::string& fragment, int column) {
  try {
    action();
    ADD_FAILURE() << "no InputError; expected one containing \"" << fragment << "\"";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message \"" << e.what() << "\" lacks \"" << fragment << "\"";
    EXPECT_EQ(e.where().column, column) << "for message \"" << e.what() << "\"";
    EXPECT_EQ(e.where().line, 0);
    EXPECT_TRUE(e.where().file.empty());
  }
}

void expect_unit_error(std::string_view unit, const std::string& fragment, int column) {
  expect_input_error([unit] { parse_unit(unit); }, fragment, column);
}

TEST(Units, KilometrePerHourIsOneOverThreePointSixMetrePerSecond) {
  const Unit kmh = parse_unit("km/h");
  EXPECT_DOUBLE_EQ(kmh.scale, 1.0 / 3.6);  // 1000 m / 3600 s
  EXPECT_EQ(kmh.offset, 0.0);
  EXPECT_EQ(kmh.dim, dims(1, 0, -1));
}

TEST(Units, RoadLoadCoefficientsPerSpeed) {
  // 1.1461 N/(km/h) = 1.1461 * 3.6 N*s/m = 4.12596; N*s/m = kg/s
  const Quantity f1 = parse_quantity("1.1461 N/(km/h)");
  EXPECT_NEAR(f1.value_si, 4.12596, 1e-12);
  EXPECT_EQ(f1.dim, dims(0, 1, -1));
  EXPECT_TRUE(f1.has_unit);
  // 0.01185 N/(km/h)^2 = 0.01185 * 3.6^2 = 0.01185 * 12.96 = 0.153576 N*s^2/m^2; that is kg/m
  const Quantity f2 = parse_quantity("0.01185 N/(km/h)^2");
  EXPECT_NEAR(f2.value_si, 0.153576, 1e-12);
  EXPECT_EQ(f2.dim, dims(-1, 1));
}

TEST(Units, CelsiusIsOffsetBy273Point15) {
  for (const char* text : {"25 C", "25 degC", "25 °C"}) {
    const Quantity t = parse_quantity(text);
    EXPECT_DOUBLE_EQ(t.value_si, 298.15) << text;
    EXPECT_EQ(t.dim, dims(0, 0, 0, 0, 1)) << text;
  }
  const Unit celsius = parse_unit("degC");
  EXPECT_EQ(celsius.scale, 1.0);
  EXPECT_EQ(celsius.offset, 273.15);
  EXPECT_DOUBLE_EQ(si("-273.15 C"), 0.0);
  EXPECT_DOUBLE_EQ(si("25 K"), 25.0);
}

TEST(Units, RotationalSpeedAndAngles) {
  // 3000 rev/min = 3000 * 2*pi / 60 rad/s = 100*pi
  const Quantity speed = parse_quantity("3000 rpm");
  EXPECT_DOUBLE_EQ(speed.value_si, 100.0 * kPi);
  EXPECT_NEAR(speed.value_si, 314.159265358979, 1e-9);
  EXPECT_EQ(speed.dim, dims(0, 0, -1));
  EXPECT_DOUBLE_EQ(si("180 deg"), kPi);
  EXPECT_DOUBLE_EQ(si("1 rev"), 2.0 * kPi);
  EXPECT_TRUE(parse_unit("rad").dim.dimensionless());
  EXPECT_TRUE(parse_unit("sr").dim.dimensionless());
  EXPECT_DOUBLE_EQ(si("5 mrad"), 0.005);
}

TEST(Units, ElectricalQuantities) {
  EXPECT_DOUBLE_EQ(si("60 Ah"), 216000.0);  // 60 * 3600 A*s
  EXPECT_EQ(parse_unit("Ah").dim, dims(0, 0, 1, 1));
  EXPECT_DOUBLE_EQ(si("2500 mAh"), 9000.0);  // 2.5 * 3600
  EXPECT_DOUBLE_EQ(si("4.2 mOhm"), 0.0042);
  EXPECT_DOUBLE_EQ(si("4.7 kΩ"), 4700.0);
  EXPECT_DOUBLE_EQ(si("1 MOhm"), 1e6);
  EXPECT_DOUBLE_EQ(si("3 As"), 3.0);
  EXPECT_DOUBLE_EQ(si("100 uF"), 1e-4);
  EXPECT_DOUBLE_EQ(si("100 µF"), 1e-4);
  EXPECT_DOUBLE_EQ(si("2 mH"), 2e-3);
}

TEST(Units, EnergyPowerPressureRatio) {
  EXPECT_DOUBLE_EQ(si("1 kWh"), 3.6e6);  // 1000 W * 3600 s
  EXPECT_DOUBLE_EQ(si("2 Wh"), 7200.0);
  EXPECT_DOUBLE_EQ(si("2 bar"), 2e5);
  EXPECT_DOUBLE_EQ(si("20 mbar"), 2000.0);
  EXPECT_DOUBLE_EQ(si("3 kPa"), 3000.0);
  EXPECT_DOUBLE_EQ(si("5 %"), 0.05);
  EXPECT_DOUBLE_EQ(si("5%"), 0.05);
  EXPECT_DOUBLE_EQ(si("5 percent"), 0.05);
  EXPECT_TRUE(parse_unit("%").dim.dimensionless());
}

TEST(Units, MomentOfInertiaAndBareNumbers) {
  const Quantity inertia = parse_quantity("0.1 kg*m^2");
  EXPECT_DOUBLE_EQ(inertia.value_si, 0.1);
  EXPECT_EQ(inertia.dim, dims(2, 1));
  const Quantity bare = parse_quantity("12");
  EXPECT_EQ(bare.value_si, 12.0);
  EXPECT_FALSE(bare.has_unit);
  EXPECT_TRUE(bare.dim.dimensionless());
  const Quantity rate = parse_quantity("-3e-2 1/s");
  EXPECT_DOUBLE_EQ(rate.value_si, -0.03);
  EXPECT_EQ(rate.dim, dims(0, 0, -1));
  EXPECT_DOUBLE_EQ(si("+.5"), 0.5);
}

TEST(Units, PrefixedNamesDoNotShadowSymbols) {
  EXPECT_EQ(parse_unit("m").scale, 1.0);
  EXPECT_EQ(parse_unit("m").dim, dims(1));
  EXPECT_EQ(parse_unit("min").scale, 60.0);
  EXPECT_EQ(parse_unit("min").dim, dims(0, 0, 1));
  EXPECT_DOUBLE_EQ(parse_unit("mm").scale, 1e-3);
  EXPECT_EQ(parse_unit("mm").dim, dims(1));
  EXPECT_DOUBLE_EQ(parse_unit("ms").scale, 1e-3);
  EXPECT_EQ(parse_unit("ms").dim, dims(0, 0, 1));
  EXPECT_EQ(parse_unit("h").scale, 3600.0);
  EXPECT_EQ(parse_unit("d").scale, 86400.0);
  EXPECT_EQ(parse_unit("kg").scale, 1.0);
  EXPECT_EQ(parse_unit("kg").dim, dims(0, 1));
  EXPECT_DOUBLE_EQ(parse_unit("g").scale, 1e-3);
  EXPECT_DOUBLE_EQ(parse_unit("mg").scale, 1e-6);
  EXPECT_EQ(parse_unit("cd").dim, dims(0, 0, 0, 0, 0, 0, 1));  // candela, not centi-day
  EXPECT_EQ(parse_unit("mol").dim, dims(0, 0, 0, 0, 0, 1));
  EXPECT_DOUBLE_EQ(parse_unit("mmol").scale, 1e-3);
  EXPECT_EQ(parse_unit("T").dim, dims(0, 1, -2, -1));  // tesla
  EXPECT_DOUBLE_EQ(parse_unit("cm").scale, 1e-2);
  EXPECT_DOUBLE_EQ(parse_unit("nm").scale, 1e-9);
  EXPECT_EQ(parse_unit("Nm").dim, dims(2, 1, -2));  // newton metre, not nanometre
  EXPECT_DOUBLE_EQ(parse_unit("GHz").scale, 1e9);
  EXPECT_DOUBLE_EQ(parse_unit("ps").scale, 1e-12);
  EXPECT_DOUBLE_EQ(parse_unit("TW").scale, 1e12);
  EXPECT_DOUBLE_EQ(parse_unit("us").scale, 1e-6);
}

TEST(Units, VolumeAndSpeedUnits) {
  EXPECT_DOUBLE_EQ(si("1 L"), 1e-3);
  EXPECT_DOUBLE_EQ(si("2 ml"), 2e-6);
  EXPECT_EQ(parse_unit("l").dim, dims(3));
  EXPECT_DOUBLE_EQ(si("1 mph"), 0.44704);
  EXPECT_EQ(parse_unit("mph").dim, parse_unit("m/s").dim);
}

TEST(Units, DerivedUnitsHaveMatchingDimensions) {
  EXPECT_EQ(parse_unit("N*m").dim, parse_unit("J").dim);
  EXPECT_EQ(parse_unit("Nm").dim, parse_unit("J").dim);
  EXPECT_EQ(parse_unit("W").dim, parse_unit("V*A").dim);
  EXPECT_EQ(parse_unit("Ohm").dim, parse_unit("V/A").dim);
  EXPECT_EQ(parse_unit("ohm").dim, parse_unit("Ω").dim);
  EXPECT_EQ(parse_unit("F").dim, parse_unit("A*s/V").dim);
  EXPECT_EQ(parse_unit("S").dim, parse_unit("1/Ohm").dim);
  EXPECT_EQ(parse_unit("H").dim, parse_unit("Wb/A").dim);
  EXPECT_EQ(parse_unit("T").dim, parse_unit("Wb/m^2").dim);
  EXPECT_EQ(parse_unit("Pa").dim, parse_unit("N/m^2").dim);
  EXPECT_EQ(parse_unit("Hz").dim, parse_unit("1/s").dim);
  EXPECT_EQ(parse_unit("J").dim, dims(2, 1, -2));
  EXPECT_NE(parse_unit("J").dim, parse_unit("W").dim);
}

TEST(Units, GrammarOperatorsAndExponents) {
  EXPECT_EQ(parse_unit("kg/m/s").dim, parse_unit("kg/(m*s)").dim);  // left-associative '/'
  EXPECT_EQ(parse_unit("kg/m/s").dim, dims(-1, 1, -1));
  EXPECT_DOUBLE_EQ(parse_unit("km/h/s").scale, 1.0 / 3.6);
  EXPECT_EQ(parse_unit("s^-1").dim, dims(0, 0, -1));
  EXPECT_EQ(parse_unit("s^(-2)").dim, dims(0, 0, -2));
  EXPECT_EQ(parse_unit("N.m").dim, parse_unit("N*m").dim);
  EXPECT_EQ(parse_unit(" kg * m ^ 2 ").dim, dims(2, 1));
  EXPECT_DOUBLE_EQ(parse_unit("km^2").scale, 1e6);
  EXPECT_DOUBLE_EQ(parse_unit("(km/h)^-2").scale, 3.6 * 3.6);
  EXPECT_EQ(parse_unit("m^0").dim, dims(0));
  EXPECT_TRUE(parse_unit("").dim.dimensionless());
  EXPECT_TRUE(parse_unit("1").dim.dimensionless());
  EXPECT_EQ(parse_unit("1").scale, 1.0);
}

TEST(Units, DimensionToString) {
  EXPECT_EQ(parse_unit("J").dim.to_string(), "kg*m^2/s^2");
  EXPECT_EQ(parse_unit("V").dim.to_string(), "kg*m^2/(s^3*A)");
  EXPECT_EQ(parse_unit("Hz").dim.to_string(), "1/s");
  EXPECT_EQ(parse_unit("m/s").dim.to_string(), "m/s");
  EXPECT_EQ(parse_unit("mol*cd*K").dim.to_string(), "K*mol*cd");
  EXPECT_EQ(Dimension{}.to_string(), "1");
  EXPECT_TRUE(Dimension{}.dimensionless());
  EXPECT_FALSE(dims(1).dimensionless());
}

TEST(Units, CoherentSi) {
  EXPECT_TRUE(is_coherent_si(parse_unit("N*m")));
  EXPECT_TRUE(is_coherent_si(parse_unit("kg")));
  EXPECT_TRUE(is_coherent_si(parse_unit("")));
  EXPECT_TRUE(is_coherent_si(parse_unit("K")));
  EXPECT_FALSE(is_coherent_si(parse_unit("km")));
  EXPECT_FALSE(is_coherent_si(parse_unit("g")));
  EXPECT_FALSE(is_coherent_si(parse_unit("degC")));
}

TEST(Units, BadUnitsNameTheProblemAndColumn) {
  expect_unit_error("kgg", "unknown unit 'kgg'", 1);
  expect_unit_error("N*kgg", "unknown unit 'kgg'", 3);
  expect_unit_error("N/", "expected a unit after '/'", 3);
  expect_unit_error("N*", "expected a unit after '*'", 3);
  expect_unit_error("N/)", "expected a unit after '/', found ')'", 3);
  expect_unit_error("N*(m/s", "expected ')' to close the '(' at column 3", 7);
  expect_unit_error("m^x", "expected an integer exponent", 3);
  expect_unit_error("m^(-2", "expected ')' after the exponent", 6);
  expect_unit_error("m2", "unexpected '2' in unit", 2);
  expect_unit_error("m)", "unexpected ')' in unit", 2);
  expect_unit_error("kmin", "unknown unit 'kmin'", 1);  // minutes take no prefix
  expect_unit_error("mC", "unknown unit 'mC'", 1);        // no coulomb
  expect_unit_error("((m^20)^20)", "exponent too large", 8);
}

TEST(Units, CelsiusOnlyAsTheWholeUnit) {
  expect_unit_error("C/s", "use K for temperature differences", 1);
  expect_unit_error("m*degC", "'degC' is degree Celsius", 3);
  expect_unit_error("C^2", "cannot be combined", 1);
  expect_input_error([] { parse_quantity("2 C/s"); }, "use K for temperature differences", 3);
}

TEST(Units, BadQuantitiesNameTheProblemAndColumn) {
  expect_input_error([] { parse_quantity("R"); }, "expected a number at the start of 'R'", 1);
  expect_input_error([] { parse_quantity(""); }, "expected a number", 1);
  expect_input_error([] { parse_quantity("inf"); }, "expected a number", 1);
  expect_input_error([] { parse_quantity("  x"); }, "expected a number", 3);
  expect_input_error([] { parse_quantity("1e999 m"); }, "number out of range", 1);
  expect_input_error([] { parse_quantity("3 N/kgg"); }, "unknown unit 'kgg'", 5);
}

TEST(Units, LooksLikeQuantity) {
  EXPECT_TRUE(looks_like_quantity("0.1 kg*m^2"));
  EXPECT_TRUE(looks_like_quantity("12"));
  EXPECT_TRUE(looks_like_quantity("1e-3"));
  EXPECT_TRUE(looks_like_quantity("-2.5 V"));
  EXPECT_TRUE(looks_like_quantity("25 C"));
  EXPECT_FALSE(looks_like_quantity("2*R"));
  EXPECT_FALSE(looks_like_quantity("R"));
  EXPECT_FALSE(looks_like_quantity("1/s"));  // an expression dividing by a variable s
  EXPECT_FALSE(looks_like_quantity("2 kgg"));
  EXPECT_FALSE(looks_like_quantity(""));
  EXPECT_FALSE(looks_like_quantity("-x"));
}

TEST(Units, ConvertChecksTheDeclaredDimension) {
  const Unit inertia = parse_unit("kg*m^2");
  EXPECT_DOUBLE_EQ(convert_quantity("0.1 kg*m^2", inertia, "J"), 0.1);
  EXPECT_DOUBLE_EQ(convert_quantity("2 bar", parse_unit("Pa"), "p"), 2e5);
  EXPECT_DOUBLE_EQ(convert_quantity("25 C", parse_unit("K"), "T"), 298.15);
  EXPECT_DOUBLE_EQ(convert_quantity("5 %", parse_unit(""), "soc"), 0.05);
  expect_input_error([&] { convert_quantity("3 kg", inertia, "J"); },
                     "unit mismatch: '3 kg' is a mass (kg) but J needs kg*m^2", 3);
  expect_input_error([] { convert_quantity("3 N*m/s^3", parse_unit("W"), "P"); },
                     "unit mismatch: '3 N*m/s^3' has dimension kg*m^2/s^5 but P needs kg*m^2/s^3", 3);
  expect_input_error([] { convert_quantity(" 3 % ", parse_unit("V"), "U"); },
                     "unit mismatch: '3 %' is dimensionless but U needs kg*m^2/(s^3*A)", 4);
  expect_input_error([] { convert_quantity("1 m", parse_unit("1"), "gain"); },
                     "'1 m' is a length (m) but gain needs a dimensionless value", 3);
}

TEST(Units, ConvertTakesBareNumbersInTheDeclaredUnit) {
  EXPECT_DOUBLE_EQ(convert_quantity("100", parse_unit("km/h"), "v"), 100.0 / 3.6);
  EXPECT_DOUBLE_EQ(convert_quantity("25", parse_unit("degC"), "T"), 298.15);
  EXPECT_DOUBLE_EQ(convert_quantity("7", parse_unit("N"), "F"), 7.0);
}

}  // namespace
}  // namespace lever
