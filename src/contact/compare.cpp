#include "bridgepound/contact/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/report/plot.hpp"

namespace bridgepound::contact {

namespace fs = std::filesystem;

std::string RestitutionRow::label() const {
  std::string s = contact_law_name(law);
  if (tension_allowed) s += " (tension allowed)";
  return s;
}

namespace {

/// Contact duration of an elastic collision: pi sqrt(m/k) (linear), 2.943 delta_m / v0 (Hertz).
double elastic_duration(ContactLaw law, double m_eff, double k, double v0) {
  if (!is_hertzian(law)) return std::acos(-1.0) * std::sqrt(m_eff / k);
  const double dm = std::pow(5.0 * m_eff * v0 * v0 / (4.0 * k), 0.4);
  return 2.9432 * dm / v0;
}

motion::GroundMotion quiet_motion(double duration_s) {
  motion::GroundMotion g;
  g.source = "builtin:quiet";
  g.description = "no shaking";
  g.dt_s = duration_s / 20.0;
  g.accel_m_s2.assign(21, 0.0);
  return g;
}

model::Model two_masses(double m1, double m2, double e, double v0, double gap) {
  model::Model m;
  m.kind = model::ModelKind::kClassicalImpact;
  m.masses = {{"deck", m1}, {"abut_right", m2}};
  m.deck = 0;
  m.impacts = {{0, 1, gap, e, model::Side::kRight}};
  m.initial_x_m = {0.0, 0.0};
  m.initial_v_m_s = {v0, 0.0};
  return m;
}

double side_stiffness(const model::BridgeSpec& b, ContactLaw law, const model::AbutmentSpec& side) {
  const auto& k = is_hertzian(law) ? side.hertz_stiffness_N_per_m1_5 : side.impact_stiffness_N_per_m;
  if (!k)
    throw InputError({b.file, 0, std::string("abutments.") + (&side == &b.left ? "left." : "right.") + stiffness_key(law),
                      "", std::string("missing: the comparison of contact laws needs abutments.") + stiffness_key(law)});
  return *k;
}

const char* law_color(ContactLaw law) {
  switch (law) {
    case ContactLaw::kClassical: return "#000000";
    case ContactLaw::kLinear: return "#1f77b4";
    case ContactLaw::kKelvinVoigt: return "#ff7f0e";
    case ContactLaw::kHertz: return "#2ca02c";
    case ContactLaw::kHertzdamp: return "#d62728";
    case ContactLaw::kHertzdampMd2006: return "#9467bd";
    case ContactLaw::kJankowski: return "#8c564b";
  }
  return "#000000";
}

bool dissipative(ContactLaw law) {
  return law == ContactLaw::kKelvinVoigt || law == ContactLaw::kHertzdamp || law == ContactLaw::kHertzdampMd2006 ||
         law == ContactLaw::kJankowski;
}

const char* aims_at(ContactLaw law, bool tension) {
  switch (law) {
    case ContactLaw::kClassical: return "e (Newton's law)";
    case ContactLaw::kLinear:
    case ContactLaw::kHertz: return "1 (elastic; e not used)";
    case ContactLaw::kKelvinVoigt:
      return tension ? "e exactly (Anagnostopoulos' derivation)"
                     : "exp(-xi/sqrt(1-xi^2) arccos(2 xi^2 - 1)) > e (clipped)";
    case ContactLaw::kHertzdamp: return "about e (Ye, Li and Zhu 2009)";
    case ContactLaw::kHertzdampMd2006: return "e only for e near 1 (Lankarani-Nikravesh)";
    case ContactLaw::kJankowski: return "about e (Jankowski 2006)";
  }
  return "";
}

std::string fmt_e(double v) { return std::isfinite(v) ? fmt::format("{:.3f}", v) : std::string("-"); }

}  // namespace

RestitutionRow single_collision(ContactLaw law, double m1, double m2, double e, double stiffness, double v0,
                                bool tension_allowed, const ContactSettings& settings) {
  RestitutionRow row;
  row.law = law;
  row.tension_allowed = tension_allowed;
  row.e_given = e;
  const double gap = 1e-3;
  const model::Model m = two_masses(m1, m2, e, v0, gap);
  const double m_eff = m1 * m2 / (m1 + m2);
  const double p0 = m1 * v0, ek0 = 0.5 * m1 * v0 * v0;
  double v1 = 0.0, v2 = 0.0;
  if (law == ContactLaw::kClassical) {
    integrate::SolverSettings s;
    s.record_history = false;
    const auto g = quiet_motion(2.0 * gap / v0);
    s.dt_s = g.dt_s;
    const auto r = integrate::simulate(m, g, s);
    const auto eps = classical_episodes(m, r);
    if (eps.empty()) throw std::runtime_error("single_collision: the classical run had no impact");
    row.e_effective = eps.front().restitution;
    v1 = eps.front().a_v_after_m_s, v2 = eps.front().b_v_after_m_s;
    row.energy_error_rel = std::abs(r.energy.kinetic_J + r.energy.impact_dissipated_J - ek0) / ek0;
  } else {
    ContactModel cm = contact_model(m, law, stiffness);
    for (auto& el : cm.elements) el.tension_allowed = tension_allowed;
    const double tc = elastic_duration(law, m_eff, stiffness, v0);
    ContactSettings s = settings;
    s.record_history = false;
    const auto g = quiet_motion(gap / v0 + 4.0 * tc);
    const auto r = simulate_contact(cm, g, s);
    if (r.episodes.size() != 1 || !r.episodes.front().complete)
      throw std::runtime_error(fmt::format("single_collision: {} with e = {} gave {} contact episodes", contact_law_name(law),
                                           e, r.episodes.size()));
    const auto& ep = r.episodes.front();
    row.e_effective = ep.restitution;
    row.duration_s = ep.t_end_s - ep.t_begin_s;
    row.max_penetration_m = ep.max_penetration_m;
    v1 = ep.a_v_after_m_s, v2 = ep.b_v_after_m_s;
    const auto& en = r.run.energy;
    row.energy_error_rel = std::abs(en.kinetic_J + en.strain_J + en.impact_dissipated_J - ek0) / ek0;
  }
  row.momentum_error_rel = std::abs(m1 * v1 + m2 * v2 - p0) / p0;
  return row;
}

CompareResult compare_contacts(const model::BridgeSpec& bridge, const motion::GroundMotion& record,
                               const CompareOptions& opt) {
  for (double e : opt.restitutions)
    if (!(e > 0.0 && e <= 1.0))
      throw InputError({"command line", 0, "--restitution", fmt::format("{}", e),
                        "expected 0 < e <= 1 (hertzdamp's and jankowski's damping is infinite at e = 0)"});
  for (double f : opt.stiffness_factors)
    if (!(f > 0.0) || !std::isfinite(f))
      throw InputError({"command line", 0, "--stiffness-factors", fmt::format("{}", f), "expected factors > 0"});
  CompareResult res;
  res.bridge = bridge.title.empty() ? bridge.file : bridge.title;
  res.record = record.source;
  if (!bridge.right.restitution || !bridge.right.mass_kg)
    (void)model::build_model(bridge, model::ModelKind::kClassicalImpact);  // throws the missing key
  res.e_bridge = *bridge.right.restitution;
  const double m1 = bridge.deck_mass_kg, m2 = *bridge.right.mass_kg;

  auto collide = [&](ContactLaw law, double e, bool tension) {
    const double k = law == ContactLaw::kClassical ? 0.0 : side_stiffness(bridge, law, bridge.right);
    return single_collision(law, m1, m2, e, k, 1.0, tension, opt.settings);
  };

  // 1. Every law on the bridge and record.
  for (ContactLaw law : kAllContactLaws) {
    ContactAnalysis a = analyze_contact(bridge, law, record, true, opt.settings);
    const auto& r = a.base.result;
    LawRow row;
    row.law = law;
    if (law != ContactLaw::kClassical) row.stiffness = side_stiffness(bridge, law, bridge.right);
    row.peak_abs_deck_m = r.deck_peak_abs_x_m;
    row.peak_time_s = r.deck_peak_time_s;
    row.impacts_left = r.impacts_left;
    row.impacts_right = r.impacts_right;
    row.deck_loss_J = r.energy.deck_impact_loss_J;
    row.dissipated_J = r.energy.impact_dissipated_J;
    row.effective_restitution = weighted_restitution(a.episodes);
    row.single_collision_restitution = collide(law, res.e_bridge, false).e_effective;
    row.balance_error_rel = r.balance_error_rel;
    row.steps = a.accepted_steps;
    row.wall_time_s = a.wall_time_s;
    res.duration_s = r.duration_s;
    res.laws.push_back(row);
    res.runs.push_back(std::move(a));
  }

  // 2. One collision of the bridge's masses: the table and the curve.
  auto rows_for = [&](double e, std::vector<RestitutionRow>& out) {
    for (ContactLaw law : kAllContactLaws) {
      out.push_back(collide(law, e, false));
      if (law == ContactLaw::kKelvinVoigt) out.push_back(collide(law, e, true));
    }
  };
  for (double e : opt.restitutions) rows_for(e, res.restitution);
  for (int i = 0; i <= 16; ++i) rows_for(0.2 + 0.05 * i, res.restitution_curve);

  // 3. The stiffness sweep, and the classical limits it should approach.
  if (!opt.stiffness_factors.empty()) {
    for (double f : opt.stiffness_factors) {
      if (!(f > 0.0) || !std::isfinite(f))
        throw InputError({"command line", 0, "--stiffness-factors", fmt::format("{}", f), "expected factors > 0"});
      model::BridgeSpec b = bridge;
      for (auto* s : {&b.left, &b.right}) {
        if (s->impact_stiffness_N_per_m) *s->impact_stiffness_N_per_m *= f;
        if (s->hertz_stiffness_N_per_m1_5) *s->hertz_stiffness_N_per_m1_5 *= f;
      }
      for (ContactLaw law : kAllContactLaws) {
        if (law == ContactLaw::kClassical) continue;
        const ContactAnalysis a = analyze_contact(b, law, record, false, opt.settings);
        SweepPoint p;
        p.law = law;
        p.factor = f;
        p.impact_stiffness_N_per_m = b.right.impact_stiffness_N_per_m.value_or(0.0);
        p.hertz_stiffness_N_per_m1_5 = b.right.hertz_stiffness_N_per_m1_5.value_or(0.0);
        p.peak_abs_deck_m = a.base.result.deck_peak_abs_x_m;
        p.impacts = a.base.result.impacts_left + a.base.result.impacts_right;
        p.deck_loss_J = a.base.result.energy.deck_impact_loss_J;
        p.effective_restitution = weighted_restitution(a.episodes);
        res.sweep.push_back(p);
      }
    }
    auto classical_at = [&](double e, const std::string& label) {
      model::BridgeSpec b = bridge;
      b.left.restitution = b.right.restitution = e;
      // Converged far below the differences the figure shows: a tenth of the run's dt.
      b.analysis.dt_s = (bridge.analysis.dt_s > 0.0 ? bridge.analysis.dt_s : record.dt_s) / 10.0;
      const auto a = run::analyze(b, model::ModelKind::kClassicalImpact, record, false);
      res.limits.push_back({label, e, a.result.deck_peak_abs_x_m});
    };
    classical_at(res.e_bridge, fmt::format("classical, e = {:.3g} (given)", res.e_bridge));
    for (ContactLaw law : kAllContactLaws) {
      if (!dissipative(law)) continue;
      const double ee = collide(law, res.e_bridge, false).e_effective;
      classical_at(ee, fmt::format("classical, e = {:.3f} ({}'s own)", ee, contact_law_name(law)));
    }
    classical_at(1.0, "classical, e = 1 (the elastic laws' limit)");
  }
  return res;
}

namespace {

std::string comparison_md(const CompareResult& r) {
  std::string s = fmt::format(
      "| law | stiffness (right) | peak abs deck x (m) | at t (s) | impacts L / R | deck energy loss L (J) | "
      "impact or contact damping (J) | effective e | balance error | steps | time (ms) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& row : r.laws)
    fmt::format_to(std::back_inserter(s), "| {} | {} | {:.5f} | {:.3f} | {} / {} | {:.4g} | {:.4g} | {} | {:.1e} | {} | {:.1f} |\n",
                   contact_law_name(row.law),
                   row.law == ContactLaw::kClassical ? std::string("-")
                                                     : fmt::format("{:.3g} {}", row.stiffness, stiffness_unit(row.law)),
                   row.peak_abs_deck_m, row.peak_time_s, row.impacts_left, row.impacts_right, row.deck_loss_J,
                   row.dissipated_J, fmt_e(row.effective_restitution), row.balance_error_rel, row.steps,
                   1e3 * row.wall_time_s);
  return s;
}

std::string restitution_md(const CompareResult& r, const std::vector<double>& es) {
  std::string s = "| law | its formula gives |";
  std::string rule = "|---|---|";
  for (double e : es) s += fmt::format(" e_eff at e = {} |", e), rule += "---|";
  s += " contact duration at e = " + fmt::format("{}", es.empty() ? 0.0 : es[es.size() / 2]) + " (ms) |\n";
  s += rule + "---|\n";
  std::vector<const RestitutionRow*> first;
  for (const auto& row : r.restitution)
    if (row.e_given == r.restitution.front().e_given) first.push_back(&row);
  for (std::size_t i = 0; i < first.size(); ++i) {
    const auto* f = first[i];
    s += fmt::format("| {} | {} |", f->label(), aims_at(f->law, f->tension_allowed));
    double dur = 0.0;
    for (std::size_t k = 0; k < es.size(); ++k) {
      const auto& row = r.restitution[k * first.size() + i];
      s += fmt::format(" {} |", fmt_e(row.e_effective));
      if (k == es.size() / 2) dur = row.duration_s;
    }
    s += fmt::format(" {:.2f} |\n", 1e3 * dur);
  }
  return s;
}

void figure(const report::Figure& f, const fs::path& dir, bool pngs) {
  if (pngs) report::plot(f, dir);
  else report::write_plot_files(f, dir);
}

/// What this record's runs say about the e of a contact and the energy lost, in numbers: the
/// report's text must hold for whatever bridge and record were run.
std::string record_vs_collision_md(const CompareResult& r) {
  std::string s = fmt::format("Effective e on this record against one collision of the two masses at e = {:.3g} (next "
                              "section):",
                              r.e_bridge);
  double worst = 0.0;
  const char* sep = " ";
  for (const auto& row : r.laws) {
    if (!dissipative(row.law) || !std::isfinite(row.effective_restitution) || !(row.single_collision_restitution > 0.0))
      continue;
    const double d = row.effective_restitution / row.single_collision_restitution - 1.0;
    fmt::format_to(std::back_inserter(s), "{}{} {} against {} ({:+.1f} %)", sep, contact_law_name(row.law),
                   fmt_e(row.effective_restitution), fmt_e(row.single_collision_restitution), 100.0 * d);
    worst = std::max(worst, std::abs(d));
    sep = ", ";
  }
  fmt::format_to(std::back_inserter(s),
                 ". They differ (here by up to {:.1f} %) as far as the pier, the abutment's soil spring and the record "
                 "move the masses during a contact, which one collision leaves out.\n",
                 100.0 * worst);
  return s;
}

std::string deck_loss_caption(const CompareResult& r) {
  std::string elastic, diss;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0, classical = 0.0;
  for (const auto& row : r.laws) {
    if (row.law == ContactLaw::kClassical) classical = row.deck_loss_J;
    else if (dissipative(row.law)) lo = std::min(lo, row.deck_loss_J), hi = std::max(hi, row.deck_loss_J);
    else elastic += fmt::format("{}{} {:.3g} J", elastic.empty() ? "" : ", ", contact_law_name(row.law), row.deck_loss_J);
  }
  return fmt::format("The deck's energy loss summed over the collisions (1/2 m_d (v_before^2 - v_after^2) per contact "
                     "episode), against time. At the end of this record: classical {:.3g} J, the dissipative laws "
                     "{:.3g} to {:.3g} J, the elastic laws {} (whose contacts dissipate nothing: the deck's loss is "
                     "what it hands to the abutment, the pier and the ground).",
                     classical, lo, hi, elastic);
}

}  // namespace

namespace {

/// comparison.csv, restitution.csv, stiffness_sweep.csv and their Markdown tables (returned:
/// the comparison's and the restitution's).
std::pair<std::string, std::string> write_compare_tables(const CompareResult& r, const fs::path& dir) {
  std::string csv = "law,stiffness,stiffness_unit,peak_abs_deck_m,peak_time_s,impacts_left,impacts_right,deck_loss_J,"
                    "dissipated_J,effective_restitution,balance_error_rel,steps,wall_time_s\n";
  for (const auto& row : r.laws)
    fmt::format_to(std::back_inserter(csv), "{},{},{},{},{},{},{},{},{},{},{},{},{}\n", contact_law_name(row.law),
                   row.stiffness, row.law == ContactLaw::kClassical ? "" : stiffness_unit(row.law), row.peak_abs_deck_m,
                   row.peak_time_s, row.impacts_left, row.impacts_right, row.deck_loss_J, row.dissipated_J,
                   fmt_e(row.effective_restitution), row.balance_error_rel, row.steps, row.wall_time_s);
  io::write_text(dir / "comparison.csv", csv);
  const std::string cmp_md = comparison_md(r);
  io::write_text(dir / "comparison.md", cmp_md);

  std::vector<double> es;
  for (const auto& row : r.restitution)
    if (std::find(es.begin(), es.end(), row.e_given) == es.end()) es.push_back(row.e_given);
  std::string rcsv = "law,tension_allowed,e_given,e_effective,contact_duration_s,max_penetration_m,momentum_error_rel,"
                     "energy_error_rel\n";
  for (const auto* rows : {&r.restitution, &r.restitution_curve})
    for (const auto& row : *rows)
      fmt::format_to(std::back_inserter(rcsv), "{},{},{},{},{},{},{},{}\n", contact_law_name(row.law),
                     row.tension_allowed ? 1 : 0, row.e_given, row.e_effective, row.duration_s, row.max_penetration_m,
                     row.momentum_error_rel, row.energy_error_rel);
  io::write_text(dir / "restitution.csv", rcsv);
  const std::string rest_md = restitution_md(r, es);
  io::write_text(dir / "restitution.md", rest_md);

  std::string scsv = "law,factor,impact_stiffness_N_m,hertz_stiffness_N_m1_5,peak_abs_deck_m,impacts,deck_loss_J,"
                     "effective_restitution\n";
  for (const auto& p : r.sweep)
    fmt::format_to(std::back_inserter(scsv), "{},{},{},{},{},{},{},{}\n", contact_law_name(p.law), p.factor,
                   p.impact_stiffness_N_per_m, p.hertz_stiffness_N_per_m1_5, p.peak_abs_deck_m, p.impacts,
                   p.deck_loss_J, fmt_e(p.effective_restitution));
  for (const auto& l : r.limits)
    fmt::format_to(std::back_inserter(scsv), "classical (e = {}),,,,{},,,\n", l.e, l.peak_abs_deck_m);
  if (!r.sweep.empty()) io::write_text(dir / "stiffness_sweep.csv", scsv);

  return {cmp_md, rest_md};
}

/// The stiffness sweep's two figures: peak deck displacement against impact stiffness.
void compare_sweep_figures(const CompareResult& r, const fs::path& dir, bool pngs,
                           std::vector<std::pair<std::string, std::string>>& figs) {
  double xmin = std::numeric_limits<double>::infinity(), xmax = 0.0;
  for (const auto& p : r.sweep) xmin = std::min(xmin, p.impact_stiffness_N_per_m), xmax = std::max(xmax, p.impact_stiffness_N_per_m);
  auto sweep_fig = [&](const std::string& name, const std::string& title, bool diss) {
    report::Figure f;
    f.name = name;
    f.title = title;
    f.xlabel = "impact stiffness k (N/m); the Hertz laws' k_h scaled by the same factor";
    f.ylabel = "peak deck displacement (m)";
    f.logx = true;
    f.key = "top right";
    for (ContactLaw law : kAllContactLaws) {
      if (law == ContactLaw::kClassical || dissipative(law) != diss) continue;
      report::Series s;
      s.title = contact_law_name(law);
      s.color = law_color(law);
      s.style = "linespoints";
      for (const auto& p : r.sweep)
        if (p.law == law) s.x.push_back(p.impact_stiffness_N_per_m), s.y.push_back(p.peak_abs_deck_m);
      f.series.push_back(std::move(s));
    }
    for (std::size_t i = 0; i < r.limits.size(); ++i) {
      const auto& l = r.limits[i];
      const bool elastic_limit = l.e == 1.0 && i + 1 == r.limits.size();
      if (diss == elastic_limit) continue;
      report::Series s;
      s.title = l.label;
      s.x = {xmin, xmax};
      s.y = {l.peak_abs_deck_m, l.peak_abs_deck_m};
      s.color = "#000000";
      if (i > 0 && diss) {
        // The law whose own e this is: the same colour, dashed.
        for (ContactLaw law : kAllContactLaws)
          if (l.label.find(std::string("(") + contact_law_name(law) + "'s") != std::string::npos) s.color = law_color(law);
        s.dash = "2";
      }
      f.series.push_back(std::move(s));
    }
    figure(f, dir, pngs);
  };
  sweep_fig("stiffness_convergence", "Peak deck displacement against impact stiffness: dissipative laws", true);
  figs.push_back({"stiffness_convergence",
                  "Peak deck displacement against the impact stiffness for the dissipative laws; horizontal lines: "
                  "the classical law (at a tenth of the run's dt) with the e given (solid) and with each law's own "
                  "single-collision e (dashed)."});
  sweep_fig("stiffness_convergence_elastic", "Peak deck displacement against impact stiffness: elastic laws", false);
  figs.push_back({"stiffness_convergence_elastic",
                  "The same for the elastic laws, whose limit is the classical law with e = 1."});
}

/// The figures of the laws' histories and restitution (and with a sweep its two), with
/// their captions.
std::vector<std::pair<std::string, std::string>> compare_figures(const CompareResult& r, const fs::path& dir, bool pngs) {
  std::vector<std::pair<std::string, std::string>> figs;
  // One curve per law of a quantity along its history, value(history, row).
  auto history_figure = [&](const char* name, const char* title, const char* ylabel, const auto& value) {
    report::Figure f;
    f.name = name;
    f.title = title;
    f.xlabel = "time t (s)";
    f.ylabel = ylabel;
    f.key = "top left";
    for (const auto& a : r.runs) {
      const auto& h = a.base.result.history;
      report::Series s;
      s.title = contact_law_name(a.law);
      s.color = law_color(a.law);
      s.x = h.t_s;
      for (std::size_t i = 0; i < h.t_s.size(); ++i) s.y.push_back(value(a, h, i));
      f.series.push_back(std::move(s));
    }
    figure(f, dir, pngs);
    return f;
  };
  {
    const auto f = history_figure("contacts_deck_displacement", "Deck displacement with each contact law",
                                  "deck displacement x_d (m)", [](const auto& a, const auto& h, std::size_t i) {
                                    return h.x_m[i * h.dof + a.base.model.deck];
                                  });
    figs.push_back({f.name, "Deck displacement histories of every contact law on the same bridge and record."});
  }
  {
    const auto f = history_figure("contacts_deck_loss", "Cumulative deck energy loss in the collisions",
                                  "deck energy loss L (J)", [](const auto&, const auto& h, std::size_t i) {
                                    return h.energy[i].deck_impact_loss_J;
                                  });
    figs.push_back({f.name, deck_loss_caption(r)});
  }
  {
    report::Figure f;
    f.name = "restitution";
    f.title = "Effective restitution of one collision against the e given";
    f.xlabel = "coefficient of restitution given, e";
    f.ylabel = "effective restitution, separation / closing speed";
    f.key = "bottom right";
    report::Series diag;
    diag.title = "effective e = e given";
    diag.x = {0.2, 1.0};
    diag.y = {0.2, 1.0};
    diag.color = "#000000";
    diag.dash = "2";
    f.series.push_back(diag);
    std::map<std::string, report::Series> by;
    std::vector<std::string> order;
    for (const auto& row : r.restitution_curve) {
      if (row.law == ContactLaw::kClassical) continue;
      const std::string key = row.label();
      if (!by.count(key)) {
        order.push_back(key);
        by[key].title = key;
        by[key].color = law_color(row.law);
        by[key].style = row.tension_allowed ? "lines" : "linespoints";
        if (row.tension_allowed) by[key].dash = "3";
      }
      by[key].x.push_back(row.e_given);
      by[key].y.push_back(row.e_effective);
    }
    for (const auto& k : order) f.series.push_back(by[k]);
    figure(f, dir, pngs);
    figs.push_back({f.name, "Effective restitution of a single deck-abutment collision (no other force) against "
                            "the e each law was given; the classical law lies on the diagonal."});
  }
  if (!r.sweep.empty()) compare_sweep_figures(r, dir, pngs, figs);
  return figs;
}

/// report.md: the tables and figures with what they say.
void write_compare_report(const CompareResult& r, const fs::path& dir, bool pngs, const std::string& cmp_md,
                          const std::string& rest_md, const std::vector<std::pair<std::string, std::string>>& figs) {
  std::string md = fmt::format("# Contact laws side by side\n\nBridge: {}. Record: {}, {} s.\n\n",
                               core::one_line(r.bridge), core::one_line(r.record), r.duration_s);
  md += "## On the record\n\n" + cmp_md +
        "\nEffective e: sum of separation speeds over sum of closing speeds of the complete contact episodes. "
        "Deck energy loss: 1/2 m_d (v_before^2 - v_after^2) per episode. Contact damping: the elements' "
        "damping work (for classical: Newton's impact loss). " +
        record_vs_collision_md(r) + "\n";
  md += "## One collision of the deck and abutment masses\n\n" + rest_md +
        "\nThe deck at 1 m/s hits the abutment at rest, no other force; the effective restitution of every law "
        "is independent of the closing speed and of the stiffness. Kelvin-Voigt with its force clipped at zero "
        "(as run) lets go before the penetration returns to zero and keeps more of the rebound than the e it "
        "was given, the more so the lower e; with tension allowed it gives e exactly. Hertz and the linear "
        "spring are elastic and ignore e. Hertzdamp with Muthukumar and DesRoches' own coefficient (after "
        "Lankarani and Nikravesh, derived for e near 1) under-dissipates badly at low e; Ye, Li and Zhu's "
        "coefficient and Jankowski's are close to e.\n\n";
  if (!r.sweep.empty()) {
    md += "## Stiffness sweep\n\n| law | factor | k (N/m) | k_h (N/m^1.5) | peak (m) | impacts | effective e |\n"
          "|---|---|---|---|---|---|---|\n";
    for (const auto& p : r.sweep)
      fmt::format_to(std::back_inserter(md), "| {} | {:.3g} | {:.3g} | {:.3g} | {:.5f} | {} | {} |\n",
                     contact_law_name(p.law), p.factor, p.impact_stiffness_N_per_m, p.hertz_stiffness_N_per_m1_5,
                     p.peak_abs_deck_m, p.impacts, fmt_e(p.effective_restitution));
    md += "\n| classical limit | peak (m) |\n|---|---|\n";
    for (const auto& l : r.limits) fmt::format_to(std::back_inserter(md), "| {} | {:.5f} |\n", l.label, l.peak_abs_deck_m);
    md += "\n";
  }
  md += "## Figures\n\n";
  for (const auto& [name, caption] : figs)
    md += pngs ? fmt::format("![{0}]({0}.png)\n\n{1}\n\n", name, caption)
               : fmt::format("`{0}.gp` (gnuplot was not found: run `gnuplot {0}.gp`): {1}\n\n", name, caption);
  io::write_text(dir / "report.md", md);
}

}  // namespace

std::string write_compare(const CompareResult& r, const fs::path& dir, bool pngs) {
  const auto [cmp_md, rest_md] = write_compare_tables(r, dir);
  // Each law's run.
  fs::create_directory(dir / "runs");
  for (const auto& a : r.runs) {
    const fs::path sub = dir / "runs" / contact_law_name(a.law);
    fs::create_directory(sub);
    write_contact_run_outputs(a, sub);
  }

  const auto figs = compare_figures(r, dir, pngs);
  write_compare_report(r, dir, pngs, cmp_md, rest_md, figs);
  return "contact laws on the record:\n" + cmp_md + "\none collision of the deck and abutment masses:\n" + rest_md;
}

}  // namespace bridgepound::contact
