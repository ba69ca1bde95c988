#include "export_command.hpp"

#include "analysis_options.hpp"
#include "warnings.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/export/opensees.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/run/run.hpp"
#include "bridgepound/units/units.hpp"

namespace bridgepound::cli {

namespace fs = std::filesystem;

struct ExportCommand::State {
  CLI::App* opensees = nullptr;
  std::string version;
  std::string bridge, model, calibration, out, contact_stiffness, contact, penetration;
  bool python = false;
  AnalysisOptions analysis;  // options that map to bridge-file keys, as for `run`
  std::vector<io::Override> overrides() const { return analysis.overrides(); }
};

ExportCommand::operator bool() const { return state_->opensees != nullptr && state_->opensees->parsed(); }

int ExportCommand::operator()() const {
  const State& s = *state_;
  const auto kind = model::parse_model_kind(s.model);
  if (!s.out.empty() && fs::exists(fs::symlink_status(s.out)))
    throw InputError({"command line", 0, "--out", s.out, "expected a file that does not exist yet (it is never replaced)"});
  const auto bridge = io::load_bridge_file(s.bridge, s.overrides());
  print_warnings(bridge.warnings);
  opensees::Options options;
  options.language = s.python ? opensees::Language::kPython : opensees::Language::kTcl;
  options.generator = s.version;
  if (!s.calibration.empty()) options.calibration = opensees::read_calibration(s.calibration);
  if (!s.contact_stiffness.empty()) {
    try {
      options.contact_stiffness_N_per_m = units::parse_si(s.contact_stiffness, units::kStiffness);
    } catch (const std::invalid_argument& e) {
      throw InputError({"command line", 0, "--contact-stiffness", s.contact_stiffness, e.what()});
    }
    if (!(options.contact_stiffness_N_per_m > 0.0))
      throw InputError({"command line", 0, "--contact-stiffness", s.contact_stiffness, "expected a stiffness > 0"});
  }
  if (!s.contact.empty()) options.contact = contact::parse_contact_law(s.contact);
  if (!s.penetration.empty()) {
    if (options.contact != contact::ContactLaw::kHertzdamp)
      throw InputError({"command line", 0, "--penetration", s.penetration, "--contact hertzdamp's (ImpactMaterial's) option"});
    try {
      options.penetration_m = units::parse_si(s.penetration, units::kLength);
    } catch (const std::invalid_argument& e) {
      throw InputError({"command line", 0, "--penetration", s.penetration, e.what()});
    }
    if (!(options.penetration_m > 0.0 && options.penetration_m <= 1.0))
      throw InputError({"command line", 0, "--penetration", s.penetration, "a penetration > 0 and at most 1 m"});
  }
  const auto record = run::read_record(bridge);
  const std::string text = opensees::script(bridge, kind, record, options);
  if (s.out.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  io::write_text(s.out, text);
  fmt::print("OpenSees{} script of model {} ({}) written to {}\n", s.python ? "Py" : " Tcl", static_cast<int>(kind),
             model::model_name(kind), s.out);
  return 0;
}

ExportCommand add_export_command(CLI::App& app, const std::string& version) {
  auto st = std::make_shared<ExportCommand::State>();
  st->version = version;
  auto* ex = app.add_subcommand("export", "Write a model for another program: export opensees");
  ex->require_subcommand(1);
  auto* os = ex->add_subcommand(
      "opensees", "A self-contained OpenSees script (Tcl, or OpenSeesPy with --python) of model 1, 2 or 3 with the "
                  "record, the integrator and recorders for the deck (docs/opensees.md)");
  st->opensees = os;
  os->add_option("BRIDGE", st->bridge, "Bridge file (TOML)")->required();
  os->add_option("--model,-m", st->model, "1|gap-spring, 2|classical-impact (approximated), 3|equivalent-damper")
      ->required();
  os->add_option("--calibration", st->calibration,
                 "Model 3: take c_eq (both sides) and the damper variant from this calibration.json");
  os->add_flag("--python", st->python, "Write OpenSeesPy (Python) instead of Tcl");
  os->add_option("--out", st->out, "Write the script to this file, which must not exist (default: stdout)");
  os->add_option("--contact-stiffness", st->contact_stiffness,
                 "Model 2: the contact spring, N/m or with a unit (default: 1000 x the stiffest spring)");
  os->add_option("--contact", st->contact,
                 "Model 2's contact law where OpenSees has it: classical (the default: a stiff ViscoelasticGap), "
                 "kelvin-voigt (ViscoelasticGap with abutments.impact_stiffness: run --contact kelvin-voigt's element) "
                 "or hertzdamp (ImpactMaterial, its bilinear approximation)");
  os->add_option("--penetration", st->penetration,
                 "--contact hertzdamp: the penetration ImpactMaterial is fitted at, e.g. \"0.1 in\" (default: the "
                 "largest that bridgepound's hertzdamp run of this bridge and record reaches)");
  st->analysis.add_to(os);
  return ExportCommand(st);
}

}  // namespace bridgepound::cli
