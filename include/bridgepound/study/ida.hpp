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
///     -min x, the left against max x), where seat widths are known.

#include <optional>
#include <string>
#include <vector>

#include "bridgepound/fragility/fragility.hpp"

namespace bridgepound::study {

struct SeatWidths {
  std::optional<double> left_m, right_m;
};

struct FragilityCurve {
  std::string limit_state;   ///< "contact" or "unseating"
  std::string model;         ///< results.csv's model name
  std::vector<fragility::Stripe> stripes;  ///< intensity in g, as results.csv's column
  std::optional<fragility::Fit> fit;
  std::string no_fit;        ///< why there is none (no failure, every case failed, ...)
};

struct IdaFragility {
  std::string measure;       ///< "pga_g" or "sa_g"
  std::vector<FragilityCurve> curves;  ///< each model (in results.csv's order), contact then unseating
};

/// The curves from run_study's results.csv of an IDA. Throws InputError (naming `source`)
/// where the text has no intensity column (a study without [intensity]) or fewer than two
/// stripes, or varies a bridge key (one curve per model and limit state: vary the
/// intensity only).
IdaFragility ida_fragility(const std::string& results_csv, const SeatWidths& seats, const std::string& source);

}  // namespace bridgepound::study
