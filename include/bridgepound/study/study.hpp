#pragma once
/// Parametric studies (interface.md, sweep): a study file names a bridge file, the models,
/// the motions and the bridge keys to vary; the cartesian product is run in parallel and
/// written as one results.csv whose rows are in a fixed order whatever the number of jobs.
///
///   bridge = "two-span-overcrossing.toml"        # relative to the study file
///   models = [1, 2]                              # or names; 3 needs calibrate or a damper
///   motions = ["builtin:synthetic", "records/elcentro.at2"]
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

#include <atomic>
#include <functional>
#include <map>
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
};

struct StudySpec {
  std::string file;
  std::string bridge_file;                 ///< resolved against the study file's folder
  std::vector<model::ModelKind> models;
  std::vector<std::string> motions;        ///< sources, paths resolved against the study file
  double duration_s = 0.0;                 ///< 0: the bridge file's
  bool calibrate = false;
  std::vector<Parameter> vary;             ///< in file order
  std::vector<std::pair<std::string, std::string>> set;  ///< fixed overrides KEY, VALUE
};

/// Reads and checks a study file; InputError with file, line and key otherwise.
StudySpec load_study(const std::string& path);
StudySpec parse_study(const std::string& text, const std::string& name, const std::string& base_dir);

/// One analysis of the product: indices into motions, vary values, models.
struct Case {
  std::size_t index = 0;
  std::size_t motion = 0;
  std::vector<std::size_t> values;  ///< one index per varied parameter
  model::ModelKind model = model::ModelKind::kGapSpring;
};

/// Every case, in the order of results.csv: motions outermost, then the dimensions ([vary]
/// keys and [[together]] groups) in file order (the first varies slowest), then the models.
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
  /// Called once for each distinct warning of the cases' bridges (BridgeSpec::warnings),
  /// before any case runs; may be empty.
  std::function<void(const std::string&)> warn;
};

/// Runs the study and returns results.csv's text. Throws InputError for a bad case (the
/// message names the case's overrides) and NumericalError as an analysis does.
std::string run_study(const StudySpec& s, const Options& options);

}  // namespace bridgepound::study
