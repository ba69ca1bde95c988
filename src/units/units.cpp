#include "bridgepound/units/units.hpp"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace bridgepound::units {

namespace {

/// One known unit name. Its SI value is numerator / denominator: decimal submultiples
/// (mm, ms, cm) are written as a division by an exact power of ten so that "25 mm" is the
/// correctly rounded 0.025, and "850 kip/in" is exactly 850 * 4448.2216152605 / 0.0254.
struct UnitDef {
  std::string_view name;
  double numerator;
  double denominator;
  Dimension dimension;
};

constexpr Dimension kPressure{1, -1, -2};

constexpr double kPoundForce_N = 4.4482216152605;
constexpr double kKip_N = 4448.2216152605;

/// In the order the error message lists them.
constexpr UnitDef kUnits[] = {
    {"kg", 1.0, 1.0, kMass},
    {"t", 1e3, 1.0, kMass},
    {"g", kStandardGravity_m_s2, 1.0, kAcceleration},
    {"gal", 1.0, 1e2, kAcceleration},
    {"kip", kKip_N, 1.0, kForce},
    {"kips", kKip_N, 1.0, kForce},
    {"k", kKip_N, 1.0, kForce},
    {"lb", kPoundForce_N, 1.0, kForce},
    {"lbf", kPoundForce_N, 1.0, kForce},
    {"N", 1.0, 1.0, kForce},
    {"kN", 1e3, 1.0, kForce},
    {"MN", 1e6, 1.0, kForce},
    {"m", 1.0, 1.0, kLength},
    {"mm", 1.0, 1e3, kLength},
    {"cm", 1.0, 1e2, kLength},
    {"km", 1e3, 1.0, kLength},
    {"in", 0.0254, 1.0, kLength},
    {"inch", 0.0254, 1.0, kLength},
    {"inches", 0.0254, 1.0, kLength},
    {"ft", 0.3048, 1.0, kLength},
    {"foot", 0.3048, 1.0, kLength},
    {"feet", 0.3048, 1.0, kLength},
    {"s", 1.0, 1.0, kTime},
    {"ms", 1.0, 1e3, kTime},
    {"min", 60.0, 1.0, kTime},
    {"Hz", 1.0, 1.0, kFrequency},
    {"J", 1.0, 1.0, kEnergy},
    {"kJ", 1e3, 1.0, kEnergy},
    {"Pa", 1.0, 1.0, kPressure},
    {"kPa", 1e3, 1.0, kPressure},
    {"MPa", 1e6, 1.0, kPressure},
    {"psi", kPoundForce_N, 0.0254 * 0.0254, kPressure},
    {"ksi", kKip_N, 0.0254 * 0.0254, kPressure},
};

/// Powers beyond this are surely typing errors (and would overflow the exponents).
constexpr int kMaxPower = 99;
/// Bound on each accumulated dimension exponent.
constexpr long kMaxExponent = 10000;

const UnitDef* find_unit(std::string_view name) {
  for (const UnitDef& u : kUnits) {
    if (u.name == name) return &u;
  }
  return nullptr;
}

std::string known_unit_list() {
  std::string out;
  for (const UnitDef& u : kUnits) {
    if (!out.empty()) out += ", ";
    out += u.name;
  }
  return out;
}

// Locale-independent character classes (std::isspace and friends depend on the locale).
constexpr bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
constexpr bool is_digit(char c) { return c >= '0' && c <= '9'; }
constexpr bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
constexpr bool is_operator(char c) { return c == '*' || c == '/' || c == '.'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

/// Result of parsing, with whether any unit was written (a bare number is taken as SI of
/// whatever dimension the caller expects; "5 Hz s" is explicitly dimensionless).
struct Parsed {
  Quantity quantity;
  bool has_unit = false;
};

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(trim(text)) {}

  Parsed parse() {
    if (text_.empty()) {
      fail("empty value: expected a number with an optional unit, e.g. '25 mm'");
    }
    Parsed result;
    double value = parse_number();
    skip_space();
    long mass = 0;
    long length = 0;
    long time = 0;
    if (!at_end()) {
      result.has_unit = true;
      if (peek() == '.' && is_digit(peek_at(1))) unexpected_text();
      if (is_operator(peek())) {
        fail("operator '" + std::string(1, peek()) + "' in " + quoted(text_) +
             " has no unit name before it");
      }
      bool divide = false;
      while (true) {
        const std::size_t name_start = pos_;
        if (!is_letter(peek())) unexpected_text();
        while (!at_end() && is_letter(peek())) ++pos_;
        const std::string_view name = text_.substr(name_start, pos_ - name_start);
        const UnitDef* unit = find_unit(name);
        if (unit == nullptr) {
          fail("unknown unit " + quoted(name) + " in " + quoted(text_) +
               "; known units: " + known_unit_list());
        }
        int power = parse_power(name);
        if (divide) power = -power;

        mass += static_cast<long>(power) * unit->dimension.mass;
        length += static_cast<long>(power) * unit->dimension.length;
        time += static_cast<long>(power) * unit->dimension.time;
        if (std::labs(mass) > kMaxExponent || std::labs(length) > kMaxExponent ||
            std::labs(time) > kMaxExponent) {
          fail("unit " + quoted(text_) + " has too large a power");
        }
        for (int i = 0; i < std::abs(power); ++i) {
          if (power > 0) {
            value = value * unit->numerator / unit->denominator;
          } else {
            value = value / unit->numerator * unit->denominator;
          }
        }

        // Separator: whitespace, '*', '.' multiply; '/' divides the next factor only.
        const bool had_space = skip_space();
        if (at_end()) break;
        const char c = peek();
        if (is_operator(c)) {
          ++pos_;
          skip_space();
          if (at_end() || is_operator(peek())) {
            fail("operator '" + std::string(1, c) + "' in " + quoted(text_) +
                 " is not followed by a unit name");
          }
          divide = (c == '/');
        } else if (had_space && is_letter(c)) {
          divide = false;
        } else {
          unexpected_text();
        }
      }
    }
    if (!std::isfinite(value)) {
      fail(quoted(text_) + " does not give a finite value in SI units");
    }
    result.quantity.value_si = value;
    result.quantity.dimension = Dimension{static_cast<int>(mass), static_cast<int>(length),
                                          static_cast<int>(time)};
    return result;
  }

 private:
  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }
  char peek_at(std::size_t offset) const {
    return pos_ + offset < text_.size() ? text_[pos_ + offset] : '\0';
  }

