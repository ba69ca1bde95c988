#include "ida_fragility_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/report/plot.hpp"
#include "bridgepound/study/ida.hpp"
#include "bridgepound/study/study.hpp"
#include "bridgepound/units/units.hpp"
#include "mpi_sweep.hpp"
#include "warnings.hpp"

namespace bridgepound::cli {

namespace fs = std::filesystem;

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// The seat widths of the study's bridge (with its [set]), each side's if it gives one.
study::LimitThresholds bridge_seats(const study::StudySpec& s, const std::string& bridge_text) {
  std::vector<io::Override> set;
  for (const auto& [k, v] : s.set) set.push_back({k + "=" + v, s.file + ": [set] " + k + " = " + v});
  const fs::path dir = fs::path(s.bridge_file).parent_path();
  io::BridgeCases cases(bridge_text, s.bridge_file, dir.empty() ? "." : dir.string(), set);
  const auto b = cases.instantiate({});
  study::LimitThresholds out{b.left.seat_width_m, b.right.seat_width_m, {}, {}};
  // Where a backfill yields (not the hyperbolic one, whose capacity is an asymptote): the
  // deck's displacement toward it at which it first reaches its capacity.
  auto fill = [](const model::AbutmentSpec& a) -> std::optional<double> {
    if (a.backfill == model::BackfillLaw::kLinear || a.backfill == model::BackfillLaw::kHyperbolic ||
        !a.passive_capacity_N || !(a.stiffness_N_per_m > 0.0))
      return std::nullopt;
    return a.gap_m + *a.passive_capacity_N / a.stiffness_N_per_m;
  };
  out.left_fill_m = fill(b.left), out.right_fill_m = fill(b.right);
  return out;
}

report::Figure figure(const study::IdaFragility& ida) {
  report::Figure f;
  f.name = "fragility";
  f.title = "Fragility from the IDA: lognormal fits (lines) to the records' fractions (points)";
  f.xlabel = ida.measure == "sa_g" ? "Sa, pseudo-spectral acceleration (g)" : "PGA (g)";
  f.ylabel = "probability of reaching the limit state";
  f.key = "top left";
  double hi = 0.0;
  for (const auto& c : ida.curves)
    for (const auto& s : c.stripes) hi = std::max(hi, s.intensity);
  for (const auto& c : ida.curves) {
    const std::string colour = c.limit_state == "contact" ? "#1f77b4" : c.limit_state == "unseating" ? "#d62728" : "#2ca02c";
    const bool impact = c.model == "classical-impact";
    report::Series curve, data;
    curve.title = fmt::format("{}, {}{}", c.limit_state, c.model,
                              c.fit ? fmt::format(": median {:.3g} g, beta {:.2f}", c.fit->theta, c.fit->beta)
                                    : std::string(" (no fit)"));
    curve.color = data.color = colour;
    curve.dash = impact ? "" : "2";
    data.style = impact ? "points pt 7" : "points pt 6";
    if (c.fit) {
      constexpr int kPoints = 200;
      for (int i = 1; i <= kPoints; ++i) {
        const double x = hi * i / kPoints;
        curve.x.push_back(x), curve.y.push_back(fragility::probability(*c.fit, x));
      }
    }
    for (const auto& s : c.stripes)
      data.x.push_back(s.intensity), data.y.push_back(static_cast<double>(s.failures) / static_cast<double>(s.count));
    f.series.push_back(std::move(curve)), f.series.push_back(std::move(data));
  }
  return f;
}

}  // namespace

