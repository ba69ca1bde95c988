// The study the paper asked for (issue 24): the example bridge over a suite of records, each
// scaled to one Sa(T1): the equivalent damper's distribution against e and the abutment
// stiffness with where it cannot be calibrated and why, how well one record's damper serves
// the others, a recommended damping ratio per e with the error it brings, the Sobol indices
// of the impact effect, and fragility curves of unseating with and without the impacts.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/core/statistics.hpp"
#include "bridgepound/fragility/fragility.hpp"
#include "bridgepound/motion/spectrum.hpp"
#include "bridgepound/motion/suite.hpp"
#include "bridgepound/run/response.hpp"
#include "bridgepound/study/sensitivity.hpp"
#include "bridgepound/units/units.hpp"
#include "../core/parallel.hpp"
#include "paper_detail.hpp"

namespace bridgepound::report::detail {

namespace {

namespace fs = std::filesystem;
using model::ModelKind;
constexpr double kG = units::kStandardGravity_m_s2;
constexpr double kTargetSa_g = 0.5;      // the common intensity: Sa(T1), 5 % damped
constexpr double kSeatWidth_m = 0.1016;  // 4 in: the unseating limit state's seat
constexpr std::size_t kStandIns = 11;

/// The suite: every *.at2 of the records' folder, else 11 synthetic records (seeds 1..11);
/// each whole, scaled so its 5 %-damped Sa at T1 is kTargetSa_g.
std::vector<PaperRecord> suite(const PaperContext& c, double t1, bool& stand_in) {
  std::vector<std::string> sources;
  std::error_code ec;
  if (!c.motions_dir().empty() && fs::is_directory(c.motions_dir(), ec)) {
    try {
      for (const auto& r : motion::expand_suite(c.motions_dir().string(), "paper", 0, "--motions", 1000))
        sources.push_back(r.source);
    } catch (const InputError&) {
      sources.clear();  // a folder without records: the stand-ins
    }
  }
  stand_in = sources.size() < 2;
  if (stand_in) {
    sources.clear();
    for (std::size_t i = 1; i <= kStandIns; ++i) sources.push_back(fmt::format("builtin:synthetic?seed={}", i));
  }
  std::vector<PaperRecord> out(sources.size());
  core::for_each_index(sources.size(), c.threads(), [&](std::size_t i, int) {
    motion::MotionRequest q;
    q.source = sources[i];
    const auto raw = motion::read_motion(q);
    const double own = motion::response_spectrum(raw, 0.05, {t1})[0].psa_m_s2;
    out[i].motion = motion::prepare(raw, kTargetSa_g * kG / own, 0.0);
    out[i].source = sources[i];
    out[i].name = stand_in ? sources[i] : fs::path(sources[i]).stem().string();
    out[i].stand_in = stand_in;
  });
  return out;
}

struct Cal {
  double zeta = 0.0;       ///< deck-and-pier basis (the paper's)
  double c = 0.0;          ///< N s/m
  bool reached = false;
  double max_ratio = 0.0;  ///< the largest L3 of the scan over the target L2
  double peak2 = 0.0;      ///< model 2's peak deck displacement
  bool impact = false;     ///< model 2's deck lost energy in its impacts (L2 > 0): something to stand in for
};

std::vector<Cal> calibrate_all(PaperContext& c, const std::vector<model::BridgeSpec>& bridges,
                               const std::vector<PaperRecord>& records) {
  const std::size_t n = bridges.size() * records.size();
  std::vector<Cal> out(n);
  std::vector<int> runs(n);
  calibrate::Settings s;
  s.jobs = 1;
  core::for_each_index(n, c.threads(), [&](std::size_t i, int) {
    const auto r = calibrate::calibrate(bridges[i / records.size()], records[i % records.size()].motion, s);
    double max_l3 = 0.0;
    for (const auto& p : r.scan) max_l3 = std::max(max_l3, p.deck_loss_J);
    out[i] = {r.zeta_deck_on_pier, r.c_eq_N_s_per_m, r.reached,
              r.target_deck_loss_J > 0.0 ? max_l3 / r.target_deck_loss_J : 0.0, r.model2.result.deck_peak_abs_x_m,
              r.target_deck_loss_J > 0.0};
    runs[i] = 2 + r.model3_runs;
  });
  for (int k : runs) c.count(k);
  return out;
}

/// The example bridge (its 5 % pier damping kept) with backfill stiffness k, restitution e,
/// on the exact integrator.
model::BridgeSpec bridge(const PaperContext& c, double k, double e) {
  model::BridgeSpec b = c.example();
  for (auto* a : {&b.left, &b.right}) a->stiffness_N_per_m = a->tension_stiffness_N_per_m = k, a->restitution = e;
  b.analysis.integrator = model::IntegratorKind::kExact;
  return b;
}

double peak(PaperContext& c, const model::BridgeSpec& b, ModelKind kind, const PaperRecord& r) {
  return c.analyze(b, kind, r, false).result.deck_peak_abs_x_m;
}

/// The damping ratio's median and band against one parameter, and the table of it.
struct Design {
  std::vector<core::Spread> zeta;  ///< over the reached calibrations, per value
  std::vector<int> reached;
  std::vector<int> no_impact;       ///< per value: records where the deck loses no energy in impacts (L2 <= 0)
  std::vector<double> worst_ratio;  ///< per value: the largest max L3 / L2 among the unreached (0: none)
};

Design spread_per_value(const std::vector<Cal>& cal, std::size_t values, std::size_t records) {
  Design d;
  for (std::size_t v = 0; v < values; ++v) {
    std::vector<double> z;
    double worst = 0.0;
    int none = 0;
    for (std::size_t r = 0; r < records; ++r) {
      const Cal& x = cal[v * records + r];
      if (!x.impact) ++none;  // (no loss to stand in for: not a calibration of an impact)
      else if (x.reached) z.push_back(100.0 * x.zeta);
      else worst = std::max(worst, x.max_ratio);
    }
    d.zeta.push_back(z.empty() ? core::Spread{} : core::spread(z));
    d.reached.push_back(static_cast<int>(z.size()));
    d.no_impact.push_back(none);
    d.worst_ratio.push_back(worst);
  }
  return d;
}

Figure band_figure(const std::string& name, const std::string& title, const std::string& xlabel,
                   const std::vector<double>& x, const Design& d, bool logx) {
  Figure f;
  f.name = name, f.title = title, f.xlabel = xlabel, f.logx = logx;
  f.ylabel = "zeta = c_{eq} / (2 sqrt(k_p m_d)) (%)";
  Series band, med;
  band.title = "16-84 % of the records", band.color = med.color = "#1f77b4";
  med.title = "median", med.style = "linespoints";
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (d.reached[i] == 0) continue;
    band.x.push_back(x[i]), band.y.push_back(d.zeta[i].p16), band.y2.push_back(d.zeta[i].p84);
    med.x.push_back(x[i]), med.y.push_back(d.zeta[i].median);
  }
  f.series = {band, med};
  f.key = "top right";
  return f;
}

std::string design_table(const std::string& what, const std::vector<double>& x, const Design& d, std::size_t records,
                         const char* xfmt) {
  std::string t = fmt::format("| {} | reached | L2 <= 0 | median zeta (%) | 16 % | 84 % | log-std | unreached: largest "
                              "L3 / L2 |\n|---|---|---|---|---|---|---|---|\n", what);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto& z = d.zeta[i];
    t += fmt::format(fmt::runtime(std::string("| ") + xfmt + " | {} of {} | {} | {} | {} | {} | {} | {} |\n"), x[i],
                     d.reached[i], records, d.no_impact[i], d.reached[i] ? fmt::format("{:.2f}", z.median) : "-",
                     d.reached[i] ? fmt::format("{:.2f}", z.p16) : "-", d.reached[i] ? fmt::format("{:.2f}", z.p84) : "-",
                     d.reached[i] > 1 && std::isfinite(z.log_std) ? fmt::format("{:.2f}", z.log_std) : "-",
                     d.worst_ratio[i] > 0.0 ? fmt::format("{:.2f}", d.worst_ratio[i]) : "-");
  }
  return t;
}

