// The bridgepound command line: parses options, calls the library, prints a short summary
// and maps errors to exit codes (0 success, 2 bad input, 1 any other failure).

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/motion/ground_motion.hpp"
#include "bridgepound/run/run.hpp"
#include "bridgepound/units/units.hpp"

namespace bp = bridgepound;
namespace fs = std::filesystem;

namespace {

constexpr const char* kVersion = "bridgepound 0.1.0";

/// Options every analysis command shares; each maps to a bridge-file key.
struct CommonOptions {
  std::string motion, duration, scale, dt, integrator, theta, output_stride;
  std::vector<std::string> sets;
  std::string out;
  bool no_history = false;
  bool force = false;

  void add_to(CLI::App* app) {
    app->add_option("--motion", motion, "Ground motion: a record file or builtin:NAME (motion.source)");
    app->add_option("--duration", duration, "Seconds of the record to apply (motion.duration)");
    app->add_option("--scale", scale, "Factor on the record's accelerations (motion.scale)");
    app->add_option("--dt", dt, "Time step, s (analysis.dt; default: the record's)");
    app->add_option("--integrator", integrator, "Integrator: wilson-theta (analysis.integrator)");
    app->add_option("--theta", theta, "Wilson's theta, >= 1.37 (analysis.theta)");
    app->add_option("--output-stride", output_stride,
                    "Write every N-th step to history.csv (analysis.output_stride)");
    app->add_option("--set", sets, "Override any bridge-file key: KEY=VALUE (repeatable)")
        ->type_name("KEY=VALUE");
    app->add_option("--out", out, "Results folder (default: a new folder named after the input)");
    app->add_flag("--no-history", no_history, "Write summary and events only (no history.csv)");
    app->add_flag("--force", force, "Replace an existing results folder given with --out");
  }

