// The bridgepound command line: parses options, calls the library, prints a short summary
// and maps errors to exit codes (0 success, 2 bad input, 1 any other failure).

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <unistd.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <algorithm>
#include <optional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/interrupt.hpp"
#include "bridgepound/core/limits.hpp"
#include "analysis_options.hpp"
#include "contacts_command.hpp"
#include "export_command.hpp"
#include "console_units.hpp"
#include "fragility_command.hpp"
#include "hysteresis_command.hpp"
#include "signals.hpp"
#include "spectrum_command.hpp"
#include "subcommand.hpp"
#include "sweep_command.hpp"
#include "run_summary.hpp"
#include "sensitivity_command.hpp"
#include "warnings.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/motion/ground_motion.hpp"
#include "bridgepound/motion/suite.hpp"
#include "bridgepound/report/paper.hpp"
#include "bridgepound/report/verify.hpp"
#include "bridgepound/run/response.hpp"
#include "bridgepound/run/run.hpp"
#include "bridgepound/units/units.hpp"

namespace bp = bridgepound;
namespace fs = std::filesystem;

namespace {

constexpr const char* kVersion = "bridgepound 0.1.0";

/// Options every analysis command shares; each maps to a bridge-file key.
struct CommonOptions : bridgepound::cli::AnalysisOptions {
  std::string output_stride;
  std::string out;
  bool no_history = false;
  bool force = false;
  std::string units = "si";

  void add_to(CLI::App* app) {
    AnalysisOptions::add_to(app);
    app->add_option("--units", units, "Units of the console summary: si (m, N, J) or us (in, kip, kip*in); "
                                      "the result files are SI")
        ->capture_default_str();
    app->add_option("--output-stride", output_stride,
                    "Write every N-th step to history.csv (analysis.output_stride)");
    app->add_option("--out", out, "Results folder (default: a new folder named after the input)");
    app->add_flag("--no-history", no_history, "Write summary and events only (no history.csv)");
    app->add_flag("--force", force, "Replace an existing results folder given with --out");
  }

