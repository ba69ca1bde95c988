#pragma once
/// Numbers with units, as bridge files may write them ("850 kip/in", "25 mm", "120 kN*s/m").
/// Everything inside bridgepound is SI (kg, m, s, N, J); this is the only place units live.

#include <string>
#include <string_view>

namespace bridgepound::units {

/// Physical dimension as integer exponents of mass, length and time.
struct Dimension {
  int mass = 0;
  int length = 0;
  int time = 0;
  friend bool operator==(const Dimension&, const Dimension&) = default;
};

inline constexpr Dimension kDimensionless{0, 0, 0};
inline constexpr Dimension kMass{1, 0, 0};
inline constexpr Dimension kLength{0, 1, 0};
inline constexpr Dimension kTime{0, 0, 1};
inline constexpr Dimension kFrequency{0, 0, -1};
inline constexpr Dimension kForce{1, 1, -2};
inline constexpr Dimension kStiffness{1, 0, -2};        ///< N/m
inline constexpr Dimension kDampingCoefficient{1, 0, -1};  ///< N s/m
inline constexpr Dimension kVelocity{0, 1, -1};
inline constexpr Dimension kAcceleration{0, 1, -2};
inline constexpr Dimension kEnergy{1, 2, -2};

/// Standard gravity, m/s2 (the unit "g").
inline constexpr double kStandardGravity_m_s2 = 9.80665;

/// A value in SI together with its dimension.
struct Quantity {
  double value_si = 0.0;
  Dimension dimension;
};

/// "kg m s^-2"-style text for error messages, e.g. "N/m" for kStiffness where a common
/// name exists.
std::string describe(Dimension d);

/// The SI unit of a dimension as the parser reads it: "m", "kg", "N", "N/m", "N s/m", "m/s",
/// "m/s2", "s", "J", "Hz", or "kg^a m^b s^c".
std::string si_unit(Dimension d);

/// Parses "NUMBER [UNIT]" where UNIT is a product or quotient of known unit names, with
/// optional integer powers: "850 kip/in", "1.2e5 kN*s/m", "9.81 m/s^2", "9.81 m/s2",
/// "120 kN s/m" (a space multiplies). A bare number is dimensionless.
/// Known names: kg, t (tonne), g (standard gravity, an acceleration), gal (cm/s2), kip
/// (kips, k), lb and lbf (pound-force), N, kN, MN, m, mm, cm, km, in (inch, inches), ft
/// (foot, feet), s, ms, min, Hz, J, kJ, Pa, kPa, MPa.
/// Throws std::invalid_argument with a sentence on what is wrong (unknown unit, bad
/// number, trailing text). The caller adds file, line and key.
Quantity parse_quantity(std::string_view text);

/// Parses `text` and checks that its dimension is `expected`; a bare number is taken as
/// already SI in that dimension. Throws std::invalid_argument when the dimension differs
/// ("'25 kg' is a mass; expected a length (m)"); a force where a mass is expected (a
/// weight) suggests dividing by g.
double parse_si(std::string_view text, Dimension expected);

}  // namespace bridgepound::units
