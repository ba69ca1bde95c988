// Beyond the study: the parametric studies its conclusions ask for (the gap, the mass ratio,
// the abutment stiffness, e), with the exact integrator on the paper's undamped bridge, and
// the example bridge's 5 % pier damping beside it where that changes the answer.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bridgepound/calibrate/calibrate.hpp"
#include "../core/parallel.hpp"
#include "paper_detail.hpp"

namespace bridgepound::report::detail {

namespace {

using model::ModelKind;

struct Calibrated {
  double zeta_pier = 0.0, zeta_abutment = 0.0;
  bool reached = false;
  std::size_t roots = 0;
  double loss_over_dissipation = 0.0;  ///< L2 / E_impact of the model-2 run
};

/// Calibrations of many bridges on one record, in parallel, in order.
std::vector<Calibrated> calibrations(PaperContext& c, const std::vector<model::BridgeSpec>& bridges, const PaperRecord& rec) {
  std::vector<Calibrated> out(bridges.size());
  std::vector<int> runs(bridges.size());
  calibrate::Settings s;
  s.jobs = 1;  // (the bridges are shared among the threads instead)
  core::for_each_index(bridges.size(), c.threads(), [&](std::size_t i, int) {
    const auto r = calibrate::calibrate(bridges[i], rec.motion, s);
    const auto& e = r.model2.result.energy;
    out[i] = {r.zeta_deck_on_pier, r.zeta_deck_on_abutment, r.reached, r.roots.size(),
              e.impact_dissipated_J > 0.0 ? e.deck_impact_loss_J / e.impact_dissipated_J : 0.0};
    runs[i] = 2 + r.model3_runs;
  });
  for (int n : runs) c.count(n);
  return out;
}

void zeta_vs_e(PaperContext& c) {
  const auto es = linspace(0.2, 0.9, 8);
  const double k = c.example().right.stiffness_N_per_m;
  std::vector<model::BridgeSpec> undamped, damped;
  for (double e : es) {
    undamped.push_back(c.exact_bridge(k, e));
    auto d = c.exact_bridge(k, e);
    d.pier_damping_N_s_per_m.reset();
    d.pier_damping_ratio = 0.05;
    damped.push_back(d);
  }
  const auto ec = calibrations(c, undamped, c.el_centro()), wh = calibrations(c, undamped, c.whittier());
  const auto ecd = calibrations(c, damped, c.el_centro());
  Figure f;
  f.name = "fig12_zeta_vs_restitution";
  f.title = "Calibrated equivalent damping ratio against restitution (exact integrator)";
  f.xlabel = "coefficient of restitution e";
  f.ylabel = "zeta = c_{eq} / (2 sqrt(k_p m_d)) (%)";
  f.logy = true;
  std::string table = fmt::format(
      "| e | {0}: zeta (deck and pier) | reached, roots | L2 / E_impact | {1}: zeta | reached | {0}, 5 % pier "
      "damping: zeta | reached |\n|---|---|---|---|---|---|---|---|\n",
      c.el_centro().name, c.whittier().name);
  std::vector<double> x1, y1, x2, y2, x3, y3;
  int unreached = 0, multiple = 0;
  for (std::size_t i = 0; i < es.size(); ++i) {
    auto cell = [](const Calibrated& z) { return z.reached ? fmt::format("{:.2f}", 100 * z.zeta_pier) : std::string("-"); };
    table += fmt::format("| {:.1f} | {} | {}, {} | {:.2f} | {} | {} | {} | {} |\n", es[i], cell(ec[i]),
                         ec[i].reached ? "yes" : "no", ec[i].roots, ec[i].loss_over_dissipation, cell(wh[i]),
                         wh[i].reached ? "yes" : "no", cell(ecd[i]), ecd[i].reached ? "yes" : "no");
    if (ec[i].reached) x1.push_back(es[i]), y1.push_back(100 * ec[i].zeta_pier);
    if (wh[i].reached) x2.push_back(es[i]), y2.push_back(100 * wh[i].zeta_pier);
    if (ecd[i].reached) x3.push_back(es[i]), y3.push_back(100 * ecd[i].zeta_pier);
    for (const auto* z : {&ec[i], &wh[i], &ecd[i]}) unreached += !z->reached, multiple += z->roots > 1;
  }
  f.series = {{c.el_centro().name, x1, y1, "linespoints", "", "", {}},
              {c.whittier().name, x2, y2, "linespoints", "", "", {}},
              {c.el_centro().name + ", 5 % pier damping", x3, y3, "linespoints", "2", "", {}}};
  auto falls = [](const std::vector<double>& z) {
    int n = 0;
    for (std::size_t i = 1; i < z.size(); ++i) n += z[i] < z[i - 1];
    return fmt::format("{} of {}", n, z.empty() ? 0 : z.size() - 1);
  };
  c.figure(f, "The equivalent damping ratio against e",
           fmt::format("On the paper's undamped bridge the ratio falls as e rises in {} steps of e under {} and {} "
                       "under {}; with the example bridge's 5 % pier damping it is {} times larger at e = 0.4 (a "
                       "damper standing in for impacts competes with the pier's). {} of the {} calibrations are not "
                       "reached and {} have more than one root; only reached ones are drawn, on the paper's "
                       "deck-and-pier basis.",
                       falls(y1), c.el_centro().name, falls(y2), c.whittier().name,
                       ec[2].reached && ecd[2].reached ? fmt::format("{:.1f}", ecd[2].zeta_pier / ec[2].zeta_pier)
                                                       : std::string("-"),
                       unreached, 3 * es.size(), multiple),
           table);
}

void zeta_vs_stiffness(PaperContext& c) {
  const auto ks = logspace(3e7, 1e9, 9);
  std::vector<model::BridgeSpec> bridges;
  for (double k : ks) bridges.push_back(c.exact_bridge(k, 0.6));
  const auto z = calibrations(c, bridges, c.el_centro());
  Figure f;
  f.name = "fig13_zeta_vs_stiffness";
  f.title = fmt::format("Calibrated equivalent damping ratio against abutment stiffness, e = 0.6, {}", c.el_centro().name);
  f.xlabel = "abutment stiffness k (N/m)";
  f.ylabel = "zeta (%)";
  f.logx = true;
  std::vector<double> kk, zp, za;
  std::string table = "| k (N/m) | zeta, deck and pier (%) | zeta, deck and abutment (%) | reached | roots |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < ks.size(); ++i) {
    table += fmt::format("| {:.3g} | {:.2f} | {:.2f} | {} | {} |\n", ks[i], 100 * z[i].zeta_pier, 100 * z[i].zeta_abutment,
                         z[i].reached ? "yes" : "no", z[i].roots);
    if (!z[i].reached) continue;
    kk.push_back(ks[i]), zp.push_back(100 * z[i].zeta_pier), za.push_back(100 * z[i].zeta_abutment);
  }
  f.series = {{"deck and pier basis (the paper's)", kk, zp, "linespoints", "", "", {}},
              {"deck and abutment basis", kk, za, "linespoints", "2", "", {}}};
  c.figure(f, "The equivalent damping ratio against abutment stiffness",
           fmt::format("On the paper's basis the ratio runs from {:.2f} % to {:.2f} % over k = {:.2g} to {:.2g} N/m "
                       "under this one record; unreached calibrations are left out (see the table).",
                       zp.empty() ? 0.0 : *std::min_element(zp.begin(), zp.end()),
                       zp.empty() ? 0.0 : *std::max_element(zp.begin(), zp.end()), ks.front(), ks.back()),
           table);
}

struct Range {
  double lo = 0.0, hi = 0.0;
};

Range peak_vs(PaperContext& c, const std::string& name, const std::string& caption, const std::string& xlabel,
              bool gap, const std::vector<double>& values, double x_scale, bool logx) {
  std::vector<double> xs(values.size()), p1(values.size()), p2(values.size());
  const double k = c.example().right.stiffness_N_per_m;
  core::for_each_index(values.size(), c.threads(), [&](std::size_t i, int) {
    auto b = c.exact_bridge(k, 0.6);
    if (gap) b.left.gap_m = b.right.gap_m = values[i];
    else b.left.mass_kg = b.right.mass_kg = values[i];
    xs[i] = values[i] * x_scale;
    p1[i] = 1000 * run::analyze(b, ModelKind::kGapSpring, c.el_centro().motion, false).result.deck_peak_abs_x_m;
    p2[i] = 1000 * run::analyze(b, ModelKind::kClassicalImpact, c.el_centro().motion, false).result.deck_peak_abs_x_m;
  });
  c.count(2 * static_cast<int>(values.size()));
  std::string table = fmt::format("| {} | model 1 peak (mm) | model 2 peak (mm) |\n|---|---|---|\n", xlabel);
  for (std::size_t i = 0; i < xs.size(); ++i) table += fmt::format("| {:.4g} | {:.2f} | {:.2f} |\n", xs[i], p1[i], p2[i]);
  Figure f;
  f.name = name;
  f.title = caption + ", " + c.el_centro().name;
  f.xlabel = xlabel;
  f.ylabel = "maximum deck displacement (mm)";
  f.logx = logx;
  f.series = {{"model 1 (gap spring)", xs, p1, "linespoints", "", "", {}}, {"model 2 (impact, e = 0.6)", xs, p2, "linespoints", "", "", {}}};
  const auto [lo, hi] = std::minmax_element(p2.begin(), p2.end());
  c.figure(f, caption,
           fmt::format("Model 2's peak ranges from {:.1f} mm (at {} = {:.3g}) to {:.1f} mm (at {:.3g}); model 1 {}.", *lo,
                       xlabel, xs[lo - p2.begin()], *hi, xs[hi - p2.begin()],
                       gap ? fmt::format("from {:.1f} to {:.1f} mm", *std::min_element(p1.begin(), p1.end()),
                                         *std::max_element(p1.begin(), p1.end()))
                           : std::string("has no abutment mass, so its line is flat")),
           table);
  return {*lo, *hi};
}

}  // namespace

