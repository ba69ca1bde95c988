#include "bridgepound/report/paper.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/report/plot.hpp"
#include "bridgepound/run/run.hpp"

namespace bridgepound::report {

namespace fs = std::filesystem;
using model::ModelKind;

namespace {

/// Soft and stiff backfill for figures 4 and 5 (docs/theory.md): the example's 1.5e8 N/m
/// is about 20 kip/in per foot of a 40 ft backwall (older Caltrans SDC, "soft"); 5.25e8 N/m
/// is 75 kip/in/ft (SDC 2019 for a 10 ft wall, "stiff").
constexpr double kSoft_N_per_m = 1.5e8;
constexpr double kStiff_N_per_m = 5.25e8;

struct Records {
  motion::GroundMotion el_centro_10s;  ///< the first 10 s (figures 6, 8 to 11 and beyond)
  motion::GroundMotion whittier;       ///< the whole record (figures 4, 5, 7)
  motion::GroundMotion el_centro_raw, whittier_raw;
};

motion::GroundMotion read(const fs::path& file, bool& found) {
  motion::MotionRequest r;
  found = !file.empty() && fs::exists(file);
  r.source = found ? file.string() : "builtin:synthetic";
  return motion::read_motion(r);
}

std::vector<double> deck_x(const run::Analysis& a) {
  const auto& h = a.result.history;
  std::vector<double> x(h.t_s.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = h.x_m[i * h.dof + a.model.deck];
  return x;
}

/// Running envelope of |x|: the largest |x| up to each time.
std::vector<double> envelope(const std::vector<double>& x, double sign) {
  std::vector<double> e(x.size());
  double m = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) e[i] = sign * (m = std::max(m, std::abs(x[i])));
  return e;
}

std::vector<double> logspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = i == n - 1 ? b : a * std::pow(b / a, static_cast<double>(i) / (n - 1));
  return v;
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = i == n - 1 ? b : a + (b - a) * i / (n - 1);
  return v;
}

std::vector<double> scaled(std::vector<double> v, double f) {
  for (double& x : v) x *= f;
  return v;
}

class Paper {
 public:
  Paper(const PaperOptions& o, fs::path dir) : opt_(o), dir_(std::move(dir)) {
    base_ = io::parse_bridge(example_bridge_toml(), "examples/two-span-overcrossing.toml");
    base_.analysis.dt_s = 0.005;
    base_.motion_duration_s = 0.0;  // each record is prepared here: El Centro's first 10 s, Whittier whole
    bool found = false;
    rec_.el_centro_raw = read(o.motions_dir.empty() ? fs::path() : o.motions_dir / "elcentro-1940-ns-peer-i-elc180.at2", found);
    res_.el_centro_source = found ? rec_.el_centro_raw.source : "builtin:synthetic (El Centro record not found)";
    rec_.whittier_raw = read(o.motions_dir.empty() ? fs::path() : o.motions_dir / "whittier-1987-bell-gardens-jaboneria-207.at2", found);
    res_.whittier_source = found ? rec_.whittier_raw.source : "builtin:synthetic (Whittier record not found)";
    rec_.el_centro_10s = motion::prepare(rec_.el_centro_raw, 1.0, 10.0);
    rec_.whittier = motion::prepare(rec_.whittier_raw, 1.0, 0.0);
    res_.pngs = opt_.figures && gnuplot_available();
  }

