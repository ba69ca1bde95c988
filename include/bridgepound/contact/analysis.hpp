#pragma once
/// One model-2 analysis with a chosen contact law, as `bridgepound run --model 2 --contact LAW`
/// runs it, and what it writes: the files of `run` (summary.json, history.csv, events.csv,
/// with the contact law in summary.json) plus contacts.csv, one row per contact episode.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "bridgepound/contact/contact.hpp"
#include "bridgepound/contact/simulate_contact.hpp"
#include "bridgepound/run/run.hpp"

namespace bridgepound::contact {

struct ContactAnalysis {
  ContactLaw law = ContactLaw::kClassical;
  /// bridge, model 2, record, prepared motion, settings and the RunResult. For a contact
  /// law, settings.dt_s is the history grid and the integrator is the one of
  /// simulate_contact (settings.integrator does not apply).
  run::Analysis base;
  ContactModel contact;            ///< the elements (none for kClassical)
  ContactSettings settings;
  std::vector<Episode> episodes;   ///< for kClassical: one per Newton impact (a plastic collapse joins its impact)
  long accepted_steps = 0, rejected_steps = 0, events = 0;
  int slow_starts = 0;
  double wall_time_s = 0.0;
};

/// Runs model 2 of `bridge` with `law` under `record` (scaled and cut as the bridge says).
/// kClassical calls run::analyze (the Wilson-theta engine with Newton's law). Throws
/// InputError (with the bridge file and line where known) and NumericalError.
ContactAnalysis analyze_contact(const model::BridgeSpec& bridge, ContactLaw law, const motion::GroundMotion& record,
                                bool record_history = true, const ContactSettings& settings = {});

/// The episodes of a classical run from its events: one per impact with closing speed > 0;
/// a contact_begin at the same instant (plastic collapse) is joined to its impact.
std::vector<Episode> classical_episodes(const model::Model& model, const integrate::RunResult& result);

/// sum of separation speeds / sum of closing speeds over the complete episodes (NaN if none):
/// the effective restitution of a whole record, weighted toward the strong impacts.
double weighted_restitution(const std::vector<Episode>& episodes);

/// summary.json of the run: io::summary_json plus "contact" (law, each side's element) and,
/// for a contact law, "integrator" and "steps" of simulate_contact.
nlohmann::json contact_summary_json(const ContactAnalysis& a);

/// summary.json, history.csv (if recorded), events.csv and contacts.csv into `dir`.
void write_contact_run_outputs(const ContactAnalysis& a, const std::filesystem::path& dir);

}  // namespace bridgepound::contact
