#pragma once
/// Fragility from an incremental dynamic analysis (issue 24): a study whose [intensity]
/// has several targets (the stripes), its records each scaled to every one, gives for each
/// model and each limit state the number of records that reach it at each stripe, and a
/// lognormal curve fitted to those counts (fragility/fragility.hpp: binomial maximum
/// likelihood over the stripes, Baker 2015).
///
/// Limit states, from each case's row of results.csv:
///   - "contact": the deck reaches an abutment (model 1: a gap spring closes; model 2: an
///     impact), at either end;
///   - "unseating": the deck's largest displacement away from an abutment beyond that
///     abutment's seat width (as run::response's seat check: the right seat against
///     -min x, the left against max x), where seat widths are known;
///   - "backfill": a yielding backfill reaching its passive capacity, models 1 and 3 (the
///     deck pushes the fill itself: the right fill at max x >= g_R + P_R / k_R, the left at
///     -min x >= g_L + P_L / k_L, exact, as the fill is linear until it first yields), where
///     a backfill has a capacity. Model 2's fill moves with its abutment mass, whose
///     displacement results.csv does not hold: its curve says so and is not fitted.

#include <optional>
#include <string>
#include <vector>

#include "bridgepound/fragility/fragility.hpp"

namespace bridgepound::study {

/// What the limit states are checked against (each none where the bridge has no such thing).
struct LimitThresholds {
  std::optional<double> left_m, right_m;  ///< the seat widths
  /// The deck displacement toward each abutment at which its backfill reaches its capacity
  /// (gap + P / k), for the backfill limit state; none: a fill without a capacity.
  std::optional<double> left_fill_m, right_fill_m;
};

struct FragilityCurve {
  std::string limit_state;   ///< "contact", "unseating" or "backfill"
  std::string model;         ///< results.csv's model name
  std::vector<fragility::Stripe> stripes;  ///< intensity in g, as results.csv's column
  std::optional<fragility::Fit> fit;
  std::string no_fit;        ///< why there is none (no failure, every case failed, ...)
};

struct IdaFragility {
  std::string measure;       ///< "pga_g" or "sa_g"
  std::vector<FragilityCurve> curves;  ///< each model (in results.csv's order): contact, unseating, backfill
};

/// The curves from run_study's results.csv of an IDA. Throws InputError (naming `source`)
/// where the text has no intensity column (a study without [intensity]) or fewer than two
/// stripes, or varies a bridge key (one curve per model and limit state: vary the
/// intensity only).
IdaFragility ida_fragility(const std::string& results_csv, const LimitThresholds& seats, const std::string& source);

}  // namespace bridgepound::study
