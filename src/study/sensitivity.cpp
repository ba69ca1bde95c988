#include "bridgepound/study/sensitivity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/core/statistics.hpp"
#include "csv_text.hpp"
#include "toml_text.hpp"

namespace bridgepound::study {

std::vector<std::vector<double>> saltelli_design(std::size_t k, std::size_t n) {
  if (k == 0 || n == 0) throw std::invalid_argument("saltelli_design: k and n must be > 0");
  boost::random::sobol sobol(static_cast<unsigned>(2 * k));
  std::vector<std::vector<double>> a(n, std::vector<double>(k)), b = a;
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < k; ++i) a[j][i] = std::ldexp(static_cast<double>(sobol()), -64);
    for (std::size_t i = 0; i < k; ++i) b[j][i] = std::ldexp(static_cast<double>(sobol()), -64);
  }
  std::vector<std::vector<double>> out;
  out.reserve(n * (k + 2));
  out.insert(out.end(), a.begin(), a.end());
  out.insert(out.end(), b.begin(), b.end());
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      out.push_back(a[j]);
      out.back()[i] = b[j][i];
    }
  return out;
}

namespace {

/// The estimators over the rows `rows` (indices into 0..n-1, with repeats in a resample).
void estimate(const std::vector<double>& f, std::size_t k, std::size_t n, const std::vector<std::size_t>& rows,
              std::vector<double>& first, std::vector<double>& total, double* mean_out, double* variance_out) {
  const double m = static_cast<double>(rows.size());
  double sum = 0.0;
  for (auto j : rows) sum += f[j] + f[n + j];
  const double mean = sum / (2.0 * m);
  double ss = 0.0;
  for (auto j : rows) ss += (f[j] - mean) * (f[j] - mean) + (f[n + j] - mean) * (f[n + j] - mean);
  const double v = ss / (2.0 * m - 1.0);
  if (mean_out) *mean_out = mean;
  if (variance_out) *variance_out = v;
  for (std::size_t i = 0; i < k; ++i) {
    const double* fab = f.data() + (2 + i) * n;
    double s1 = 0.0, st = 0.0;
    for (auto j : rows) {
      s1 += f[n + j] * (fab[j] - f[j]);
      st += (f[j] - fab[j]) * (f[j] - fab[j]);
    }
    first[i] = v > 0.0 ? s1 / m / v : 0.0;
    total[i] = v > 0.0 ? st / (2.0 * m) / v : 0.0;
  }
}

}  // namespace

SobolIndices sobol_indices(const std::vector<double>& f, std::size_t k, std::size_t n, int bootstrap,
                           double confidence, std::uint64_t seed) {
  if (k == 0 || n < 2 || f.size() != n * (k + 2))
    throw std::invalid_argument(fmt::format("sobol_indices: {} values for k = {}, n = {}", f.size(), k, n));
  for (double x : f)
    if (!std::isfinite(x)) throw std::invalid_argument("sobol_indices: an output that is not a finite number");
  if (!(confidence > 0.0 && confidence < 1.0) || bootstrap < 0)
    throw std::invalid_argument("sobol_indices: a confidence in (0, 1) and bootstrap >= 0");
  SobolIndices out;
  out.confidence = confidence;
  out.bootstrap = bootstrap;
  out.factors.resize(k);
  std::vector<std::size_t> rows(n);
  for (std::size_t j = 0; j < n; ++j) rows[j] = j;
  std::vector<double> first(k), total(k);
  estimate(f, k, n, rows, first, total, &out.mean, &out.variance);
  for (std::size_t i = 0; i < k; ++i) out.factors[i].first_order = first[i], out.factors[i].total = total[i];
  if (bootstrap == 0) {
    for (auto& x : out.factors)
      x.first_order_low = x.first_order_high = x.first_order, x.total_low = x.total_high = x.total;
    return out;
  }
  // The bootstrap: the rows drawn with replacement, the estimators again, the percentiles.
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> s1(k), st(k);
  for (int b = 0; b < bootstrap; ++b) {
    for (auto& r : rows) r = static_cast<std::size_t>(rng() % n);
    estimate(f, k, n, rows, first, total, nullptr, nullptr);
    for (std::size_t i = 0; i < k; ++i) s1[i].push_back(first[i]), st[i].push_back(total[i]);
  }
  const double lo = (1.0 - confidence) / 2.0, hi = 1.0 - lo;
  for (std::size_t i = 0; i < k; ++i) {
    std::sort(s1[i].begin(), s1[i].end());
    std::sort(st[i].begin(), st[i].end());
    out.factors[i].first_order_low = core::quantile_sorted(s1[i], lo);
    out.factors[i].first_order_high = core::quantile_sorted(s1[i], hi);
    out.factors[i].total_low = core::quantile_sorted(st[i], lo);
    out.factors[i].total_high = core::quantile_sorted(st[i], hi);
  }
  return out;
}

