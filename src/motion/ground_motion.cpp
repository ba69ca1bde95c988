/// GroundMotion's derived figures, read_motion (dispatch on source and format) and prepare
/// (scale and truncation).

#include "bridgepound/motion/ground_motion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/units/units.hpp"
#include "readers.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define BRIDGEPOUND_AVX2_SAMPLE 1
#else
#define BRIDGEPOUND_AVX2_SAMPLE 0
#endif

namespace bridgepound::motion {

const char* accel_units_name(AccelUnits units) {
  switch (units) {
    case AccelUnits::kG: return "g";
    case AccelUnits::kMetersPerSecond2: return "m/s2";
    case AccelUnits::kCentimetersPerSecond2: return "cm/s2";
    case AccelUnits::kInchesPerSecond2: return "in/s2";
    case AccelUnits::kFeetPerSecond2: return "ft/s2";
  }
  return "?";
}

std::optional<AccelUnits> parse_accel_units(std::string_view text) {
  if (text == "g") return AccelUnits::kG;
  if (text == "gal" || text == "Gal") return AccelUnits::kCentimetersPerSecond2;
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  const std::string_view length = text.substr(0, slash), per = text.substr(slash);
  if (per != "/s2" && per != "/s^2" && per != "/s/s") return std::nullopt;
  if (length == "m") return AccelUnits::kMetersPerSecond2;
  if (length == "cm") return AccelUnits::kCentimetersPerSecond2;
  if (length == "in") return AccelUnits::kInchesPerSecond2;
  if (length == "ft") return AccelUnits::kFeetPerSecond2;
  return std::nullopt;
}

double accel_to_si(double value, AccelUnits units) {
  switch (units) {
    case AccelUnits::kG: return value * bridgepound::units::kStandardGravity_m_s2;
    case AccelUnits::kMetersPerSecond2: return value;
    case AccelUnits::kCentimetersPerSecond2: return value / 100.0;
    case AccelUnits::kInchesPerSecond2: return value * 0.0254;
    case AccelUnits::kFeetPerSecond2: return value * 0.3048;
  }
  return value;
}

#if BRIDGEPOUND_AVX2_SAMPLE
namespace {

/// Excitation::sample four values at a time: k = first + j stride as int32 (exact in a
/// double), t = k h, s = t / dt as t * (1 / dt), i = trunc(s), f = s - i, a[i] + f (a[i+1] -
/// a[i]), each the scalar operation; a group with a time <= 0, past the record or beyond
/// int32 is left to the scalar path (returns its first j).
[[gnu::target("avx2")]] long sample_avx2(const double* a, std::size_t n, double inv_dt, double h, long first,
                                         long stride, long count, double* out) {
  const long limit = std::numeric_limits<int>::max();
  if (n < 2 || first < 0 || stride <= 0 || first + (count + 4) * stride >= limit) return 0;
  const __m256d hv = _mm256_set1_pd(h), inv = _mm256_set1_pd(inv_dt), zero = _mm256_setzero_pd();
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));  // gather every lane
  const __m128i last = _mm_set1_epi32(static_cast<int>(n - 1));
  const __m128i steps = _mm_setr_epi32(0, static_cast<int>(stride), static_cast<int>(2 * stride),
                                       static_cast<int>(3 * stride));
  long j = 0;
  for (; j + 4 <= count; j += 4) {
    const __m128i k = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(first + j * stride)), steps);
    const __m256d t = _mm256_mul_pd(_mm256_cvtepi32_pd(k), hv);
    const __m256d s = _mm256_mul_pd(t, inv);
    const __m128i i = _mm256_cvttpd_epi32(s);
    // Every t > 0 and every i + 1 < n (i < n - 1), else the scalar path takes over.
    const int positive = _mm256_movemask_pd(_mm256_cmp_pd(t, zero, _CMP_GT_OQ));
    const int inside = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmplt_epi32(i, last)));
    if (positive != 0xf || inside != 0xf) break;
    const __m256d f = _mm256_sub_pd(s, _mm256_cvtepi32_pd(i));
    const __m256d a0 = _mm256_mask_i32gather_pd(zero, a, i, all, 8);
    const __m256d a1 = _mm256_mask_i32gather_pd(zero, a + 1, i, all, 8);
    _mm256_storeu_pd(out + j, _mm256_add_pd(a0, _mm256_mul_pd(f, _mm256_sub_pd(a1, a0))));
  }
  return j;
}

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

}  // namespace
#endif

