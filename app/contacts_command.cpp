#include "contacts_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "analysis_options.hpp"
#include "warnings.hpp"
#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/contact/compare.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/report/plot.hpp"
#include "bridgepound/run/run.hpp"

namespace bridgepound::cli {

namespace fs = std::filesystem;

struct ContactsCommand::State {
  CLI::App* app = nullptr;
  std::string bridge, out;
  bool force = false, no_sweep = false;
  std::vector<double> restitutions = {0.4, 0.6, 0.8};
  std::vector<double> factors;
  double rtol = contact::ContactSettings{}.rtol;
  AnalysisOptions analysis;
};

ContactsCommand::operator bool() const { return state_->app != nullptr && state_->app->parsed(); }

namespace {

std::vector<fs::path> inputs_of(const std::string& bridge_file, const model::BridgeSpec& bridge) {
  std::vector<fs::path> inputs = {bridge_file};
  if (bridge.motion.source.rfind("builtin:", 0) != 0) inputs.push_back(bridge.motion.source);
  return inputs;
}

void check_rtol(double rtol) {
  if (!(rtol >= 1e-13 && rtol <= 1e-4))
    throw InputError({"command line", 0, "--rtol", fmt::format("{}", rtol), "expected 1e-13 <= rtol <= 1e-4"});
}

}  // namespace

int ContactsCommand::operator()() const {
  const State& s = *state_;
  check_rtol(s.rtol);
  if (s.factors.size() > 100)
    throw InputError({"command line", 0, "--stiffness-factors", fmt::format("{} values", s.factors.size()),
                      "at most 100 factors"});
  for (double f : s.factors)
    if (!(f >= 1e-6 && f <= 1e6))
      throw InputError({"command line", 0, "--stiffness-factors", fmt::format("{}", f),
                        "factors on the bridge's contact stiffnesses from 1e-6 to 1e6"});
  if (s.restitutions.size() > 100)
    throw InputError({"command line", 0, "--restitution", fmt::format("{} values", s.restitutions.size()),
                      "at most 100 coefficients of restitution"});
  const auto bridge = io::load_bridge_file(s.bridge, s.analysis.overrides());
  print_warnings(bridge.warnings);
  contact::CompareOptions opt;
  opt.restitutions = s.restitutions;
  if (!s.factors.empty()) opt.stiffness_factors = s.factors;
  if (s.no_sweep) opt.stiffness_factors.clear();
  opt.settings.rtol = s.rtol;
  const fs::path target = s.out.empty() ? io::default_output_dir(s.bridge, "contacts") : fs::path(s.out);
  io::OutputDir dir(target, s.force, inputs_of(s.bridge, bridge));
  const auto record = run::read_record(bridge);
  const auto t0 = std::chrono::steady_clock::now();
  const auto result = contact::compare_contacts(bridge, record, opt);
  const bool pngs = report::gnuplot_available();
  const std::string text = contact::write_compare(result, dir.staging(), pngs);
  dir.commit();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("contact laws compared ({}), {} s of {}, in {:.1f} s\n\n{}", result.bridge, result.duration_s,
             result.record, seconds, text);
  if (!pngs) fmt::print("  (gnuplot not found: data and plot scripts written, no PNG)\n");
  fmt::print("  report: {}/report.md\n", dir.target().string());
  return 0;
}

ContactsCommand add_contacts_command(CLI::App& app) {
  auto st = std::make_shared<ContactsCommand::State>();
  auto* c = app.add_subcommand(
      "contacts", "Model 2 with every contact law (classical, linear, kelvin-voigt, hertz, hertzdamp, "
                  "hertzdamp-md2006, jankowski) on one bridge and record: a table, the effective restitution of one "
                  "collision against e, peak deck displacement against impact stiffness, figures and report.md");
  st->app = c;
  c->footer("--dt, --integrator, --theta, --gamma, --beta and --alpha set the classical law's integrator; the "
            "contact laws are integrated adaptively (docs/theory.md 14) and write their history every dt.");
  c->add_option("BRIDGE", st->bridge, "Bridge file (TOML) with abutments.impact_stiffness and abutments.hertz_stiffness")
      ->required();
  c->add_option("--restitution", st->restitutions, "The restitution table's e, comma-separated, each in (0, 1]")
      ->delimiter(',')
      ->capture_default_str();
  c->add_option("--stiffness-factors", st->factors,
                "Factors on the bridge file's impact and Hertz stiffness for the sweep, comma-separated "
                "(default: 0.01 to 1000, two per decade)")
      ->delimiter(',');
  c->add_flag("--no-sweep", st->no_sweep, "Skip the stiffness sweep");
  c->add_option("--rtol", st->rtol, "Relative tolerance of the contact integrator's local error")
      ->capture_default_str();
  c->add_option("--out", st->out, "Results folder (default: a new folder BRIDGE-contacts[-N])");
  c->add_flag("--force", st->force, "Replace an existing results folder given with --out");
  st->analysis.add_to(c);
  return ContactsCommand(st);
}

int run_contact_analysis(const std::string& bridge_file, const std::string& law_text,
                         const std::vector<io::Override>& overrides, const std::string& out, bool force,
                         bool no_history) {
  const auto law = contact::parse_contact_law(law_text);
  const auto bridge = io::load_bridge_file(bridge_file, overrides);
  const fs::path target =
      out.empty() ? io::default_output_dir(bridge_file, fmt::format("model2-{}", contact::contact_law_name(law)))
                  : fs::path(out);
  io::OutputDir dir(target, force, inputs_of(bridge_file, bridge));
  const auto record = run::read_record(bridge);
  const auto a = contact::analyze_contact(bridge, law, record, !no_history);
  print_warnings(a.base.bridge.warnings);
  contact::write_contact_run_outputs(a, dir.staging());
  dir.commit();
  const auto& r = a.base.result;
  const auto& e = r.energy;
  fmt::print("classical-impact with the {} contact law ({}), {} s of {}\n", contact::contact_law_name(law),
             bridge.title.empty() ? bridge.file : bridge.title, r.duration_s, a.base.record.source);
  for (const auto& el : a.contact.elements)
    fmt::print("  {} element: stiffness {:.4g} {}, e = {}\n", model::side_name(el.side), el.stiffness,
               contact::stiffness_unit(law), el.restitution);
  fmt::print("  deck peak |x| = {:.4g} m at t = {:.3f} s  (max {:.4g} m, min {:.4g} m)\n", r.deck_peak_abs_x_m,
             r.deck_peak_time_s, r.deck_max_x_m, r.deck_min_x_m);
  const double ee = contact::weighted_restitution(a.episodes);
  fmt::print("  contact episodes: {} left, {} right; effective restitution {}\n", r.impacts_left, r.impacts_right,
             std::isfinite(ee) ? fmt::format("{:.3f}", ee) : std::string("-"));
  fmt::print("  contact damping {:.4g} J, deck loss {:.4g} J\n", e.impact_dissipated_J, e.deck_impact_loss_J);
  fmt::print("  energy: input {:.4g} J, damping {:.4g} J, balance error {:.2e} (relative)\n", e.input_J, e.damping_J,
             r.balance_error_rel);
  fmt::print("  Dormand-Prince 5(4), rtol {:.0e}: {} steps ({} rejected), {} located switches, {:.3f} s\n",
             a.settings.rtol, a.accepted_steps, a.rejected_steps, a.events, a.wall_time_s);
  if (a.slow_starts > 0)
    fmt::print("  note: {} contacts began slower than {} m/s; hertzdamp used that speed as v0\n", a.slow_starts,
               a.settings.hertzdamp_min_v0_m_s);
  fmt::print("  results in {}/\n", dir.target().string());
  return 0;
}

}  // namespace bridgepound::cli