  /// Skips whitespace; true if there was any.
  bool skip_space() {
    const std::size_t start = pos_;
    while (!at_end() && is_space(peek())) ++pos_;
    return pos_ != start;
  }

  [[noreturn]] void unexpected_text() const {
    fail("unexpected text " + quoted(text_.substr(pos_)) + " in " + quoted(text_) +
         ": expected a number followed by units such as 'kN*s/m' or 'm/s^2'");
  }

  double parse_number() {
    const char* const begin = text_.data();
    const char* const end = begin + text_.size();
    const char* first = begin;
    // std::from_chars rejects a leading '+', which people do write.
    if (*first == '+') {
      ++first;
      if (first == end || *first == '+' || *first == '-') no_number();
    }
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(first, end, value, std::chars_format::general);
    if (ec == std::errc::invalid_argument) no_number();
    const std::string_view number(begin, static_cast<std::size_t>(ptr - begin));
    if (ec == std::errc::result_out_of_range) {
      fail("number " + quoted(number) + " in " + quoted(text_) +
           " is out of range for a double");
    }
    if (!std::isfinite(value)) {
      fail("number " + quoted(number) + " in " + quoted(text_) + " is not finite");
    }
    pos_ = static_cast<std::size_t>(ptr - begin);
    return value;
  }

  [[noreturn]] void no_number() const {
    fail(quoted(text_) + " does not start with a number (expected e.g. '25 mm' or '1.5e8 N/m')");
  }

