// Figures 4 to 11 of the source study, one to one: records, durations and e as published,
// the study's method (Wilson theta = 1.4, dt = 0.005 s) with its distance from the exact
// solution, an e = 1 control in figures 4 to 7 and, in figures 8 to 11, model 3 with the
// paper's assumed damping ratios beside the calibrated damper.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/run/agreement.hpp"
#include "../core/parallel.hpp"
#include "paper_detail.hpp"

namespace bridgepound::report::detail {

namespace {

using model::ModelKind;

/// Soft and stiff backfill for figures 4 and 5 (docs/theory.md): the example's 1.5e8 N/m
/// is about 20 kip/in per foot of a 40 ft backwall (older Caltrans SDC, "soft"); 5.25e8 N/m
/// is 75 kip/in/ft (SDC 2019 for a 10 ft wall, "stiff").
constexpr double kSoft_N_per_m = 1.5e8;
constexpr double kStiff_N_per_m = 5.25e8;

/// How far the study's method is from the exact solution for one analysis: the deck's peak
/// and the rms difference of its history (both on the same output grid).
struct Distance {
  double peak_rel = 0.0, rms_rel = 0.0;
};

Distance distance(const run::Analysis& wilson, const run::Analysis& exact) {
  const auto g = run::agreement(exact.result, exact.model.deck, wilson.result, wilson.model.deck);
  return {std::abs(g.peak_ratio - 1.0), g.rms_error_rel};
}

std::string distance_text(const std::vector<Distance>& ds) {
  Distance worst;
  for (const auto& d : ds) worst.peak_rel = std::max(worst.peak_rel, d.peak_rel), worst.rms_rel = std::max(worst.rms_rel, d.rms_rel);
  return fmt::format("Wilson theta = 1.4 at dt = 0.005 s is within {:.2g} % of the exact solution in the peak and "
                     "{:.2g} % in the rms of the deck displacement history{}",
                     100 * worst.peak_rel, 100 * worst.rms_rel,
                     worst.rms_rel > 0.1 ? " (the histories drift apart in phase: an undamped bridge's impact sequence "
                                           "is sensitive to the step)."
                                         : ".");
}

/// Figures 4 and 5: deck displacement histories and envelopes under Whittier.
struct Envelopes {
  double model1 = 0.0, model2 = 0.0, elastic = 0.0;  ///< peaks: model 1, model 2 (e = 0.6), model 2 (e = 1)
};

Envelopes histories(PaperContext& c, const std::string& name, int number, double k, const char* soil) {
  const auto& rec = c.whittier();
  const auto b = c.study_bridge(k, 0.6), b1 = c.study_bridge(k, 1.0);
  const auto m1 = c.analyze(b, ModelKind::kGapSpring, rec, true);
  const auto m2 = c.analyze(b, ModelKind::kClassicalImpact, rec, true);
  const auto el = c.analyze(b1, ModelKind::kClassicalImpact, rec, true);
  const auto x1 = c.analyze(c.exact_bridge(k, 0.6), ModelKind::kGapSpring, rec, true);
  const auto x2 = c.analyze(c.exact_bridge(k, 0.6), ModelKind::kClassicalImpact, rec, true);
  c.count(5);
  Figure f;
  f.name = name;
  f.title = fmt::format("Deck displacement envelopes, {} abutment soil (k = {:.3g} N/m), {}", soil, k, rec.name);
  f.xlabel = "time t (s)";
  f.ylabel = "deck displacement x_d (m)";
  f.width_px = 1200;
  f.key = "bmargin center horizontal";
  const auto& t = m1.result.history.t_s;
  const auto d1 = deck_x(m1), d2 = deck_x(m2), de = deck_x(el);
  const std::string c1 = "#7b2cbf", c2 = "#009e73", c3 = "#e69f00";
  f.series = {{"model 1 (gap spring)", t, d1, "lines", "", c1, {}},
              {"model 2 (impact, e = 0.6)", t, d2, "lines", "", c2, {}},
              {"model 1 envelope", t, envelope(d1, 1.0), "lines", "2", c1, {}},
              {"", t, envelope(d1, -1.0), "lines", "2", c1, {}},
              {"model 2 envelope (e = 0.6)", t, envelope(d2, 1.0), "lines", "2", c2, {}},
              {"", t, envelope(d2, -1.0), "lines", "2", c2, {}},
              {"model 2 envelope, e = 1 (no energy lost: the control)", t, envelope(de, 1.0), "lines", "4", c3, {}},
              {"", t, envelope(de, -1.0), "lines", "4", c3, {}}};
  Envelopes e{m1.result.deck_peak_abs_x_m, m2.result.deck_peak_abs_x_m, el.result.deck_peak_abs_x_m};
  const std::string sentence = fmt::format(
      "The paper's figure {}: deck displacement envelopes of models 1 and 2 for {} abutment soil (e = 0.6, "
      "Whittier 1987). Here model 2's impacts change the peak from {:.1f} mm (model 1) to {:.1f} mm ({:+.0f} %); with "
      "e = 1, the abutment masses alone and no energy lost, it is {:.1f} mm ({:+.0f} %), so {:.0f} % of the change is "
      "the energy lost in the {} impacts ({:.3g} J from the deck). {}",
      number, soil, 1000 * e.model1, 1000 * e.model2, 100 * (e.model2 / e.model1 - 1), 1000 * e.elastic,
      100 * (e.elastic / e.model1 - 1),
      e.model2 != e.model1 ? 100 * (e.model2 - e.elastic) / (e.model2 - e.model1) : 0.0,
      m2.result.impacts_left + m2.result.impacts_right, m2.result.energy.deck_impact_loss_J,
      distance_text({distance(m1, x1), distance(m2, x2)}));
  const std::string table = fmt::format(
      "| model | peak x_d (mm) | at t (s) | closings or impacts (left/right) | exact: peak (mm) |\n|---|---|---|---|---|\n"
      "| 1 | {:.2f} | {:.3f} | {} / {} | {:.2f} |\n| 2, e = 0.6 | {:.2f} | {:.3f} | {} / {} | {:.2f} |\n"
      "| 2, e = 1 (control) | {:.2f} | {:.3f} | {} / {} | |\n",
      1000 * e.model1, m1.result.deck_peak_time_s, m1.result.closures_left, m1.result.closures_right,
      1000 * x1.result.deck_peak_abs_x_m, 1000 * e.model2, m2.result.deck_peak_time_s, m2.result.impacts_left,
      m2.result.impacts_right, 1000 * x2.result.deck_peak_abs_x_m, 1000 * e.elastic, el.result.deck_peak_time_s,
      el.result.impacts_left, el.result.impacts_right);
  c.figure(f, fmt::format("Figure {}: deck displacement, {} abutment soil (k = {:.3g} N/m), e = 0.6, {}", number, soil, k,
                          rec.name),
           sentence, table);
  return e;
}

/// Figures 6 and 7: the maximum deck displacement against the abutment stiffness.
struct Sweep {
  double soft = 0.0, stiff = 0.0;  ///< largest |model 2 / model 1 - 1| in each half
};

Sweep stiffness_sweep(PaperContext& c, const std::string& name, int number, const PaperRecord& rec,
                      const char* earthquake) {
  const auto ks = logspace(1e7, 1e10, 31);
  std::vector<double> p1(ks.size()), p2(ks.size()), pe(ks.size());
  std::vector<Distance> dist(2 * ks.size());
  core::for_each_index(ks.size(), c.threads(), [&](std::size_t i, int) {
    const auto b = c.study_bridge(ks[i], 0.6);
    const auto m1 = run::analyze(b, ModelKind::kGapSpring, rec.motion, true);
    const auto m2 = run::analyze(b, ModelKind::kClassicalImpact, rec.motion, true);
    pe[i] = run::analyze(c.study_bridge(ks[i], 1.0), ModelKind::kClassicalImpact, rec.motion, false).result.deck_peak_abs_x_m;
    dist[2 * i] = distance(m1, run::analyze(c.exact_bridge(ks[i], 0.6), ModelKind::kGapSpring, rec.motion, true));
    dist[2 * i + 1] = distance(m2, run::analyze(c.exact_bridge(ks[i], 0.6), ModelKind::kClassicalImpact, rec.motion, true));
    p1[i] = m1.result.deck_peak_abs_x_m, p2[i] = m2.result.deck_peak_abs_x_m;
  });
  c.count(5 * static_cast<int>(ks.size()));
  std::string table = "| k (N/m) | model 1 peak (mm) | model 2 peak, e = 0.6 (mm) | model 2 peak, e = 1 (mm) |\n|---|---|---|---|\n";
  for (std::size_t i = 0; i < ks.size(); ++i)
    table += fmt::format("| {:.3g} | {:.2f} | {:.2f} | {:.2f} |\n", ks[i], 1000 * p1[i], 1000 * p2[i], 1000 * pe[i]);
  Figure f;
  f.name = name;
  f.title = fmt::format("Maximum deck displacement against abutment stiffness, {}", rec.name);
  f.xlabel = "abutment stiffness k (N/m)";
  f.ylabel = "maximum deck displacement (mm)";
  f.logx = true;
  f.series = {{"model 1 (gap spring)", ks, scaled(p1, 1000), "linespoints", "", "", {}},
              {"model 2 (impact, e = 0.6)", ks, scaled(p2, 1000), "linespoints", "", "", {}},
              {"model 2, e = 1 (the control)", ks, scaled(pe, 1000), "linespoints", "2", "", {}}};
  Sweep s;
  for (std::size_t i = 0; i < ks.size(); ++i) {
    double& half = i < ks.size() / 2 ? s.soft : s.stiff;
    half = std::max(half, std::abs(p2[i] / p1[i] - 1));
  }
  const std::string sentence = fmt::format(
      "The paper's figure {}: the variation of the deck displacement with the abutment stiffness for the {} "
      "earthquake. Here models 1 and 2 differ by up to {:.0f} % in the softer half (k < {:.2g} N/m) and {:.0f} % in "
      "the stiffer; model 1's peak falls from {:.1f} mm to {:.1f} mm as the abutments stiffen. {}",
      number, earthquake, 100 * s.soft, ks[ks.size() / 2], 100 * s.stiff, 1000 * p1.front(), 1000 * p1.back(),
      distance_text(dist));
  c.figure(f, fmt::format("Figure {}: maximum deck displacement against abutment stiffness, {}", number, rec.name), sentence,
           table);
  return s;
}

/// One model-3 damper against model 2 (figures 8 to 11).
struct DamperRow {
  std::string label;
  double c = 0.0, zeta_pier = 0.0, zeta_abutment = 0.0, loss_ratio = 0.0;
  run::Agreement agreement;
  bool reached = true;
};

DamperRow row(const std::string& label, const model::BridgeSpec& b, double c_eq, const run::Analysis& m2,
              const run::Analysis& m3) {
  const auto z = calibrate::damping_ratios(b, c_eq);
  DamperRow r;
  r.label = label;
  r.c = c_eq, r.zeta_pier = z.deck_on_pier, r.zeta_abutment = z.deck_on_abutment;
  r.loss_ratio = m3.result.energy.equivalent_damper_J / m2.result.energy.deck_impact_loss_J;
  r.agreement = run::agreement(m2.result, m2.model.deck, m3.result, m3.model.deck);
  return r;
}

std::string row_text(const DamperRow& r) {
  const auto& g = r.agreement;
  return fmt::format("| {} | {:.4g} | {:.2f} % | {:.2f} % | {:.3f}{} | {:.3f} | {:.0f} % | {:.3f} | {:.0f} % | {:.3f} |\n",
                     r.label, r.c, 100 * r.zeta_pier, 100 * r.zeta_abutment, r.loss_ratio, r.reached ? "" : " (not reached)",
                     g.energy_correlation, 100 * g.energy_rms_error_rel, g.correlation, 100 * g.rms_error_rel,
                     g.peak_ratio);
}

/// The model-3 run with damper c on both sides.
model::BridgeSpec with_damper(model::BridgeSpec b, double c) {
  for (auto* a : {&b.left, &b.right}) a->equivalent_damping_ratio.reset(), a->equivalent_damping_N_s_per_m = c;
  return b;
}

struct Comparison {
  double e = 0.0;
  DamperRow assumed, calibrated, damped_assumed, damped_calibrated;  ///< (damped: 5 % pier damping)
};

Comparison assumed_and_calibrated(PaperContext& c, double e, double zeta, int first) {
  const auto& rec = c.el_centro();
  const auto b = c.study_bridge(c.example().right.stiffness_N_per_m, e);
  // The paper's damper: its damping ratio "evaluated ... based on the mass and stiffness
  // properties of the middle mass", the deck on its pier.
  const double c_assumed = zeta * 2.0 * std::sqrt(b.pier_stiffness_N_per_m * b.deck_mass_kg);
  const auto m2 = c.analyze(b, ModelKind::kClassicalImpact, rec, true);
  const auto m3a = c.analyze(with_damper(b, c_assumed), ModelKind::kEquivalentDamper, rec, true);
  const auto cal = calibrate::calibrate(b, rec.motion);
  const auto x2 = c.analyze(c.exact_bridge(b.right.stiffness_N_per_m, e), ModelKind::kClassicalImpact, rec, true);
  const auto x3 = c.analyze(with_damper(c.exact_bridge(b.right.stiffness_N_per_m, e), c_assumed),
                            ModelKind::kEquivalentDamper, rec, true);
  c.count(4 + 1 + cal.model3_runs);
  // The example bridge's 5 % pier damping: the same two dampers, for where it changes things.
  auto damped = b;
  damped.pier_damping_N_s_per_m.reset();
  damped.pier_damping_ratio = 0.05;
  damped.analysis.integrator = model::IntegratorKind::kExact;
  const auto d2 = c.analyze(damped, ModelKind::kClassicalImpact, rec, true);
  const auto d3 = c.analyze(with_damper(damped, c_assumed), ModelKind::kEquivalentDamper, rec, true);
  const auto dcal = calibrate::calibrate(damped, rec.motion);
  c.count(3 + dcal.model3_runs);

  Comparison out;
  out.e = e;
  out.assumed = row(fmt::format("assumed {:g} % (the paper's)", 100 * zeta), b, c_assumed, m2, m3a);
  out.calibrated = row("calibrated (L3 = L2)", b, cal.c_eq_N_s_per_m, m2, cal.model3);
  out.calibrated.reached = cal.reached;
  out.damped_assumed = row(fmt::format("5 % pier damping: assumed {:g} %", 100 * zeta), damped, c_assumed, d2, d3);
  out.damped_calibrated = row("5 % pier damping: calibrated", damped, dcal.c_eq_N_s_per_m, d2, dcal.model3);
  out.damped_calibrated.reached = dcal.reached;
  const DamperRow &drow_a = out.damped_assumed, &drow_c = out.damped_calibrated;

  std::string table =
      "| model 3's damper | c (N s/m) | zeta on the deck and pier (the paper's basis) | zeta on the deck and "
      "abutment | L3 / L2 | energy: correlation | energy: rms difference | displacement: correlation | "
      "displacement: rms difference | peak ratio (3 / 2) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  table += row_text(out.assumed) + row_text(out.calibrated) + row_text(drow_a) + row_text(drow_c);
  std::string roots;
  for (double r : cal.roots) roots += (roots.empty() ? "" : ", ") + fmt::format("{:.4g}", r);
  table += fmt::format(
      "\nL2 = {:.4g} J (the deck's loss to {} impacts), E_impact = {:.4g} J (dissipated), L2 / E_impact = {:.2f}; "
      "the calibration's roots: {} N s/m{}. {} The calibration at dt/2 moves c_eq by {:.2g} %{}. With 5 % pier "
      "damping (exact integrator): L2 = {:.4g} J, c_eq = {:.4g} N s/m ({} root(s)).\n",
      m2.result.energy.deck_impact_loss_J, m2.result.impacts_left + m2.result.impacts_right,
      m2.result.energy.impact_dissipated_J, m2.result.energy.deck_impact_loss_J / m2.result.energy.impact_dissipated_J,
      roots.empty() ? std::string("none") : roots, cal.roots.size() > 1 ? " (the smallest used)" : "",
      distance_text({distance(m2, x2), distance(m3a, x3)}), 100 * cal.step_check.change_rel,
      cal.step_check.converged ? "" : " (not converged)", d2.result.energy.deck_impact_loss_J, dcal.c_eq_N_s_per_m,
      dcal.roots.size());

  const auto& h2 = m2.result.history;
  const auto& ha = m3a.result.history;
  const auto& hc = cal.model3.result.history;
  Figure fe;
  fe.name = fmt::format("fig{:02d}_energy_e{:02d}", first, static_cast<int>(std::lround(10 * e)));
  fe.title = fmt::format("Deck energy, model 2 (e = {}) and model 3, {}", e, rec.name);
  fe.xlabel = "time t (s)";
  fe.ylabel = "deck energy E_{deck} (J)";
  fe.key = "top left";
  fe.series = {{fmt::format("model 2 (impact, e = {})", e), h2.t_s, h2.deck_energy_J, "lines", "", "#009e73", {}},
               {fmt::format("model 3, the paper's {:g} % (c = {:.3g} N s/m)", 100 * zeta, c_assumed), ha.t_s,
                ha.deck_energy_J, "lines", "2", "#d55e00", {}},
               {fmt::format("model 3, calibrated (c = {:.3g} N s/m)", cal.c_eq_N_s_per_m), hc.t_s, hc.deck_energy_J,
                "lines", "4", "#0072b2", {}}};
  const std::string shown = fmt::format(
      "model 2 with e = {} against model 3 with the paper's assumed {:g} % damping on the deck-and-pier basis "
      "(\"evaluated from the assumed damping ratio based on the mass and stiffness properties of the middle mass\"), "
      "and the damper calibrated to take the impacts' deck loss",
      e, 100 * zeta);
  const auto& ga = out.assumed.agreement;
  const auto& gc = out.calibrated.agreement;
  c.figure(fe, fmt::format("Figure {}: deck energy histories, e = {}, {}", first, e, rec.name),
           fmt::format("The paper's figure {}: {}. The assumed damper takes {:.0f} % of model 2's deck loss L2 and "
                       "its deck energy correlates with model 2's at {:.3f}; the calibrated one takes all of it "
                       "(zeta {:.2f} % on the paper's basis) and correlates at {:.3f}.",
                       first, shown, 100 * out.assumed.loss_ratio, ga.energy_correlation, 100 * out.calibrated.zeta_pier,
                       gc.energy_correlation),
           table);
  Figure fd = fe;
  fd.name = fmt::format("fig{:02d}_displacement_e{:02d}", first + 1, static_cast<int>(std::lround(10 * e)));
  fd.title = fmt::format("Deck displacement, model 2 (e = {}) and model 3, {}", e, rec.name);
  fd.ylabel = "deck displacement x_d (m)";
  fd.series[0].y = deck_x(m2);
  fd.series[1].y = deck_x(m3a);
  fd.series[2].y = deck_x(cal.model3);
  c.figure(fd, fmt::format("Figure {}: deck displacement histories, e = {}, {}", first + 1, e, rec.name),
           fmt::format("The paper's figure {}: the same, the deck displacement. The assumed damper's displacement "
                       "correlates with model 2's at {:.3f} (peak ratio {:.2f}), the calibrated one's at {:.3f} (peak "
                       "ratio {:.2f}); the numbers of both figures are in the table under figure {}.",
                       first + 1, ga.correlation, ga.peak_ratio, gc.correlation, gc.peak_ratio, first),
           "");
  return out;
}

}  // namespace

void study_as_published(PaperContext& c) {
  const Envelopes soft = histories(c, "fig04_whittier_soft", 4, kSoft_N_per_m, "soft");
  const Envelopes stiff = histories(c, "fig05_whittier_stiff", 5, kStiff_N_per_m, "stiff");
  const Sweep wh = stiffness_sweep(c, "fig06_peak_vs_stiffness_whittier", 6, c.whittier(), "Whittier");
  const Sweep ec = stiffness_sweep(c, "fig07_peak_vs_stiffness_elcentro", 7, c.el_centro(), "El Centro");
  const Comparison e07 = assumed_and_calibrated(c, 0.7, 0.03, 8);
  const Comparison e04 = assumed_and_calibrated(c, 0.4, 0.06, 10);
  c.section({"The study as published: figures 4 to 11",
             "Each figure with its records, duration and e as the paper gives them, the study's method, and beside "
             "it the paper's caption. Figures 4 to 7 add model 2 with e = 1 (elastic impacts: the abutment masses "
             "without energy loss) as a control; figures 8 to 11 show model 3 with the paper's assumed damping "
             "ratio and with the calibrated damper.",
             {"fig04_whittier_soft", "fig05_whittier_stiff", "fig06_peak_vs_stiffness_whittier",
              "fig07_peak_vs_stiffness_elcentro", "fig08_energy_e07", "fig09_displacement_e07", "fig10_energy_e04",
              "fig11_displacement_e04"}});

  // Conclusion (i): how much the energy lost in impacts changes the response, apart from the
  // abutment masses (the e = 1 control).
  auto share = [](const Envelopes& e) {
    return e.model2 != e.model1 ? (e.model2 - e.elastic) / (e.model2 - e.model1) : 0.0;
  };
  c.finding(1, fmt::format(
      "(i) *The energy lost in the impacts changes the deck's response, most with soft abutment soil.* {} Under {} "
      "model 2 changes model 1's peak by {:+.0f} % (soft soil) and {:+.0f} % (stiff); the e = 1 "
      "control, with the abutment masses but no energy lost, by {:+.0f} % and {:+.0f} %: the energy loss is {:.0f} % "
      "and {:.0f} % of the change, the rest is the abutment masses. Over the stiffness sweeps the models differ by up "
      "to {:.0f} % / {:.0f} % in the softer half and {:.0f} % / {:.0f} % in the stiffer (figures 6, 7: Whittier / "
      "El Centro).",
      share(soft) > 0.5 && share(soft) > share(stiff)
          ? "Supported with soft soil, where most of the change is the energy lost; with stiff soil the change is "
            "mostly the abutment masses'."
          : share(soft) > share(stiff) ? "Supported in part: the energy lost is less than half of the change."
                                       : "Not supported here.",
      c.whittier().name, 100 * (soft.model2 / soft.model1 - 1), 100 * (stiff.model2 / stiff.model1 - 1),
      100 * (soft.elastic / soft.model1 - 1), 100 * (stiff.elastic / stiff.model1 - 1), 100 * share(soft),
      100 * share(stiff), 100 * wh.soft, 100 * ec.soft, 100 * wh.stiff, 100 * ec.stiff));
  // Conclusion (iii): the equivalent damper; does a better energy match give a better
  // displacement match?
  const DamperRow* rows[] = {&e07.assumed, &e07.calibrated, &e04.assumed, &e04.calibrated};
  int pairs = 0, concordant = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double de = rows[i]->agreement.energy_correlation - rows[j]->agreement.energy_correlation;
      const double dd = rows[i]->agreement.correlation - rows[j]->agreement.correlation;
      ++pairs;
      concordant += de * dd > 0.0;
    }
  c.finding(3, fmt::format(
      "(iii) *A viscous damper can stand in for the impacts; a better energy correlation gives a better "
      "displacement correlation; lower e needs more damping.* The calibrated damper needs zeta = {:.2f} % (e = 0.7) "
      "and {:.2f} % (e = 0.4) on the paper's deck-and-pier basis, against the paper's 3 % and 6 %: lower e does need "
      "more ({}). The paper's assumed dampers take {:.0f} % and {:.0f} % of L2 and correlate in displacement at "
      "{:.3f} and {:.3f}, the calibrated ones at {:.3f} and {:.3f}. Over the four dampers, the one with the "
      "better energy correlation has the better displacement correlation in {} of {} pairs: {}. The example "
      "bridge's 5 % pier damping changes this conclusion: with it every one of these dampers follows model 2 "
      "(displacement correlations {:.2f} to {:.2f}), the calibrated ones at zeta {:.1f} % and {:.1f} %; without it "
      "none does, whatever it takes from the deck. A damper acting only in contact stands in for the impacts only "
      "where the structure's own damping shapes the response between them.",
      100 * e07.calibrated.zeta_pier, 100 * e04.calibrated.zeta_pier,
      e04.calibrated.zeta_pier > e07.calibrated.zeta_pier ? "supported" : "not supported here",
      100 * e07.assumed.loss_ratio, 100 * e04.assumed.loss_ratio, e07.assumed.agreement.correlation,
      e04.assumed.agreement.correlation, e07.calibrated.agreement.correlation, e04.calibrated.agreement.correlation,
      concordant, pairs,
      concordant == pairs ? "supported" : concordant * 2 > pairs ? "mostly, not always" : "not supported",
      std::min({e07.damped_assumed.agreement.correlation, e07.damped_calibrated.agreement.correlation,
                e04.damped_assumed.agreement.correlation, e04.damped_calibrated.agreement.correlation}),
      std::max({e07.damped_assumed.agreement.correlation, e07.damped_calibrated.agreement.correlation,
                e04.damped_assumed.agreement.correlation, e04.damped_calibrated.agreement.correlation}),
      100 * e07.damped_calibrated.zeta_pier, 100 * e04.damped_calibrated.zeta_pier));
}

}  // namespace bridgepound::report::detail
