#include "sensitivity_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/report/plot.hpp"
#include "bridgepound/study/journal.hpp"
#include "bridgepound/study/sensitivity.hpp"
#include "bridgepound/study/study.hpp"
#include "mpi_sweep.hpp"
#include "warnings.hpp"

namespace bridgepound::cli {

namespace fs = std::filesystem;

namespace {

struct Args {
  std::string file, out, output = "peak_abs_displacement_m", model;
  std::size_t samples = 1024;
  int bootstrap = 1000, jobs = 0;
  bool force = false;
};

study::SensitivityOptions options(const Args& a) {
  study::SensitivityOptions o;
  o.samples = a.samples;
  o.output = a.output;
  o.bootstrap = a.bootstrap;
  if (!a.model.empty()) {
    try {
      o.model = model::parse_model_kind(a.model);
    } catch (const InputError&) {
      throw InputError({"command line", 0, "--model", a.model, "1, 2, 3, gap-spring, classical-impact or equivalent-damper"});
    }
  }
  if (a.bootstrap < 0 || a.bootstrap > 100000)
    throw InputError({"command line", 0, "--bootstrap", std::to_string(a.bootstrap), "0 to 100000 resamples"});
  return o;
}

/// What every rank must agree on: the program, the study file, the options, the inputs.
std::string fingerprint(const std::string& version, const Args& a, const study::PreparedStudy& p) {
  std::string bytes = version + "\nsensitivity\n" +
                      core::read_input_file(a.file, limits::kStudyFileBytes, "", "the study file") + "\n" +
                      p.bridge_text() + "\n" + fmt::format("{} {} {} {}\n", a.samples, a.output, a.model, a.bootstrap);
  return study::fingerprint(bytes + p.records_digest());
}

report::Figure bar_chart(const study::SensitivityDesign& d, const study::SobolIndices& ix, const std::string& output) {
  report::Figure f;
  f.name = "sensitivity";
  f.title = fmt::format("Sobol indices of {}: N = {}, {} analyses", report::literal(output), d.n, d.points() * d.models.size());
  f.ylabel = "index (share of the output's variance)";
  f.xlabel = "";
  f.key = "top right";
  f.box_width = 0.35;
  report::Series first, total;
  first.style = total.style = "boxes";
  first.color = "#1f77b4", total.color = "#d62728";
  for (std::size_t i = 0; i < d.factors.size(); ++i) {
    f.xtic_labels.push_back(report::literal(d.factors[i].name));
    first.x.push_back(static_cast<double>(i + 1) - 0.18), first.y.push_back(ix.factors[i].first_order);
    total.x.push_back(static_cast<double>(i + 1) + 0.18), total.y.push_back(ix.factors[i].total);
  }
  first.title = "first order S\\_i", total.title = "total ST\\_i";
  f.series = {first, total};
  // Each interval a black segment over its bar.
  for (std::size_t i = 0; i < d.factors.size() && ix.bootstrap > 0; ++i) {
    report::Series a, b;
    a.color = b.color = "#000000";
    a.x = {first.x[i], first.x[i]}, a.y = {ix.factors[i].first_order_low, ix.factors[i].first_order_high};
    b.x = {total.x[i], total.x[i]}, b.y = {ix.factors[i].total_low, ix.factors[i].total_high};
    if (i == 0) a.title = fmt::format("{:g} % interval (bootstrap)", 100.0 * ix.confidence);
    f.series.push_back(a), f.series.push_back(b);
  }
  return f;
}

int cmd_sensitivity(const std::string& version, const Args& a) {
  namespace mpi = cli::mpi;
  if (a.jobs < 0 || a.jobs > limits::kJobs)
    throw InputError({"command line", 0, "--jobs", std::to_string(a.jobs),
                      fmt::format("expected 1 to {} jobs (0: every core)", limits::kJobs)});
  const auto o = options(a);
  auto load = [&] {
    auto design = study::sensitivity_design(study::load_study(a.file), o);
    auto prepared = std::make_unique<study::PreparedStudy>(design.spec, a.jobs);
    return std::pair{std::move(design), std::move(prepared)};
  };
#ifdef BRIDGEPOUND_WITH_MPI
  std::optional<mpi::Session> session;
  if (mpi::launched_by_mpi()) session.emplace();
  if (session && session->rank() > 0) {
    session->work([&] {
      auto [design, prepared] = load();
      auto fp = fingerprint(version, a, *prepared);
      return std::pair{std::move(prepared), std::move(fp)};
    }, std::max(0, a.jobs));
    return 0;
  }
#else
  if (mpi::launched_with_others()) {
    if (mpi::launcher_rank() > 0) return 2;
    throw InputError({"command line", 0, "mpirun", "",
                      "this bridgepound was built without MPI, so each rank would run the whole study: build it "
                      "with MPI (cmake -DBRIDGEPOUND_MPI=ON, docs/cluster.md) or run it without mpirun"});
  }
#endif
  auto [design, prepared] = load();
  for (const auto& w : prepared->warnings()) print_warnings({w});
  std::vector<fs::path> inputs = {a.file, design.spec.bridge_file};
  for (const auto& m : design.spec.motions)
    if (m.rfind("builtin:", 0) != 0) inputs.push_back(m);
  const fs::path target = io::OutputDir::check(
      a.out.empty() ? io::default_output_dir(a.file, "sensitivity") : fs::path(a.out), a.force, inputs);
  io::OutputDir dir(target, a.force, inputs);
  const auto t0 = std::chrono::steady_clock::now();
  study::Options opt;
  opt.jobs = a.jobs;
#ifdef BRIDGEPOUND_WITH_MPI
  mpi::Stats stats;
  const std::string csv =
      session ? session->coordinate(*prepared, opt, fingerprint(version, a, *prepared), stats) : study::run_study(*prepared, opt);
#else
  const std::string csv = study::run_study(*prepared, opt);
#endif
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t unreached = 0;
  const auto f = study::design_outputs(design, o, csv, &unreached);
  if (unreached > 0)
    print_warnings({fmt::format("{} of the {} calibrations did not reach their target: their damper is the scan's "
                                "closest (calibration_reached in samples.csv), and the indices include them",
                                unreached, design.points() * design.models.size())});
  study::SobolIndices ix;
  try {
    ix = study::sobol_indices(f, design.factors.size(), design.n, o.bootstrap);
  } catch (const std::invalid_argument&) {
    throw InputError({"command line", 0, "--output", o.output,
                      "an output that is a finite number at every sample (impact_effect needs model 1 to move)"});
  }
  io::write_text(dir.staging() / "sensitivity.csv", study::sensitivity_csv(design, ix));
  io::write_text(dir.staging() / "samples.csv", csv);
  nlohmann::json j;
  j["method"] = "Sobol indices: Saltelli 2010 design on a Sobol sequence (Boost.Random), Saltelli 2010 first-order "
                "and Jansen 1999 total estimators, percentile bootstrap intervals";
  j["study"] = a.file;
  j["output"] = o.output;
  auto& models = j["models"] = nlohmann::json::array();
  for (auto m : design.models) models.push_back(model::model_name(m));
  j["samples"] = design.n;
  j["analyses"] = design.points() * design.models.size();
  j["seconds"] = seconds;
  j["mean"] = ix.mean;
  j["variance"] = ix.variance;
  j["bootstrap"] = ix.bootstrap;
  j["confidence"] = ix.confidence;
  auto& fs_ = j["factors"] = nlohmann::json::array();
  for (std::size_t i = 0; i < design.factors.size(); ++i) {
    const auto& x = ix.factors[i];
    const auto& fa = design.factors[i];
    fs_.push_back({{"parameter", fa.name},
                   {"distribution", fa.levels ? fmt::format("{} levels, equally likely", fa.levels)
                                              : std::string(design.spec.vary[fa.parameters.front()].range->log
                                                                ? "log-uniform over its range"
                                                                : "uniform over its range")},
                   {"first_order", x.first_order},
                   {"total", x.total},
                   {"first_order_interval", {x.first_order_low, x.first_order_high}},
                   {"total_interval", {x.total_low, x.total_high}}});
  }
  io::write_text(dir.staging() / "sensitivity.json", j.dump(2) + "\n");
  std::string note;
  const auto fig = bar_chart(design, ix, o.output);
  if (report::gnuplot_available()) report::plot(fig, dir.staging());
  else report::write_plot_files(fig, dir.staging()), note = " (gnuplot was not found: sensitivity.gp, no PNG)";
  dir.commit();
  fmt::print("sensitivity {}: {} of {}, {} analyses (N = {}, {} factors) in {:.2f} s\n", a.file, o.output,
             models.dump(), design.points() * design.models.size(), design.n, design.factors.size(), seconds);
  fmt::print("  mean {:.6g}, variance {:.6g}; {:g} % intervals from {} bootstrap resamples\n", ix.mean, ix.variance,
             100.0 * ix.confidence, ix.bootstrap);
  fmt::print("  {:<36} {:>22} {:>22}\n", "parameter", "first order", "total");
  for (std::size_t i = 0; i < design.factors.size(); ++i) {
    const auto& x = ix.factors[i];
    fmt::print("  {:<36} {:7.3f} [{:6.3f},{:6.3f}] {:7.3f} [{:6.3f},{:6.3f}]\n", design.factors[i].name,
               x.first_order, x.first_order_low, x.first_order_high, x.total, x.total_low, x.total_high);
  }
  fmt::print("  results in {}/sensitivity.csv{}\n", dir.target().string(), note);
#ifdef BRIDGEPOUND_WITH_MPI
  if (session)
    fmt::print("  {} MPI rank(s), {} thread(s) on rank 0; {} rows from the other ranks in {} chunks\n", stats.ranks,
               stats.threads_rank0, stats.rows_from_workers, stats.chunks);
#endif
  return 0;
}

}  // namespace

Subcommand add_sensitivity_command(CLI::App& app, const std::string& version) {
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand(
      "sensitivity",
      "Variance-based global sensitivity: first-order and total Sobol indices (Saltelli 2010 on a Sobol sequence, "
      "bootstrap intervals) of one output over a study's varied keys, its records and its intensities; each range "
      "uniform (log = [a, b]: log-uniform), each list's values equally likely. Runs N (k + 2) analyses per model as a "
      "sweep does (over MPI ranks in the MPI build)");
  c->add_option("STUDY", a->file, "Study file (TOML), as for sweep")->required();
  c->add_option("--samples", a->samples, "Base sample N: N (k + 2) analyses per model, k factors (a power of 2 balances "
                                         "the Sobol sequence best)")
      ->capture_default_str();
  c->add_option("--output", a->output,
                "A results.csv column (peak_abs_displacement_m, deck_impact_loss_J, impact_dissipated_J, "
                "zeta_deck_on_pier with calibrate = true, ...) or impact_effect: model 2's peak over model 1's")
      ->capture_default_str();
  c->add_option("--model", a->model, "The model whose output (where the study lists several; not for impact_effect)");
  c->add_option("--bootstrap", a->bootstrap, "Bootstrap resamples for the 95 % intervals (0: none)")->capture_default_str();
  c->add_option("--jobs,-j", a->jobs, "Parallel jobs (default: every core)");
  c->add_option("--out", a->out, "Results folder (default: a new folder named after the study)");
  c->add_flag("--force", a->force, "Replace an existing results folder given with --out");
  return {c, [a, version] { return cmd_sensitivity(version, *a); }};
}

}  // namespace bridgepound::cli