  /// After a unit name: "^2", "^-1", "**2", or digits appended directly ("s2").
  int parse_power(std::string_view name) {
    bool allow_sign = true;
    if (peek() == '^') {
      ++pos_;
    } else if (peek() == '*' && peek_at(1) == '*') {
      pos_ += 2;
    } else if (is_digit(peek())) {
      allow_sign = false;
    } else {
      return 1;
    }
    const std::size_t start = pos_;
    bool negative = false;
    if (allow_sign && (peek() == '-' || peek() == '+')) {
      negative = peek() == '-';
      ++pos_;
    }
    const std::size_t digits_start = pos_;
    while (!at_end() && is_digit(peek())) ++pos_;
    const bool has_digits = pos_ != digits_start;
    // A fraction ("^1.5", "^.5") or no digits at all ("^", "^x") is not an integer; a '.'
    // followed by a letter is the multiplication in "m^2.s".
    const bool fraction = peek() == '.' && is_digit(peek_at(1));
    if (!has_digits || fraction) {
      std::size_t token_end = pos_;
      while (token_end < text_.size() && !is_space(text_[token_end]) &&
             text_[token_end] != '*' && text_[token_end] != '/') {
        ++token_end;
      }
      const std::string_view token = text_.substr(start, token_end - start);
      fail("power of unit " + quoted(name) + " in " + quoted(text_) +
           " must be an integer, got " + (token.empty() ? std::string("nothing") : quoted(token)));
    }
    const std::string_view digits = text_.substr(digits_start, pos_ - digits_start);
    int magnitude = 0;
    const auto [ptr, ec] =
        std::from_chars(digits.data(), digits.data() + digits.size(), magnitude);
    (void)ptr;
    if (ec != std::errc() || magnitude > kMaxPower) {
      fail("power " + quoted(text_.substr(start, pos_ - start)) + " of unit " + quoted(name) +
           " in " + quoted(text_) + " is too large (at most " + std::to_string(kMaxPower) + ")");
    }
    return negative ? -magnitude : magnitude;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

/// "a length (m)" and the like, or empty where the dimension has no common name.
std::string common_name(Dimension d) {
  if (d == kLength) return "a length (m)";
  if (d == kMass) return "a mass (kg)";
  if (d == kTime) return "a time (s)";
  if (d == kForce) return "a force (N)";
  if (d == kStiffness) return "a stiffness (N/m)";
  if (d == kDampingCoefficient) return "a damping coefficient (N s/m)";
  if (d == kVelocity) return "a velocity (m/s)";
  if (d == kAcceleration) return "an acceleration (m/s2)";
  if (d == kEnergy) return "an energy (J)";
  if (d == kFrequency) return "a frequency (Hz)";
  if (d == kDimensionless) return "a dimensionless number";
  return {};
}

void append_power(std::string& out, std::string_view symbol, int power) {
  if (power == 0) return;
  if (!out.empty()) out += ' ';
  out += symbol;
  if (power != 1) out += '^' + std::to_string(power);
}

}  // namespace

std::string describe(Dimension d) {
  std::string name = common_name(d);
  if (!name.empty()) return name;
  std::string out;
  append_power(out, "kg", d.mass);
  append_power(out, "m", d.length);
  append_power(out, "s", d.time);
  return out;
}

std::string si_unit(Dimension d) {
  if (d == kLength) return "m";
  if (d == kMass) return "kg";
  if (d == kTime) return "s";
  if (d == kForce) return "N";
  if (d == kStiffness) return "N/m";
  if (d == kDampingCoefficient) return "N s/m";
  if (d == kVelocity) return "m/s";
  if (d == kAcceleration) return "m/s2";
  if (d == kEnergy) return "J";
  if (d == kFrequency) return "Hz";
  std::string out;
  append_power(out, "kg", d.mass);
  append_power(out, "m", d.length);
  append_power(out, "s", d.time);
  return out;
}

Quantity parse_quantity(std::string_view text) { return Parser(text).parse().quantity; }

double parse_si(std::string_view text, Dimension expected) {
  const Parsed parsed = Parser(text).parse();
  if (!parsed.has_unit) return parsed.quantity.value_si;
  const Dimension actual = parsed.quantity.dimension;
  if (actual == expected) return parsed.quantity.value_si;
  // Unnamed dimensions read "'5 kPa' is in kg m^-1 s^-2; expected a length (m)".
  const std::string what =
      common_name(actual).empty() ? "in " + describe(actual) : describe(actual);
  std::string hint;
  if (expected == kMass && actual == kForce)  // a weight, as US practice gives a deck's
    hint = ": for the mass whose weight that is, divide by g, e.g. \"" + std::string(trim(text)) + "/g\"";
  throw std::invalid_argument(quoted(trim(text)) + " is " + what + "; expected " +
                              describe(expected) + hint);
}

}  // namespace bridgepound::units