namespace {

[[noreturn]] void fail(const StudySpec& s, const std::string& key, const std::string& value, const std::string& what) {
  const bool option = key.rfind("--", 0) == 0;  // a command-line option's, not the study file's
  throw InputError({option ? std::string("command line") : s.file, 0, key, value, what});
}

/// A range parameter's value at u in [0, 1), as the override's TOML text.
std::string range_value(const Parameter::Range& r, double u) {
  const double v = r.log ? r.a * std::pow(r.b / r.a, u) : r.a + (r.b - r.a) * u;
  if (r.unit.empty()) return number_text(v);
  return as_toml(toml::value<std::string>(number_text(v) + " " + r.unit));
}

std::size_t level(double u, std::size_t levels) {
  return std::min(levels - 1, static_cast<std::size_t>(u * static_cast<double>(levels)));
}

}  // namespace

SensitivityDesign sensitivity_design(const StudySpec& s, const SensitivityOptions& o) {
  SensitivityDesign d;
  d.n = o.samples;
  if (o.samples < 2 || o.samples > (std::size_t{1} << 20))
    fail(s, "--samples", std::to_string(o.samples), "a base sample of 2 to 1048576 (a power of 2 balances it best)");
  // The factors: the records, the intensities, then each dimension of [vary] / [[together]].
  const std::size_t nm = std::max<std::size_t>(1, s.motions.size());
  const std::size_t ni = std::max<std::size_t>(1, s.intensity.values_m_s2.size());
  if (nm > 1) d.factors.push_back({"motion", {}, true, false, nm});
  if (ni > 1) d.factors.push_back({"intensity", {}, false, true, ni});
  for (std::size_t p = 0; p < s.vary.size(); ++p) {
    if (p == 0 || s.vary[p].dimension != s.vary[p - 1].dimension) {
      Factor f;
      f.name = s.vary[p].key;
      f.levels = s.vary[p].range ? 0 : s.vary[p].values.size();
      d.factors.push_back(std::move(f));
    } else {
      d.factors.back().name += " + " + s.vary[p].key;
      if (!s.vary[p].range) d.factors.back().levels = s.vary[p].values.size();
    }
    d.factors.back().parameters.push_back(p);
  }
  if (d.factors.empty())
    fail(s, "vary", "", "at least one factor: a [vary] key, several records or several intensities");
  // The output: one results.csv has (calibration_reached is a flag, not a quantity).
  const auto columns = output_columns(s.calibrate);
  if (o.output != "impact_effect" &&
      (std::find(columns.begin(), columns.end(), o.output) == columns.end() || o.output == "calibration_reached"))
    fail(s, "--output", o.output,
         std::string("impact_effect or an output column of results.csv: ") + [&] {
           std::string list;
           for (const auto& c : columns)
             if (c != "calibration_reached") list += (list.empty() ? "" : ", ") + c;
           return list;
         }() + (s.calibrate ? "" : " (the calibration's zeta and c with calibrate = true)"));
  // The models: the output's.
  if (o.output == "impact_effect") {
    if (o.model) fail(s, "--model", model::model_name(*o.model), "no --model with impact_effect (it is model 2 over model 1)");
    d.models = {model::ModelKind::kGapSpring, model::ModelKind::kClassicalImpact};
  } else if (o.model) {
    if (std::find(s.models.begin(), s.models.end(), *o.model) == s.models.end())
      fail(s, "--model", model::model_name(*o.model), "one of the study's models");
    d.models = {*o.model};
  } else if (s.models.size() == 1) {
    d.models = s.models;
  } else {
    fail(s, "models", "", "one model for the output, or --model to choose one of the study's");
  }
  const double analyses = static_cast<double>(d.points()) * static_cast<double>(d.models.size());
  if (analyses > static_cast<double>(limits::kCases))
    fail(s, "--samples", std::to_string(o.samples),
         fmt::format("at most {} analyses; N (k + 2) x models = {:.0f}", limits::kCases, analyses));

  // The study to run: the design's points as its cases. A range parameter's values are its
  // sampled values, one a point; a list's stay its list, each point picking one.
  d.spec = s;
  d.spec.models = d.models;
  const auto points = saltelli_design(d.factors.size(), d.n);
  for (std::size_t f = 0; f < d.factors.size(); ++f)
    for (auto p : d.factors[f].parameters)
      if (s.vary[p].range) {
        auto& values = d.spec.vary[p].values;
        values.clear();
        for (const auto& x : points) values.push_back(range_value(*s.vary[p].range, x[f]));
      }
  d.spec.explicit_cases.reserve(points.size() * d.models.size());
  for (std::size_t j = 0; j < points.size(); ++j)
    for (auto kind : d.models) {
      Case c;
      c.index = d.spec.explicit_cases.size();
      c.model = kind;
      c.values.assign(s.vary.size(), 0);
      for (std::size_t f = 0; f < d.factors.size(); ++f) {
        const Factor& fa = d.factors[f];
        const double u = points[j][f];
        if (fa.motion) c.motion = level(u, nm);
        if (fa.intensity) c.intensity = level(u, ni);
        for (auto p : fa.parameters) c.values[p] = s.vary[p].range ? j : level(u, s.vary[p].values.size());
      }
      d.spec.explicit_cases.push_back(std::move(c));
    }
  return d;
}

