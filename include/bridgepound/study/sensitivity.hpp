#pragma once
/// Variance-based global sensitivity (issue 24, docs/theory.md §12): the first-order and
/// total Sobol indices of one output of a study over its varied keys (and its records and
/// intensities, where it has several), each factor uniform over what the study gives it:
/// a range log = [a, b] log-uniform between a and b, linear = [a, b] uniform, a list each
/// value equally likely, a [[together]] group one factor whose keys advance together.
///
/// Saltelli's design (Saltelli et al. 2010, Comput. Phys. Commun. 181, 259-270): on N points
/// of a 2k-dimensional Sobol sequence (Boost.Random's, Joe and Kuo's directions), A is the
/// first k coordinates, B the last k, and A_B^i is A with its column i from B: N (k + 2)
/// points. With f_A, f_B, f_ABi the output there and V the variance of f_A and f_B together,
///   S_i  = (1/N) sum_j f_B(j) (f_ABi(j) - f_A(j)) / V       (Saltelli 2010, table 2 (b))
///   ST_i = (1/2N) sum_j (f_A(j) - f_ABi(j))^2 / V           (Jansen 1999; table 2 (f))
/// and their confidence intervals by the bootstrap: the N rows resampled with replacement
/// (a seeded 64-bit Mersenne twister, so the same every run), the percentile interval.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bridgepound/study/study.hpp"

namespace bridgepound::study {

/// Saltelli's design: the N (k + 2) points of [0, 1)^k, in the order A (N rows), B (N),
/// then A_B^1 ... A_B^k (N each).
std::vector<std::vector<double>> saltelli_design(std::size_t k, std::size_t n);

struct SobolIndex {
  double first_order = 0.0, total = 0.0;
  double first_order_low = 0.0, first_order_high = 0.0;  ///< the bootstrap's interval
  double total_low = 0.0, total_high = 0.0;
};

struct SobolIndices {
  std::vector<SobolIndex> factors;
  double mean = 0.0, variance = 0.0;  ///< of f_A and f_B together
  double confidence = 0.95;
  int bootstrap = 0;
};

/// The indices from the output `f` at saltelli_design(k, n)'s points (in its order), with
/// `bootstrap` resamples (0: no interval) at `confidence`. Throws std::invalid_argument for
/// a size that does not match or a non-finite value; a variance of 0 gives indices of 0.
SobolIndices sobol_indices(const std::vector<double>& f, std::size_t k, std::size_t n, int bootstrap,
                           double confidence = 0.95, std::uint64_t seed = 20100101);

/// What `bridgepound sensitivity` asks for.
struct SensitivityOptions {
  std::size_t samples = 1024;  ///< N, the base sample: N (k + 2) analyses per model
  /// A results.csv column, or "impact_effect": model 2's peak deck displacement over model 1's.
  std::string output = "peak_abs_displacement_m";
  std::optional<model::ModelKind> model;  ///< the model whose output (not for impact_effect)
  int bootstrap = 1000;
};

/// One factor: a dimension of the study (its keys), the records, or the intensities.
struct Factor {
  std::string name;                     ///< the key, or keys joined by " + ", or "motion", "intensity"
  std::vector<std::size_t> parameters;  ///< indices into the study's vary (a dimension's keys)
  bool motion = false, intensity = false;
  std::size_t levels = 0;               ///< the values it takes; 0: continuous (a range)
};

/// A study's sensitivity design: the study to run (its explicit_cases the design's points,
/// each point the models it needs, in order) and the factors.
struct SensitivityDesign {
  StudySpec spec;
  std::vector<Factor> factors;
  std::vector<model::ModelKind> models;  ///< run at each point, in this order
  std::size_t n = 0;                     ///< the base sample
  std::size_t points() const { return n * (factors.size() + 2); }
};

/// The design for `s` (InputError, naming the study file, where it has no factor, the
/// output or model is not one it can give, or the analyses would exceed limits::kCases).
SensitivityDesign sensitivity_design(const StudySpec& s, const SensitivityOptions& o);

/// The output at each point of the design (in its order) from run_study's results.csv;
/// `unreached`, where given, the number of its cases whose calibration did not reach its
/// target (their damper is the scan's closest, not an equivalent one).
std::vector<double> design_outputs(const SensitivityDesign& d, const SensitivityOptions& o,
                                   const std::string& results_csv, std::size_t* unreached = nullptr);

/// sensitivity.csv: parameter,first_order,total,first_order_low,first_order_high,total_low,
/// total_high, a row per factor.
std::string sensitivity_csv(const SensitivityDesign& d, const SobolIndices& ix);

}  // namespace bridgepound::study
