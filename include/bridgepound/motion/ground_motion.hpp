#pragma once
/// Ground-motion records: reading them (PEER AT2, two-column, single-column text, built-in
/// synthetic, sine and quiet records), and the piecewise-linear ground acceleration a_g(t)
/// that every integrator uses.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bridgepound::motion {

/// How to read a record file.
enum class Format { kAuto, kAt2, kTwoColumn, kSingleColumn };

/// Units of a record's acceleration values: named by its header, or by motion.units where
/// the file does not say.
enum class AccelUnits {
  kG,                      ///< standard gravity, x 9.80665
  kMetersPerSecond2,
  kCentimetersPerSecond2,  ///< gal, / 100
  kInchesPerSecond2,       ///< x 0.0254
  kFeetPerSecond2,         ///< x 0.3048
};
/// "g", "m/s2", "cm/s2", "in/s2", "ft/s2".
const char* accel_units_name(AccelUnits units);
/// motion.units as written: g, m/s2, cm/s2 (and gal), in/s2, ft/s2, also with ^2 for the
/// 2, and "/s/s"; nothing for any other text.
std::optional<AccelUnits> parse_accel_units(std::string_view text);
/// A value in `units` in m/s2: the record's own arithmetic (gal divided by 100, so a gal
/// record equals the same values in m/s2 written as v / 100, to the bit).
double accel_to_si(double value, AccelUnits units);

/// What the user asked for: a path or "builtin:NAME[?k=v&...]", and how to read it.
struct MotionRequest {
  std::string source;               ///< path, or builtin:synthetic, builtin:sine?..., builtin:quiet?...
  Format format = Format::kAuto;
  AccelUnits units = AccelUnits::kG;  ///< for files whose header does not give units
  double dt_s = 0.0;                ///< required for single-column files; 0 = not given
};

/// A uniformly sampled record of ground acceleration (m/s2), sample i at t = i * dt_s.
/// Immutable once read; scale and truncation are applied by `prepare`.
struct GroundMotion {
  std::string source;       ///< as requested (path or builtin:...)
  std::string description;  ///< event/station line of the header, or the built-in's parameters
  double dt_s = 0.0;
  std::vector<double> accel_m_s2;  ///< samples, SI
  /// Where an analysis ends, s: a requested duration (set by `prepare`, at most the last
  /// sample's time), or 0 for the last sample.
  double end_s = 0.0;

  std::size_t points() const { return accel_m_s2.size(); }
  /// Time of the last sample, (points - 1) dt.
  double duration_s() const;
  /// How long an analysis of this motion runs: end_s if set, else duration_s().
  double analysis_end_s() const { return end_s > 0.0 ? end_s : duration_s(); }
  /// max |a|, m/s2, and the time of the first sample where it occurs.
  double pga_m_s2() const;
  double pga_time_s() const;
};

/// Reads a record. Files: errors name the file, the line and what was expected (NPTS
/// disagreeing with the values, non-numeric tokens, dt <= 0, non-uniform or decreasing
/// times in two-column files) and are thrown as bridgepound::InputError.
/// Relative paths are taken as they are (the caller resolves them against the bridge file).
GroundMotion read_motion(const MotionRequest& request);

/// Parsers on text already in memory (for tests and fuzzing); `name` is used in messages.
GroundMotion parse_at2(const std::string& text, const std::string& name);
GroundMotion parse_two_column(const std::string& text, const std::string& name, AccelUnits units);
GroundMotion parse_single_column(const std::string& text, const std::string& name,
                                 AccelUnits units, double dt_s);

/// Built-in records. `spec` is the part after "builtin:", e.g. "synthetic",
/// "sine?amplitude=3&frequency=1.5&duration=10&dt=0.005", "quiet?duration=5&dt=0.01".
/// Unknown names or parameters are InputError.
GroundMotion builtin_motion(const std::string& spec);

/// Names and one-line descriptions of the built-ins, for `bridgepound motion`.
struct BuiltinInfo {
  std::string name;
  std::string description;
};
std::vector<BuiltinInfo> builtin_list();

/// The record as an analysis uses it: values multiplied by `scale`, cut after
/// `duration_s` (0 = the whole record; a duration longer than the record is an InputError
/// naming both). The last sample kept is the first at or after duration_s, and end_s is
/// set to duration_s so the analysis stops exactly there. Fewer than two samples left is an
/// InputError.
/// `pad_s` seconds of zero acceleration are appended first (ceil(pad / dt) samples; the
/// last sample ramps to zero over one dt, a_g being linear between samples), so duration_s
/// may reach into them (free vibration after the record).
GroundMotion prepare(const GroundMotion& record, double scale, double duration_s, double pad_s = 0.0);
/// The same in place: the record's values become the motion's, with no copy of them (a
/// run that reads its record holds it once).
GroundMotion prepare(GroundMotion&& record, double scale, double duration_s, double pad_s = 0.0);

/// What a record is, without its values (summary.json's motion, as read).
struct RecordInfo {
  std::string source;
  std::string description;
  double dt_s = 0.0;
  std::size_t points = 0;
  double pga_m_s2 = 0.0;
  static RecordInfo of(const GroundMotion& g) {
    return {g.source, g.description, g.dt_s, g.points(), g.pga_m_s2()};
  }
};

/// The longest padding, s, and the most samples a record may have (padding included).
inline constexpr double kMaxPad_s = 1e5;
inline constexpr double kMaxPoints = 1e8;

/// a_g(t) linear between samples; t is clamped to [0, duration]. O(1), no allocation.
class Excitation {
 public:
  explicit Excitation(const GroundMotion& motion)
      : a_(motion.accel_m_s2.data()), n_(motion.accel_m_s2.size()), dt_(motion.dt_s),
        inv_dt_(1.0 / motion.dt_s) {}
  double operator()(double t_s) const {
    if (t_s <= 0.0) return a_[0];
    const double s = t_s * inv_dt_;
    std::size_t i = static_cast<std::size_t>(s);
    if (i + 1 >= n_) return a_[n_ - 1];
    const double f = s - static_cast<double>(i);
    return a_[i] + f * (a_[i + 1] - a_[i]);
  }
  /// out[j] = (*this)(static_cast<double>(first + j * stride) * h), j < count: the record
  /// on a step grid, value for value what the call gives at those times (four at a time
  /// with AVX2 gathers where the CPU has them: the same operations, no FMA).
  void sample(double h, long first, long stride, long count, double* out) const;
  double dt_s() const { return dt_; }

 private:
  const double* a_;
  std::size_t n_;
  double dt_;
  double inv_dt_;
};

}  // namespace bridgepound::motion
