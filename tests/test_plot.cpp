// Figures through gnuplot: the .dat and .gp beside each PNG, and the PNG itself where
// gnuplot is installed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bridgepound/report/plot.hpp"

namespace {

namespace fs = std::filesystem;
namespace rp = bridgepound::report;

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

struct Block {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
};

/// Reads a .dat file back the way the tests expect it: "# title" opening each block,
/// "x y" rows, and exactly two blank lines between blocks.
std::vector<Block> parse_dat(const std::string& text) {
  std::vector<Block> blocks;
  std::istringstream in(text);
  std::string line;
  int blanks = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      ++blanks;
      continue;
    }
    if (line.rfind("# ", 0) == 0) {
      if (!blocks.empty()) {
        EXPECT_EQ(blanks, 2) << "before block \"" << line << "\"";
      }
      blocks.push_back({line.substr(2), {}, {}});
    } else {
      EXPECT_EQ(blanks, 0) << "blank line inside a block before \"" << line << "\"";
      EXPECT_FALSE(blocks.empty()) << "data before the first title: " << line;
      if (blocks.empty()) return blocks;
      std::istringstream row(line);
      std::string xs, ys, rest;
      row >> xs >> ys;
      EXPECT_FALSE(ys.empty()) << "row with one column: " << line;
      EXPECT_FALSE(row >> rest) << "row with more than two columns: " << line;
      blocks.back().x.push_back(std::strtod(xs.c_str(), nullptr));
      blocks.back().y.push_back(std::strtod(ys.c_str(), nullptr));
    }
    blanks = 0;
  }
  EXPECT_EQ(blanks, 0) << "trailing blank lines";
  return blocks;
}

rp::Series series(std::string title, std::vector<double> x, std::vector<double> y,
                  std::string style = "lines", std::string dash = "") {
  rp::Series s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = std::move(style);
  s.dash = std::move(dash);
  return s;
}

bool same_number(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

rp::Figure sample_figure(const std::string& name) {
  rp::Figure f;
  f.name = name;
  f.title = "Deck displacement, soft abutments";
  f.xlabel = "time t (s)";
  f.ylabel = "displacement u (m)";
  const int n = 400;
  rp::Series a = series("deck", {}, {});
  rp::Series b = series("left abutment", {}, {}, "lines", "2");
  rp::Series c = series("gap closed", {}, {}, "points");
  for (int i = 0; i <= n; ++i) {
    const double t = 10.0 * i / n;
    a.x.push_back(t);
    a.y.push_back(0.08 * std::exp(-0.15 * t) * std::sin(2.0 * std::numbers::pi * 0.9 * t));
    b.x.push_back(t);
    b.y.push_back(-0.03 * std::exp(-0.1 * t) * std::sin(2.0 * std::numbers::pi * 1.7 * t + 0.4));
    if (i % 40 == 20) {
      c.x.push_back(t);
      c.y.push_back(0.025);
    }
  }
  f.series = {a, b, c};
  return f;
}

class Plot : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    for (int i = 0; i < 1000; ++i) {
      dir_ = fs::path("/tmp") / ("bridgepound-plot-" + std::string(info->name()) + "-" +
                                 std::to_string(::getpid()) + "-" + std::to_string(i));
      std::error_code ec;
      if (fs::create_directory(dir_, ec)) return;
    }
    FAIL() << "cannot create a temporary folder under /tmp";
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

bool has_png_signature(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<char, 8> head{};
  if (!in.read(head.data(), head.size())) return false;
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (static_cast<unsigned char>(head[i]) != kPngSignature[i]) return false;
  }
  return true;
}

