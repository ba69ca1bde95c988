#pragma once
/// `bridgepound paper`: the source study end to end with the example bridge, its figures 4
/// to 11 and the studies its conclusions ask for, as PNG figures (with their data and plot
/// scripts) and a report.md that shows each with a sentence and the numbers behind it.

#include <filesystem>
#include <string>
#include <vector>

namespace bridgepound::report {

struct PaperOptions {
  /// Folder with the El Centro 1940 (I-ELC180) and Whittier 1987 (Bell Gardens 207) AT2
  /// files; empty or missing files: builtin:synthetic stands in, and the report says so.
  std::filesystem::path motions_dir;
  bool figures = true;  ///< false: data, scripts and report only (no gnuplot)
  int jobs = 0;         ///< threads (0: every core); the report does not depend on them
  /// The inverse study (which bridge calibrates near the paper's 3 % and 6 %); false leaves
  /// it out (quicker, for tests of the other parts).
  bool inverse_study = true;
  /// The study the paper asked for (a suite of records): false leaves it out (tests); and the
  /// base sample of its Sobol indices (N (k + 2) = 7 N points, two models each).
  bool suite_study = true;
  std::size_t suite_samples = 4096;
};

struct PaperFigure {
  std::string name;      ///< file stem in the output folder
  std::string caption;
  std::string sentence;  ///< what it shows, from the numbers
};

struct PaperResult {
  std::vector<PaperFigure> figures;
  std::string el_centro_source, whittier_source;
  bool pngs = false;     ///< whether gnuplot drew the PNGs
  int analyses = 0;      ///< model runs, calibrations' included
};

/// Where the real records are by default: ../shared/data/ground-motions from the current
/// folder, else beside the source tree bridgepound was built from; empty if neither exists.
std::filesystem::path default_motions_dir();

/// The example bridge of examples/two-span-overcrossing.toml (embedded at build time).
const char* example_bridge_toml();
/// examples/two-frame-bridge.toml, compiled in (the report's section on several frames).
const char* two_frame_bridge_toml();

/// Runs the whole study into `dir` (which must exist): figures, data, report.md.
PaperResult run_paper(const PaperOptions& options, const std::filesystem::path& dir);

}  // namespace bridgepound::report