void Excitation::sample(double h, long first, long stride, long count, double* out) const {
  long j = 0;
  while (j < count) {
#if BRIDGEPOUND_AVX2_SAMPLE
    if (cpu_has_avx2()) j += sample_avx2(a_, n_, inv_dt_, h, first + j * stride, stride, count - j, out + j);
#endif
    // The group the fast path stopped at (or the last few) the scalar way.
    for (const long end = std::min(count, j + 4); j < end; ++j)
      out[j] = (*this)(static_cast<double>(first + j * stride) * h);
  }
}

namespace {

constexpr std::string_view kBuiltinPrefix = "builtin:";

std::string format_double(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

/// Index of the first sample with the largest |a| (0 for an empty record).
std::size_t peak_index(const std::vector<double>& a) {
  std::size_t best = 0;
  double peak = -1.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double v = std::fabs(a[i]);
    if (v > peak) {
      peak = v;
      best = i;
    }
  }
  return best;
}

std::string read_file(const std::string& path) {
  return core::read_input_file(path, limits::kRecordFileBytes, "motion.source", "the ground-motion record");
}

}  // namespace

double GroundMotion::duration_s() const {
  return accel_m_s2.empty() ? 0.0 : static_cast<double>(accel_m_s2.size() - 1) * dt_s;
}

double GroundMotion::pga_m_s2() const {
  return accel_m_s2.empty() ? 0.0 : std::fabs(accel_m_s2[peak_index(accel_m_s2)]);
}

double GroundMotion::pga_time_s() const {
  return accel_m_s2.empty() ? 0.0 : static_cast<double>(peak_index(accel_m_s2)) * dt_s;
}

GroundMotion read_motion(const MotionRequest& request) {
  const std::string& source = request.source;
  if (source.compare(0, kBuiltinPrefix.size(), kBuiltinPrefix) == 0) {
    GroundMotion m = builtin_motion(source.substr(kBuiltinPrefix.size()));
    m.source = source;
    return m;
  }
  if (source.empty()) {
    throw InputError(InputErrorInfo{"", 0, "motion.source", "",
                                    "a record file path or builtin:NAME (see `bridgepound "
                                    "motion`)"});
  }
  const std::string text = read_file(source);
  const Format format =
      request.format == Format::kAuto ? detail::detect_format(text) : request.format;
  GroundMotion m;
  switch (format) {
    case Format::kAt2:
      m = detail::parse_at2_with_default_units(text, source, request.units);
      break;
    case Format::kTwoColumn:
      m = parse_two_column(text, source, request.units);
      break;
    case Format::kSingleColumn:
    case Format::kAuto:
      m = parse_single_column(text, source, request.units, request.dt_s);
      break;
  }
  m.source = source;
  return m;
}