  std::vector<bp::io::Override> overrides() const {
    auto o = AnalysisOptions::overrides();
    if (!output_stride.empty())
      o.push_back({"analysis.output_stride=" + output_stride, "--output-stride " + output_stride});
    return o;
  }
};

int cmd_run(const std::string& bridge_file, const std::string& model_text, const std::string& contact,
            const CommonOptions& opt) {
  const auto kind = bp::model::parse_model_kind(model_text);
  if (!contact.empty()) {
    const auto law = bp::contact::parse_contact_law(contact);
    if (kind != bp::model::ModelKind::kClassicalImpact)
      throw bp::InputError({"command line", 0, "--contact", contact,
                            "contact laws belong to model 2 (classical-impact); run with --model 2, or drop --contact"});
    if (law != bp::contact::ContactLaw::kClassical)
      return bp::cli::run_contact_analysis(bridge_file, contact, opt.overrides(), opt.out, opt.force, opt.no_history);
  }
  const auto bridge = bp::io::load_bridge_file(bridge_file, opt.overrides());
  bp::cli::print_warnings(bridge.warnings);
  const fs::path target = opt.out.empty()
                              ? bp::io::default_output_dir(bridge_file, fmt::format("model{}", static_cast<int>(kind)))
                              : fs::path(opt.out);
  std::vector<fs::path> inputs = {bridge_file};
  if (bridge.motion.source.rfind("builtin:", 0) != 0) inputs.push_back(bridge.motion.source);
  bp::io::OutputDir dir(target, opt.force, inputs);
  // history.csv and events.csv are written as the analysis makes them: a run's memory does
  // not grow with the record's length.
  std::unique_ptr<bp::io::HistoryCsv> history;
  if (!opt.no_history) history = std::make_unique<bp::io::HistoryCsv>(bp::model::build_model(bridge, kind),
                                                                        dir.staging() / "history.csv");
  bp::io::EventsCsv events(bp::model::build_model(bridge, kind), dir.staging() / "events.csv");  // likewise
  const auto a = bp::run::analyze(bridge, kind, !opt.no_history, history.get(), &events);
  if (history) history->close();
  events.close();
  bp::io::write_run_outputs(a, dir.staging());
  dir.commit();
  bp::cli::print_run_summary(a, dir.target(), bp::cli::ConsoleUnits(opt.units));
  return 0;
}

double parse_restitution(const std::string& text) {
  std::size_t used = 0;
  double e = -1.0;
  try {
    e = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(e >= 0.0 && e <= 1.0))
    throw bp::InputError({"command line", 0, "--restitution", text,
                          "expected coefficients of restitution 0 <= e <= 1, separated by commas"});
  return e;
}

void print_calibration(const bp::calibrate::Result& c, const bp::cli::ConsoleUnits& u) {
  const auto& g = c.agreement;
  const double rel = c.target_deck_loss_J > 0
                         ? std::abs(c.achieved_deck_loss_J - c.target_deck_loss_J) / c.target_deck_loss_J
                         : 0.0;
  if (c.reached && !c.model2.bridge.frames.empty()) {
    fmt::print("  one ratio for every gap: zeta = {:.2f} % (c = zeta 2 sqrt(k m) of each gap's own k and masses):",
               100 * c.zeta_deck_on_abutment);
    const auto& m = c.model3.model;
    for (const auto& g : m.gaps)
      if (!g.cable && g.label >= 0) fmt::print(" {} {}", m.labels[static_cast<std::size_t>(g.label)], u.damping(g.damping_N_s_per_m));
    fmt::print("\n");
  } else if (c.reached) {
    fmt::print("  c_eq = {}  (zeta {:.2f} % deck-on-abutment, {:.2f} % deck-on-pier, {:.2f} % deck-on-pier+abutment)\n",
               u.damping(c.c_eq_N_s_per_m), 100 * c.zeta_deck_on_abutment, 100 * c.zeta_deck_on_pier,
               100 * c.zeta_deck_on_pier_and_abutment);
  } else {
    fmt::print("  NOT REACHED: no c_eq in [{}, {}] makes the damper take the deck's impact loss; the closest, "
               "c = {}, takes {} of {}\n",
               u.damping(c.c_min_N_s_per_m), u.damping(c.c_max_N_s_per_m), u.damping(c.c_eq_N_s_per_m),
               u.energy(c.achieved_deck_loss_J), u.energy(c.target_deck_loss_J));
  }
  fmt::print("  deck loss: impacts L2 = {}, damper L3 = {} (relative difference {:.1e})\n",
             u.energy(c.target_deck_loss_J), u.energy(c.achieved_deck_loss_J), rel);
  if (!c.roots.empty() && c.c_eq_N_s_per_m > 0.0) {
    std::string roots;
    for (double r : c.roots) roots += (roots.empty() ? "" : ", ") + u.damping(r);
    fmt::print("  roots in the range: {}{}\n", roots, c.roots.size() > 1 ? " (the smallest is used)" : "");
    const auto& k = c.certainty;
    fmt::print("  certainty: d ln L3 / d ln c = {:.3g} at c_eq, so a 1 % larger L2 moves c_eq by {:+.2g} %{}\n",
               k.slope_J_per_N_s_m * c.c_eq_N_s_per_m / c.target_deck_loss_J, 100 * k.c_change_per_percent_target,
               k.smooth ? "" : " (L3 is not smooth at c_eq: a closing appears or vanishes there)");
  }
  if (c.step_check.done) {
    const auto& k = c.step_check;
    if (k.converged)
      fmt::print("  checked at dt/2 = {} s: c_eq = {} ({:.2g} % apart)\n", k.dt_s, u.damping(k.c_eq_N_s_per_m),
                 100 * k.change_rel);
    else
      fmt::print("  WARNING: at dt/2 = {} s, c_eq = {}{} ({:.3g} % apart, more than {:g} %): this c_eq has not "
                 "converged; use the exact integrator (the default) or a smaller --dt\n",
                 k.dt_s, u.damping(k.c_eq_N_s_per_m), k.reached ? "" : " (not reached)", 100 * k.change_rel,
                 100 * bp::calibrate::kStepCheckTolerance);
  }
  fmt::print("  agreement of deck displacement: peak ratio {:.3f}, rms difference {:.1f} %, correlation {:.3f}\n",
             g.peak_ratio, 100 * g.rms_error_rel, g.correlation);
  fmt::print("  agreement of deck energy:       rms difference {:.1f} %, correlation {:.3f}\n",
             100 * g.energy_rms_error_rel, g.energy_correlation);
  fmt::print("  model 3 runs: {}\n", c.model3_runs);
}

int cmd_calibrate(const std::string& bridge_file, const std::vector<std::string>& restitutions,
                  const bp::calibrate::Settings& settings, const CommonOptions& opt) {
  std::vector<double> es;
  if (restitutions.size() > static_cast<std::size_t>(bp::limits::kRestitutions))
    throw bp::InputError({"command line", 0, "--restitution", fmt::format("{} values", restitutions.size()),
                          fmt::format("at most {} coefficients of restitution", bp::limits::kRestitutions)});
  for (const auto& t : restitutions) es.push_back(parse_restitution(t));
  if (!(settings.zeta_min >= 1e-12 && settings.zeta_max > settings.zeta_min && settings.zeta_max <= 1e6))
    throw bp::InputError({"command line", 0, "--zeta-min/--zeta-max",
                          fmt::format("{} .. {}", settings.zeta_min, settings.zeta_max),
                          "expected 1e-12 <= zeta-min < zeta-max <= 1e6"});
  if (settings.jobs < 0 || settings.jobs > bp::limits::kJobs)
    throw bp::InputError({"command line", 0, "--jobs", std::to_string(settings.jobs),
                          fmt::format("expected 1 to {} threads (0: every core)", bp::limits::kJobs)});
  if (settings.scan_points < 3 || settings.scan_points > bp::limits::kScanPoints)
    throw bp::InputError({"command line", 0, "--scan-points", std::to_string(settings.scan_points),
                          fmt::format("expected 3 to {} points", bp::limits::kScanPoints)});
  const auto bridge = bp::io::load_bridge_file(bridge_file, opt.overrides());
  bp::cli::print_warnings(bridge.warnings);
  const fs::path target = opt.out.empty() ? bp::io::default_output_dir(bridge_file, "calibration") : fs::path(opt.out);
  std::vector<fs::path> inputs = {bridge_file};
  if (bridge.motion.source.rfind("builtin:", 0) != 0) inputs.push_back(bridge.motion.source);
  bp::io::OutputDir dir(target, opt.force, inputs);
  const auto record = bp::run::read_record(bridge);
  const bp::cli::ConsoleUnits u(opt.units);
  if (es.empty()) {
    const auto c = bp::calibrate::calibrate(bridge, record, settings);
    bp::io::write_calibration_outputs(c, settings, dir.staging());
    dir.commit();
    fmt::print("calibration of model 3 against model 2 ({}), {} s of {}, {} integrator at dt = {} s\n",
               bridge.title.empty() ? bridge.file : bridge.title, c.model2.result.duration_s, record.source,
               bp::cli::integrator_text(c.model2.settings), c.model2.settings.dt_s);
    print_calibration(c, u);
  } else {
    std::string table = "restitution,equivalent_damping_N_s_m,zeta_deck_on_abutment,zeta_deck_on_pier,"
                        "zeta_deck_on_pier_and_abutment,target_deck_loss_J,achieved_deck_loss_J,reached,"
                        "peak_ratio,rms_error_rel,correlation,c_eq_change_rel_per_percent_target,"
                        "step_check_change_rel,step_check_converged\n";
    std::string integrator;
    std::string lines;
    double duration_run = 0.0;
    for (double e : es) {
      auto b = bridge;
      b.left.restitution = b.right.restitution = e;
      for (auto& h : b.hinges) h.restitution = e;  // (every gap's, as --model treats every gap)
      const auto c = bp::calibrate::calibrate(b, record, settings);
      duration_run = c.model2.result.duration_s;
      const fs::path sub = dir.staging() / fmt::format("e{:.2f}", e);
      fs::create_directory(sub);
      bp::io::write_calibration_outputs(c, settings, sub);
      const auto& k = c.step_check;
      table += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", e, c.c_eq_N_s_per_m, c.zeta_deck_on_abutment,
                           c.zeta_deck_on_pier, c.zeta_deck_on_pier_and_abutment, c.target_deck_loss_J,
                           c.achieved_deck_loss_J, c.reached, c.agreement.peak_ratio, c.agreement.rms_error_rel,
                           c.agreement.correlation, c.reached ? fmt::format("{}", c.certainty.c_change_per_percent_target) : "",
                           k.done ? fmt::format("{}", k.change_rel) : "", k.done ? (k.converged ? "true" : "false") : "");
      integrator = fmt::format("{} integrator at dt = {} s", bp::cli::integrator_text(c.model2.settings), c.model2.settings.dt_s);
      if (c.reached)
        lines += fmt::format("  {:>5.2f}  {:>18}  {:>8.2f}  {:>8.2f}  {:>8.2f}  {:>14}  {:>6.3f}{}\n", e,
                             u.damping(c.c_eq_N_s_per_m), 100 * c.zeta_deck_on_abutment, 100 * c.zeta_deck_on_pier,
                             100 * c.zeta_deck_on_pier_and_abutment, u.energy(c.target_deck_loss_J),
                             c.agreement.peak_ratio,
                             k.done && !k.converged ? fmt::format("  NOT CONVERGED: {:.3g} % apart at dt/2", 100 * k.change_rel)
                                                    : std::string());
      else
        lines += fmt::format("  {:>5.2f}  {:>18}  not reached: the closest damper, {}, takes {} of L2 = {}\n", e,
                             "-", u.damping(c.c_eq_N_s_per_m), u.energy(c.achieved_deck_loss_J),
                             u.energy(c.target_deck_loss_J));
    }
    bp::io::write_text(dir.staging() / "calibration_table.csv", table);
    dir.commit();
    fmt::print("equivalent damping against restitution ({}), {} s of {}, {}\n",
               bridge.title.empty() ? bridge.file : bridge.title, duration_run, record.source, integrator);
    fmt::print("      e                c_eq    zeta %    zeta %    zeta %              L2    peak\n");
    fmt::print("                            deck-abut deck-pier pier+abut                   ratio\n");
    fmt::print("{}", lines);
  }
  fmt::print("  results in {}/\n", dir.target().string());
  return 0;
}

