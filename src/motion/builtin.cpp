/// Built-in records: a deterministic synthetic El Centro-like record, a sine and quiet.
///
/// The synthetic record must be the same to the last bit with every compiler and on every
/// machine. Its generation therefore uses only IEEE-754 basic operations (+ - * /) in a
/// fixed order, no libm transcendental function, and this file is compiled with
/// -ffp-contract=off (no fused multiply-add; see CMakeLists.txt). It also assumes
/// double-precision SSE-style arithmetic (x86-64, AArch64), not the x87's excess precision.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/motion/ground_motion.hpp"
#include "bridgepound/units/units.hpp"

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

namespace bridgepound::motion {
namespace {

constexpr std::string_view kAccepted =
    "builtin:synthetic[?seed=N], builtin:sine?amplitude=A&frequency=F&duration=D&dt=H&phase=P "
    "(m/s2, Hz, s, s, rad; each optional, defaults 1, 1, 10, 0.005, 0) or "
    "builtin:quiet?duration=D&dt=H (s, s; defaults 10, 0.01), with duration and dt "
    "positive and every value a finite number";

/// At most this many samples in a sine or quiet record (80 MB).
constexpr double kMaxPoints = 1.0e7;

// ---- synthetic record ---------------------------------------------------------------
//
// Kanai-Tajimi filtered white noise under a Jennings-type envelope:
//   x'' + 2 zeta_g omega_g x' + omega_g^2 x = -w(t),   a(t) = e(t) * (-(2 zeta_g omega_g x' +
//   omega_g^2 x)),
// the filter's absolute acceleration. w is unit-variance noise drawn every 0.01 s
// (splitmix64 with seed kSyntheticSeed; each value the sum of 12 uniforms minus 6) and
// interpolated linearly between draws. The filter is integrated from rest with Newmark's
// average-acceleration rule at h = dt / 10. Envelope e(t) = (t / 2 s)^2 for t < 2 s, 1 up to
// 7 s, exp(-0.25 (t - 7 s)) after (exp computed arithmetically). The result is scaled so
// that its PGA is exactly 0.32 g.

constexpr std::uint64_t kSyntheticSeed = 19400519;  // the El Centro earthquake, 1940-05-19
constexpr double kSyntheticDt = 0.01;               // s
constexpr std::size_t kSyntheticPoints = 2001;      // t = 0 .. 20 s
constexpr int kSubsteps = 10;
constexpr double kOmegaG = 15.6;    // rad/s
constexpr double kZetaG = 0.6;
constexpr double kRiseEnd = 2.0;    // s, t1: end of the (t/t1)^2 rise
constexpr double kStrongEnd = 7.0;  // s, t2: end of the strong phase
constexpr double kDecay = 0.25;     // 1/s, c in exp(-c (t - t2))
constexpr double kSyntheticPga = 0.32 * units::kStandardGravity_m_s2;

/// splitmix64 (Steele, Lea, Flood 2014): integer operations only.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform on [0, 1): the top 53 bits, exactly representable.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Approximately standard normal: sum of 12 uniforms minus 6 (mean 0, variance 1).
  double gaussian() {
    double sum = 0.0;
    for (int i = 0; i < 12; ++i) sum += uniform();
    return sum - 6.0;
  }