  PaperResult run() {
    histories("fig04_whittier_soft", "Figure 4: deck displacement, soft abutment soil (k = 1.5e8 N/m), e = 0.6",
              kSoft_N_per_m);
    histories("fig05_whittier_stiff", "Figure 5: deck displacement, stiff abutment soil (k = 5.25e8 N/m), e = 0.6",
              kStiff_N_per_m);
    stiffness_sweep("fig06_peak_vs_stiffness_elcentro", "Figure 6: maximum deck displacement against abutment stiffness, El Centro 1940 (first 10 s)",
                    rec_.el_centro_10s);
    stiffness_sweep("fig07_peak_vs_stiffness_whittier", "Figure 7: maximum deck displacement against abutment stiffness, Whittier 1987",
                    rec_.whittier);
    calibrated(0.7, "fig08_energy_e07", "fig09_displacement_e07", "Figures 8 and 9");
    calibrated(0.4, "fig10_energy_e04", "fig11_displacement_e04", "Figures 10 and 11");
    zeta_vs_e();
    zeta_vs_stiffness();
    peak_vs("fig14_peak_vs_gap", "Beyond the study: maximum deck displacement against the gap, El Centro 1940 (first 10 s)",
            "gap g (mm)", "abutments.gap", linspace(0.0, 0.1, 21), 1000.0);
    peak_vs("fig15_peak_vs_mass_ratio", "Beyond the study: maximum deck displacement against the abutment-to-deck mass ratio, El Centro 1940 (first 10 s)",
            "abutment mass / deck mass", "abutments.mass", scaled(logspace(0.02, 1.0, 15), base_.deck_mass_kg),
            1.0 / base_.deck_mass_kg, true);
    write_report();
    return res_;
  }

 private:
  model::BridgeSpec bridge(double k, double e) const {
    model::BridgeSpec b = base_;
    for (auto* a : {&b.left, &b.right}) {
      a->stiffness_N_per_m = a->tension_stiffness_N_per_m = k;
      a->restitution = e;
    }
    return b;
  }

  run::Analysis analyze(const model::BridgeSpec& b, ModelKind kind, const motion::GroundMotion& g, bool history) {
    ++res_.analyses;
    return run::analyze(b, kind, g, history);
  }

  void figure(const Figure& f, const std::string& caption, const std::string& sentence, const std::string& table) {
    if (res_.pngs) plot(f, dir_);
    else write_plot_files(f, dir_);
    res_.figures.push_back({f.name, caption, sentence});
    tables_[f.name] = table;
  }

  void histories(const std::string& name, const std::string& caption, double k) {
    const auto b = bridge(k, 0.6);
    const auto m1 = analyze(b, ModelKind::kGapSpring, rec_.whittier, true);
    const auto m2 = analyze(b, ModelKind::kClassicalImpact, rec_.whittier, true);
    Figure f;
    f.name = name;
    f.title = caption.substr(caption.find(':') + 2);
    f.xlabel = "time t (s)";
    f.ylabel = "deck displacement x_d (m)";
    f.width_px = 1200;
    const auto& t = m1.result.history.t_s;
    const auto x1 = deck_x(m1), x2 = deck_x(m2);
    const std::string c1 = "#7b2cbf", c2 = "#009e73";
    f.series = {{"model 1 (gap spring)", t, x1, "lines", "", c1},
                {"model 2 (impact, e = 0.6)", t, x2, "lines", "", c2},
                {"model 1 envelope (largest |x_d| so far)", t, envelope(x1, 1.0), "lines", "2", c1},
                {"", t, envelope(x1, -1.0), "lines", "2", c1},
                {"model 2 envelope", t, envelope(x2, 1.0), "lines", "2", c2},
                {"", t, envelope(x2, -1.0), "lines", "2", c2}};
    const double p1 = m1.result.deck_peak_abs_x_m, p2 = m2.result.deck_peak_abs_x_m;
    const std::string sentence = fmt::format(
        "With abutment springs of {:.3g} N/m the impacts of model 2 change the deck's peak displacement from "
        "{:.1f} mm (model 1) to {:.1f} mm ({:+.0f} %), with {} impacts taking {:.3g} J from the deck.",
        k, 1000 * p1, 1000 * p2, 100 * (p2 / p1 - 1), m2.result.impacts_left + m2.result.impacts_right,
        m2.result.energy.deck_impact_loss_J);
    const std::string table = fmt::format(
        "| model | peak x_d (mm) | at t (s) | closings or impacts (left/right) |\n|---|---|---|---|\n"
        "| 1 | {:.2f} | {:.3f} | {} / {} |\n| 2 | {:.2f} | {:.3f} | {} / {} |\n",
        1000 * p1, m1.result.deck_peak_time_s, m1.result.closures_left, m1.result.closures_right, 1000 * p2,
        m2.result.deck_peak_time_s, m2.result.impacts_left, m2.result.impacts_right);
    soft_stiff_.push_back(p2 / p1 - 1);
    figure(f, caption, sentence, table);
  }