TEST_F(Plot, DatRoundTripsAtFullPrecision) {
  rp::Figure f;
  f.name = "roundtrip";
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f.series.push_back(series("first", {0.0, 0.1, 1.0 / 3.0, std::numbers::pi, -2.5e17},
                            {1e-300, -0.0, 2.0 / 3.0, std::nextafter(1.0, 2.0), 4.9e-324}));
  f.series.push_back(series("second one", {1.0, 2.0, 3.0, 4.0}, {nan, inf, -inf, 123456789.123456789}));
  f.series.push_back(series("empty", {}, {}));
  f.series.push_back(series("last", {7.0}, {8.0}));
  rp::write_plot_files(f, dir_);

  const std::string text = read_text(dir_ / "roundtrip.dat");
  const auto blocks = parse_dat(text);
  ASSERT_EQ(blocks.size(), 4u) << text;
  EXPECT_EQ(blocks[0].title, "first");
  EXPECT_EQ(blocks[1].title, "second one");
  EXPECT_EQ(blocks[2].title, "empty");
  EXPECT_EQ(blocks[3].title, "last");
  for (std::size_t b : {0u, 1u, 3u}) {
    const rp::Series& s = f.series[b];
    ASSERT_EQ(blocks[b].x.size(), s.x.size()) << "block " << b;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double want_x = std::isfinite(s.x[k]) ? s.x[k] : nan;
      const double want_y = std::isfinite(s.y[k]) ? s.y[k] : nan;
      EXPECT_TRUE(same_number(blocks[b].x[k], want_x)) << b << "," << k << ": " << blocks[b].x[k];
      EXPECT_TRUE(same_number(blocks[b].y[k], want_y)) << b << "," << k << ": " << blocks[b].y[k];
    }
  }
  // Non-finite values are written as NaN, which gnuplot skips.
  EXPECT_EQ(count_of(text, "NaN"), 3u + 2u) << text;  // three in "second one", a placeholder
  EXPECT_EQ(count_of(text, "inf"), 0u) << text;
  // An empty series keeps its block (and so every later index) with one undefined point.
  ASSERT_EQ(blocks[2].x.size(), 1u);
  EXPECT_TRUE(std::isnan(blocks[2].x[0]) && std::isnan(blocks[2].y[0]));
}

TEST_F(Plot, ScriptHasLabelsAndOnePlotEntryPerSeries) {
  rp::Figure f = sample_figure("fig_labels");
  f.key = "bottom left";
  f.width_px = 800;
  f.height_px = 500;
  rp::write_plot_files(f, dir_);
  ASSERT_TRUE(fs::exists(dir_ / "fig_labels.dat"));
  const std::string gp = read_text(dir_ / "fig_labels.gp");

  EXPECT_NE(gp.find("set terminal pngcairo size 800,500 enhanced font \"Sans,11\"\n"),
            std::string::npos) << gp;
  EXPECT_NE(gp.find("set output \"fig_labels.png\"\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set title \"Deck displacement, soft abutments\"\n"), std::string::npos);
  EXPECT_NE(gp.find("set xlabel \"time t (s)\"\n"), std::string::npos);
  EXPECT_NE(gp.find("set ylabel \"displacement u (m)\"\n"), std::string::npos);
  EXPECT_NE(gp.find("set grid\n"), std::string::npos);
  EXPECT_NE(gp.find("set key bottom left box opaque\n"), std::string::npos);
  EXPECT_NE(gp.find("set offsets 0, 0, graph 0.05, graph 0.05\n"), std::string::npos);
  EXPECT_EQ(gp.find("logscale"), std::string::npos);

  // Only relative names, so the script runs from inside the folder.
  EXPECT_EQ(gp.find(dir_.string()), std::string::npos) << gp;
  EXPECT_EQ(count_of(gp, "\nplot "), 1u) << gp;
  EXPECT_EQ(count_of(gp, "\"fig_labels.dat\" index "), 3u) << gp;
  EXPECT_NE(gp.find("\"fig_labels.dat\" index 0 using 1:2 with lines lw 2 title \"deck\""),
            std::string::npos) << gp;
  EXPECT_NE(gp.find("\"fig_labels.dat\" index 1 using 1:2 with lines lw 2 dt 2 title "
                    "\"left abutment\""),
            std::string::npos) << gp;
  EXPECT_NE(gp.find("\"fig_labels.dat\" index 2 using 1:2 with points lw 2 title \"gap closed\""),
            std::string::npos) << gp;
  EXPECT_EQ(count_of(gp, " dt "), 1u) << gp;
}

