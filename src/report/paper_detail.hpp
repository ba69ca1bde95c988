#pragma once
// `bridgepound paper`, internal: what its parts share. The study as published (figures 4 to
// 11, paper_study.cpp), the studies beyond it (paper_beyond.cpp), which bridge the paper
// analysed (paper_inverse.cpp) and the report (paper.cpp).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bridgepound/model/bridge_spec.hpp"
#include "bridgepound/motion/ground_motion.hpp"
#include "bridgepound/report/paper.hpp"
#include "bridgepound/report/plot.hpp"
#include "bridgepound/run/run.hpp"

namespace bridgepound::report::detail {

/// A record as the paper uses it, or the synthetic record that stands in for it.
struct PaperRecord {
  motion::GroundMotion motion;  ///< prepared: El Centro's first 10 s, Whittier whole
  std::string name;             ///< "El Centro 1940 (first 10 s)", or "synthetic stand-in for El Centro 1940"
  std::string source;           ///< the file, or the built-in with its seed
  bool stand_in = false;
};

/// One section of the report: a heading, a paragraph, its figures (by name) in order.
struct Section {
  std::string heading, text;
  std::vector<std::string> figures;
};

class PaperContext {
 public:
  PaperContext(const PaperOptions& options, std::filesystem::path dir);

  /// The paper's bridge: the example bridge without structural damping (the study's pier is
  /// a spring), Wilson theta = 1.4 at dt = 0.005 s (the study's method).
  model::BridgeSpec study_bridge(double k_abutment, double e) const;
  /// The same with the exact integrator (converged), for everything beyond the study and for
  /// the study's distance from the exact solution.
  model::BridgeSpec exact_bridge(double k_abutment, double e) const;
  const model::BridgeSpec& example() const { return example_; }

  run::Analysis analyze(const model::BridgeSpec& b, model::ModelKind kind, const PaperRecord& r, bool history);
  void count(int analyses) { analyses_ += analyses; }

  /// Draws (or writes the data and script of) a figure and files it for the report.
  void figure(const Figure& f, const std::string& caption, const std::string& sentence, const std::string& table);
  void section(Section s) { sections_.push_back(std::move(s)); }
  /// A sentence on one of the paper's conclusions; the report lists them in `order`.
  void finding(int order, const std::string& text) { findings_.emplace_back(order, text); }

  const PaperRecord& el_centro() const { return el_centro_; }
  const PaperRecord& whittier() const { return whittier_; }
  const std::filesystem::path& dir() const { return dir_; }
  /// The records' folder (--motions; may be empty or missing).
  const std::filesystem::path& motions_dir() const { return options_.motions_dir; }
  const PaperOptions& options() const { return options_; }
  int threads() const { return threads_; }
  int analyses() const { return analyses_; }

  PaperResult result() const;
  void write_report(double seconds) const;

 private:
  PaperOptions options_;
  std::filesystem::path dir_;
  model::BridgeSpec example_;
  PaperRecord el_centro_, whittier_;
  bool pngs_ = false;
  int threads_ = 1;
  int analyses_ = 0;
  std::vector<PaperFigure> figures_;
  std::map<std::string, std::string> tables_;
  std::vector<Section> sections_;
  std::vector<std::pair<int, std::string>> findings_;
};

/// Figures 4 to 11 as published, each beside what the paper shows, with the e = 1 control,
/// the paper's assumed dampers and the calibrated one, and each figure's distance from the
/// exact solution.
void study_as_published(PaperContext& c);
/// The parametric studies the paper's conclusions ask for, with the exact integrator.
void beyond_the_study(PaperContext& c);
/// The study the paper asked for (paper_suite.cpp): the example bridge over a suite of
/// records at one Sa(T1): the damper's distribution and limits, Sobol indices, fragility.
void study_it_asked_for(PaperContext& c);
/// Which parameter sets calibrate near the paper's 3 % and 6 %, and how fragile that is.
void which_bridge(PaperContext& c);
/// The source study's question asked of a bridge of two frames (paper_frames.cpp): how
/// much the impact changes the response, with yielding bents and with linear ones.
void several_frames(PaperContext& c);

// ---- small helpers --------------------------------------------------------------------

std::vector<double> deck_x(const run::Analysis& a);
/// Running envelope of |x| with a sign: the largest |x| up to each time.
std::vector<double> envelope(const std::vector<double>& x, double sign);
std::vector<double> logspace(double a, double b, int n);
std::vector<double> linspace(double a, double b, int n);
std::vector<double> scaled(std::vector<double> v, double f);
/// The relative difference |a - b| / |b| (0 where both are 0).
double rel(double a, double b);

}  // namespace bridgepound::report::detail