  void stiffness_sweep(const std::string& name, const std::string& caption, const motion::GroundMotion& g) {
    const auto ks = logspace(1e7, 1e10, 31);
    std::vector<double> p1, p2;
    std::string table = "| k (N/m) | model 1 peak (mm) | model 2 peak (mm) |\n|---|---|---|\n";
    for (double k : ks) {
      const auto b = bridge(k, 0.6);
      p1.push_back(analyze(b, ModelKind::kGapSpring, g, false).result.deck_peak_abs_x_m);
      p2.push_back(analyze(b, ModelKind::kClassicalImpact, g, false).result.deck_peak_abs_x_m);
      table += fmt::format("| {:.3g} | {:.2f} | {:.2f} |\n", k, 1000 * p1.back(), 1000 * p2.back());
    }
    Figure f;
    f.name = name;
    f.title = caption.substr(caption.find(':') + 2);
    f.xlabel = "abutment stiffness k (N/m)";
    f.ylabel = "maximum deck displacement (mm)";
    f.logx = true;
    f.series = {{"model 1 (gap spring)", ks, scaled(p1, 1000), "linespoints", "", ""},
                {"model 2 (impact, e = 0.6)", ks, scaled(p2, 1000), "linespoints", "", ""}};
    // Where do the two models differ most, in the soft or the stiff half?
    double soft = 0, stiff = 0;
    for (std::size_t i = 0; i < ks.size(); ++i)
      (i < ks.size() / 2 ? soft : stiff) = std::max(i < ks.size() / 2 ? soft : stiff, std::abs(p2[i] / p1[i] - 1));
    const std::string sentence = fmt::format(
        "Over three decades of abutment stiffness the two models differ by up to {:.0f} % in the softer half "
        "(k < {:.2g} N/m) and up to {:.0f} % in the stiffer half; the peak falls from {:.1f} mm to {:.1f} mm "
        "(model 1) as the abutments stiffen.",
        100 * soft, ks[ks.size() / 2], 100 * stiff, 1000 * p1.front(), 1000 * p1.back());
    sweep_diff_.push_back({soft, stiff});
    figure(f, caption, sentence, table);
  }

