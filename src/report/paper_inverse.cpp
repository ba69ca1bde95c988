// Which bridge did the paper analyse? Its properties are unpublished; its figures 8 to 11
// give a damping ratio "of about 3 %" at e = 0.7 and "about 6 %" at e = 0.4 on the
// deck-and-pier basis. Over a grid of the unpublished properties, the sets whose calibrated
// ratios come near those, how many there are and how fragile they are.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bridgepound/calibrate/calibrate.hpp"
#include "../core/parallel.hpp"
#include "paper_detail.hpp"

namespace bridgepound::report::detail {

namespace {

struct Set {
  double mass_ratio = 0.0, k = 0.0, gap = 0.0, pier_zeta = 0.0;
  double z07 = 0.0, z04 = 0.0;  ///< calibrated zeta, deck-and-pier basis
  bool reached07 = false, reached04 = false;
};

model::BridgeSpec bridge_of(const PaperContext& c, const Set& s, double e, double gap) {
  auto b = c.exact_bridge(s.k, e);
  for (auto* a : {&b.left, &b.right}) a->mass_kg = s.mass_ratio * b.deck_mass_kg, a->gap_m = gap;
  if (s.pier_zeta > 0.0) b.pier_damping_N_s_per_m.reset(), b.pier_damping_ratio = s.pier_zeta;
  return b;
}

/// The paper's "about 3 %" and "about 6 %", read as within a third of each.
bool near(double z, double target) { return std::abs(z - target) <= target / 3.0; }

}  // namespace

void which_bridge(PaperContext& c) {
  std::vector<Set> sets;
  for (double mr : {0.05, 0.1, 0.25, 0.5})
    for (double k : {5e7, 1.5e8, 5.25e8, 1e9})
      for (double g : {0.005, 0.0125, 0.025, 0.05})
        for (double pz : {0.0, 0.02, 0.05}) sets.push_back({mr, k, g, pz});
  calibrate::Settings settings;
  settings.jobs = 1;
  settings.step_check = false;  // (exact)
  std::vector<int> runs(2 * sets.size());
  core::for_each_index(2 * sets.size(), c.threads(), [&](std::size_t i, int) {
    Set& s = sets[i / 2];
    const double e = i % 2 == 0 ? 0.7 : 0.4;
    const auto r = calibrate::calibrate(bridge_of(c, s, e, s.gap), c.el_centro().motion, settings);
    (i % 2 == 0 ? s.z07 : s.z04) = r.zeta_deck_on_pier;
    (i % 2 == 0 ? s.reached07 : s.reached04) = r.reached;
    runs[i] = 2 + r.model3_runs;
  });
  for (int n : runs) c.count(n);

  std::vector<const Set*> matches;
  int reached = 0;
  for (const auto& s : sets) {
    reached += s.reached07 && s.reached04;
    if (s.reached07 && s.reached04 && near(s.z07, 0.03) && near(s.z04, 0.06)) matches.push_back(&s);
  }
  // Fragility: the same bridges with the gap 5 mm narrower and wider, at e = 0.4.
  const std::size_t shown = std::min<std::size_t>(matches.size(), 12);
  std::vector<double> lo(shown), hi(shown);
  std::vector<int> more(2 * shown);
  core::for_each_index(2 * shown, c.threads(), [&](std::size_t i, int) {
    const Set& s = *matches[i / 2];
    const double g = std::max(0.0, s.gap + (i % 2 == 0 ? -0.005 : 0.005));
    const auto r = calibrate::calibrate(bridge_of(c, s, 0.4, g), c.el_centro().motion, settings);
    (i % 2 == 0 ? lo : hi)[i / 2] = r.reached ? r.zeta_deck_on_pier : std::nan("");
    more[i] = 2 + r.model3_runs;
  });
  for (int n : more) c.count(n);

  std::string table =
      "| abutment mass / deck mass | abutment stiffness (N/m) | gap (mm) | pier damping | zeta, e = 0.7 | zeta, e = 0.4 | "
      "zeta, e = 0.4, gap - 5 mm | zeta, e = 0.4, gap + 5 mm |\n|---|---|---|---|---|---|---|---|\n";
  double worst = 1.0;
  for (std::size_t i = 0; i < shown; ++i) {
    const Set& s = *matches[i];
    auto z = [](double v) { return std::isfinite(v) ? fmt::format("{:.2f} %", 100 * v) : std::string("not reached"); };
    table += fmt::format("| {:g} | {:.3g} | {:g} | {:g} % | {:.2f} % | {:.2f} % | {} | {} |\n", s.mass_ratio, s.k,
                         1000 * s.gap, 100 * s.pier_zeta, 100 * s.z07, 100 * s.z04, z(lo[i]), z(hi[i]));
    for (double v : {lo[i], hi[i]})
      worst = std::isfinite(v) ? std::max(worst, std::max(v / s.z04, s.z04 / v)) : std::numeric_limits<double>::infinity();
  }
  Figure f;
  f.name = "fig16_which_bridge";
  f.title = fmt::format("Calibrated zeta at e = 0.7 and 0.4 over {} parameter sets, {}", sets.size(), c.el_centro().name);
  f.xlabel = "zeta at e = 0.7, deck and pier basis (%)";
  f.ylabel = "zeta at e = 0.4 (%)";
  f.logx = f.logy = true;
  f.key = "bottom right";
  std::vector<double> x, y, mx, my;
  for (const auto& s : sets)
    if (s.reached07 && s.reached04 && s.z07 > 0.0 && s.z04 > 0.0) x.push_back(100 * s.z07), y.push_back(100 * s.z04);
  for (const auto* s : matches) mx.push_back(100 * s->z07), my.push_back(100 * s->z04);
  f.series = {{"parameter sets (both reached)", x, y, "points", "", "#999999", {}},
              {"near the paper's (within a third of each)", mx, my, "points", "", "#d55e00", {}},
              {"the paper: 3 % and 6 %", {3.0}, {6.0}, "points", "", "#000000", {}}};
  const std::string sentence = fmt::format(
      "Over {} sets of abutment mass (0.05 to 0.5 of the deck's), abutment stiffness (5e7 to 1e9 N/m), gap (5 to 50 "
      "mm) and pier damping (0, 2 %, 5 %), {} calibrate at both e; {} within a third of the paper's 3 % and 6 % "
      "at once. {}",
      sets.size(), reached, matches.size() == 1 ? std::string("one comes") : fmt::format("{} come", matches.size()),
      matches.empty()
          ? std::string("None does: the paper's ratios are not those of a bridge of this kind under this record.")
          : fmt::format("{} no fingerprint of the bridge: moving the gap by 5 mm {}, so zeta is a property of the "
                        "bridge, the record and the impact sequence together, not of the bridge alone.",
                        matches.size() == 1 ? "It is" : "They are",
                        std::isfinite(worst) ? fmt::format("moves zeta(0.4) by up to a factor {:.2g}", worst)
                                             : std::string("makes a calibration at e = 0.4 unreachable")));
  c.figure(f, "Which bridge did the paper analyse?", sentence, matches.empty() ? std::string() : table);
  c.section({"Which bridge did the paper analyse?",
             "The paper's bridge properties are unpublished; its figures 8 to 11 give about 3 % at e = 0.7 and about "
             "6 % at e = 0.4 on the deck-and-pier basis. A grid of the unknowns, each calibrated with the exact "
             "integrator under the paper's record for those figures.",
             {"fig16_which_bridge"}});
}

}  // namespace bridgepound::report::detail
