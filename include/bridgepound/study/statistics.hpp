#pragma once
/// A sweep over a suite of records, summarised per parameter point (issue 24): for each
/// point of the study's other dimensions (model, intensity, varied keys) and each output of
/// results.csv, the spread of that output across the records (core/statistics.hpp):
/// median, log-standard deviation, 16th and 84th percentiles.

#include <string>
#include <vector>

#include "bridgepound/core/statistics.hpp"

namespace bridgepound::study {

struct PointSpread {
  std::vector<std::string> point;  ///< the point's values, one per StudyStatistics::columns
  std::string output;              ///< a results.csv column
  core::Spread spread;             ///< across the records (the rows with a value)
};

struct StudyStatistics {
  std::vector<std::string> columns;  ///< what a point is: model, [pga_g | sa_g], the varied keys
  std::vector<PointSpread> rows;     ///< points in results.csv's order, each point's outputs in column order
  /// statistics.csv: the columns, then output,records,median,log_std,p16,p84.
  std::string csv() const;
};

/// The statistics of results.csv's text (run_study's): the rows grouped by every column but
/// case, motion and scale and the outputs; each output's values in a group (its empty
/// fields left out: model 1 has no calibration). The outputs are the displacements, counts,
/// energies and the calibration's damper; not peak_time_s, balance_error_rel or
/// calibration_reached (a flag, counted as reached_fraction instead).
StudyStatistics statistics(const std::string& results_csv);

}  // namespace bridgepound::study