/// The suite the part runs over: its records (scaled to Sa(T1)), T1 and the example's k.
struct Suite {
  std::vector<PaperRecord> records;
  double t1 = 0.0, k0 = 0.0;
  bool stand_in = false;
};

/// The calibrations against e, and what the parts after them take from them.
struct ByRestitution {
  std::vector<double> es;
  std::vector<model::BridgeSpec> by_e;
  std::vector<Cal> cal_e;
  Design de;
};

/// Figures 18 to 21: the damper's distribution against e, k, the gap and the mass ratio.
ByRestitution damper_distributions(PaperContext& c, const Suite& su) {
  const double t1 = su.t1;
  const auto& records = su.records;
  const std::size_t nr = records.size();
  const double k0 = su.k0;
  const auto es = linspace(0.2, 0.9, 8);
  const auto ks = logspace(3e7, 6.5e8, 8);
  std::vector<model::BridgeSpec> by_e, by_k;
  for (double e : es) by_e.push_back(bridge(c, k0, e));
  for (double k : ks) by_k.push_back(bridge(c, k, 0.6));
  const auto cal_e = calibrate_all(c, by_e, records), cal_k = calibrate_all(c, by_k, records);
  const auto de = spread_per_value(cal_e, es.size(), nr), dk = spread_per_value(cal_k, ks.size(), nr);
  // ... and against the gap and the abutment-to-deck mass ratio (e = 0.6, the example's k).
  const auto gaps = linspace(0.0127, 0.0762, 6);
  const auto ratios = logspace(0.02, 1.0, 6);
  std::vector<model::BridgeSpec> by_g, by_m;
  for (double g : gaps) {
    by_g.push_back(bridge(c, k0, 0.6));
    by_g.back().left.gap_m = by_g.back().right.gap_m = g;
  }
  for (double r : ratios) {
    by_m.push_back(bridge(c, k0, 0.6));
    by_m.back().left.mass_kg = by_m.back().right.mass_kg = r * c.example().deck_mass_kg;
  }
  const auto cal_g = calibrate_all(c, by_g, records), cal_m = calibrate_all(c, by_m, records);
  const auto dg = spread_per_value(cal_g, gaps.size(), nr), dm = spread_per_value(cal_m, ratios.size(), nr);
  c.figure(band_figure("fig18_suite_zeta_vs_restitution",
                       fmt::format("Equivalent damping ratio against e over {} records at Sa(T1) = {:g} g", nr, kTargetSa_g),
                       "coefficient of restitution e", es, de, false),
           "The equivalent damper over a suite of records: against e",
           fmt::format("Over {} records, each scaled to Sa(T1 = {:.2f} s) = {:g} g, on the example bridge (5 % pier "
                       "damping, exact integrator): the median and the 16-84 % band of the calibrated ratio, from "
                       "the calibrations that reach their target (a record under which model 2's deck loses no energy "
                       "in impacts, L2 <= 0, has nothing for a damper to stand in for: counted apart).",
                       nr, t1, kTargetSa_g),
           design_table("e", es, de, nr, "{:.1f}"));
  c.figure(band_figure("fig19_suite_zeta_vs_stiffness",
                       fmt::format("Equivalent damping ratio against abutment stiffness, e = 0.6, {} records", nr),
                       "abutment stiffness k (N/m)", ks, dk, true),
           "The equivalent damper over a suite of records: against the abutment stiffness",
           "The same at e = 0.6 against the backfill stiffness (the one-record chart of figure 13 is the jagged "
           "line this band replaces).",
           design_table("k (N/m)", ks, dk, nr, "{:.3g}"));

  c.figure(band_figure("fig20_suite_zeta_vs_gap",
                       fmt::format("Equivalent damping ratio against the gap, e = 0.6, {} records", nr), "gap g (mm)",
                       scaled(gaps, 1000.0), dg, false),
           "The equivalent damper over a suite of records: against the gap",
           "The same at e = 0.6 against the gap at both abutments, 0.5 to 3 in.",
           design_table("gap (mm)", scaled(gaps, 1000.0), dg, nr, "{:.1f}"));
  c.figure(band_figure("fig21_suite_zeta_vs_mass_ratio",
                       fmt::format("Equivalent damping ratio against the abutment-to-deck mass ratio, e = 0.6, {} records",
                                   nr),
                       "abutment mass / deck mass", ratios, dm, true),
           "The equivalent damper over a suite of records: against the mass ratio",
           "The same at e = 0.6 against each abutment's participating mass over the deck's.",
           design_table("mass ratio", ratios, dm, nr, "{:.3g}"));

  return {es, by_e, cal_e, de};
}