std::vector<double> design_outputs(const SensitivityDesign& d, const SensitivityOptions& o,
                                   const std::string& results_csv, std::size_t* unreached) {
  std::istringstream in(results_csv);
  std::string line;
  std::getline(in, line);
  const auto header = split_csv(line);
  const std::string column = o.output == "impact_effect" ? "peak_abs_displacement_m" : o.output;
  const auto at = static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
  if (at == header.size() || at < 3)
    throw std::logic_error("design_outputs: results.csv lacks the output " + o.output);
  const auto reached_at =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), "calibration_reached") - header.begin());
  if (unreached) *unreached = 0;
  std::vector<double> per_case;
  per_case.reserve(d.points() * d.models.size());
  while (std::getline(in, line)) {
    const auto f = split_csv(line);
    if (unreached && reached_at < f.size() && f[reached_at] == "false") ++*unreached;
    if (f.size() != header.size() || f[at].empty())
      throw InputError({"command line", 0, "--output", o.output,
                        fmt::format("an output every case has (case {} has none)", per_case.size())});
    per_case.push_back(f[at] == "true" ? 1.0 : f[at] == "false" ? 0.0 : std::stod(f[at]));
  }
  if (per_case.size() != d.points() * d.models.size())
    throw std::logic_error("design_outputs: results.csv has another number of rows than the design");
  std::vector<double> out(d.points());
  for (std::size_t j = 0; j < out.size(); ++j)
    out[j] = o.output == "impact_effect" ? per_case[2 * j + 1] / per_case[2 * j] : per_case[j];
  return out;
}

std::string sensitivity_csv(const SensitivityDesign& d, const SobolIndices& ix) {
  std::string out = "parameter,first_order,total,first_order_low,first_order_high,total_low,total_high\n";
  for (std::size_t i = 0; i < d.factors.size(); ++i) {
    const auto& x = ix.factors[i];
    out += fmt::format("{},{},{},{},{},{},{}\n", csv_field(d.factors[i].name), x.first_order, x.total,
                       x.first_order_low, x.first_order_high, x.total_low, x.total_high);
  }
  return out;
}

}  // namespace bridgepound::study