int cmd_paper(const std::string& out, const std::string& motions, bool force) {
  bp::report::PaperOptions o;
  o.motions_dir = motions.empty() ? bp::report::default_motions_dir() : fs::path(motions);
  if (!motions.empty() && !fs::is_directory(o.motions_dir))
    throw bp::InputError({"command line", 0, "--motions", motions, "is not a folder"});
  const fs::path target = out.empty() ? bp::io::default_output_dir("paper", "report") : fs::path(out);
  bp::io::OutputDir dir(target, force);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = bp::report::run_paper(o, dir.staging());
  dir.commit();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("the source study, end to end: {} analyses in {:.1f} s\n", r.analyses, seconds);
  fmt::print("  El Centro 1940: {}\n  Whittier 1987:  {}\n", r.el_centro_source, r.whittier_source);
  for (const auto& f : r.figures)
    fmt::print("  {}/{}{}  {}\n", dir.target().string(), f.name, r.pngs ? ".png" : ".gp ", f.caption);
  if (!r.pngs) fmt::print("  (gnuplot not found: data and plot scripts written, no PNG)\n");
  fmt::print("  report: {}/report.md\n", dir.target().string());
  return 0;
}

/// Options of CommonOptions that a command does not read: an error naming the option and why,
/// never a silent no-op.
void reject_unused(const CLI::App& app, std::initializer_list<const char*> options, const std::string& why) {
  for (const char* o : options)
    if (app.count(o) > 0)
      throw bp::InputError({"command line", 0, o, "", std::string(app.get_name()) + " does not take it: " + why});
}