TEST_F(Plot, LogScaleLines) {
  rp::Figure f;
  f.name = "spectrum";
  f.title = "Response spectrum";
  f.xlabel = "period T (s)";
  f.ylabel = "S_a (g)";
  f.logx = true;
  f.logy = true;
  f.series.push_back(series("5 %", {0.01, 0.1, 1.0, 10.0}, {0.3, 0.9, 0.5, 0.02}));
  rp::write_plot_files(f, dir_);
  const std::string gp = read_text(dir_ / "spectrum.gp");
  EXPECT_NE(gp.find("set logscale x\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set logscale y\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set format x \"%g\"\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set format y \"%g\"\n"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("set offsets"), std::string::npos) << "no margin on a log y axis\n" << gp;

  f.logy = false;
  rp::write_plot_files(f, dir_);
  const std::string gp2 = read_text(dir_ / "spectrum.gp");
  EXPECT_NE(gp2.find("set logscale x\n"), std::string::npos) << gp2;
  EXPECT_EQ(gp2.find("set logscale y"), std::string::npos) << gp2;
  EXPECT_NE(gp2.find("set offsets 0, 0, graph 0.05, graph 0.05\n"), std::string::npos) << gp2;
}

TEST_F(Plot, EscapesQuotesAndBackslashes) {
  rp::Figure f;
  f.name = "escape";
  f.title = R"(the "soft" case \ C:\path)";
  f.xlabel = "x \"quoted\"";
  f.ylabel = "two\nlines";
  f.series.push_back(series(R"(say "hi")", {0.0, 1.0}, {1.0, 2.0}));
  rp::write_plot_files(f, dir_);
  const std::string gp = read_text(dir_ / "escape.gp");
  EXPECT_NE(gp.find(R"(set title "the \"soft\" case \\ C:\\path")" "\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find(R"(set xlabel "x \"quoted\"")" "\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find(R"(set ylabel "two\nlines")" "\n"), std::string::npos) << gp;
  EXPECT_NE(gp.find(R"(title "say \"hi\"")"), std::string::npos) << gp;
  // The .dat comment stays one line.
  const auto blocks = parse_dat(read_text(dir_ / "escape.dat"));
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0].title, R"(say "hi")");
}

TEST_F(Plot, InvalidInputThrows) {
  rp::Figure f;
  f.name = "bad";
  EXPECT_THROW(rp::write_plot_files(f, dir_), std::invalid_argument) << "no series";
  EXPECT_THROW(rp::plot(f, dir_), std::invalid_argument) << "no series";

  f.series.push_back(series("ok", {0.0, 1.0}, {0.0, 1.0}));
  f.series.push_back(series("short", {0.0, 1.0, 2.0}, {0.0, 1.0}));
  EXPECT_THROW(rp::write_plot_files(f, dir_), std::invalid_argument) << "x and y differ";
  EXPECT_THROW(rp::plot(f, dir_), std::invalid_argument) << "x and y differ";

  f.series.pop_back();
  rp::Figure g = f;
  g.name = "";
  EXPECT_THROW(rp::write_plot_files(g, dir_), std::invalid_argument) << "no name";
  g.name = "sub/dir";
  EXPECT_THROW(rp::write_plot_files(g, dir_), std::invalid_argument) << "name with a slash";
  g = f;
  g.width_px = 0;
  EXPECT_THROW(rp::write_plot_files(g, dir_), std::invalid_argument) << "zero width";
  g = f;
  g.key = "top right\nsystem \"rm -rf x\"";
  EXPECT_THROW(rp::write_plot_files(g, dir_), std::invalid_argument) << "key with a newline";
  g = f;
  g.series[0].style = "lines; system \"true\"";
  EXPECT_THROW(rp::write_plot_files(g, dir_), std::invalid_argument) << "style with ';'";

  // Nothing was written for any rejected figure.
  EXPECT_TRUE(fs::is_empty(dir_));
  EXPECT_NO_THROW(rp::write_plot_files(f, dir_));
}

