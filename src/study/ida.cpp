#include "bridgepound/study/ida.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <sstream>

#include "bridgepound/core/error.hpp"
#include "bridgepound/study/study.hpp"
#include "csv_text.hpp"

namespace bridgepound::study {

IdaFragility ida_fragility(const std::string& results_csv, const LimitThresholds& seats, const std::string& source) {
  std::istringstream in(results_csv);
  std::string line;
  std::getline(in, line);
  const auto header = split_csv(line);
  auto at = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  IdaFragility out;
  out.measure = at("sa_g") < header.size() ? "sa_g" : at("pga_g") < header.size() ? "pga_g" : "";
  if (out.measure.empty())
    throw InputError({source, 1, "intensity", "",
                      "the results of an IDA: a study with [intensity] and several targets (the stripes)"});
  // Only the case's own columns before the outputs: any other is a varied key.
  const auto outputs = output_columns(false);
  for (const auto& h : header) {
    if (h == outputs.front()) break;
    if (h != "case" && h != "motion" && h != "model" && h != "scale" && h != out.measure)
      throw InputError({source, 1, h, "",
                        "an IDA that varies the intensity only (one curve per model and limit state): this one varies "
                        "a bridge key too"});
  }
  const std::size_t im = at(out.measure), model = at("model"), max_x = at("max_displacement_m"),
                    min_x = at("min_displacement_m"), cl = at("closures_left"), cr = at("closures_right"),
                    il = at("impacts_left"), ir = at("impacts_right");
  // Per model, per stripe (in the order they come): cases, contacts, unseatings.
  struct Count {
    long cases = 0, contact = 0, unseated = 0, fill = 0;
  };
  std::vector<std::string> models;
  std::map<std::string, std::vector<std::pair<double, Count>>> counts;
  for (long n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const auto f = split_csv(line);
    if (f.size() != header.size()) throw InputError({source, n, "", "", "a row as wide as the header"});
    const double x = std::stod(f[im]);
    if (!counts.count(f[model])) models.push_back(f[model]);
    auto& stripes = counts[f[model]];
    auto s = std::find_if(stripes.begin(), stripes.end(), [&](const auto& p) { return p.first == x; });
    if (s == stripes.end()) s = stripes.insert(stripes.end(), {x, Count{}});
    Count& c = s->second;
    ++c.cases;
    if (std::stod(f[cl]) + std::stod(f[cr]) + std::stod(f[il]) + std::stod(f[ir]) > 0.0) ++c.contact;
    const bool left = seats.left_m && std::stod(f[max_x]) > *seats.left_m;
    const bool right = seats.right_m && -std::stod(f[min_x]) > *seats.right_m;
    if (left || right) ++c.unseated;
    const bool fill_right = seats.right_fill_m && std::stod(f[max_x]) >= *seats.right_fill_m;
    const bool fill_left = seats.left_fill_m && -std::stod(f[min_x]) >= *seats.left_fill_m;
    if (fill_left || fill_right) ++c.fill;
  }
  for (const auto& m : models) {
    auto stripes = counts[m];
    std::sort(stripes.begin(), stripes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    if (stripes.size() < 2)
      throw InputError({source, 0, "intensity", "", "at least two stripes (targets of [intensity]) to fit a curve to"});
    for (const std::string state : {"contact", "unseating", "backfill"}) {
      if (state == "unseating" && !seats.left_m && !seats.right_m) continue;
      if (state == "backfill" && !seats.left_fill_m && !seats.right_fill_m) continue;
      FragilityCurve c;
      c.limit_state = state, c.model = m;
      for (const auto& [x, n] : stripes)
        c.stripes.push_back({x, n.cases, state == "contact" ? n.contact : state == "unseating" ? n.unseated : n.fill});
      if (state == "backfill" && m == "classical-impact") {
        for (auto& s : c.stripes) s.failures = 0;
        c.no_fit = "model 2's backfill moves with its abutment mass, whose displacement results.csv does not hold";
        out.curves.push_back(std::move(c));
        continue;
      }
      try {
        c.fit = fragility::fit_lognormal(c.stripes, source);
      } catch (const InputError& e) {
        c.no_fit = e.info().expected;
      }
      out.curves.push_back(std::move(c));
    }
  }
  return out;
}

}  // namespace bridgepound::study