/// What model 3 gets wrong: one record's damper on the others, and the recommended ratio.
struct DamperErrors {
  core::Spread transfer;
  double worst_under = 0.0;
};

/// Figure 22: a damper carried from one record to the others, and the median ratio per e.
DamperErrors damper_errors(PaperContext& c, const Suite& su, const ByRestitution& r) {
  const auto& records = su.records;
  const std::size_t nr = records.size();
  const auto& es = r.es;
  const auto& by_e = r.by_e;
  const auto& cal_e = r.cal_e;
  const auto& de = r.de;
  // 2. Transferability: each record's damper (e = 0.6, the example's k) on every other record.
  const std::size_t e06 = 4;  // es[4] = 0.6
  std::vector<double> transfer(nr * nr, std::nan(""));
  core::for_each_index(nr * nr, c.threads(), [&](std::size_t i, int) {
    const Cal& from = cal_e[e06 * nr + i / nr];
    const std::size_t to = i % nr;
    if (!from.reached || i / nr == to) return;
    auto b = by_e[e06];
    b.left.equivalent_damping_N_s_per_m = b.right.equivalent_damping_N_s_per_m = from.c;
    transfer[i] = peak(c, b, ModelKind::kEquivalentDamper, records[to]) / cal_e[e06 * nr + to].peak2 - 1.0;
  });
  std::vector<double> errors;
  for (double x : transfer)
    if (!std::isnan(x)) errors.push_back(x), c.count(1);
  // 3. A recommended ratio per e (the median), applied to every record.
  std::string rec_table = "| e | recommended zeta (%) | model 3's peak error: median | 16 % | 84 % | largest "
                          "under-estimate | conservative |\n|---|---|---|---|---|---|---|\n";
  std::vector<double> rec_x, rec_med, rec_lo, rec_hi;
  double worst_under = 0.0;
  for (std::size_t v = 0; v < es.size(); ++v) {
    if (de.reached[v] == 0) continue;
    const double zeta = de.zeta[v].median / 100.0;
    std::vector<double> err(nr);
    core::for_each_index(nr, c.threads(), [&](std::size_t r, int) {
      auto b = by_e[v];
      b.left.equivalent_damping_ratio = b.right.equivalent_damping_ratio = zeta;
      b.damping_basis = model::DampingBasis::kDeckOnPier;
      b.left.equivalent_damping_N_s_per_m.reset(), b.right.equivalent_damping_N_s_per_m.reset();
      err[r] = peak(c, b, ModelKind::kEquivalentDamper, records[r]) / cal_e[v * nr + r].peak2 - 1.0;
    });
    c.count(static_cast<int>(nr));
    const auto s = core::spread(err);
    const double under = *std::min_element(err.begin(), err.end());
    worst_under = std::min(worst_under, under);
    const auto conservative = std::count_if(err.begin(), err.end(), [](double x) { return x >= 0.0; });
    rec_table += fmt::format("| {:.1f} | {:.2f} | {:+.1f} % | {:+.1f} % | {:+.1f} % | {:+.1f} % | {} of {} |\n", es[v],
                             100 * zeta, 100 * s.median, 100 * s.p16, 100 * s.p84, 100 * under, conservative, nr);
    rec_x.push_back(es[v]), rec_med.push_back(100 * s.median), rec_lo.push_back(100 * s.p16), rec_hi.push_back(100 * s.p84);
  }
  Figure fr;
  fr.name = "fig22_recommended_zeta_error";
  fr.title = "Model 3 with the recommended (median) ratio against model 2: peak deck displacement error";
  fr.xlabel = "coefficient of restitution e";
  fr.ylabel = "model 3's peak / model 2's - 1 (%)";
  fr.series = {{"16-84 % of the records", rec_x, rec_lo, "lines", "", "#d62728", rec_hi},
               {"median", rec_x, rec_med, "linespoints", "", "#d62728", {}}};
  const auto ts = errors.empty() ? core::Spread{} : core::spread(errors);
  const auto transfer_conservative = std::count_if(errors.begin(), errors.end(), [](double x) { return x >= 0.0; });
  c.figure(fr, "A recommended damping ratio per e, and the error it brings",
           fmt::format("At each e the median calibrated ratio, applied to every record: the error of model 3's peak "
                       "against model 2's. A damper calibrated on one record and applied to each of the others (e = "
                       "0.6, {} pairs): median error {:+.1f} %, 16-84 % from {:+.1f} to {:+.1f} %, conservative in {} "
                       "of {}.",
                       errors.size(), 100 * ts.median, 100 * ts.p16, 100 * ts.p84, transfer_conservative,
                       errors.size()),
           rec_table);

  return {ts, worst_under};
}