  void calibrated(double e, const std::string& energy_name, const std::string& disp_name, const std::string& label) {
    const auto b = bridge(base_.right.stiffness_N_per_m, e);
    const auto c = calibrate::calibrate(b, rec_.el_centro_10s);
    res_.analyses += 1 + c.model3_runs;
    const auto& h2 = c.model2.result.history;
    const auto& h3 = c.model3.result.history;
    const auto& g = c.agreement;
    const std::string what = fmt::format(
        "e = {}: c_eq = {:.3g} N s/m, zeta = {:.1f} % (deck on abutment), {:.1f} % (deck on pier), {:.1f} % "
        "(pier + abutment); L2 = {:.4g} J, L3 = {:.4g} J{}",
        e, c.c_eq_N_s_per_m, 100 * c.zeta_deck_on_abutment, 100 * c.zeta_deck_on_pier,
        100 * c.zeta_deck_on_pier_and_abutment, c.target_deck_loss_J, c.achieved_deck_loss_J,
        c.reached ? "" : " (NOT reached: the closest damper)");
    const std::string table = fmt::format(
        "| quantity | value |\n|---|---|\n| restitution e | {} |\n| c_eq (N s/m) | {:.4g} |\n"
        "| zeta deck on abutment / on pier / on pier + abutment | {:.2f} % / {:.2f} % / {:.2f} % |\n"
        "| L2 (impacts) / L3 (damper) (J) | {:.6g} / {:.6g} |\n| reached | {} |\n"
        "| peak ratio (model 3 / model 2) | {:.3f} |\n| displacement: rms difference, correlation | {:.1f} %, {:.3f} |\n"
        "| deck energy: rms difference, correlation | {:.1f} %, {:.3f} |\n",
        e, c.c_eq_N_s_per_m, 100 * c.zeta_deck_on_abutment, 100 * c.zeta_deck_on_pier,
        100 * c.zeta_deck_on_pier_and_abutment, c.target_deck_loss_J, c.achieved_deck_loss_J,
        c.reached ? "yes" : "no", g.peak_ratio, 100 * g.rms_error_rel, g.correlation, 100 * g.energy_rms_error_rel,
        g.energy_correlation);
    Figure fe;
    fe.name = energy_name;
    fe.title = fmt::format("Deck energy, model 2 and the calibrated model 3, e = {}, El Centro (first 10 s)", e);
    fe.xlabel = "time t (s)";
    fe.ylabel = "deck energy E_{deck} (J)";
    fe.key = "top left";
    fe.series = {{"model 2 (impact)", h2.t_s, h2.deck_energy_J, "lines", "", ""},
                 {fmt::format("model 3 (c_{{eq}} = {:.3g} N s/m)", c.c_eq_N_s_per_m), h3.t_s, h3.deck_energy_J, "lines", "2", ""}};
    figure(fe, label + fmt::format(" (energy): deck energy histories, e = {}", e),
           what + fmt::format("; the deck-energy histories correlate at {:.3f} (rms difference {:.0f} %).",
                              g.energy_correlation, 100 * g.energy_rms_error_rel),
           table);
    Figure fd = fe;
    fd.name = disp_name;
    fd.title = fmt::format("Deck displacement, model 2 and the calibrated model 3, e = {}, El Centro (first 10 s)", e);
    fd.ylabel = "deck displacement x_d (m)";
    fd.series[0].y = deck_x(c.model2);
    fd.series[1].y = deck_x(c.model3);
    figure(fd, label + fmt::format(" (displacement): deck displacement histories, e = {}", e),
           fmt::format("With the damper that takes the same energy from the deck as the impacts, model 3's peak "
                       "displacement is {:.2f} times model 2's, and the histories correlate at {:.3f} (rms "
                       "difference {:.0f} %).",
                       g.peak_ratio, g.correlation, 100 * g.rms_error_rel),
           table);
    matches_.push_back({g.energy_correlation, g.correlation});
  }

  void zeta_vs_e() {
    const auto es = linspace(0.2, 0.9, 8);
    Figure f;
    f.name = "fig12_zeta_vs_restitution";
    f.title = "Calibrated equivalent damping ratio against restitution";
    f.xlabel = "coefficient of restitution e";
    f.ylabel = "zeta = c_{eq} / (2 sqrt(k_R m_d)) (%)";
    std::string table = "| e | zeta El Centro (%) | reached | zeta Whittier (%) | reached |\n|---|---|---|---|---|\n";
    std::vector<double> z_ec, z_wh, e_ec, e_wh;
    std::vector<std::string> rows(es.size());
    for (std::size_t i = 0; i < es.size(); ++i) {
      const auto b = bridge(base_.right.stiffness_N_per_m, es[i]);
      const auto a = calibrate::calibrate(b, rec_.el_centro_10s);
      const auto w = calibrate::calibrate(b, rec_.whittier);
      res_.analyses += 2 + a.model3_runs + w.model3_runs;
      if (a.reached) e_ec.push_back(es[i]), z_ec.push_back(100 * a.zeta_deck_on_abutment);
      if (w.reached) e_wh.push_back(es[i]), z_wh.push_back(100 * w.zeta_deck_on_abutment);
      table += fmt::format("| {:.1f} | {:.1f} | {} | {:.1f} | {} |\n", es[i], 100 * a.zeta_deck_on_abutment,
                           a.reached ? "yes" : "no", 100 * w.zeta_deck_on_abutment, w.reached ? "yes" : "no");
    }
    f.series = {{"El Centro 1940 (first 10 s)", e_ec, z_ec, "linespoints", "", ""},
                {"Whittier 1987", e_wh, z_wh, "linespoints", "", ""}};
    auto trend = [](const std::vector<double>& z) {
      int falls = 0;
      for (std::size_t i = 1; i < z.size(); ++i) falls += z[i] < z[i - 1];
      return fmt::format("{} of {} steps", falls, z.empty() ? 0 : z.size() - 1);
    };
    figure(f, "Beyond the study: the equivalent damping ratio against e",
           fmt::format("The damping ratio needed falls as e rises in {} (El Centro) and {} (Whittier) of the "
                       "steps in e; only reached calibrations are drawn.",
                       trend(z_ec), trend(z_wh)),
           table);
  }