 private:
  std::uint64_t state_;
};

/// exp(x) for moderate |x| with + - * / only: x / 2^10, a Taylor polynomial of order 12
/// (Horner), squared back 10 times. Relative error about 1e-13 for |x| < 10.
double arithmetic_exp(double x) {
  constexpr int kHalvings = 10;
  constexpr int kOrder = 12;
  const double r = x / 1024.0;  // 2^kHalvings, exact
  double p = 1.0;
  for (int k = kOrder; k >= 1; --k) p = 1.0 + p * r / static_cast<double>(k);
  for (int i = 0; i < kHalvings; ++i) p = p * p;
  return p;
}

double envelope(double t) {
  if (t < kRiseEnd) {
    const double s = t / kRiseEnd;
    return s * s;
  }
  if (t <= kStrongEnd) return 1.0;
  return arithmetic_exp(-kDecay * (t - kStrongEnd));
}

std::vector<double> make_synthetic(std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<double> noise(kSyntheticPoints);
  for (double& w : noise) w = rng.gaussian();

  const double c = 2.0 * kZetaG * kOmegaG;  // filter damping, 1/s
  const double k = kOmegaG * kOmegaG;       // filter stiffness, 1/s2
  const double h = kSyntheticDt / static_cast<double>(kSubsteps);
  const double a0 = 4.0 / (h * h);
  const double a1 = 2.0 / h;
  const double a2 = 4.0 / h;
  const double k_eff = k + c * a1 + a0;

  std::vector<double> out(kSyntheticPoints);
  double x = 0.0;
  double v = 0.0;
  double acc = -noise[0];  // x'' at rest: the forcing alone
  out[0] = (0.0 - (c * v + k * x)) * envelope(0.0);  // +0: at rest and under a zero envelope
  for (std::size_t j = 0; j + 1 < kSyntheticPoints; ++j) {
    const double w0 = noise[j];
    const double dw = noise[j + 1] - noise[j];
    for (int m = 1; m <= kSubsteps; ++m) {
      const double f = -(w0 + dw * (static_cast<double>(m) / static_cast<double>(kSubsteps)));
      const double rhs = f + (a0 * x + a2 * v + acc) + c * (a1 * x + v);
      const double x_new = rhs / k_eff;
      const double v_new = a1 * (x_new - x) - v;
      const double acc_new = a0 * (x_new - x) - a2 * v - acc;
      x = x_new;
      v = v_new;
      acc = acc_new;
    }
    const double t = static_cast<double>(j + 1) * kSyntheticDt;
    out[j + 1] = (0.0 - (c * v + k * x)) * envelope(t);
  }

  // Scale to the target PGA, then make the peak exactly the target (the product can be off
  // by an ulp) and no other sample above it.
  double peak = 0.0;
  std::size_t peak_at = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (std::fabs(out[i]) > peak) {
      peak = std::fabs(out[i]);
      peak_at = i;
    }
  }
  const double scale = kSyntheticPga / peak;
  for (double& a : out) {
    a *= scale;
    if (a > kSyntheticPga) a = kSyntheticPga;
    if (a < -kSyntheticPga) a = -kSyntheticPga;
  }
  out[peak_at] = out[peak_at] < 0.0 ? -kSyntheticPga : kSyntheticPga;
  return out;
}

constexpr const char* kSyntheticDescription =
    "synthetic El Centro-like record (Kanai-Tajimi omega_g=15.6 rad/s, zeta_g=0.6, "
    "Jennings-type envelope 2/7 s, exp(-0.25 t) decay, PGA 0.32 g, dt 0.01 s, 20 s)";

// ---- sine and quiet -----------------------------------------------------------------

std::string format_double(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

[[noreturn]] void fail(const std::string& source, const std::string& why) {
  throw InputError(
      InputErrorInfo{"", 0, "motion.source", source, why + "; accepted: " + std::string(kAccepted)});
}

/// Parses "k=v&k=v" into `params`, which holds the accepted keys with their defaults.
void parse_parameters(std::string_view query, std::map<std::string, double>& params,
                      const std::string& name, const std::string& source) {
  std::map<std::string, bool> seen;
  bool more = !query.empty();  // "name?" alone is "name"; "name?a=1&" is an error
  while (more) {
    const std::size_t amp = query.find('&');
    const std::string_view item = query.substr(0, amp);
    more = amp != std::string_view::npos;
    query = more ? query.substr(amp + 1) : std::string_view();
    const std::size_t eq = item.find('=');
    const std::string key(item.substr(0, eq));
    if (eq == std::string_view::npos || key.empty()) {
      fail(source, "parameters written as key=value separated by '&', not '" +
                       std::string(item) + "'");
    }
    const auto it = params.find(key);
    if (it == params.end()) {
      std::string known;
      for (const auto& [k, v] : params) known += (known.empty() ? "" : ", ") + k;
      fail(source, "unknown parameter '" + key + "' for builtin:" + name + " (it takes " +
                       (known.empty() ? std::string("none") : known) + ")");
    }
    if (seen[key]) fail(source, "parameter '" + key + "' given twice");
    seen[key] = true;
    std::string_view text = item.substr(eq + 1);
    if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') {
      text.remove_prefix(1);
    }
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() ||
        !std::isfinite(value)) {
      fail(source, "a finite number for '" + key + "', not '" + std::string(text) + "'");
    }
    it->second = value;
  }
}

