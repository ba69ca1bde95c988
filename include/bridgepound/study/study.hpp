#pragma once
/// Parametric studies (interface.md, sweep): a study file names a bridge file, the models,
/// the motions and the bridge keys to vary; the cartesian product is run in parallel and
/// written as one results.csv whose rows are in a fixed order whatever the number of jobs.
///
///   bridge = "two-span-overcrossing.toml"        # relative to the study file
///   models = [1, 2]                              # or names; 3 needs calibrate or a damper
///   motions = ["builtin:synthetic", "records/elcentro.at2"]   # or a suite: "records/",
///                                                # "records/*.at2", "far-field.suite" (motion/suite.hpp)
///   duration = 10.0                              # optional, s (motion.duration)
///   calibrate = false                            # a calibration of model 3 per case
///   [vary]                                       # any bridge key: a list, or a range
///   "abutments.stiffness" = { log = [1e7, 1e9], points = 9 }
///   "abutments.restitution" = [0.4, 0.6, 0.8]
///   "abutments.gap" = { linear = ["0 in", "2 in"], points = 6 }    # ends with a unit
///   [[together]]                                 # keys that advance together (one dimension)
///   "abutments.left.gap" = [0.01, 0.02, 0.03]
///   "abutments.right.gap" = [0.03, 0.02, 0.01]
///   [set]                                        # fixed overrides of any bridge key
///   "analysis.dt" = 0.005
///   contact = "hertzdamp"                        # model 2's contact law (also in [vary]: a list)
///   [intensity]                                  # every record scaled to a common intensity
///   measure = "sa"                               # "pga", or "sa": 5 %-damped pseudo-acceleration
///   value = "0.4 g"                              # or a list or a range: the stripes of an IDA
///   period = "T1"                                # sa: the bridge's deck-on-pier period, or "0.6 s"

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bridgepound/model/model.hpp"

namespace bridgepound::study {

/// One varied key and its values, as TOML text (so "25 mm" keeps its unit).
struct Parameter {
  std::string key;
  std::vector<std::string> values;
  /// Its dimension of the product: a [vary] key has one of its own, the keys of a
  /// [[together]] group share one (and have as many values). Ascending in StudySpec::vary.
  std::size_t dimension = 0;
  /// Where the values came from a range (log = [a, b] or linear = [a, b]): its ends in
  /// `unit` (empty: SI), so a sensitivity study can sample between them.
  struct Range {
    bool log = false;
    double a = 0.0, b = 0.0;
    std::string unit;
  };
  std::optional<Range> range;
};

/// One analysis of the product: indices into motions, vary values, models.
struct Case {
  std::size_t index = 0;
  std::size_t motion = 0;
  std::size_t intensity = 0;        ///< index into Intensity::values_m_s2 (0 without)
  std::vector<std::size_t> values;  ///< one index per varied parameter
  model::ModelKind model = model::ModelKind::kGapSpring;
};

/// A study's records scaled to a common intensity: each case's record (cut and padded as
/// the case asks) by target / its own measure, so the motion the case runs has the target
/// intensity exactly. The targets are a dimension of the product, just inside the motions.
enum class IntensityMeasure { kNone, kPga, kSa };
struct Intensity {
  IntensityMeasure measure = IntensityMeasure::kNone;
  std::vector<double> values_m_s2;  ///< the targets
  double period_s = 0.0;            ///< kSa: 0 for each case's deck-on-pier period T1
  double damping = 0.05;            ///< kSa: the oscillator's damping ratio
  long line = 0;                    ///< where [intensity] is, for messages
};

struct StudySpec {
  std::string file;
  std::string bridge_file;                 ///< resolved against the study file's folder
  std::vector<model::ModelKind> models;
  std::vector<std::string> motions;        ///< sources, paths resolved against the study file
  std::vector<double> motion_scales;       ///< each motion's factor from its suite file (else 1)
  Intensity intensity;                     ///< kNone: the records as the bridge scales them
  double duration_s = 0.0;                 ///< 0: the bridge file's
  bool calibrate = false;
  std::vector<Parameter> vary;             ///< in file order
  std::vector<std::pair<std::string, std::string>> set;  ///< fixed overrides KEY, VALUE
  /// Model 2's contact law for every case ([set] contact; contact/contact.hpp's names), or
  /// empty: classical, unless [vary] has `contact` (a Parameter, not a bridge key).
  std::string contact;
  /// Not from a file: the cases to run, instead of the product (a sensitivity study's
  /// samples, study/sensitivity.hpp); each Case::values indexes its parameter's values.
  std::vector<Case> explicit_cases;
};

/// Reads and checks a study file; InputError with file, line and key otherwise.
StudySpec load_study(const std::string& path);
StudySpec parse_study(const std::string& text, const std::string& name, const std::string& base_dir);


/// Every case, in the order of results.csv (StudySpec::explicit_cases where given): motions outermost, then the intensities, then
/// the dimensions ([vary] keys and [[together]] groups) in file order (the first varies
/// slowest), then the models.
std::vector<Case> cases(const StudySpec& s);

struct Options {
  int jobs = 0;  ///< 0: every core
  /// Called from worker threads after each case with (done, total); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
  /// Rows already finished (a resumed sweep), by case index: not run again.
  const std::map<std::size_t, std::string>* done = nullptr;
  /// Called from worker threads with each newly finished case's row (for the journal).
  std::function<void(std::size_t, const std::string&)> on_row;
  /// Where the worker threads take their cases (a sweep over MPI ranks hands them out from
  /// rank 0): sets the next case index and returns true, or returns false when none is left;
  /// called from several threads at once, must not throw. Empty: every case, in order. The
  /// text returned then holds the header and the rows of the cases taken (and of `done`'s
  /// cases taken), in case order; a failing case is still rethrown at the end.
  std::function<bool(std::size_t&)> next_case;
};

/// A study ready to run: every case's bridge built and checked, every record read, scaled,
/// cut and sampled, every case's run within the limits (core/limits.hpp). Whatever is wrong
/// with the inputs is thrown here (InputError naming the case's overrides), before anything
/// runs or is written.
class PreparedStudy {
 public:
  PreparedStudy(const StudySpec& s, int jobs);
  ~PreparedStudy();
  PreparedStudy(PreparedStudy&&) noexcept;
  PreparedStudy(const PreparedStudy&) = delete;
  PreparedStudy& operator=(const PreparedStudy&) = delete;
  const StudySpec& spec() const;
  std::size_t size() const;  ///< cases
  /// What the cases' bridges said has no effect (BridgeSpec::warnings), each once.
  const std::vector<std::string>& warnings() const;
  /// The bridge file's text, as the cases were built from it.
  const std::string& bridge_text() const;
  /// 16 hex digits over every record's source, dt and samples as read: what the cases run on.
  std::string records_digest() const;

 private:
  friend std::string run_study(PreparedStudy& p, const Options& options);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The output columns of results.csv, in order (after the case's own: case, motion, model,
/// intensity and scale where the study has them, the varied keys); with the calibration's
/// where `calibrate`.
std::vector<std::string> output_columns(bool calibrate);

/// Runs a prepared study (once: its cases' bridges are freed as they finish) and returns
/// results.csv's text. Throws NumericalError as an analysis does, and Interrupted where a
/// stop was requested (core/interrupt.hpp).
std::string run_study(PreparedStudy& p, const Options& options);
/// The same, prepared here.
std::string run_study(const StudySpec& s, const Options& options);

}  // namespace bridgepound::study
