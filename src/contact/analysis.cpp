#include "bridgepound/contact/analysis.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>

#include "bridgepound/core/error.hpp"
#include "bridgepound/io/outputs.hpp"

namespace bridgepound::contact {

namespace fs = std::filesystem;

std::vector<Episode> classical_episodes(const model::Model& model, const integrate::RunResult& result) {
  std::vector<Episode> eps;
  const int deck = model.deck;
  for (std::size_t i = 0; i < result.events.size(); ++i) {
    const auto& ev = result.events[i];
    if (ev.kind != integrate::EventKind::kImpact || !(ev.closing_speed_m_s > 0.0)) continue;
    // Which end of the pair the deck is: a on the right (deck pushes the abutment), b on the left.
    int pair = 0;
    for (std::size_t p = 0; p < model.impacts.size(); ++p)
      if (model.impacts[p].side == ev.side) pair = static_cast<int>(p);
    const bool a_is_deck = model.impacts.empty() || model.impacts[static_cast<std::size_t>(pair)].a == deck;
    Episode ep;
    ep.pair = pair;
    ep.side = ev.side;
    ep.complete = true;
    ep.t_begin_s = ep.t_end_s = ev.t_s;
    ep.closing_speed_m_s = ev.closing_speed_m_s;
    ep.dissipated_J = ev.dissipated_J;
    ep.deck_loss_J = ev.deck_loss_J;
    double dv_after = ev.deck_v_after_m_s, av_after = ev.abut_v_after_m_s;
    if (i + 1 < result.events.size()) {
      const auto& nx = result.events[i + 1];
      if (nx.kind == integrate::EventKind::kContactBegin && nx.side == ev.side && nx.t_s == ev.t_s) {
        dv_after = nx.deck_v_after_m_s, av_after = nx.abut_v_after_m_s;
        ep.dissipated_J += nx.dissipated_J;
        ep.deck_loss_J += nx.deck_loss_J;
      }
    }
    ep.a_v_before_m_s = a_is_deck ? ev.deck_v_before_m_s : ev.abut_v_before_m_s;
    ep.b_v_before_m_s = a_is_deck ? ev.abut_v_before_m_s : ev.deck_v_before_m_s;
    ep.a_v_after_m_s = a_is_deck ? dv_after : av_after;
    ep.b_v_after_m_s = a_is_deck ? av_after : dv_after;
    ep.separation_speed_m_s = -(ep.a_v_after_m_s - ep.b_v_after_m_s);
    ep.restitution = ep.separation_speed_m_s / ep.closing_speed_m_s;
    eps.push_back(ep);
  }
  return eps;
}

double weighted_restitution(const std::vector<Episode>& episodes) {
  double sep = 0.0, close = 0.0;
  for (const auto& e : episodes)
    if (e.complete && e.closing_speed_m_s > 0.0) sep += e.separation_speed_m_s, close += e.closing_speed_m_s;
  return close > 0.0 ? sep / close : std::numeric_limits<double>::quiet_NaN();
}

ContactAnalysis analyze_contact(const model::BridgeSpec& bridge, ContactLaw law, const motion::GroundMotion& record,
                                bool record_history, const ContactSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  ContactAnalysis a;
  a.law = law;
  a.settings = settings;
  if (law == ContactLaw::kClassical) {
    a.base = run::analyze(bridge, model::ModelKind::kClassicalImpact, record, record_history);
    a.episodes = classical_episodes(a.base.model, a.base.result);
    a.accepted_steps = a.base.result.steps;
    a.events = static_cast<long>(a.base.result.events.size());
  } else {
    auto& b = a.base;
    b.bridge = bridge;
    // The contact laws run on their own adaptive integrator: the step method's keys are idle.
    for (const char* key : {"analysis.integrator", "analysis.theta", "analysis.gamma", "analysis.beta", "analysis.alpha"})
      if (const auto it = bridge.origins.find(key); it != bridge.origins.end())
        b.bridge.warnings.push_back(fmt::format(
            "{}{}: {} has no effect: the {} contact law runs on the adaptive Dormand-Prince 5(4) integrator "
            "(analysis.dt sets only its output grid)",
            it->second.file, it->second.line > 0 ? fmt::format(":{}", it->second.line) : std::string(), key,
            contact_law_name(law)));
    try {
      a.contact = build_contact_model(bridge, law);
    } catch (const InputError& e) {
      throw run::with_origin(bridge, e);
    }
    b.model = a.contact.model;
    b.record = motion::RecordInfo::of(record);
    try {
      b.motion = motion::prepare(record, bridge.motion_scale, bridge.motion_duration_s, bridge.motion_pad_s);
    } catch (const InputError& e) {
      throw run::with_origin(bridge, e);
    }
    b.settings = run::solver_settings(bridge, b.motion);
    b.settings.record_history = record_history;
    a.settings.record_history = record_history;
    a.settings.output_dt_s = b.settings.dt_s;
    a.settings.output_stride = b.settings.output_stride;
    ContactResult r;
    try {
      r = simulate_contact(a.contact, b.motion, a.settings);
    } catch (const InputError& e) {
      throw run::with_origin(bridge, e);
    }
    b.result = std::move(r.run);
    a.episodes = std::move(r.episodes);
    a.accepted_steps = r.accepted_steps;
    a.rejected_steps = r.rejected_steps;
    a.events = r.events;
    a.slow_starts = r.slow_starts;
  }
  a.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json contact_summary_json(const ContactAnalysis& a) {
  using nlohmann::json;
  json j = io::summary_json(a.base);
  int complete = 0;
  for (const auto& e : a.episodes) complete += e.complete;
  json c = {{"law", contact_law_name(a.law)},
            {"episodes", a.episodes.size()},
            {"complete_episodes", complete},
            {"effective_restitution", number_or_null(weighted_restitution(a.episodes))},
            {"effective_restitution_basis",
             "sum of separation speeds / sum of closing speeds over the complete contact episodes"}};
  if (a.law == ContactLaw::kClassical) {
    c["elements"] = "none: Newton's law at each impact (the model-2 engine)";
  } else {
    json els = json::object();
    for (const auto& el : a.contact.elements) {
      json e = {{"stiffness", el.stiffness},
                {"stiffness_unit", stiffness_unit(el.law)},
                {"stiffness_key", std::string("abutments.") + model::side_name(el.side) + "." + stiffness_key(el.law)},
                {"exponent", el.exponent},
                {"restitution_given", el.restitution},
                {"effective_mass_kg", el.effective_mass_kg}};
      if (el.law == ContactLaw::kKelvinVoigt)
        e["damping_ratio"] = el.damping_ratio, e["damping_N_s_m"] = el.damping_N_s_per_m,
        e["damping_formula"] = "Anagnostopoulos 1988: xi = -ln e / sqrt(pi^2 + ln^2 e), c = 2 xi sqrt(k m_eff); "
                               "force clipped at >= 0";
      if (el.law == ContactLaw::kHertzdamp)
        e["xi_bar"] = el.xi_bar, e["damping_formula"] = "Ye, Li and Zhu 2009: xi_bar = 8 (1 - e) / (5 e)";
      if (el.law == ContactLaw::kHertzdampMd2006)
        e["xi_bar"] = el.xi_bar, e["damping_formula"] = "Muthukumar and DesRoches 2006: xi_bar = 3 (1 - e^2) / 4";
      if (el.law == ContactLaw::kJankowski)
        e["damping_ratio"] = el.damping_ratio,
        e["damping_formula"] = "Jankowski 2006: xi = (9 sqrt5 / 2) (1 - e^2) / (e (e (9 pi - 16) + 16))";
      els[model::side_name(el.side)] = e;
    }
    c["elements"] = els;
    if (a.law == ContactLaw::kHertzdamp || a.law == ContactLaw::kHertzdampMd2006)
      c["slow_starts"] = a.slow_starts, c["min_v0_m_s"] = a.settings.hertzdamp_min_v0_m_s;
    j["integrator"] = {{"name", "dormand-prince-5(4)"},
                       {"rtol", a.settings.rtol},
                       {"event_location", true},
                       {"output_dt_s", a.base.settings.dt_s},
                       {"steps_end_at", "every record sample and output time"}};
    j["steps"] = {{"accepted", a.accepted_steps}, {"rejected", a.rejected_steps}, {"located_switches", a.events}};
    for (const char* k : {"shortest_period_s", "shortest_damping_time_s", "dt_over_shortest_period"}) j.erase(k);
    j["substepping"] = "adaptive steps, local error below rtol";
    j["coarse"] = false;
    j["energy"]["note"] = "impact_dissipated_J is the contact elements' damping work; strain_J includes their "
                          "elastic potential; deck_impact_loss_J sums 1/2 m_d (v_begin^2 - v_end^2) over episodes";
  }
  c["wall_time_s"] = a.wall_time_s;
  j["contact"] = c;
  return j;
}

void write_contact_run_outputs(const ContactAnalysis& a, const fs::path& dir) {
  io::write_run_outputs(a.base, dir);
  io::write_text(dir / "summary.json", contact_summary_json(a).dump(2) + "\n");
  std::string csv =
      "side,t_begin_s,t_end_s,duration_s,complete,closing_speed_m_s,separation_speed_m_s,restitution,"
      "max_penetration_m,peak_force_N,dissipated_J,deck_loss_J\n";
  for (const auto& e : a.episodes)
    fmt::format_to(std::back_inserter(csv), "{},{},{},{},{},{},{},{},{},{},{},{}\n", model::side_name(e.side),
                   e.t_begin_s, e.t_end_s, e.t_end_s - e.t_begin_s, e.complete ? 1 : 0, e.closing_speed_m_s,
                   e.separation_speed_m_s, e.restitution, e.max_penetration_m, e.peak_force_N, e.dissipated_J,
                   e.deck_loss_J);
  io::write_text(dir / "contacts.csv", csv);
}

}  // namespace bridgepound::contact