/// Figure 23: the Sobol indices of the impact effect; returns the factor of the largest total
/// index and that index.
std::pair<std::string, double> impact_sensitivity(PaperContext& c, const Suite& su) {
  const auto& records = su.records;
  const std::size_t nr = records.size();
  // 4. Sobol indices of the impact effect (model 2's peak over model 1's).
  const std::vector<std::string> names = {"record", "gap", "abutment stiffness", "restitution e",
                                          "abutment mass / deck mass"};
  const std::size_t base_n = c.options().suite_samples;
  const auto points = study::saltelli_design(names.size(), base_n);
  std::vector<double> effect(points.size());
  core::for_each_index(points.size(), c.threads(), [&](std::size_t j, int) {
    const auto& u = points[j];
    const std::size_t r = std::min(nr - 1, static_cast<std::size_t>(u[0] * static_cast<double>(nr)));
    auto b = bridge(c, 3e7 * std::pow(6.5e8 / 3e7, u[2]), 0.2 + 0.8 * u[3]);
    for (auto* a : {&b.left, &b.right})
      a->gap_m = 0.0127 + (0.0762 - 0.0127) * u[1], a->mass_kg = c.example().deck_mass_kg * 0.02 * std::pow(50.0, u[4]);
    effect[j] = peak(c, b, ModelKind::kClassicalImpact, records[r]) / peak(c, b, ModelKind::kGapSpring, records[r]);
  });
  c.count(static_cast<int>(2 * points.size()));
  const auto ix = study::sobol_indices(effect, names.size(), base_n, 1000);
  Figure fs_;
  fs_.name = "fig23_sensitivity";
  fs_.title = fmt::format("Sobol indices of the impact effect (model 2's peak / model 1's), N = {}", base_n);
  fs_.ylabel = "index (share of the variance)";
  fs_.box_width = 0.35;
  Series s1, st;
  s1.title = "first order", st.title = "total";
  s1.style = st.style = "boxes";
  s1.color = "#1f77b4", st.color = "#d62728";
  std::string sens_table = "| factor | range | first order [95 %] | total [95 %] |\n|---|---|---|---|\n";
  const std::vector<std::string> ranges = {fmt::format("{} records, equally likely", nr), "0.5 to 3 in", "3e7 to 6.5e8 N/m (log)",
                                           "0.2 to 1", "0.02 to 1 (log)"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& x = ix.factors[i];
    fs_.xtic_labels.push_back(names[i]);
    s1.x.push_back(i + 1 - 0.18), s1.y.push_back(x.first_order);
    st.x.push_back(i + 1 + 0.18), st.y.push_back(x.total);
    sens_table += fmt::format("| {} | {} | {:.3f} [{:.3f}, {:.3f}] | {:.3f} [{:.3f}, {:.3f}] |\n", names[i], ranges[i],
                              x.first_order, x.first_order_low, x.first_order_high, x.total, x.total_low, x.total_high);
  }
  fs_.series = {s1, st};
  std::size_t top = 0;
  for (std::size_t i = 1; i < names.size(); ++i)
    if (ix.factors[i].total > ix.factors[top].total) top = i;
  c.figure(fs_, "Which parameter the impact effect depends on",
           fmt::format("Variance-based sensitivity of model 2's peak over model 1's ({} analyses): mean {:.3f}, "
                       "standard deviation {:.3f}. The largest total index is the {}'s ({:.2f}).",
                       2 * points.size(), ix.mean, std::sqrt(ix.variance), names[top], ix.factors[top].total),
           sens_table);

  return {names[top], ix.factors[top].total};
}

