#pragma once
/// Figures as PNG through gnuplot. Each figure is written with the data and the plot script
/// that drew it beside it (NAME.dat, NAME.gp, NAME.png), so a user can restyle it by editing
/// NAME.gp and running `gnuplot NAME.gp` in that folder.

#include <filesystem>
#include <string>
#include <vector>

namespace bridgepound::report {

/// One curve: x and y of equal length.
struct Series {
  std::string title;                ///< legend entry
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines";      ///< gnuplot style: "lines", "linespoints", "points"
  std::string dash;                 ///< optional gnuplot dashtype, e.g. "2" or "(10,5)"
  std::string color;                ///< optional, e.g. "#1f77b4"; empty: gnuplot's next colour
  /// Optional: a band between y and y2 (as long as x), drawn filled and pale in `color`
  /// (a 16-84 % band); `style` is then unused.
  std::vector<double> y2;
};

struct Figure {
  std::string name;                 ///< file stem, e.g. "fig04_displacement_soft"
  std::string title;
  std::string xlabel;               ///< with units, e.g. "time t (s)"
  std::string ylabel;
  bool logx = false;
  bool logy = false;
  std::string key = "top right";    ///< gnuplot legend position
  int width_px = 960;
  int height_px = 560;
  std::vector<Series> series;
  /// Optional: a bar chart's categories, labelling x = 1, 2, ... (the x axis then shows
  /// these instead of numbers), and the width of its bars (a Series style "boxes").
  std::vector<std::string> xtic_labels;
  double box_width = 0.0;
};

/// `text` shown as written in a title, label or key: gnuplot's enhanced text would take an
/// underscore for a subscript (and ^ for a superscript).
std::string literal(const std::string& text);

/// True where a `gnuplot` with the pngcairo terminal can be run.
bool gnuplot_available();

/// Writes NAME.dat and NAME.gp into `dir` and runs gnuplot there to make NAME.png.
/// Returns the PNG's path. Throws std::runtime_error when gnuplot is missing or fails
/// (the .dat and .gp are left, so the figure can still be drawn by hand).
std::filesystem::path plot(const Figure& figure, const std::filesystem::path& dir);

/// Writes NAME.dat and NAME.gp only (no gnuplot run).
void write_plot_files(const Figure& figure, const std::filesystem::path& dir);

}  // namespace bridgepound::report
