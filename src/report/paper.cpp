#include "bridgepound/report/paper.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "bridgepound/core/input_file.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "../core/parallel.hpp"
#include "paper_detail.hpp"

namespace bridgepound::report {

namespace fs = std::filesystem;

namespace detail {

namespace {

/// The paper's record from `dir`, or the synthetic record standing in for it under its own
/// seed (two stand-ins are two different records).
PaperRecord paper_record(const fs::path& dir, const char* file, const char* name, const char* seed,
                         double duration_s) {
  PaperRecord r;
  motion::MotionRequest q;
  const fs::path path = dir.empty() ? fs::path() : dir / file;
  std::error_code ec;
  r.stand_in = path.empty() || !fs::is_regular_file(path, ec);
  q.source = r.stand_in ? std::string("builtin:synthetic") + seed : path.string();
  const auto raw = motion::read_motion(q);
  r.source = raw.source;
  r.motion = motion::prepare(raw, 1.0, r.stand_in ? 0.0 : duration_s);
  r.name = r.stand_in ? std::string("synthetic stand-in for ") + name : std::string(name);
  if (!r.stand_in && duration_s > 0.0) r.name += fmt::format(" (first {:g} s)", duration_s);
  return r;
}

}  // namespace

PaperContext::PaperContext(const PaperOptions& o, fs::path dir) : options_(o), dir_(std::move(dir)) {
  example_ = io::parse_bridge(example_bridge_toml(), "examples/two-span-overcrossing.toml");
  example_.motion_duration_s = 0.0;  // each record is prepared here
  el_centro_ = paper_record(o.motions_dir, "elcentro-1940-ns-peer-i-elc180.at2", "El Centro 1940", "", 10.0);
  // The seed of the Whittier stand-in: the Whittier Narrows earthquake, 1987-10-01.
  whittier_ = paper_record(o.motions_dir, "whittier-1987-bell-gardens-jaboneria-207.at2", "Whittier 1987",
                           "?seed=19871001", 0.0);
  pngs_ = o.figures && gnuplot_available();
  threads_ = core::thread_count(o.jobs, 1000);
}

model::BridgeSpec PaperContext::study_bridge(double k, double e) const {
  model::BridgeSpec b = example_;
  b.pier_damping_ratio.reset();
  b.pier_damping_N_s_per_m = 0.0;
  for (auto* a : {&b.left, &b.right}) {
    a->stiffness_N_per_m = a->tension_stiffness_N_per_m = k;
    a->restitution = e;
  }
  b.analysis.integrator = model::IntegratorKind::kWilsonTheta;
  b.analysis.theta = 1.4;
  b.analysis.dt_s = 0.005;
  return b;
}

model::BridgeSpec PaperContext::exact_bridge(double k, double e) const {
  model::BridgeSpec b = study_bridge(k, e);
  b.analysis.integrator = model::IntegratorKind::kExact;
  return b;
}

run::Analysis PaperContext::analyze(const model::BridgeSpec& b, model::ModelKind kind, const PaperRecord& r,
                                    bool history) {
  return run::analyze(b, kind, r.motion, history);
}

void PaperContext::figure(const Figure& f, const std::string& caption, const std::string& sentence,
                          const std::string& table) {
  if (pngs_) plot(f, dir_);
  else write_plot_files(f, dir_);
  figures_.push_back({f.name, caption, sentence});
  tables_[f.name] = table;
}

PaperResult PaperContext::result() const {
  PaperResult r;
  r.figures = figures_;
  r.el_centro_source = el_centro_.stand_in ? el_centro_.source + " (El Centro record not found)" : el_centro_.source;
  r.whittier_source = whittier_.stand_in ? whittier_.source + " (Whittier record not found)" : whittier_.source;
  r.pngs = pngs_;
  r.analyses = analyses_;
  return r;
}

void PaperContext::write_report(double seconds) const {
  const auto& b = example_;
  std::string md = "# The source study, reproduced\n\n";
  md += "Maragakis, Douglas and Vrontinos, *Classical formulation of the impact between bridge deck and "
        "abutments during strong earthquakes* (about 1991): its figures 4 to 11 one to one, its conclusions "
        "tested, the parametric studies they ask for, and which bridge the paper may have analysed, computed "
        "by bridgepound.\n\n";
  md += "## The reproduction\n\n";
  md += fmt::format(
      "- **Bridge**: the example bridge (examples/two-span-overcrossing.toml; illustrative values, the study's "
      "own are unpublished): deck {:.3g} kg on a pier of {:.3g} N/m (T = {:.3f} s), abutment springs {:.3g} N/m "
      "(soft) or 5.25e8 N/m (stiff) behind {:g} mm gaps, abutment masses {:.3g} kg (model 2).\n",
      b.deck_mass_kg, b.pier_stiffness_N_per_m, 2 * 3.141592653589793 * std::sqrt(b.deck_mass_kg / b.pier_stiffness_N_per_m),
      b.right.stiffness_N_per_m, 1000 * b.right.gap_m, b.right.mass_kg.value_or(0.0));
  md += "- **Damping**: none in the structure, as in the paper, whose pier is \"a translational spring\" and whose "
        "only damper is model 3's. The example bridge's 5 % pier damping is shown beside it where it changes a "
        "conclusion (figures 8 to 11 and the damping-ratio charts).\n";
  md += "- **Integrator**: figures 4 to 11 with the study's method, Wilson theta = 1.4 at dt = 0.005 s, each with "
        "its distance from the exact solution (the same analyses with the exact integrator: peak and rms "
        "difference of the deck displacement); every chart beyond the study with the exact integrator.\n";
  md += fmt::format("- **Records**: {} ({}); {} ({}).\n", el_centro_.name, core::one_line(el_centro_.source),
                    whittier_.name, core::one_line(whittier_.source));
  if (el_centro_.stand_in || whittier_.stand_in)
    md += "\n**A real record was not found: the built-in synthetic record stands in for it, under a seed of its "
          "own for each, and every title says so. These figures show the method, not the study's records.** "
          "Give the folder of the records with --motions.\n\n";
  md += "- **Figures 8 to 11**: the paper's captions and its text disagree on which show the deck energy and "
        "which the displacement; this report follows the order energy, then displacement: figure 8 the deck "
        "energy and figure 9 the displacement at e = 0.7, figures 10 and 11 the same at e = 0.4.\n";
  md += fmt::format("- **Cost**: {} analyses (calibrations' runs included) in {:.1f} s on {} thread(s).\n\n",
                    analyses_, seconds, threads_);
  if (!findings_.empty()) {
    md += "## The study's conclusions, tested\n\n";
    auto sorted = findings_;
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& f : sorted) md += "- " + f.second + "\n";
    md += "\n";
  }
  for (const auto& s : sections_) {
    if (!s.heading.empty()) md += "## " + s.heading + "\n\n";
    if (!s.text.empty()) md += s.text + "\n\n";
    for (const auto& name : s.figures) {
      const auto it = std::find_if(figures_.begin(), figures_.end(), [&](const PaperFigure& f) { return f.name == name; });
      if (it == figures_.end()) continue;
      md += "### " + it->caption + "\n\n";
      if (pngs_) md += "![" + it->caption + "](" + it->name + ".png)\n\n";
      else md += "(PNG not drawn: gnuplot is not installed; run `gnuplot " + it->name + ".gp` here.)\n\n";
      md += it->sentence + "\n\n";
      if (const std::string& t = tables_.at(it->name); !t.empty()) md += t + "\n";
      md += "Data: `" + it->name + ".dat`, plot script: `" + it->name + ".gp`.\n\n";
    }
  }
  io::write_text(dir_ / "report.md", md);
}

// ---- helpers ----------------------------------------------------------------------------

std::vector<double> deck_x(const run::Analysis& a) {
  const auto& h = a.result.history;
  std::vector<double> x(h.t_s.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = h.x_m[i * h.dof + a.model.deck];
  return x;
}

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

double rel(double a, double b) { return b != 0.0 ? std::abs(a - b) / std::abs(b) : (a == 0.0 ? 0.0 : 1.0); }

}  // namespace detail

fs::path default_motions_dir() {
  for (const fs::path& p : {fs::path("../shared/data/ground-motions"), fs::path(BRIDGEPOUND_DEFAULT_MOTIONS)}) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) return p.lexically_normal();
  }
  return {};
}

PaperResult run_paper(const PaperOptions& options, const fs::path& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  detail::PaperContext c(options, dir);
  detail::study_as_published(c);
  detail::beyond_the_study(c);
  detail::several_frames(c);
  if (options.suite_study) detail::study_it_asked_for(c);
  if (options.inverse_study) detail::which_bridge(c);
  c.write_report(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return c.result();
}

}  // namespace bridgepound::report