int cmd_verify(const std::string& bridge_file, const CommonOptions& opt, int levels) {
  const auto bridge = bridge_file.empty()
                          ? bp::io::parse_bridge(bp::report::example_bridge_toml(), "examples/two-span-overcrossing.toml",
                                                 opt.overrides())
                          : bp::io::load_bridge_file(bridge_file, opt.overrides());
  bp::cli::print_warnings(bridge.warnings);
  if (levels < 2 || levels > 12)
    throw bp::InputError({"command line", 0, "--levels", std::to_string(levels), "expected 2 to 12 halvings"});
  const auto record = bp::run::read_record(bridge);
  bp::motion::GroundMotion motion;
  try {
    motion = bp::motion::prepare(record, bridge.motion_scale, bridge.motion_duration_s, bridge.motion_pad_s);
  } catch (const bp::InputError& e) {
    throw bp::run::with_origin(bridge, e);
  }
  const fs::path target = opt.out.empty() ? bp::io::default_output_dir("verify", "report") : fs::path(opt.out);
  bp::io::OutputDir dir(target, opt.force);
  const auto rows = bp::report::verify(bridge, motion, levels);
  const std::string table = bp::report::write_verify(rows, dir.staging(), true);
  dir.commit();
  fmt::print("every integrator against the exact one: {} s of {}, dt = {} s / 2 ... / {}\n", motion.analysis_end_s(),
             record.source, motion.dt_s, 1 << levels);
  fmt::print("{}", table);
  fmt::print("  results in {}/ (verify.csv, convergence_*.png)\n", dir.target().string());
  return 0;
}

