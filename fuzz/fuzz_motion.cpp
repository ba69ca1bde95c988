/// libFuzzer target: every ground-motion reader.
///
/// The first byte picks the reader, the rest is its input:
///   'A' parse_at2                      'D' format detection, then that reader (read_motion's path)
///   'T' parse_two_column, units g      't' parse_two_column, units m/s2
///   'S' parse_single_column, units g   's' parse_single_column, units m/s2
///   'B' builtin_motion(rest), rest being the part after "builtin:"
/// any other first byte picks one of these by its value modulo 7. For 'S' and 's' the input
/// may begin with a line "dt=NUMBER" giving dt (default 0.01 s).
///
/// bridgepound::InputError is the one accepted failure. Anything else -- another exception,
/// a crash, a sanitizer report, a hang, an allocation beyond -rss_limit_mb -- is a finding,
/// and so is a record that parses but breaks GroundMotion's contract (checked below): at
/// least one sample, dt positive with a finite reciprocal (Excitation divides by it), every
/// sample finite, and prepare/Excitation giving finite values.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "bridgepound/core/error.hpp"
#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::motion::detail {
// Defined in src/motion/readers.cpp (read_motion's own dispatch, not in the public header).
GroundMotion parse_at2_with_default_units(const std::string& text, const std::string& name,
                                          AccelUnits default_units);
Format detect_format(const std::string& text);
}  // namespace bridgepound::motion::detail

namespace {

namespace bm = bridgepound::motion;

/// Built-in specs asking for more samples than this are not passed on: the library's own
/// bound is 1e7 samples (80 MB, refused above that, see tests), which is legitimate but
/// would make each such input cost a second under ASan.
constexpr double kMaxBuiltinSamples = 1.0e6;

[[noreturn]] void contract_broken(const char* what, const bm::GroundMotion& m) {
  std::fprintf(stderr, "fuzz_motion: contract broken: %s (points %zu, dt %.17g)\n", what,
               m.points(), m.dt_s);
  std::abort();
}

void check(const bm::GroundMotion& m) {
  if (m.points() == 0) contract_broken("a record without samples", m);
  if (!(m.dt_s > 0.0) || !std::isfinite(m.dt_s) || !std::isfinite(1.0 / m.dt_s)) {
    contract_broken("dt not positive, finite and with a finite reciprocal", m);
  }
  for (const double a : m.accel_m_s2) {
    if (!std::isfinite(a)) contract_broken("a sample that is not finite", m);
  }
  if (!std::isfinite(m.duration_s())) contract_broken("duration not finite", m);
  if (!std::isfinite(m.pga_m_s2()) || !std::isfinite(m.pga_time_s())) {
    contract_broken("PGA or its time not finite", m);
  }
  // What an analysis does with it: prepare (the whole record, half of it, and the whole
  // record under a hostile scale factor) and sample the excitation across it.
  for (const auto& [scale, fraction] : {std::pair{1.0, 0.0}, std::pair{1.0, 0.5}, std::pair{-1e300, 0.0}}) {
    bm::GroundMotion p;
    try {
      p = bm::prepare(m, scale, fraction * m.duration_s());
    } catch (const bridgepound::InputError&) {
      continue;  // fewer than two samples, or samples too large once scaled
    }
    for (const double a : p.accel_m_s2) {
      if (!std::isfinite(a)) contract_broken("prepare gave a sample that is not finite", p);
    }
    if (p.points() < 2) contract_broken("prepare kept fewer than two samples", p);
    const bm::Excitation a(p);
    const double end = p.analysis_end_s();
    for (int i = 0; i <= 8; ++i) {
      const double v = a(end * (static_cast<double>(i) / 8.0));
      if (!std::isfinite(v)) contract_broken("Excitation gave a value that is not finite", p);
    }
  }
}

/// The value of `key=` in a builtin query, or `fallback` if absent or unparsable (then the
/// library refuses the spec itself).
double query_value(std::string_view spec, std::string_view key, double fallback) {
  const std::size_t q = spec.find('?');
  if (q == std::string_view::npos) return fallback;
  std::string_view query = spec.substr(q + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view item = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
    if (item.size() > key.size() && item.substr(0, key.size()) == key && item[key.size()] == '=') {
      std::string_view text = item.substr(key.size() + 1);
      if (!text.empty() && text.front() == '+') text.remove_prefix(1);
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (ec == std::errc() && ptr == text.data() + text.size()) return v;
    }
  }
  return fallback;
}

bool builtin_too_long(std::string_view spec) {
  const std::string_view name = spec.substr(0, spec.find('?'));
  double duration = 10.0, dt = 0.0;
  if (name == "sine") dt = 0.005;
  else if (name == "quiet") dt = 0.01;
  else return false;
  duration = query_value(spec, "duration", duration);
  dt = query_value(spec, "dt", dt);
  if (!(duration > 0.0) || !(dt > 0.0)) return false;  // refused by the library
  return !(std::fabs(duration / dt) <= kMaxBuiltinSamples);
}

double single_column_dt(std::string& text) {
  if (text.compare(0, 3, "dt=") != 0) return 0.01;
  const std::size_t eol = text.find('\n');
  const std::string line = text.substr(3, eol == std::string::npos ? std::string::npos : eol - 3);
  text.erase(0, eol == std::string::npos ? text.size() : eol + 1);
  double dt = 0.0;
  const auto [ptr, ec] = std::from_chars(line.data(), line.data() + line.size(), dt);
  (void)ptr;
  return ec == std::errc() ? dt : 0.0;  // 0: the library refuses it
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static constexpr char kModes[] = {'A', 'T', 't', 'S', 's', 'D', 'B'};
  char mode = static_cast<char>(data[0]);
  if (std::string_view("ATtSsDB").find(mode) == std::string_view::npos) {
    mode = kModes[data[0] % sizeof kModes];
  }
  std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string name = "fuzz-input";
  try {
    bm::GroundMotion m;
    switch (mode) {
      case 'A':
        m = bm::parse_at2(text, name);
        break;
      case 'T':
      case 't':
        m = bm::parse_two_column(text, name,
                                 mode == 'T' ? bm::AccelUnits::kG : bm::AccelUnits::kMetersPerSecond2);
        break;
      case 'S':
      case 's': {
        const double dt = single_column_dt(text);
        m = bm::parse_single_column(
            text, name, mode == 'S' ? bm::AccelUnits::kG : bm::AccelUnits::kMetersPerSecond2, dt);
        break;
      }
      case 'D':
        switch (bm::detail::detect_format(text)) {
          case bm::Format::kAt2:
            m = bm::detail::parse_at2_with_default_units(text, name, bm::AccelUnits::kG);
            break;
          case bm::Format::kTwoColumn:
            m = bm::parse_two_column(text, name, bm::AccelUnits::kG);
            break;
          case bm::Format::kSingleColumn:
          case bm::Format::kAuto:
            m = bm::parse_single_column(text, name, bm::AccelUnits::kG, 0.01);
            break;
        }
        break;
      case 'B':
        if (text.size() > 256 || builtin_too_long(text)) return 0;
        m = bm::builtin_motion(text);
        break;
    }
    check(m);
  } catch (const bridgepound::InputError& e) {
    // The expected failure; its message must be buildable.
    if (std::string_view(e.what()).empty()) std::abort();
  }
  return 0;
}