/// Figure 24: unseating fragility with and without the impacts.
void unseating_fragility(PaperContext& c, const Suite& su) {
  const auto& records = su.records;
  const std::size_t nr = records.size();
  const double k0 = su.k0;
  // 5. Fragility: each record scaled to Sa(T1) from 0.2 to 2 g; unseating beyond a 4 in seat.
  const auto stripes = linspace(0.2, 2.0, 10);
  std::vector<double> away(2 * stripes.size() * nr);
  core::for_each_index(away.size(), c.threads(), [&](std::size_t i, int) {
    const ModelKind kind = i % 2 ? ModelKind::kClassicalImpact : ModelKind::kGapSpring;
    const std::size_t s = (i / 2) / nr, r = (i / 2) % nr;
    PaperRecord scaled = records[r];
    scaled.motion = motion::prepare(records[r].motion, stripes[s] / kTargetSa_g, 0.0);
    const auto res = c.analyze(bridge(c, k0, 0.6), kind, scaled, false).result;
    away[i] = std::max(res.deck_max_x_m, -res.deck_min_x_m);
  });
  c.count(static_cast<int>(away.size()));
  Figure ff;
  ff.name = "fig24_fragility_unseating";
  ff.title = fmt::format("Unseating (a {:g} in seat) with and without the impacts, {} records", kSeatWidth_m / 0.0254, nr);
  ff.xlabel = "Sa(T1), 5 % damped (g)";
  ff.ylabel = "probability of unseating";
  ff.key = "top left";
  std::string frag = "| model | median Sa(T1) (g) [95 %] | beta |\n|---|---|---|\n";
  std::vector<double> medians;
  for (int m = 0; m < 2; ++m) {
    std::vector<fragility::Stripe> st_;
    for (std::size_t s = 0; s < stripes.size(); ++s) {
      long fails = 0;
      for (std::size_t r = 0; r < nr; ++r) fails += away[2 * (s * nr + r) + m] > kSeatWidth_m;
      st_.push_back({stripes[s], static_cast<long>(nr), fails});
    }
    const char* label = m ? "model 2 (impacts)" : "model 1 (gap springs)";
    Series curve, data;
    curve.color = data.color = m ? "#d62728" : "#1f77b4";
    curve.dash = m ? "" : "2";
    data.style = "points pt 7";
    for (const auto& s : st_) data.x.push_back(s.intensity), data.y.push_back(double(s.failures) / s.count);
    try {
      const auto fit = fragility::fit_lognormal(st_, "paper");
      for (int i = 1; i <= 100; ++i) curve.x.push_back(2.1 * i / 100), curve.y.push_back(fragility::probability(fit, 2.1 * i / 100));
      curve.title = fmt::format("{}: median {:.2f} g, beta {:.2f}", label, fit.theta, fit.beta);
      const auto ci = fragility::intervals95(fit);
      frag += fmt::format("| {} | {:.3f} [{:.3f}, {:.3f}] | {:.3f} |\n", label, fit.theta, ci.median_low,
                          ci.median_high, fit.beta);
      medians.push_back(fit.theta);
    } catch (const InputError& e) {
      curve.title = fmt::format("{}: no fit", label);
      frag += fmt::format("| {} | no fit: {} | - |\n", label, e.info().expected);
    }
    ff.series.push_back(curve), ff.series.push_back(data);
  }
  c.figure(ff, "Unseating fragility: does modelling the impact change it?",
           medians.size() == 2
               ? fmt::format("An IDA over the {} records (10 stripes of Sa(T1) from 0.2 to 2 g, e = 0.6): the median intensity that "
                             "unseats the deck is {:.2f} g with the impacts modelled and {:.2f} g with gap springs "
                             "alone ({:+.0f} %).",
                             nr, medians[1], medians[0], 100 * (medians[1] / medians[0] - 1))
               : std::string("An IDA over the records: a curve could not be fitted to one of the models (table)."),
           frag);

}

}  // namespace