/// Number of intervals of a sine or quiet record, checking duration and dt.
std::size_t intervals(double duration, double dt, const std::string& source) {
  if (!(duration > 0.0 && duration <= limits::kDuration_s))
    fail(source, "a positive duration of at most " + format_double(limits::kDuration_s) + " s, not " + format_double(duration));
  if (!(dt >= limits::kRecordDtMin_s && dt <= limits::kRecordDtMax_s)) {
    fail(source, "a dt of " + format_double(limits::kRecordDtMin_s) + " to " + format_double(limits::kRecordDtMax_s) +
                     " s, not " + format_double(dt));
  }
  const double n = std::round(duration / dt);
  if (!(n >= 1.0)) fail(source, "a duration of at least one dt");
  if (!std::isfinite(n * dt)) fail(source, "a duration that stays finite once rounded to whole steps of dt");
  if (n + 1.0 > kMaxPoints) {
    fail(source, "at most " + format_double(kMaxPoints) + " samples (duration / dt = " +
                     format_double(n) + ")");
  }
  return static_cast<std::size_t>(n);
}

}  // namespace

GroundMotion builtin_motion(const std::string& spec) {
  const std::string source = "builtin:" + spec;
  const std::size_t q = spec.find('?');
  const std::string name = spec.substr(0, q);
  const std::string_view query =
      q == std::string::npos ? std::string_view() : std::string_view(spec).substr(q + 1);

  GroundMotion m;
  m.source = source;
  if (name == "synthetic") {
    std::map<std::string, double> p{{"seed", static_cast<double>(kSyntheticSeed)}};
    parse_parameters(query, p, name, source);
    const double seed = p["seed"];
    if (!(seed >= 0.0 && seed < 9007199254740992.0 && seed == std::floor(seed)))
      fail(source, "a whole number 0 <= seed < 2^53, not " + format_double(seed));
    static const std::vector<double> kRecord = make_synthetic(kSyntheticSeed);
    m.dt_s = kSyntheticDt;
    m.accel_m_s2 = seed == static_cast<double>(kSyntheticSeed) ? kRecord : make_synthetic(static_cast<std::uint64_t>(seed));
    m.description = kSyntheticDescription;
    if (seed != static_cast<double>(kSyntheticSeed)) m.description += ", seed " + format_double(seed);
    return m;
  }
  if (name == "sine") {
    std::map<std::string, double> p{{"amplitude", 1.0}, {"frequency", 1.0}, {"duration", 10.0},
                                    {"dt", 0.005},      {"phase", 0.0}};
    parse_parameters(query, p, name, source);
    const double amplitude = p["amplitude"];
    const double frequency = p["frequency"];
    const double phase = p["phase"];
    const double dt = p["dt"];
    if (frequency < 0.0) fail(source, "a frequency >= 0 Hz, not " + format_double(frequency));
    const std::size_t n = intervals(p["duration"], dt, source);
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    m.dt_s = dt;
    m.accel_m_s2.resize(n + 1);
    for (std::size_t i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) * dt;
      m.accel_m_s2[i] = amplitude * std::sin(kTwoPi * frequency * t + phase);
      // sin of an infinite argument is NaN: 2 pi F t + P must stay finite.
      if (!std::isfinite(m.accel_m_s2[i])) {
        fail(source, "a frequency, duration and phase for which 2 pi F t + P is finite, not "
                     "frequency " + format_double(frequency) + " Hz at t = " + format_double(t) +
                     " s with phase " + format_double(phase));
      }
    }
    m.description = "sine amplitude " + format_double(amplitude) + " m/s2, " +
                    format_double(frequency) + " Hz";
    if (phase != 0.0) m.description += ", phase " + format_double(phase) + " rad";
    m.description += ", " + format_double(m.duration_s()) + " s at dt " + format_double(dt) + " s";
    return m;
  }
  if (name == "quiet") {
    std::map<std::string, double> p{{"duration", 10.0}, {"dt", 0.01}};
    parse_parameters(query, p, name, source);
    const double dt = p["dt"];
    const std::size_t n = intervals(p["duration"], dt, source);
    m.dt_s = dt;
    m.accel_m_s2.assign(n + 1, 0.0);
    m.description = "quiet (no ground motion), " + format_double(m.duration_s()) + " s at dt " +
                    format_double(dt) + " s";
    return m;
  }
  fail(source, "a known built-in record, not '" + name + "'");
}

std::vector<BuiltinInfo> builtin_list() {
  return {
      {"synthetic", std::string(kSyntheticDescription) + "; synthetic?seed=N: another record of the same kind"},
      {"sine",
       "sine?amplitude=A&frequency=F&duration=D&dt=H&phase=P: A sin(2 pi F t + P) "
       "(m/s2, Hz, s, s, rad; defaults 1, 1, 10, 0.005, 0)"},
      {"quiet", "quiet?duration=D&dt=H: no ground motion, for free vibration (s, s; defaults 10, "
                "0.01)"},
  };
}

}  // namespace bridgepound::motion