int cmd_motion(const std::vector<std::string>& sources, const std::string& format, const std::string& units,
               double dt, bool spectrum, double damping, const std::string& out, bool force) {
  if (sources.empty()) {
    if (spectrum) throw bp::InputError({"command line", 0, "--spectrum", "", "a record: motion SOURCE --spectrum"});
    fmt::print("Built-in records (use as builtin:NAME):\n");
    for (const auto& b : bp::motion::builtin_list()) fmt::print("  {:<10} {}\n", b.name, b.description);
    return 0;
  }
  if (!spectrum && sources.size() > 1)
    throw bp::InputError({"command line", 0, "SOURCE", sources[1],
                          "one record (several, or a folder of them, go with --spectrum)"});
  bp::motion::MotionRequest req;
  req.dt_s = dt;
  if (format == "auto") req.format = bp::motion::Format::kAuto;
  else if (format == "at2") req.format = bp::motion::Format::kAt2;
  else if (format == "two-column") req.format = bp::motion::Format::kTwoColumn;
  else if (format == "single-column") req.format = bp::motion::Format::kSingleColumn;
  else throw bp::InputError({"command line", 0, "--format", format, "expected auto, at2, two-column or single-column"});
  const auto u = bp::motion::parse_accel_units(units);
  if (!u) throw bp::InputError({"command line", 0, "--units", units, "expected g, m/s2, cm/s2 (gal), in/s2 or ft/s2"});
  req.units = *u;
  if (spectrum) {
    std::vector<bp::motion::GroundMotion> records;
    for (const auto& source : sources)
      for (const auto& r : bp::motion::expand_suite(source, "command line", 0, "SOURCE", bp::limits::kSuiteRecords)) {
        req.source = r.source;
        auto m = bp::motion::read_motion(req);
        records.push_back(r.scale == 1.0 ? std::move(m) : bp::motion::prepare(std::move(m), r.scale, 0.0));
        if (records.size() > bp::limits::kSuiteRecords)
          throw bp::InputError({"command line", 0, "SOURCE", source,
                                fmt::format("a suite of at most {} records", bp::limits::kSuiteRecords)});
      }
    return bp::cli::write_spectrum(records, damping, out, force);
  }
  if (!out.empty() || force)
    throw bp::InputError({"command line", 0, out.empty() ? "--force" : "--out", out,
                          "--out and --force go with --spectrum (without it nothing is written)"});
  req.source = sources[0];
  const auto m = bp::motion::read_motion(req);
  const double g = bp::units::kStandardGravity_m_s2;
  fmt::print("source:      {}\n", m.source);
  if (!m.description.empty()) fmt::print("description: {}\n", m.description);
  fmt::print("dt:          {} s\n", m.dt_s);
  fmt::print("points:      {}\n", m.points());
  fmt::print("duration:    {} s (time of the last sample)\n", m.duration_s());
  fmt::print("PGA:         {:.4f} g = {:.4f} m/s2 at t = {} s\n", m.pga_m_s2() / g, m.pga_m_s2(), m.pga_time_s());
  return 0;
}

