#include "fragility_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/fragility/fragility.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/report/plot.hpp"
#include "ida_fragility_command.hpp"

namespace bridgepound::cli {

namespace fs = std::filesystem;

namespace {

int cmd_fragility(const std::string& file, const std::string& out, bool force) {
  const std::string text = core::read_input_file(file, limits::kStudyFileBytes, "", "the stripes file");
  const auto stripes = fragility::parse_stripes(text, file);
  const auto fit = fragility::fit_lognormal(stripes, file);
  const fs::path target = out.empty() ? io::default_output_dir(file, "fragility") : fs::path(out);
  io::OutputDir dir(target, force, {file});

  nlohmann::json j;
  j["method"] = "lognormal, binomial maximum likelihood over the stripes (Baker 2015), as probit regression";
  j["median"] = fit.theta;  // theta: the intensity of a 50 % probability
  j["beta"] = fit.beta;
  const auto ci = fragility::intervals95(fit);
  j["median_ci95"] = {ci.median_low, ci.median_high};
  j["beta_ci95"] = {ci.beta_low, ci.beta_high};
  j["theta"] = fit.theta;
  j["se_ln_theta"] = fit.se_ln_theta;
  j["se_beta"] = fit.se_beta;
  j["log_likelihood"] = fit.log_likelihood;
  j["iterations"] = fit.iterations;
  j["source"] = file;
  auto& rows = j["stripes"] = nlohmann::json::array();
  for (std::size_t i = 0; i < stripes.size(); ++i)
    rows.push_back({{"intensity", stripes[i].intensity}, {"count", stripes[i].count},
                    {"failures", stripes[i].failures},
                    {"fraction", static_cast<double>(stripes[i].failures) / static_cast<double>(stripes[i].count)},
                    {"fitted", fit.fitted[i]}});
  io::write_text(dir.staging() / "fragility.json", j.dump(2) + "\n");

  double lo = stripes.front().intensity, hi = lo;
  for (const auto& s : stripes) lo = std::min(lo, s.intensity), hi = std::max(hi, s.intensity);
  lo = std::min(lo, fit.theta * std::exp(-3.0 * fit.beta)), hi = std::max(hi, fit.theta * std::exp(3.0 * fit.beta));
  std::string csv = "intensity,probability\n";
  report::Figure f;
  f.name = "fragility";
  f.title = fmt::format("Fragility: theta = {:.4g}, beta = {:.3f}", fit.theta, fit.beta);
  f.xlabel = "intensity measure";
  f.ylabel = "probability of failure";
  f.key = "bottom right";
  report::Series curve, data;
  curve.title = "lognormal fit (maximum likelihood)";
  constexpr int kPoints = 200;
  for (int i = 0; i <= kPoints; ++i) {
    const double x = lo * std::pow(hi / lo, static_cast<double>(i) / kPoints);
    const double p = fragility::probability(fit, x);
    fmt::format_to(std::back_inserter(csv), "{},{}\n", x, p);
    curve.x.push_back(x), curve.y.push_back(p);
  }
  data.title = "failures / analyses at each stripe";
  data.style = "points";
  for (const auto& s : stripes)
    data.x.push_back(s.intensity), data.y.push_back(static_cast<double>(s.failures) / static_cast<double>(s.count));
  f.series = {curve, data};
  io::write_text(dir.staging() / "fragility.csv", csv);
  std::string note;
  if (report::gnuplot_available()) report::plot(f, dir.staging());
  else report::write_plot_files(f, dir.staging()), note = " (gnuplot was not found: fragility.gp, no PNG)";
  dir.commit();
  fmt::print("{}: {} stripes, {} analyses\n", file, stripes.size(), [&] {
    long n = 0;
    for (const auto& s : stripes) n += s.count;
    return n;
  }());
  fmt::print("  theta = {:.6g} (ln theta +- {:.3g}), beta = {:.4f} +- {:.3g}; log-likelihood {:.6g}\n", fit.theta,
             fit.se_ln_theta, fit.beta, fit.se_beta, fit.log_likelihood);
  fmt::print("  results in {}/{}\n", dir.target().string(), note);
  return 0;
}

}  // namespace

Subcommand add_fragility_command(CLI::App& app) {
  struct Args {
    std::string file, out, seat_width;
    int jobs = 0;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("fragility", "Lognormal fragility curves fitted by maximum likelihood to stripes: a CSV "
                                            "of intensity,count,failures; or an IDA (a study with [intensity] stripes, "
                                            "or a sweep's results.csv of one): a curve per model and limit state "
                                            "(contact, unseating)");
  c->add_option("DATA", a->file,
                "CSV file: intensity,count,failures per line (a header line and # comments allowed); or a study "
                "(.toml) with [intensity] stripes; or a sweep's results.csv of such a study")
      ->required();
  c->add_option("--seat-width", a->seat_width,
                "IDA: the seat width both abutments' unseating is checked against (default: the bridge's "
                "abutments.seat_width), e.g. \"12 in\"");
  c->add_option("--jobs,-j", a->jobs, "IDA study: parallel jobs (default: every core)");
  c->add_option("--out", a->out, "Results folder (default: a new folder named after the file)");
  c->add_flag("--force", a->force, "Replace an existing results folder given with --out");
  return {c, [a] {
            if (is_ida_input(a->file)) return cmd_ida_fragility(a->file, a->seat_width, a->jobs, a->out, a->force);
            if (!a->seat_width.empty() || a->jobs != 0)
              throw InputError({"command line", 0, a->seat_width.empty() ? "--jobs" : "--seat-width",
                                a->seat_width.empty() ? std::to_string(a->jobs) : a->seat_width,
                                "an IDA's option (a study or a sweep's results.csv), not a stripes file's"});
            return cmd_fragility(a->file, a->out, a->force);
          }};
}

}  // namespace bridgepound::cli