void study_it_asked_for(PaperContext& c) {
  const int analyses_before = c.analyses();
  Suite s;
  s.t1 = run::periods(c.example(), ModelKind::kGapSpring).deck_on_pier_s;
  s.records = suite(c, s.t1, s.stand_in);
  s.k0 = c.example().right.stiffness_N_per_m;
  const std::size_t nr = s.records.size();
  const double t1 = s.t1;
  const bool stand_in = s.stand_in;
  const auto by_e = damper_distributions(c, s);
  const auto errors = damper_errors(c, s, by_e);
  const auto [top_name, top_total] = impact_sensitivity(c, s);
  unseating_fragility(c, s);
  const auto& cal_e = by_e.cal_e;
  const auto& ts = errors.transfer;
  const double worst_under = errors.worst_under;
  const int analyses = c.analyses() - analyses_before;
  c.section({"The study the paper asked for",
             fmt::format("The example bridge (5 % pier damping, the exact integrator) over {} records{}, each scaled "
                         "so that its 5 %-damped Sa at the deck-on-pier period T1 = {:.2f} s is {:g} g: the "
                         "equivalent damper's distribution (against e, k, the gap and the mass ratio), how far one record's damper carries, a recommended "
                         "ratio with its error, the Sobol indices of the impact effect, and unseating fragility "
                         "with and without the impacts. {} analyses.",
                         nr, stand_in ? " (synthetic stand-ins: the records' folder was not found)" : " (every *.at2 "
                         "of the records' folder)", t1, kTargetSa_g, analyses),
             {"fig18_suite_zeta_vs_restitution", "fig19_suite_zeta_vs_stiffness", "fig20_suite_zeta_vs_gap",
              "fig21_suite_zeta_vs_mass_ratio", "fig22_recommended_zeta_error", "fig23_sensitivity",
              "fig24_fragility_unseating"}});
  int unreached = 0, calibrations = 0;  // (of the cases with impacts)
  for (const auto& x : cal_e)
    if (x.impact) ++calibrations, unreached += !x.reached;
  c.finding(5, fmt::format(
      "(ii and iii, over a suite) The impact effect's largest total Sobol index is the {}'s ({:.2f}; figure 23). "
      "Over {} records, {} of {} calibrations against e reach their target (the rest ask more loss than the "
      "damper can give at any c: the largest L3 falls short of L2). The median ratio is the recommended one; "
      "with it model 3's peak falls short of model 2's by up to {:.1f} % on some record, and one record's "
      "damper applied to the others errs by {:+.1f} % to {:+.1f} % (16-84 %): a design value, with that error.",
      top_name, top_total, nr, calibrations - unreached, calibrations, -100 * worst_under, 100 * ts.p16,
      100 * ts.p84));
}

}  // namespace bridgepound::report::detail