bp::cli::Subcommand add_run(CLI::App& app) {
  struct Args {
    CommonOptions opt;
    std::string bridge, model, contact;
  };
  auto a = std::make_shared<Args>();
  auto* run = app.add_subcommand("run", "One analysis of a bridge file with model 1, 2 or 3");
  run->add_option("BRIDGE", a->bridge, "Bridge file (TOML)")->required();
  run->add_option("--model,-m", a->model, "1|gap-spring, 2|classical-impact, 3|equivalent-damper")->required();
  run->add_option("--contact", a->contact,
                  "Model 2's contact law: classical (Newton's law, the default), linear, kelvin-voigt, hertz, "
                  "hertzdamp, hertzdamp-md2006 or jankowski (stiffness from abutments.impact_stiffness or "
                  "abutments.hertz_stiffness)");
  a->opt.add_to(run);
  return {run, [a] { return cmd_run(a->bridge, a->model, a->contact, a->opt); }};
}

bp::cli::Subcommand add_calibrate(CLI::App& app) {
  struct Args {
    CommonOptions opt;
    std::string bridge;
    std::vector<std::string> e;
    bp::calibrate::Settings settings;
  };
  auto a = std::make_shared<Args>();
  auto* cal = app.add_subcommand("calibrate", "Model 3's equivalent damper from model 2: c_eq with L3 = L2");
  cal->add_option("BRIDGE", a->bridge, "Bridge file (TOML)")->required();
  cal->add_option("--restitution", a->e, "Calibrate for each of these e (comma-separated), e.g. 0.4,0.6,0.8")
      ->delimiter(',');
  cal->add_option("--zeta-min", a->settings.zeta_min, "Lower end of the scanned range, as a deck-on-abutment damping ratio")
      ->capture_default_str();
  cal->add_option("--zeta-max", a->settings.zeta_max, "Upper end of the scanned range, likewise")->capture_default_str();
  cal->add_option("--scan-points", a->settings.scan_points, "Log-spaced points of the bracketing scan")
      ->capture_default_str();
  a->settings.jobs = 0;
  cal->add_option("--jobs", a->settings.jobs, "Threads for the model-2 run and the scan (0: every core); the result does not depend on it")
      ->capture_default_str();
  a->opt.add_to(cal);
  return {cal, [a, cal] {
            reject_unused(*cal, {"--no-history"}, "the calibration writes both runs' histories (model2/, model3/), which "
                                                  "its agreement measures compare");
            return cmd_calibrate(a->bridge, a->e, a->settings, a->opt);
          }};
}

