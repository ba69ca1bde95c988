#include "bridgepound/units/units.hpp"

#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace u = bridgepound::units;

// Reference values, written out here independently of the implementation.
constexpr double kLbf = 4.4482216152605;
constexpr double kKip = 4448.2216152605;
constexpr double kInch = 0.0254;
constexpr double kFoot = 0.3048;
constexpr double kGee = 9.80665;

/// The message of the std::invalid_argument that parsing `text` throws ("" if none).
std::string quantity_error(std::string_view text) {
  try {
    (void)u::parse_quantity(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument for '" << text << "'";
  return {};
}

std::string si_error(std::string_view text, u::Dimension expected) {
  try {
    (void)u::parse_si(text, expected);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument for '" << text << "'";
  return {};
}

#define EXPECT_QUANTITY(text, value, dim)                   \
  do {                                                      \
    const u::Quantity q_ = u::parse_quantity(text);         \
    EXPECT_DOUBLE_EQ(q_.value_si, (value)) << (text);       \
    EXPECT_EQ(q_.dimension, (dim)) << (text);               \
  } while (false)

// ---------------------------------------------------------------------------------------
// describe

TEST(UnitsDescribe, CommonNames) {
  EXPECT_EQ(u::describe(u::kLength), "a length (m)");
  EXPECT_EQ(u::describe(u::kMass), "a mass (kg)");
  EXPECT_EQ(u::describe(u::kTime), "a time (s)");
  EXPECT_EQ(u::describe(u::kForce), "a force (N)");
  EXPECT_EQ(u::describe(u::kStiffness), "a stiffness (N/m)");
  EXPECT_EQ(u::describe(u::kDampingCoefficient), "a damping coefficient (N s/m)");
  EXPECT_EQ(u::describe(u::kVelocity), "a velocity (m/s)");
  EXPECT_EQ(u::describe(u::kAcceleration), "an acceleration (m/s2)");
  EXPECT_EQ(u::describe(u::kEnergy), "an energy (J)");
  EXPECT_EQ(u::describe(u::kFrequency), "a frequency (Hz)");
  EXPECT_EQ(u::describe(u::kDimensionless), "a dimensionless number");
}

TEST(UnitsDescribe, OtherDimensionsAsExponents) {
  EXPECT_EQ(u::describe(u::Dimension{1, -1, -2}), "kg m^-1 s^-2");
  EXPECT_EQ(u::describe(u::Dimension{0, 2, 0}), "m^2");
  EXPECT_EQ(u::describe(u::Dimension{2, 0, 3}), "kg^2 s^3");
  EXPECT_EQ(u::describe(u::Dimension{-1, 0, 0}), "kg^-1");
}

// ---------------------------------------------------------------------------------------
// numbers

TEST(UnitsParseQuantity, BareNumbersAreDimensionless) {
  EXPECT_QUANTITY("42", 42.0, u::kDimensionless);
  EXPECT_QUANTITY("1.5e8", 1.5e8, u::kDimensionless);
  EXPECT_QUANTITY("-.25", -0.25, u::kDimensionless);
  EXPECT_QUANTITY("2E-3", 2e-3, u::kDimensionless);
  EXPECT_QUANTITY("+3.5", 3.5, u::kDimensionless);
  EXPECT_QUANTITY("+.5", 0.5, u::kDimensionless);
  EXPECT_QUANTITY("7.", 7.0, u::kDimensionless);
  EXPECT_QUANTITY("0", 0.0, u::kDimensionless);
  EXPECT_QUANTITY("-0", 0.0, u::kDimensionless);
  EXPECT_QUANTITY("1e+3", 1000.0, u::kDimensionless);
}

TEST(UnitsParseQuantity, SurroundingWhitespaceIsIgnored) {
  EXPECT_QUANTITY("  42  ", 42.0, u::kDimensionless);
  EXPECT_QUANTITY("\t25 mm\n", 25.0 / 1000.0, u::kLength);
  EXPECT_QUANTITY(" \r\n 1 in \t ", kInch, u::kLength);
}

// ---------------------------------------------------------------------------------------
// every unit name

TEST(UnitsParseQuantity, EveryKnownUnitName) {
  struct Case {
    const char* text;
    double si;
    u::Dimension dimension;
  };
  const u::Dimension pressure{1, -1, -2};
  const std::vector<Case> cases = {
      {"2 kg", 2.0, u::kMass},
      {"2 t", 2000.0, u::kMass},
      {"2 g", 2.0 * kGee, u::kAcceleration},
      {"2 kip", 2.0 * kKip, u::kForce},
      {"2 lb", 2.0 * kLbf, u::kForce},
      {"2 lbf", 2.0 * kLbf, u::kForce},
      {"2 N", 2.0, u::kForce},
      {"2 kN", 2000.0, u::kForce},
      {"2 MN", 2e6, u::kForce},
      {"2 m", 2.0, u::kLength},
      {"2 mm", 2e-3, u::kLength},
      {"2 cm", 2e-2, u::kLength},
      {"2 km", 2000.0, u::kLength},
      {"2 in", 2.0 * kInch, u::kLength},
      {"2 ft", 2.0 * kFoot, u::kLength},
      {"2 s", 2.0, u::kTime},
      {"2 ms", 2e-3, u::kTime},
      {"2 min", 120.0, u::kTime},
      {"2 Hz", 2.0, u::kFrequency},
      {"2 J", 2.0, u::kEnergy},
      {"2 kJ", 2000.0, u::kEnergy},
      {"2 Pa", 2.0, pressure},
      {"2 kPa", 2000.0, pressure},
      {"2 MPa", 2e6, pressure},
      {"100 psi", 100 * 4.4482216152605 / (0.0254 * 0.0254), pressure},
      {"0.1 ksi", 0.1 * 4448.2216152605 / (0.0254 * 0.0254), pressure},
  };
  for (const Case& c : cases) {
    EXPECT_QUANTITY(c.text, c.si, c.dimension);
  }
}

TEST(UnitsParseQuantity, UnitNamesAreCaseSensitive) {
  EXPECT_NE(quantity_error("1 KN").find("'KN'"), std::string::npos);
  EXPECT_NE(quantity_error("1 M").find("'M'"), std::string::npos);
  EXPECT_NE(quantity_error("1 hz").find("'hz'"), std::string::npos);
  EXPECT_NE(quantity_error("1 Kg").find("'Kg'"), std::string::npos);
}

TEST(UnitsParseQuantity, GIsStandardGravityNotGram) {
  const u::Quantity q = u::parse_quantity("0.32 g");
  EXPECT_DOUBLE_EQ(q.value_si, 0.32 * 9.80665);
  EXPECT_EQ(q.dimension, u::kAcceleration);
  EXPECT_DOUBLE_EQ(u::parse_si("0.32 g", u::kAcceleration), 0.32 * 9.80665);
  EXPECT_DOUBLE_EQ(u::kStandardGravity_m_s2, 9.80665);
}

// ---------------------------------------------------------------------------------------
// the examples from bridge files

TEST(UnitsParseQuantity, BridgeFileExamples) {
  EXPECT_QUANTITY("850 kip/in", 850.0 * 4448.2216152605 / 0.0254, u::kStiffness);
  EXPECT_QUANTITY("1 in", 0.0254, u::kLength);
  EXPECT_QUANTITY("25 mm", 0.025, u::kLength);
  EXPECT_QUANTITY("120 kN*s/m", 120.0 * 1000.0, u::kDampingCoefficient);
  EXPECT_QUANTITY("1800 kip", 1800.0 * 4448.2216152605, u::kForce);
  EXPECT_QUANTITY("9.81 m/s2", 9.81, u::kAcceleration);
  EXPECT_QUANTITY("0.32 g", 0.32 * 9.80665, u::kAcceleration);
  EXPECT_QUANTITY("1.2e5 kN*s/m", 1.2e5 * 1000.0, u::kDampingCoefficient);
  EXPECT_QUANTITY("120 kN s/m", 120.0 * 1000.0, u::kDampingCoefficient);
  EXPECT_QUANTITY("9.81 m/s^2", 9.81, u::kAcceleration);
}

TEST(UnitsParseQuantity, MillimetresAreExact) {
  // Division by 1000 is correctly rounded, so "25 mm" is the double nearest 0.025.
  EXPECT_EQ(u::parse_quantity("25 mm").value_si, 0.025);
  EXPECT_EQ(u::parse_quantity("1 ms").value_si, 0.001);
}

// ---------------------------------------------------------------------------------------
// products, quotients, powers

TEST(UnitsParseQuantity, ProductsAndQuotients) {
  EXPECT_QUANTITY("3 N*m", 3.0, u::kEnergy);
  EXPECT_QUANTITY("3 N.m", 3.0, u::kEnergy);
  EXPECT_QUANTITY("3 N m", 3.0, u::kEnergy);
  EXPECT_QUANTITY("3 kN*m", 3000.0, u::kEnergy);
  EXPECT_QUANTITY("5 m/s", 5.0, u::kVelocity);
  EXPECT_QUANTITY("60 km/min", 60.0 * 1000.0 / 60.0, u::kVelocity);
  EXPECT_QUANTITY("10 ft/s", 10.0 * kFoot, u::kVelocity);
  EXPECT_QUANTITY("2 kN/mm", 2.0 * 1000.0 * 1000.0, u::kStiffness);
  EXPECT_QUANTITY("4 lbf/in", 4.0 * kLbf / kInch, u::kStiffness);
  EXPECT_QUANTITY("1 kJ/m", 1000.0, u::kForce);
  EXPECT_QUANTITY("7 t*m/s2", 7000.0, u::kForce);
  EXPECT_QUANTITY("3 Hz*s", 3.0, u::kDimensionless);
  EXPECT_QUANTITY("2 kg m s^-2", 2.0, u::kForce);
}

TEST(UnitsParseQuantity, SlashDividesOnlyTheNextFactor) {
  EXPECT_QUANTITY("6 kg/m/s", 6.0, (u::Dimension{1, -1, -1}));
  EXPECT_QUANTITY("6 m/s/s", 6.0, u::kAcceleration);
  // "kN/m s" is kN m^-1 s, not kN / (m s).
  EXPECT_QUANTITY("6 kN/m s", 6000.0, (u::Dimension{1, 0, -1}));
  EXPECT_QUANTITY("6 kN/m*s", 6000.0, (u::Dimension{1, 0, -1}));
  EXPECT_QUANTITY("6 m/s*kg", 6.0, (u::Dimension{1, 1, -1}));
}

TEST(UnitsParseQuantity, PowerSyntaxes) {
  EXPECT_QUANTITY("9.81 m/s^2", 9.81, u::kAcceleration);
  EXPECT_QUANTITY("9.81 m/s**2", 9.81, u::kAcceleration);
  EXPECT_QUANTITY("9.81 m/s2", 9.81, u::kAcceleration);
  EXPECT_QUANTITY("9.81 m*s^-2", 9.81, u::kAcceleration);
  EXPECT_QUANTITY("9.81 m s**-2", 9.81, u::kAcceleration);
}

TEST(UnitsParseQuantity, PowersOfScaledUnits) {
  const u::Dimension area{0, 2, 0};
  EXPECT_QUANTITY("3 in2", 3.0 * kInch * kInch, area);
  EXPECT_QUANTITY("3 in^2", 3.0 * kInch * kInch, area);
  EXPECT_QUANTITY("3 mm^2", 3.0 / 1000.0 / 1000.0, area);
  EXPECT_QUANTITY("3 m2", 3.0, area);
  EXPECT_QUANTITY("3 ft^3", 3.0 * kFoot * kFoot * kFoot, (u::Dimension{0, 3, 0}));
  EXPECT_QUANTITY("3 ms^-1", 3000.0, u::kFrequency);
  EXPECT_QUANTITY("3 kip/in^2", 3.0 * kKip / (kInch * kInch), (u::Dimension{1, -1, -2}));
  EXPECT_QUANTITY("3 m^0", 3.0, u::kDimensionless);
  EXPECT_QUANTITY("3 m^+2", 3.0, area);
  EXPECT_QUANTITY("3 m^2.s", 3.0, (u::Dimension{0, 2, 1}));
  EXPECT_QUANTITY("3 m2 s", 3.0, (u::Dimension{0, 2, 1}));
}

TEST(UnitsParseQuantity, WhitespaceVariants) {
  const double stiffness = 850.0 * kKip / kInch;
  for (const char* text : {"850 kip/in", "850kip/in", "850  kip / in", "850\tkip /in",
                           "850 kip/ in", " 850 kip/in ", "850 kip*in^-1", "850 kip in^-1"}) {
    EXPECT_QUANTITY(text, stiffness, u::kStiffness);
  }
  for (const char* text : {"25mm", "25 mm", "25   mm", "25\tmm", "2.5e1mm", "2.5E1 mm"}) {
    EXPECT_QUANTITY(text, 0.025, u::kLength);
  }
  for (const char* text : {"120 kN*s/m", "120kN*s/m", "120 kN * s / m", "120 kN s/m",
                           "120 kN.s/m", "120 kN  s  /  m"}) {
    EXPECT_QUANTITY(text, 120e3, u::kDampingCoefficient);
  }
}

// ---------------------------------------------------------------------------------------
// errors

TEST(UnitsParseQuantityErrors, EmptyText) {
  EXPECT_NE(quantity_error("").find("empty"), std::string::npos);
  EXPECT_NE(quantity_error("   \t ").find("empty"), std::string::npos);
}

TEST(UnitsParseQuantityErrors, NoNumber) {
  for (const char* text : {"mm", "kip/in", "abc", "+", "-", ".", "+-3", "- 3", "in 3", "e5"}) {
    const std::string message = quantity_error(text);
    EXPECT_NE(message.find("does not start with a number"), std::string::npos) << message;
    EXPECT_NE(message.find(std::string("'") + text + "'"), std::string::npos) << message;
  }
}

TEST(UnitsParseQuantityErrors, UnknownUnitNamesItAndListsKnownOnes) {
  const std::string message = quantity_error("5 lbs");
  EXPECT_NE(message.find("unknown unit 'lbs'"), std::string::npos) << message;
  EXPECT_NE(message.find("'5 lbs'"), std::string::npos) << message;
  const std::string list_label = "known units: ";
  const std::size_t list_start = message.find(list_label);
  ASSERT_NE(list_start, std::string::npos) << message;
  std::vector<std::string> listed;
  std::string rest = message.substr(list_start + list_label.size());
  for (std::size_t comma; (comma = rest.find(", ")) != std::string::npos;) {
    listed.push_back(rest.substr(0, comma));
    rest = rest.substr(comma + 2);
  }
  listed.push_back(rest);
  const std::vector<std::string> expected = {
      "kg", "t",  "g",  "gal", "kip", "kips", "k",    "lb",   "lbf",  "N",  "kN", "MN", "m",  "mm",  "cm", "km",
      "in", "inch", "inches", "ft", "foot", "feet", "s", "ms", "min", "Hz", "J",  "kJ", "Pa", "kPa", "MPa", "psi", "ksi"};
  EXPECT_EQ(listed, expected) << message;
  EXPECT_NE(quantity_error("5 kN/furlong").find("'furlong'"), std::string::npos);
  EXPECT_NE(quantity_error("5 gram").find("'gram'"), std::string::npos);
  EXPECT_NE(quantity_error("5 kN*sec").find("'sec'"), std::string::npos);
}

TEST(UnitsParseQuantityErrors, DanglingOperator) {
  for (const char* text : {"5 kN/", "5 kN*", "5 kN.", "5 kN/ ", "5 kN*/m", "5 kN//m",
                           "5 kN / * m"}) {
    const std::string message = quantity_error(text);
    EXPECT_NE(message.find("is not followed by a unit name"), std::string::npos)
        << text << ": " << message;
  }
  EXPECT_NE(quantity_error("5 kN/").find("operator '/'"), std::string::npos);
  EXPECT_NE(quantity_error("5 kN*").find("operator '*'"), std::string::npos);
  for (const char* text : {"5 /s", "5 *m", "5 * m"}) {
    const std::string message = quantity_error(text);
    EXPECT_NE(message.find("has no unit name before it"), std::string::npos)
        << text << ": " << message;
  }
}

TEST(UnitsParseQuantityErrors, NonIntegerPower) {
  {
    const std::string message = quantity_error("5 m^1.5");
    EXPECT_NE(message.find("must be an integer"), std::string::npos) << message;
    EXPECT_NE(message.find("'1.5'"), std::string::npos) << message;
    EXPECT_NE(message.find("'m'"), std::string::npos) << message;
  }
  EXPECT_NE(quantity_error("5 s2.5").find("'2.5'"), std::string::npos);
  EXPECT_NE(quantity_error("5 m^x").find("'x'"), std::string::npos);
  EXPECT_NE(quantity_error("5 m**.5").find("'.5'"), std::string::npos);
  EXPECT_NE(quantity_error("5 m^-").find("'-'"), std::string::npos);
  EXPECT_NE(quantity_error("5 m^").find("must be an integer, got nothing"), std::string::npos);
  EXPECT_NE(quantity_error("5 m^ 2").find("must be an integer"), std::string::npos);
  EXPECT_NE(quantity_error("5 m**").find("must be an integer"), std::string::npos);
}

TEST(UnitsParseQuantityErrors, PowerTooLarge) {
  EXPECT_NE(quantity_error("5 m^100").find("'100'"), std::string::npos);
  EXPECT_NE(quantity_error("5 m^99999999999999999999").find("too large"), std::string::npos);
}

TEST(UnitsParseQuantityErrors, TrailingGarbage) {
  {
    const std::string message = quantity_error("5 m, 3");
    EXPECT_NE(message.find("unexpected text ', 3'"), std::string::npos) << message;
  }
  EXPECT_NE(quantity_error("1.5.3").find("'.3'"), std::string::npos);
  EXPECT_NE(quantity_error("5 3").find("'3'"), std::string::npos);
  EXPECT_NE(quantity_error("5 m (x)").find("'(x)'"), std::string::npos);
  EXPECT_NE(quantity_error("5 m^2x").find("'x'"), std::string::npos);
  EXPECT_NE(quantity_error("5 m-2").find("'-2'"), std::string::npos);
  EXPECT_NE(quantity_error("5 m ^2").find("'^2'"), std::string::npos);
  EXPECT_NE(quantity_error("5 kN/m;").find("';'"), std::string::npos);
  EXPECT_NE(quantity_error("5 kN/1").find("'1'"), std::string::npos);
  EXPECT_NE(quantity_error("0x10").find("'x'"), std::string::npos);
}

TEST(UnitsParseQuantityErrors, NonFiniteValuesAreRejected) {
  {
    const std::string message = quantity_error("1e400");
    EXPECT_NE(message.find("'1e400'"), std::string::npos) << message;
  }
  {
    const std::string message = quantity_error("-1e400 m");
    EXPECT_NE(message.find("'-1e400'"), std::string::npos) << message;
  }
  {
    // Underflow is reported too rather than silently becoming zero.
    const std::string message = quantity_error("1e-400 s");
    EXPECT_NE(message.find("'1e-400'"), std::string::npos) << message;
    EXPECT_NE(message.find("out of range"), std::string::npos) << message;
  }
  for (const char* text : {"nan", "NaN", "inf", "-inf", "+inf", "infinity", "nan m", "inf kN"}) {
    const std::string message = quantity_error(text);
    EXPECT_NE(message.find("not finite"), std::string::npos) << text << ": " << message;
  }
  // Finite number, infinite SI value.
  const std::string message = quantity_error("1e300 km^3");
  EXPECT_NE(message.find("finite"), std::string::npos) << message;
  EXPECT_NE(message.find("'1e300 km^3'"), std::string::npos) << message;
}

TEST(UnitsParseQuantityErrors, ThrowsInvalidArgument) {
  EXPECT_THROW((void)u::parse_quantity("5 furlong"), std::invalid_argument);
  EXPECT_THROW((void)u::parse_quantity(""), std::invalid_argument);
  EXPECT_THROW((void)u::parse_si("5 kg", u::kLength), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// parse_si

TEST(UnitsParseSi, BareNumberIsAlreadySi) {
  EXPECT_DOUBLE_EQ(u::parse_si("0.025", u::kLength), 0.025);
  EXPECT_DOUBLE_EQ(u::parse_si("1.5e8", u::kStiffness), 1.5e8);
  EXPECT_DOUBLE_EQ(u::parse_si(" -3 ", u::kForce), -3.0);
  EXPECT_DOUBLE_EQ(u::parse_si("0.05", u::kDimensionless), 0.05);
}

TEST(UnitsParseSi, MatchingDimensionConverts) {
  EXPECT_DOUBLE_EQ(u::parse_si("850 kip/in", u::kStiffness), 850.0 * kKip / kInch);
  EXPECT_DOUBLE_EQ(u::parse_si("25 mm", u::kLength), 25.0 / 1000.0);
  EXPECT_DOUBLE_EQ(u::parse_si("1800 kip", u::kForce), 1800.0 * kKip);
  EXPECT_DOUBLE_EQ(u::parse_si("120 kN*s/m", u::kDampingCoefficient), 120.0 * 1000.0);
  EXPECT_DOUBLE_EQ(u::parse_si("9.81 m/s2", u::kAcceleration), 9.81);
  EXPECT_DOUBLE_EQ(u::parse_si("2 t", u::kMass), 2000.0);
  EXPECT_DOUBLE_EQ(u::parse_si("20 ms", u::kTime), 0.02);
  EXPECT_DOUBLE_EQ(u::parse_si("5 Hz", u::kFrequency), 5.0);
  EXPECT_DOUBLE_EQ(u::parse_si("3 kJ", u::kEnergy), 3000.0);
  EXPECT_DOUBLE_EQ(u::parse_si("3 N*m", u::kEnergy), 3.0);
  EXPECT_DOUBLE_EQ(u::parse_si("1 Hz*s", u::kDimensionless), 1.0);
}

TEST(UnitsParseSi, WrongDimensionSaysWhatItIsAndWhatWasExpected) {
  EXPECT_EQ(si_error("25 kg", u::kLength), "'25 kg' is a mass (kg); expected a length (m)");
  EXPECT_EQ(si_error(" 0.32 g ", u::kForce),
            "'0.32 g' is an acceleration (m/s2); expected a force (N)");
  EXPECT_EQ(si_error("850 kip", u::kStiffness),
            "'850 kip' is a force (N); expected a stiffness (N/m)");
  EXPECT_EQ(si_error("5 kPa", u::kLength),
            "'5 kPa' is in kg m^-1 s^-2; expected a length (m)");
  EXPECT_EQ(si_error("1 Hz*s", u::kTime),
            "'1 Hz*s' is a dimensionless number; expected a time (s)");
}

TEST(UnitsParseSi, DimensionlessExpectedRejectsUnits) {
  EXPECT_EQ(si_error("5 mm", u::kDimensionless),
            "'5 mm' is a length (m); expected a dimensionless number");
}

TEST(UnitsParseSi, ParseErrorsPassThrough) {
  EXPECT_NE(si_error("5 furlong", u::kLength).find("'furlong'"), std::string::npos);
  EXPECT_NE(si_error("nan", u::kLength).find("not finite"), std::string::npos);
}

}  // namespace

namespace {

TEST(Units, AliasesEngineersWrite) {
  EXPECT_EQ(u::parse_si("850 kips/inch", u::kStiffness), u::parse_si("850 kip/in", u::kStiffness));
  EXPECT_EQ(u::parse_si("850 k/in", u::kStiffness), u::parse_si("850 kip/in", u::kStiffness));
  EXPECT_EQ(u::parse_si("2 inches", u::kLength), 2 * kInch);
  EXPECT_EQ(u::parse_si("3 feet", u::kLength), 3 * kFoot);
  EXPECT_EQ(u::parse_si("1 foot", u::kLength), kFoot);
  EXPECT_EQ(u::parse_si("250 gal", u::kAcceleration), 2.5);
  EXPECT_DOUBLE_EQ(u::parse_si("1800 kip/g", u::kMass), 1800 * kKip / kGee);
}

TEST(Units, AWeightWhereAMassIsExpectedSuggestsDividingByG) {
  const std::string m = si_error("1800 kip", u::kMass);
  EXPECT_NE(m.find("is a force (N); expected a mass (kg)"), std::string::npos) << m;
  EXPECT_NE(m.find("\"1800 kip/g\""), std::string::npos) << m;
  // No such hint for other mix-ups.
  EXPECT_EQ(si_error("1800 kg", u::kForce).find("/g"), std::string::npos);
}

}  // namespace