GroundMotion prepare(GroundMotion&& raw, double scale, double duration_s, double pad_s) {
  // In place: the record's values become the motion's (no copy of them).
  if (!std::isfinite(pad_s) || pad_s < 0.0 || pad_s > kMaxPad_s) {
    throw InputError(InputErrorInfo{"", 0, "motion.pad", format_double(pad_s),
                                    "seconds of zero ground acceleration after the record, 0 to " +
                                        format_double(kMaxPad_s)});
  }
  if (pad_s > 0.0 && !raw.accel_m_s2.empty()) {
    const double extra = std::ceil(pad_s / raw.dt_s - 1e-9);
    if (!(extra < static_cast<double>(kMaxPoints)) || static_cast<double>(raw.points()) + extra > kMaxPoints)
      throw InputError(InputErrorInfo{"", 0, "motion.pad", format_double(pad_s),
                                      fmt::format("a record of at most {:g} points with its padding (dt {} s)",
                                                  kMaxPoints, format_double(raw.dt_s))});
    raw.accel_m_s2.resize(raw.points() + static_cast<std::size_t>(extra), 0.0);
    raw.description += fmt::format(" + {} s of zeros (motion.pad)", format_double(pad_s));
  }
  GroundMotion& record = raw;
  if (!std::isfinite(scale)) {
    throw InputError(InputErrorInfo{"", 0, "motion.scale", format_double(scale),
                                    "a finite scale factor"});
  }
  if (!std::isfinite(duration_s) || duration_s < 0.0) {
    throw InputError(InputErrorInfo{"", 0, "motion.duration", format_double(duration_s),
                                    "a finite duration >= 0 s (0 = the whole record)"});
  }
  GroundMotion& out = record;
  if (duration_s > 0.0 && !record.accel_m_s2.empty()) {
    const double last_t = record.duration_s();
    if (duration_s > last_t + 1e-9) {
      throw InputError(InputErrorInfo{
          "", 0, "motion.duration", format_double(duration_s),
          "at most the record's duration, " + format_double(last_t) + " s (" +
              std::to_string(record.points()) + " points at dt " + format_double(record.dt_s) +
              " s, " + record.source + (pad_s > 0.0 ? ", with motion.pad" : "") + "); asked for " +
              format_double(duration_s) + " s. For free vibration after the record, add seconds of zero "
              "ground acceleration with motion.pad (--set motion.pad=" +
              format_double(std::ceil(duration_s - last_t + pad_s)) + ")"});
    }
    // Keep samples 0..k, k the first index with k dt >= duration (to within 1e-9 dt).
    const double dt = record.dt_s;
    const double threshold = duration_s - 1e-9 * dt;
    const std::size_t last_index = record.points() - 1;
    const double guess = std::ceil(threshold / dt);
    std::size_t k = guess <= 0.0 ? 0
                    : guess >= static_cast<double>(last_index)
                        ? last_index
                        : static_cast<std::size_t>(guess);
    while (k > 0 && static_cast<double>(k - 1) * dt >= threshold) --k;
    while (k < last_index && static_cast<double>(k) * dt < threshold) ++k;
    out.accel_m_s2.resize(k + 1);
  } else if (duration_s > 0.0 && duration_s > 1e-9) {
    throw InputError(InputErrorInfo{"", 0, "motion.duration", format_double(duration_s),
                                    "at most the record's duration, 0 s (the record " +
                                        record.source + " is empty)"});
  }
  if (out.points() < 2)
    throw InputError(InputErrorInfo{"", 0, duration_s > 0.0 ? "motion.duration" : "motion.source",
                                    duration_s > 0.0 ? format_double(duration_s) : record.source,
                                    "a record of at least two samples to analyse (one step)"});
  if (duration_s > 0.0) out.end_s = duration_s;
  // Every scaled sample finite, and small enough that the excitation between two samples,
  // a_i + f (a_i+1 - a_i), cannot overflow: |a| <= DBL_MAX / 2.
  constexpr double kMaxAccel = std::numeric_limits<double>::max() / 2.0;
  for (std::size_t i = 0; i < out.accel_m_s2.size(); ++i) {
    double& a = out.accel_m_s2[i];
    const double unscaled = a;
    a *= scale;
    if (!(std::fabs(a) <= kMaxAccel)) {
      const bool scaled = scale != 1.0;
      throw InputError(InputErrorInfo{
          "", 0, scaled ? "motion.scale" : "motion.source",
          scaled ? format_double(scale) : record.source,
          "a record whose every scaled sample is finite and at most " + format_double(kMaxAccel) +
              " m/s2 in magnitude; sample " + std::to_string(i) + " at t = " +
              format_double(static_cast<double>(i) * record.dt_s) + " s is " +
              format_double(unscaled) + " m/s2" + (scaled ? " before scaling" : "")});
    }
  }
  return std::move(out);
}


GroundMotion prepare(const GroundMotion& raw, double scale, double duration_s, double pad_s) {
  return prepare(GroundMotion(raw), scale, duration_s, pad_s);
}

}  // namespace bridgepound::motion