  std::vector<bp::io::Override> overrides() const {
    std::vector<bp::io::Override> o;
    auto add = [&](const std::string& value, const char* key, const char* option) {
      if (!value.empty()) o.push_back({std::string(key) + "=" + value, std::string(option) + " " + value});
    };
    add(motion, "motion.source", "--motion");
    add(duration, "motion.duration", "--duration");
    add(scale, "motion.scale", "--scale");
    add(dt, "analysis.dt", "--dt");
    add(integrator, "analysis.integrator", "--integrator");
    add(theta, "analysis.theta", "--theta");
    add(output_stride, "analysis.output_stride", "--output-stride");
    for (const auto& s : sets) o.push_back({s, "--set " + s});
    return o;
  }
};

std::string si(double v, const char* unit) { return fmt::format("{:.4g} {}", v, unit); }

void print_run_summary(const bp::run::Analysis& a, const fs::path& dir) {
  const auto& r = a.result;
  const auto& e = r.energy;
  fmt::print("{} ({}), {} s of {} at dt = {} s\n", bp::model::model_name(a.model.kind),
             a.bridge.title.empty() ? a.bridge.file : a.bridge.title, r.duration_s, a.record.source,
             a.settings.dt_s);
  fmt::print("  deck peak |x| = {} at t = {} s  (max {}, min {})\n", si(r.deck_peak_abs_x_m, "m"),
             fmt::format("{:.3f}", r.deck_peak_time_s), si(r.deck_max_x_m, "m"), si(r.deck_min_x_m, "m"));
  if (a.model.kind == bp::model::ModelKind::kClassicalImpact)
    fmt::print("  impacts: {} left, {} right; impact dissipation {}, deck loss L2 {}\n", r.impacts_left,
               r.impacts_right, si(e.impact_dissipated_J, "J"), si(e.deck_impact_loss_J, "J"));
  else
    fmt::print("  gap closings: {} left, {} right\n", r.closures_left, r.closures_right);
  if (a.model.kind == bp::model::ModelKind::kEquivalentDamper)
    fmt::print("  equivalent damper energy L3 {}\n", si(e.equivalent_damper_J, "J"));
  fmt::print("  energy: input {}, damping {}, balance error {:.2e} (relative)\n", si(e.input_J, "J"),
             si(e.damping_J, "J"), r.balance_error_rel);
  const double ratio = a.settings.dt_s / r.shortest_period_s;
  if (ratio > 0.05)
    fmt::print("  note: dt is {:.3f} of the shortest period ({} s) in some contact state; "
               "above 1/20 the run is coarse\n", ratio, fmt::format("{:.4g}", r.shortest_period_s));
  fmt::print("  results in {}/\n", dir.string());
}

int cmd_run(const std::string& bridge_file, const std::string& model_text, const CommonOptions& opt) {
  const auto kind = bp::model::parse_model_kind(model_text);
  const auto bridge = bp::io::load_bridge_file(bridge_file, opt.overrides());
  const fs::path target = opt.out.empty()
                              ? bp::io::default_output_dir(bridge_file, fmt::format("model{}", static_cast<int>(kind)))
                              : fs::path(opt.out);
  std::vector<fs::path> inputs = {bridge_file};
  if (bridge.motion.source.rfind("builtin:", 0) != 0) inputs.push_back(bridge.motion.source);
  bp::io::OutputDir dir(target, opt.force, inputs);
  const auto a = bp::run::analyze(bridge, kind, !opt.no_history);
  bp::io::write_run_outputs(a, dir.staging());
  dir.commit();
  print_run_summary(a, dir.target());
  return 0;
}

int cmd_motion(const std::string& source, const std::string& format, const std::string& units, double dt) {
  if (source.empty()) {
    fmt::print("Built-in records (use as builtin:NAME):\n");
    for (const auto& b : bp::motion::builtin_list()) fmt::print("  {:<10} {}\n", b.name, b.description);
    return 0;
  }
  bp::motion::MotionRequest req;
  req.source = source;
  req.dt_s = dt;
  if (format == "auto") req.format = bp::motion::Format::kAuto;
  else if (format == "at2") req.format = bp::motion::Format::kAt2;
  else if (format == "two-column") req.format = bp::motion::Format::kTwoColumn;
  else if (format == "single-column") req.format = bp::motion::Format::kSingleColumn;
  else throw bp::InputError({"command line", 0, "--format", format, "expected auto, at2, two-column or single-column"});
  if (units == "g") req.units = bp::motion::AccelUnits::kG;
  else if (units == "m/s2") req.units = bp::motion::AccelUnits::kMetersPerSecond2;
  else throw bp::InputError({"command line", 0, "--units", units, "expected g or m/s2"});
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bridgepound: deck-abutment pounding of seat-type bridges by the classical impact "
               "formulation, and the equivalent viscous damper that stands in for it."};
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);

  CommonOptions run_opt;
  std::string run_bridge, run_model;
  auto* run = app.add_subcommand("run", "One analysis of a bridge file with model 1, 2 or 3");
  run->add_option("BRIDGE", run_bridge, "Bridge file (TOML)")->required();
  run->add_option("--model,-m", run_model, "1|gap-spring, 2|classical-impact, 3|equivalent-damper")->required();
  run_opt.add_to(run);

  std::string motion_source, motion_format = "auto", motion_units = "g";
  double motion_dt = 0.0;
  auto* motion = app.add_subcommand("motion", "What a ground-motion record holds (dt, points, PGA, duration); "
                                              "without an argument, the list of built-in records");
  motion->add_option("SOURCE", motion_source, "A record file or builtin:NAME[?key=value&...]");
  motion->add_option("--format", motion_format, "auto | at2 | two-column | single-column");
  motion->add_option("--units", motion_units, "Units of files that do not say: g | m/s2");
  motion->add_option("--dt", motion_dt, "Time step of a single-column file, s");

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

  try {
    if (*run) return cmd_run(run_bridge, run_model, run_opt);
    if (*motion) return cmd_motion(motion_source, motion_format, motion_units, motion_dt);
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
