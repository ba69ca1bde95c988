#include "bridgepound/study/statistics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "csv_text.hpp"

namespace bridgepound::study {

namespace {

bool is_output(const std::string& c) {
  static const char* outputs[] = {"peak_abs_displacement_m", "max_displacement_m", "min_displacement_m",
                                  "closures_left", "closures_right", "impacts_left", "impacts_right", "input_J",
                                  "impact_dissipated_J", "deck_impact_loss_J", "equivalent_damper_J", "damping_J",
                                  "c_eq_N_s_m", "zeta_deck_on_abutment", "zeta_deck_on_pier",
                                  "zeta_deck_on_pier_and_abutment", "target_deck_loss_J", "agreement_peak_ratio",
                                  "agreement_rms_error_rel", "agreement_correlation"};
  return std::find(std::begin(outputs), std::end(outputs), c) != std::end(outputs);
}

bool is_left_out(const std::string& c) {
  return c == "case" || c == "motion" || c == "scale" || c == "peak_time_s" || c == "balance_error_rel" ||
         c == "calibration_reached";
}

}  // namespace

StudyStatistics statistics(const std::string& results_csv) {
  std::istringstream in(results_csv);
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument("statistics of an empty results.csv");
  const auto header = split_csv(line);
  StudyStatistics st;
  std::vector<std::size_t> point_at, output_at;
  std::size_t reached_at = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "calibration_reached") reached_at = i;
    if (is_output(header[i])) output_at.push_back(i);
    else if (!is_left_out(header[i])) point_at.push_back(i), st.columns.push_back(header[i]);
  }
  // The groups in the order their first row comes; each output's values in a group.
  std::map<std::vector<std::string>, std::size_t> group_of;
  std::vector<std::vector<std::string>> points;
  std::vector<std::vector<std::vector<double>>> values;  // [group][output][row]
  std::vector<std::vector<double>> reached;              // [group][row]: 1 or 0
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto f = split_csv(line);
    if (f.size() != header.size()) throw std::invalid_argument("results.csv: a row of another width than its header");
    std::vector<std::string> point;
    for (auto i : point_at) point.push_back(f[i]);
    auto [it, fresh] = group_of.emplace(point, points.size());
    if (fresh) {
      points.push_back(point);
      values.emplace_back(output_at.size());
      reached.emplace_back();
    }
    const std::size_t g = it->second;
    for (std::size_t o = 0; o < output_at.size(); ++o)
      if (!f[output_at[o]].empty()) values[g][o].push_back(std::stod(f[output_at[o]]));
    if (reached_at < f.size() && !f[reached_at].empty()) reached[g].push_back(f[reached_at] == "true" ? 1.0 : 0.0);
  }
  for (std::size_t g = 0; g < points.size(); ++g) {
    for (std::size_t o = 0; o < output_at.size(); ++o)
      if (!values[g][o].empty()) st.rows.push_back({points[g], header[output_at[o]], core::spread(values[g][o])});
    if (!reached[g].empty()) {
      // The fraction of records whose calibration reached its target, as a "median" of one value.
      double sum = 0.0;
      for (double r : reached[g]) sum += r;
      core::Spread s;
      s.count = static_cast<int>(reached[g].size());
      s.median = s.p16 = s.p84 = sum / static_cast<double>(reached[g].size());
      s.log_std = std::nan("");
      st.rows.push_back({points[g], "reached_fraction", s});
    }
  }
  return st;
}

std::string StudyStatistics::csv() const {
  std::string out;
  for (const auto& c : columns) out += csv_field(c) + ",";
  out += "output,records,median,log_std,p16,p84\n";
  for (const auto& r : rows) {
    for (const auto& v : r.point) out += csv_field(v) + ",";
    const auto& s = r.spread;
    out += fmt::format("{},{},{},{},{},{}\n", r.output, s.count, s.median,
                       std::isnan(s.log_std) ? std::string() : fmt::format("{}", s.log_std), s.p16, s.p84);
  }
  return out;
}

}  // namespace bridgepound::study
