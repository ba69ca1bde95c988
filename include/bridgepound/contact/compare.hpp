#pragma once
/// Every contact law side by side on one bridge and record (`bridgepound contacts`):
/// - the record: peak deck displacement, impact count, deck energy loss, contact damping
///   and effective restitution of each law;
/// - one collision of the bridge's deck and abutment masses, free of every other force,
///   for each law and each e asked for: the effective restitution against the e given;
/// - the stiffness sweep: peak deck displacement against the impact stiffness, with the
///   classical law at e and at each dissipative law's measured single-collision e.

#include <filesystem>
#include <string>
#include <vector>

#include "bridgepound/contact/analysis.hpp"

namespace bridgepound::contact {

struct CompareOptions {
  std::vector<double> restitutions = {0.4, 0.6, 0.8};  ///< the restitution table's e
  /// Factors on the bridge file's impact and Hertz stiffness (both together) for the sweep;
  /// empty: no sweep.
  std::vector<double> stiffness_factors = {0.01, 0.0316227766, 0.1, 0.316227766, 1.0, 3.16227766,
                                           10.0, 31.6227766, 100.0, 316.227766, 1000.0};
  ContactSettings settings;
};

/// One law on the bridge and record.
struct LawRow {
  ContactLaw law = ContactLaw::kClassical;
  double stiffness = 0.0;          ///< right side's, in stiffness_unit(law); 0 for classical
  double peak_abs_deck_m = 0.0;
  double peak_time_s = 0.0;
  int impacts_left = 0, impacts_right = 0;
  double deck_loss_J = 0.0;        ///< L2: sum of 1/2 m_d (v_before^2 - v_after^2)
  double dissipated_J = 0.0;       ///< Newton's impact loss, or the elements' damping work
  double effective_restitution = 0.0;  ///< weighted_restitution
  /// The same law's effective e in one collision of the deck and abutment masses at the
  /// bridge's e (no pier, ground or record): what effective_restitution would be if nothing
  /// but the two masses took part in a contact.
  double single_collision_restitution = 0.0;
  double balance_error_rel = 0.0;
  long steps = 0;
  double wall_time_s = 0.0;
};

/// One collision of two free masses (the bridge's deck and right abutment masses, the
/// abutment at rest, the deck at 1 m/s) under one law.
struct RestitutionRow {
  ContactLaw law = ContactLaw::kClassical;
  bool tension_allowed = false;    ///< kelvin-voigt's unclipped reference
  double e_given = 0.0;
  double e_effective = 0.0;        ///< separation / closing speed
  double duration_s = 0.0;         ///< of the contact
  double max_penetration_m = 0.0;
  double momentum_error_rel = 0.0; ///< |p_after - p_before| / |p_before|
  double energy_error_rel = 0.0;   ///< |E_k,after + E_d - E_k,before| / E_k,before
  std::string label() const;       ///< "kelvin-voigt (tension allowed)" etc.
};

struct SweepPoint {
  ContactLaw law = ContactLaw::kLinear;
  double factor = 1.0;
  double impact_stiffness_N_per_m = 0.0;  ///< right side, after the factor
  double hertz_stiffness_N_per_m1_5 = 0.0;
  double peak_abs_deck_m = 0.0;
  int impacts = 0;
  double deck_loss_J = 0.0;
  double effective_restitution = 0.0;
};

/// A classical run at another e, for the sweep's limits.
struct ClassicalLimit {
  std::string label;   ///< "classical, e = 0.6 (given)", "classical, e = 0.632 (kelvin-voigt's)"
  double e = 0.0;
  double peak_abs_deck_m = 0.0;
};

struct CompareResult {
  std::string bridge;       ///< title or file
  std::string record;       ///< source
  double duration_s = 0.0;
  double e_bridge = 0.0;    ///< the right side's e (the sweep's limits are at it)
  std::vector<LawRow> laws;
  std::vector<ContactAnalysis> runs;  ///< same order as laws, with histories
  std::vector<RestitutionRow> restitution;
  std::vector<RestitutionRow> restitution_curve;  ///< e from 0.2 to 1 in 0.05, for the figure
  std::vector<SweepPoint> sweep;
  std::vector<ClassicalLimit> limits;
};

/// One collision of two free masses m1 (moving at v0 toward m2 at rest, gap 1 mm) under
/// `law` with e and stiffness. Exposed for tests.
RestitutionRow single_collision(ContactLaw law, double m1_kg, double m2_kg, double e, double stiffness,
                                double v0_m_s = 1.0, bool tension_allowed = false,
                                const ContactSettings& settings = {});

/// Runs everything. Throws InputError when the bridge lacks a key a law needs.
CompareResult compare_contacts(const model::BridgeSpec& bridge, const motion::GroundMotion& record,
                               const CompareOptions& options);

/// Writes comparison.csv/.md, restitution.csv/.md, stiffness_sweep.csv, report.md, the
/// figures (PNG with .dat and .gp, or .dat and .gp only when `pngs` is false) and each law's
/// run in runs/LAW/. Returns the text printed on stdout (the two tables).
std::string write_compare(const CompareResult& result, const std::filesystem::path& dir, bool pngs);

}  // namespace bridgepound::contact