void beyond_the_study(PaperContext& c) {
  zeta_vs_e(c);
  zeta_vs_stiffness(c);
  const Range gap = peak_vs(c, "fig14_peak_vs_gap", "Maximum deck displacement against the gap", "gap g (mm)", true,
                            linspace(0.0, 0.1, 21), 1000.0, false);
  const Range mass = peak_vs(c, "fig15_peak_vs_mass_ratio", "Maximum deck displacement against the abutment-to-deck mass ratio",
                             "abutment mass / deck mass", false, scaled(logspace(0.02, 1.0, 15), c.example().deck_mass_kg),
                             1.0 / c.example().deck_mass_kg, true);
  c.section({"Beyond the study",
             "The parametric studies the paper's conclusions ask for, one parameter at a time around the paper's "
             "bridge (no structural damping), with the exact integrator, under one record each. The answer an "
             "engineer needs is over a suite of records; these charts show how much one record's answer moves.",
             {"fig12_zeta_vs_restitution", "fig13_zeta_vs_stiffness", "fig14_peak_vs_gap", "fig15_peak_vs_mass_ratio"}});
  c.finding(2, fmt::format(
      "(ii) *The response depends on the gap, the deck-to-abutment mass ratio, the abutment stiffness and e, and "
      "extensive parametric studies are needed.* Supported, under one record: model 2's peak moves between "
      "{:.1f} and {:.1f} mm over gaps of 0 to 100 mm and between {:.1f} and {:.1f} mm over mass ratios 0.02 to 1 "
      "(figures 14, 15), and the calibrated damping ratio changes by factors against e and the stiffness "
      "(figures 12, 13). One record cannot separate the bridge from the record: that needs record suites.",
      gap.lo, gap.hi, mass.lo, mass.hi));
}

}  // namespace bridgepound::report::detail
