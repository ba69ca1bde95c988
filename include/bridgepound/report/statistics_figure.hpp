#pragma once
/// The figure of a sweep over a suite (study/statistics.hpp): one output's median across
/// the records against the one parameter that varies, each model a line with its 16-84 %
/// band.

#include <optional>
#include <string>

#include "bridgepound/report/plot.hpp"
#include "bridgepound/study/statistics.hpp"

namespace bridgepound::report {

/// The figure of `output` (a results.csv column), or nothing where no single column of the
/// points but the model varies, or its values are not numbers (with or without a unit:
/// "0.4 in" is drawn at 0.4, the unit going into the axis label). `title` heads it.
std::optional<Figure> statistics_figure(const study::StudyStatistics& st, const std::string& output,
                                        const std::string& name, const std::string& title);

}  // namespace bridgepound::report