TEST_F(Plot, GnuplotAvailableIsStable) {
  EXPECT_EQ(rp::gnuplot_available(), rp::gnuplot_available());
}

TEST_F(Plot, WritesPngAndOverwritesCleanly) {
  if (!rp::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  rp::Figure f = sample_figure("fig04_displacement_soft");
  const fs::path png = rp::plot(f, dir_);
  EXPECT_EQ(png, dir_ / "fig04_displacement_soft.png");
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_TRUE(has_png_signature(png));

  // Again with other data and size: the same three files, the PNG replaced.
  f.width_px = 640;
  f.height_px = 400;
  f.series.pop_back();
  const fs::path again = rp::plot(f, dir_);
  EXPECT_EQ(again, png);
  EXPECT_TRUE(has_png_signature(png));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"fig04_displacement_soft.dat",
                                             "fig04_displacement_soft.gp",
                                             "fig04_displacement_soft.png"}));
  EXPECT_EQ(count_of(read_text(dir_ / "fig04_displacement_soft.gp"), ".dat\" index "), 2u);
  // PNG width and height are big-endian at bytes 16..23 (the IHDR chunk).
  const std::string bytes = read_text(png);
  ASSERT_GT(bytes.size(), 24u);
  auto be32 = [&bytes](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  EXPECT_EQ(be32(16), 640u);
  EXPECT_EQ(be32(20), 400u);
}

TEST_F(Plot, RunsInAFolderWithAwkwardName) {
  if (!rp::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path sub = dir_ / "with space 'and' \"quotes\" $HOME";
  rp::Figure f;
  f.name = "awkward";
  f.title = "log-log, with a gap";
  f.xlabel = "period T (s)";
  f.ylabel = "spectral acceleration (m/s^2)";
  f.logx = true;
  f.logy = true;
  f.series.push_back(series("a", {0.05, 0.1, 0.5, 1.0, 3.0}, {2.0, 6.0, 9.0, 4.0, 0.5}));
  f.series.push_back(series("empty", {}, {}));
  f.series.push_back(series("with NaN", {0.05, 0.5, 3.0}, {1.0, std::nan(""), 0.2}, "linespoints", "(10,5)"));
  const fs::path png = rp::plot(f, sub);  // the folder is created
  EXPECT_EQ(png, sub / "awkward.png");
  EXPECT_TRUE(has_png_signature(png));
}

TEST_F(Plot, GnuplotFailureNamesTheScript) {
  if (!rp::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  rp::Figure f;
  f.name = "broken";
  f.series.push_back(series("a", {0.0, 1.0}, {0.0, 1.0}, "no_such_style"));
  // A PNG left from before must not pass for this run.
  { std::ofstream(dir_ / "broken.png") << "old"; }
  try {
    rp::plot(f, dir_);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.gp"), std::string::npos) << e.what();
  }
  // The data and script stay, for drawing by hand.
  EXPECT_TRUE(fs::exists(dir_ / "broken.dat"));
  EXPECT_TRUE(fs::exists(dir_ / "broken.gp"));
  EXPECT_FALSE(fs::exists(dir_ / "broken.png"));

  // Nothing plottable at all.
  rp::Figure g;
  g.name = "nothing";
  g.series.push_back(series("all undefined", {std::nan(""), 1.0}, {1.0, std::nan("")}));
  EXPECT_THROW(rp::plot(g, dir_), std::runtime_error);
}

}  // namespace