bp::cli::Subcommand add_paper(CLI::App& app) {
  struct Args {
    std::string out, motions;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  auto* paper = app.add_subcommand("paper", "The source study end to end with the example bridge: figures 4 to 11, "
                                            "further studies, and report.md");
  paper->add_option("--out", a->out, "Results folder (default: a new folder paper-report[-N])");
  paper->add_option("--motions", a->motions,
                    "Folder with the El Centro 1940 and Whittier 1987 AT2 records (default: "
                    "../shared/data/ground-motions if present, else builtin:synthetic)");
  paper->add_flag("--force", a->force, "Replace an existing results folder given with --out");
  return {paper, [a] { return cmd_paper(a->out, a->motions, a->force); }};
}

bp::cli::Subcommand add_verify(CLI::App& app) {
  struct Args {
    CommonOptions opt;
    std::string bridge;
    int levels = 7;
  };
  auto a = std::make_shared<Args>();
  auto* verify = app.add_subcommand("verify", "Every integrator against the exact one on all three models: errors "
                                              "over a series of dt, fitted orders, convergence plots");
  verify->add_option("BRIDGE", a->bridge, "Bridge file (default: the example bridge)");
  verify->add_option("--levels", a->levels, "Halvings of the record's dt")->capture_default_str();
  a->opt.add_to(verify);
  return {verify, [a, verify] {
            reject_unused(*verify, {"--integrator", "--theta", "--gamma", "--beta", "--alpha", "--dt"},
                          "it runs every integrator, at the record's dt halved --levels times");
            reject_unused(*verify, {"--output-stride", "--no-history", "--units"}, "it writes verify.csv and its plots only");
            return cmd_verify(a->bridge, a->opt, a->levels);
          }};
}

bp::cli::Subcommand add_motion(CLI::App& app) {
  struct Args {
    std::vector<std::string> sources;
    std::string format = "auto", units = "g", out;
    double dt = 0.0, damping = 0.05;
    bool spectrum = false, force = false;
  };
  auto a = std::make_shared<Args>();
  auto* motion = app.add_subcommand("motion", "What a ground-motion record holds (dt, points, PGA, duration); "
                                              "without an argument, the list of built-in records");
  motion->add_option("SOURCE", a->sources,
                     "A record file or builtin:NAME[?key=value&...]; with --spectrum several, a folder of *.at2 "
                     "records, a glob ('records/*.at2') or a .suite file (lines PATH [SCALE]): a suite, its median "
                     "spectrum too");
  motion->add_option("--format", a->format, "auto | at2 | two-column | single-column");
  motion->add_option("--units", a->units, "Units of files that do not say: g | m/s2 | cm/s2 (gal) | in/s2 | ft/s2");
  motion->add_option("--dt", a->dt, "Time step of a single-column file, s");
  motion->add_flag("--spectrum", a->spectrum,
                   "Its linear elastic response spectrum (Sa, Sd at 120 periods from 0.02 to 10 s, exact for a_g "
                   "linear between samples), and for a suite the median, 16 and 84 % and log-std: spectrum.csv "
                   "(a suite's records in spectra.csv) and spectrum.png in --out");
  auto* damping = motion->add_option("--damping", a->damping, "Damping ratio of the spectrum's oscillators")
                      ->capture_default_str();
  motion->add_option("--out", a->out, "With --spectrum: results folder (default: a new folder named after the record)");
  motion->add_flag("--force", a->force, "With --spectrum: replace an existing results folder given with --out");
  return {motion, [a, damping] {
            if (damping->count() > 0 && !a->spectrum)
              throw bp::InputError({"command line", 0, "--damping", fmt::format("{}", a->damping),
                                    "--damping goes with --spectrum"});
            return cmd_motion(a->sources, a->format, a->units, a->dt, a->spectrum, a->damping, a->out, a->force);
          }};
}

/// The subcommand given (after parsing), run; its errors as the exit status of physics.md.
int dispatch(const CLI::App& app, const std::vector<bp::cli::Subcommand>& commands) {
  try {
    // An --out given empty would silently mean the default folder.
    for (const CLI::App* sub : app.get_subcommands())
      if (const CLI::Option* o = sub->get_option_no_throw("--out"); o && o->count() > 0 && o->as<std::string>().empty())
        throw bp::InputError({"command line", 0, "--out", "", "expected a folder name (an empty --out names none)"});
    for (const bp::cli::Subcommand& c : commands)
      if (c.given()) return c.run();
  } catch (const bp::core::Interrupted& e) {
    const std::string note = bp::cli::interruption_note();
    std::fprintf(stderr, "bridgepound: interrupted by %s: stopped, and the unfinished results removed.%s%s\n",
                 bp::cli::signal_name(e.signal()).c_str(), note.empty() ? "" : " ", note.c_str());
    return 128 + e.signal();
  } catch (const bp::InputError& e) {
    std::fprintf(stderr, "bridgepound: error: %s\n", e.what());
    return 2;
  } catch (const bp::NumericalError& e) {
    std::fprintf(stderr, "bridgepound: numerical failure: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bridgepound: failure: %s\n", e.what());
    return 1;
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const bridgepound::cli::SignalWatch signals;  // before any thread
  CLI::App app{"bridgepound: deck-abutment pounding of seat-type bridges by the classical impact "
               "formulation, and the equivalent viscous damper that stands in for it."};
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);
  std::vector<bp::cli::Subcommand> commands = {add_run(app), add_calibrate(app), bp::cli::add_sweep_command(app, kVersion),
                                      add_paper(app), add_verify(app), add_motion(app)};
  const auto export_cmd = bridgepound::cli::add_export_command(app, kVersion);
  const auto contacts_cmd = bridgepound::cli::add_contacts_command(app);
  commands.emplace_back([export_cmd] { return static_cast<bool>(export_cmd); }, [export_cmd] { return export_cmd(); });
  commands.emplace_back([contacts_cmd] { return static_cast<bool>(contacts_cmd); }, [contacts_cmd] { return contacts_cmd(); });
  commands.push_back(bp::cli::add_fragility_command(app));
  commands.push_back(bp::cli::add_hysteresis_command(app));
  commands.push_back(bp::cli::add_sensitivity_command(app, kVersion));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  return dispatch(app, commands);
}
