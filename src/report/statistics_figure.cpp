#include "bridgepound/report/statistics_figure.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <set>

namespace bridgepound::report {

namespace {

/// "0.4 in" -> 0.4 and "in"; "2e7" -> 2e7 and "". Nothing for text that is no number.
std::optional<std::pair<double, std::string>> leading_number(const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || !std::isfinite(v)) return std::nullopt;
  std::string unit(ptr, end);
  while (!unit.empty() && unit.front() == ' ') unit.erase(0, 1);
  return std::pair{v, unit};
}

/// A column's name as an axis label: gnuplot's enhanced text would take an underscore for
/// a subscript.
std::string label(const std::string& column, const std::string& unit) {
  if (column == "pga_g") return "PGA (g)";
  if (column == "sa_g") return "Sa, pseudo-spectral acceleration (g)";
  if (column == "peak_abs_displacement_m") return "peak deck displacement (m)";
  return unit.empty() ? literal(column) : fmt::format("{} ({})", literal(column), unit);
}

}  // namespace

std::optional<Figure> statistics_figure(const study::StudyStatistics& st, const std::string& output,
                                        const std::string& name, const std::string& title) {
  std::size_t model_at = st.columns.size(), x_at = st.columns.size();
  for (std::size_t c = 0; c < st.columns.size(); ++c) {
    if (st.columns[c] == "model") {
      model_at = c;
      continue;
    }
    std::set<std::string> seen;
    for (const auto& r : st.rows) seen.insert(r.point[c]);
    if (seen.size() > 1) {
      if (x_at != st.columns.size()) return std::nullopt;  // two vary: no one curve per model
      x_at = c;
    }
  }
  if (x_at == st.columns.size()) return std::nullopt;
  Figure f;
  f.name = name;
  f.title = title;
  std::string unit;
  std::vector<std::string> models;
  std::vector<Series> median, band;
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  for (const auto& r : st.rows) {
    if (r.output != output) continue;
    const auto x = leading_number(r.point[x_at]);
    if (!x) return std::nullopt;
    unit = x->second;
    const std::string model = model_at < r.point.size() ? r.point[model_at] : "";
    std::size_t m = 0;
    while (m < models.size() && models[m] != model) ++m;
    if (m == models.size()) {
      models.push_back(model);
      Series med, b;
      med.title = model.empty() ? "median" : model + ", median";
      b.title = model.empty() ? "16-84 %" : model + ", 16-84 %";
      med.color = b.color = colours[m % 4];
      median.push_back(std::move(med)), band.push_back(std::move(b));
    }
    median[m].x.push_back(x->first), median[m].y.push_back(r.spread.median);
    band[m].x.push_back(x->first), band[m].y.push_back(r.spread.p16), band[m].y2.push_back(r.spread.p84);
  }
  if (models.empty()) return std::nullopt;
  f.xlabel = label(st.columns[x_at], unit);
  f.ylabel = label(output, "");
  for (std::size_t m = 0; m < models.size(); ++m) f.series.push_back(std::move(band[m]));
  for (std::size_t m = 0; m < models.size(); ++m) f.series.push_back(std::move(median[m]));
  f.key = "top left";
  // A range given as log = [a, b] reads best on a log axis.
  const auto& xs = f.series.front().x;
  if (xs.size() > 2 && xs.front() > 0.0 && xs[1] / xs[0] > 1.0 &&
      std::abs(xs[2] / xs[1] - xs[1] / xs[0]) < 1e-9 * (xs[1] / xs[0]) && std::abs((xs[2] - xs[1]) - (xs[1] - xs[0])) > 1e-9 * std::abs(xs[1]))
    f.logx = true;
  return f;
}

}  // namespace bridgepound::report