  void zeta_vs_stiffness() {
    const auto ks = logspace(3e7, 1e9, 9);
    Figure f;
    f.name = "fig13_zeta_vs_stiffness";
    f.title = "Calibrated equivalent damping ratio against abutment stiffness, e = 0.6, El Centro (first 10 s)";
    f.xlabel = "abutment stiffness k (N/m)";
    f.ylabel = "zeta (%)";
    f.logx = true;
    std::vector<double> kk, za, zp;
    std::string table = "| k (N/m) | c_eq (N s/m) | zeta deck on abutment (%) | zeta deck on pier (%) | reached |\n|---|---|---|---|---|\n";
    for (double k : ks) {
      const auto c = calibrate::calibrate(bridge(k, 0.6), rec_.el_centro_10s);
      res_.analyses += 1 + c.model3_runs;
      table += fmt::format("| {:.3g} | {:.4g} | {:.1f} | {:.1f} | {} |\n", k, c.c_eq_N_s_per_m,
                           100 * c.zeta_deck_on_abutment, 100 * c.zeta_deck_on_pier, c.reached ? "yes" : "no");
      if (!c.reached) continue;
      kk.push_back(k);
      za.push_back(100 * c.zeta_deck_on_abutment);
      zp.push_back(100 * c.zeta_deck_on_pier);
    }
    f.series = {{"deck on abutment basis", kk, za, "linespoints", "", ""}, {"deck on pier basis", kk, zp, "linespoints", "2", ""}};
    figure(f, "Beyond the study: the equivalent damping ratio against abutment stiffness",
           fmt::format("On the deck-on-abutment basis the ratio runs from {:.1f} % to {:.1f} % over k = {:.2g} to "
                       "{:.2g} N/m; unreached calibrations are left out (see the table).",
                       za.empty() ? 0.0 : *std::min_element(za.begin(), za.end()),
                       za.empty() ? 0.0 : *std::max_element(za.begin(), za.end()), ks.front(), ks.back()),
           table);
  }

  void peak_vs(const std::string& name, const std::string& caption, const std::string& xlabel,
               const std::string& key, const std::vector<double>& values, double x_scale, bool logx = false) {
    std::vector<double> xs, p1, p2;
    std::string table = fmt::format("| {} | model 1 peak (mm) | model 2 peak (mm) |\n|---|---|---|\n", xlabel);
    for (double v : values) {
      auto b = base_;
      if (key == "abutments.gap") b.left.gap_m = b.right.gap_m = v;
      else b.left.mass_kg = b.right.mass_kg = v;
      xs.push_back(v * x_scale);
      p1.push_back(1000 * analyze(b, ModelKind::kGapSpring, rec_.el_centro_10s, false).result.deck_peak_abs_x_m);
      p2.push_back(1000 * analyze(b, ModelKind::kClassicalImpact, rec_.el_centro_10s, false).result.deck_peak_abs_x_m);
      table += fmt::format("| {:.4g} | {:.2f} | {:.2f} |\n", xs.back(), p1.back(), p2.back());
    }
    Figure f;
    f.name = name;
    f.title = caption.substr(caption.find(':') + 2);
    f.xlabel = xlabel;
    f.ylabel = "maximum deck displacement (mm)";
    f.logx = logx;
    f.series = {{"model 1 (gap spring)", xs, p1, "linespoints", "", ""}, {"model 2 (impact, e = 0.6)", xs, p2, "linespoints", "", ""}};
    const auto [lo, hi] = std::minmax_element(p2.begin(), p2.end());
    figure(f, caption,
           fmt::format("Model 2's peak ranges from {:.1f} mm (at {} = {:.3g}) to {:.1f} mm (at {:.3g}); model 1 "
                       "{}.",
                       *lo, xlabel, xs[lo - p2.begin()], *hi, xs[hi - p2.begin()],
                       key == "abutments.mass" ? "has no abutment mass, so its line is flat"
                                               : fmt::format("from {:.1f} to {:.1f} mm", *std::min_element(p1.begin(), p1.end()),
                                                             *std::max_element(p1.begin(), p1.end()))),
           table);
  }

