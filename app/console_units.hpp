#pragma once
// The console summary's figures in SI (m, N, J, N s/m) or in US units (in, kip, kip*in,
// kip*s/in), as --units asks; the result files stay SI.

#include <fmt/format.h>

#include <string>

#include "bridgepound/core/error.hpp"

namespace bridgepound::cli {

class ConsoleUnits {
 public:
  /// "si" or "us"; InputError naming --units otherwise.
  explicit ConsoleUnits(const std::string& system = "si") {
    if (system == "us") us_ = true;
    else if (system != "si")
      throw InputError({"command line", 0, "--units", system, "expected si (m, N, J) or us (in, kip, kip*in)"});
  }
  std::string length(double m) const { return us_ ? num(m / kInch, "in") : num(m, "m"); }
  std::string force(double n) const { return us_ ? num(n / kKip, "kip") : num(n, "N"); }
  std::string energy(double j) const { return us_ ? num(j / (kKip * kInch), "kip*in") : num(j, "J"); }
  std::string velocity(double v) const { return us_ ? num(v / kInch, "in/s") : num(v, "m/s"); }
  std::string impulse(double ns) const { return us_ ? num(ns / kKip, "kip*s") : num(ns, "N s"); }
  std::string damping(double c) const { return us_ ? num(c / (kKip / kInch), "kip*s/in") : num(c, "N s/m"); }
  std::string stiffness(double k) const { return us_ ? num(k / (kKip / kInch), "kip/in") : num(k, "N/m"); }
  bool us() const { return us_; }

 private:
  static constexpr double kInch = 0.0254, kKip = 4448.2216152605;
  static std::string num(double v, const char* unit) { return fmt::format("{:.4g} {}", v, unit); }
  bool us_ = false;
};

}  // namespace bridgepound::cli