bool is_ida_input(const std::string& file) {
  if (ends_with(file, ".toml")) return true;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;  // (read_input_file says what it is)
  std::ifstream in(file, std::ios::binary);
  std::string head(17, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in && head == "case,motion,model";
}

int cmd_ida_fragility(const std::string& file, const std::string& seat_width, int jobs, const std::string& out,
                      bool force) {
  if (jobs < 0 || jobs > limits::kJobs)
    throw InputError({"command line", 0, "--jobs", std::to_string(jobs),
                      fmt::format("expected 1 to {} jobs (0: every core)", limits::kJobs)});
  std::optional<double> seat;
  if (!seat_width.empty()) {
    try {
      seat = units::parse_si(seat_width, units::kLength);
    } catch (const std::invalid_argument& e) {
      throw InputError({"command line", 0, "--seat-width", seat_width, e.what()});
    }
    if (!(*seat > 0.0 && *seat <= limits::kGap_m))
      throw InputError({"command line", 0, "--seat-width", seat_width, "a width > 0 and at most 100 m"});
  }
  std::string csv;
  study::LimitThresholds seats;
  std::vector<fs::path> inputs = {file};
  const bool is_study = ends_with(file, ".toml");
  if (!is_study && jobs != 0)
    throw InputError({"command line", 0, "--jobs", std::to_string(jobs),
                      "a study's option (a results.csv is read, not run): drop --jobs"});
  // The results folder, checked before anything runs (it must not hold an input).
  fs::path target;
  auto check_out = [&] {
    target = io::OutputDir::check(out.empty() ? io::default_output_dir(file, "fragility") : fs::path(out), force,
                                  inputs);
  };
  if (is_study) {
    // Under mpirun every rank would run the whole study: the ranks share an IDA as a sweep.
    if (mpi::launched_with_others()) {
      if (mpi::launcher_rank() > 0) return 2;  // rank 0 says why
      throw InputError({"command line", 0, "mpirun", "",
                        "an IDA over MPI ranks as a sweep: `mpirun -np N bridgepound sweep STUDY.toml --out DIR`, then "
                        "`bridgepound fragility DIR/results.csv` (the same curves)"});
    }
    const auto s = study::load_study(file);
    if (s.intensity.values_m_s2.size() < 2)
      throw InputError({file, s.intensity.line, "intensity.value", "",
                        "an IDA: [intensity] with several targets (the stripes), e.g. value = { linear = [\"0.1 g\", "
                        "\"1.5 g\"], points = 8 }"});
    if (!s.vary.empty())
      throw InputError({file, 0, "vary", s.vary.front().key,
                        "an IDA that varies the intensity only (one curve per model and limit state)"});
    study::PreparedStudy prepared(s, jobs);
    for (const auto& w : prepared.warnings()) print_warnings({w});
    seats = bridge_seats(s, prepared.bridge_text());
    inputs.push_back(s.bridge_file);
    for (const auto& m : s.motions)
      if (m.rfind("builtin:", 0) != 0) inputs.push_back(m);
    check_out();
    study::Options o;
    o.jobs = jobs;
    csv = study::run_study(prepared, o);
  } else {
    csv = core::read_input_file(file, limits::kResultsFileBytes, "", "the results file");
    check_out();
  }
  if (seat) {
    if (seats.left_m || seats.right_m)
      print_warnings({fmt::format("--seat-width {} replaces the bridge's seat widths for the unseating limit state",
                                  seat_width)});
    seats.left_m = seats.right_m = seat;
  }
  const auto ida = study::ida_fragility(csv, seats, file);
  io::OutputDir dir(target, force, inputs);
  if (is_study) io::write_text(dir.staging() / "results.csv", csv);
  nlohmann::json j;
  j["method"] = "lognormal, binomial maximum likelihood over the stripes (Baker 2015), as probit regression";
  j["source"] = file;
  j["intensity"] = ida.measure;
  if (seats.left_m) j["seat_width_left_m"] = *seats.left_m;
  if (seats.right_m) j["seat_width_right_m"] = *seats.right_m;
  if (seats.left_fill_m) j["backfill_capacity_left_at_m"] = *seats.left_fill_m;
  if (seats.right_fill_m) j["backfill_capacity_right_at_m"] = *seats.right_fill_m;
  auto& curves = j["curves"] = nlohmann::json::array();
  std::string stripes = "limit_state,model,intensity,count,failures\n", table = "limit_state,model,intensity,probability\n";
  for (const auto& c : ida.curves) {
    nlohmann::json cj = {{"limit_state", c.limit_state}, {"model", c.model}};
    if (c.fit) {
      cj["median"] = c.fit->theta, cj["beta"] = c.fit->beta;
      const auto ci = fragility::intervals95(*c.fit);
      cj["median_ci95"] = {ci.median_low, ci.median_high};
      cj["beta_ci95"] = {ci.beta_low, ci.beta_high};
      cj["log_likelihood"] = c.fit->log_likelihood;
      for (const auto& s : c.stripes)
        fmt::format_to(std::back_inserter(table), "{},{},{},{}\n", c.limit_state, c.model, s.intensity,
                       fragility::probability(*c.fit, s.intensity));
    } else {
      cj["no_fit"] = c.no_fit;
    }
    auto& sj = cj["stripes"] = nlohmann::json::array();
    for (const auto& s : c.stripes) {
      sj.push_back({{"intensity", s.intensity}, {"count", s.count}, {"failures", s.failures}});
      fmt::format_to(std::back_inserter(stripes), "{},{},{},{},{}\n", c.limit_state, c.model, s.intensity, s.count,
                     s.failures);
    }
    curves.push_back(std::move(cj));
  }
  io::write_text(dir.staging() / "fragility.json", j.dump(2) + "\n");
  io::write_text(dir.staging() / "stripes.csv", stripes);
  io::write_text(dir.staging() / "fragility.csv", table);
  std::string note;
  const auto fig = figure(ida);
  if (report::gnuplot_available()) report::plot(fig, dir.staging());
  else report::write_plot_files(fig, dir.staging()), note = " (gnuplot was not found: fragility.gp, no PNG)";
  dir.commit();
  fmt::print("{}: fragility from an IDA over {} stripes of {}\n", file, ida.curves.front().stripes.size(),
             ida.measure == "sa_g" ? "Sa (g)" : "PGA (g)");
  if (!seats.left_m && !seats.right_m)
    fmt::print("  no seat widths (abutments.seat_width, or --seat-width): no unseating limit state\n");
  if (!seats.left_fill_m && !seats.right_fill_m)
    fmt::print("  no backfill with a capacity (abutments.backfill elastoplastic or caltrans-*): no backfill limit state\n");
  for (const auto& c : ida.curves) {
    const auto ci = c.fit ? fragility::intervals95(*c.fit) : fragility::Intervals95{};
    if (c.fit)
      fmt::print("  {:<10} {:<17} median {:.4g} g [{:.4g}, {:.4g}], beta {:.3f}\n", c.limit_state, c.model,
                 c.fit->theta, ci.median_low, ci.median_high, c.fit->beta);
    else
      fmt::print("  {:<10} {:<17} no fit: {}\n", c.limit_state, c.model, c.no_fit);
  }
  fmt::print("  results in {}/fragility.json{}\n", dir.target().string(), note);
  return 0;
}

}  // namespace bridgepound::cli