  void write_report() {
    std::string md = "# The source study, reproduced\n\n";
    md += "Maragakis, Douglas and Vrontinos, *Classical formulation of the impact between bridge deck and "
          "abutments during strong earthquakes* (about 1991), figures 4 to 11, and the parametric studies its "
          "conclusions ask for, computed by bridgepound with the example bridge "
          "(examples/two-span-overcrossing.toml: illustrative values, the study's own are unpublished).\n\n";
    md += fmt::format("- El Centro 1940: {}\n- Whittier 1987: {}\n", res_.el_centro_source, res_.whittier_source);
    if (res_.el_centro_source.rfind("builtin:", 0) == 0 || res_.whittier_source.rfind("builtin:", 0) == 0)
      md += "\n**The real records were not found: the built-in synthetic record stands in for them, so these "
            "figures show the method, not the study's records.** Give the folder with --motions.\n";
    md += fmt::format("- Wilson theta = {}, dt = {} s; {} analyses in all.\n", base_.analysis.theta,
                      base_.analysis.dt_s, res_.analyses);
    md += fmt::format("- Soft soil: k = {:.3g} N/m, stiff soil: k = {:.3g} N/m (docs/theory.md).\n\n", kSoft_N_per_m,
                      kStiff_N_per_m);
    md += "## Findings against the study's\n\n";
    if (soft_stiff_.size() == 2)
      md += fmt::format("- *Impact matters more for softer abutment springs*: model 2 changes the peak by {:+.0f} % "
                        "with soft soil and {:+.0f} % with stiff soil under Whittier (figures 4, 5); over the "
                        "stiffness sweeps the models differ by up to {:.0f} % / {:.0f} % (soft half) against {:.0f} % / "
                        "{:.0f} % (stiff half) (figures 6, 7).\n",
                        100 * soft_stiff_[0], 100 * soft_stiff_[1], 100 * sweep_diff_[0].first,
                        100 * sweep_diff_[1].first, 100 * sweep_diff_[0].second, 100 * sweep_diff_[1].second);
    if (matches_.size() == 2)
      md += fmt::format("- *A better energy match gives a better displacement match*: deck-energy correlation {:.3f} "
                        "with displacement correlation {:.3f} (e = 0.7), against {:.3f} and {:.3f} (e = 0.4) "
                        "(figures 8 to 11).\n",
                        matches_[0].first, matches_[0].second, matches_[1].first, matches_[1].second);
    md += "\n";
    for (const auto& f : res_.figures) {
      md += "## " + f.caption + "\n\n";
      if (res_.pngs) md += "![" + f.caption + "](" + f.name + ".png)\n\n";
      else md += "(PNG not drawn: gnuplot is not installed; run `gnuplot " + f.name + ".gp` here.)\n\n";
      md += f.sentence + "\n\n" + tables_[f.name] + "\n";
      md += "Data: `" + f.name + ".dat`, plot script: `" + f.name + ".gp`.\n\n";
    }
    io::write_text(dir_ / "report.md", md);
  }

  PaperOptions opt_;
  fs::path dir_;
  model::BridgeSpec base_;
  Records rec_;
  PaperResult res_;
  std::map<std::string, std::string> tables_;
  std::vector<double> soft_stiff_;
  std::vector<std::pair<double, double>> sweep_diff_, matches_;
};

}  // namespace

fs::path default_motions_dir() {
  for (const fs::path& p : {fs::path("../shared/data/ground-motions"), fs::path(BRIDGEPOUND_DEFAULT_MOTIONS)}) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) return p.lexically_normal();
  }
  return {};
}

PaperResult run_paper(const PaperOptions& options, const fs::path& dir) { return Paper(options, dir).run(); }

}  // namespace bridgepound::report
