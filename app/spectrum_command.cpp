#include "spectrum_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/statistics.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/motion/spectrum.hpp"
#include "bridgepound/report/plot.hpp"
#include "bridgepound/units/units.hpp"

namespace bridgepound::cli {

namespace fs = std::filesystem;

namespace {

bool builtin(const std::string& s) { return s.rfind("builtin:", 0) == 0; }

std::string label(const motion::GroundMotion& r) {
  return builtin(r.source) ? r.source : fs::path(r.source).filename().string();
}

void draw(report::Figure& f, const fs::path& dir, std::string& note) {
  if (report::gnuplot_available()) {
    report::plot(f, dir);
  } else {
    report::write_plot_files(f, dir);
    note = " (gnuplot was not found: spectrum.gp and spectrum.dat written, no PNG)";
  }
}

}  // namespace

int write_spectrum(const std::vector<motion::GroundMotion>& records, double zeta, const std::string& out, bool force) {
  if (!(zeta >= 0.0 && zeta < 1.0))
    throw InputError({"command line", 0, "--damping", fmt::format("{}", zeta), "a damping ratio in [0, 1)"});
  const auto periods = motion::default_spectrum_periods();
  std::vector<std::vector<motion::SpectrumPoint>> sp;
  for (const auto& r : records) sp.push_back(motion::response_spectrum(r, zeta, periods));
  const double g = units::kStandardGravity_m_s2;
  const auto& first = records.front();
  const std::string name = builtin(first.source) ? "builtin-" + first.source.substr(8, first.source.find('?') - 8)
                                                 : first.source;
  const fs::path target = out.empty() ? io::default_output_dir(name, records.size() > 1 ? "spectra" : "spectrum")
                                      : fs::path(out);
  std::vector<fs::path> inputs;
  for (const auto& r : records)
    if (!builtin(r.source)) inputs.push_back(r.source);
  io::OutputDir dir(target, force, inputs);
  const bool suite = records.size() > 1;

  report::Figure f;
  f.name = "spectrum";
  f.xlabel = "period T (s)";
  f.ylabel = "pseudo-acceleration Sa (g)";
  f.logx = true;
  std::vector<core::Spread> stats;
  if (!suite) {
    std::string csv = "period_s,sa_g,psa_m_s2,psv_m_s,sd_m,peak_time_s\n";
    for (const auto& p : sp[0])
      fmt::format_to(std::back_inserter(csv), "{},{},{},{},{},{}\n", p.period_s, p.psa_m_s2 / g, p.psa_m_s2, p.psv_m_s,
                     p.sd_m, p.peak_time_s);
    io::write_text(dir.staging() / "spectrum.csv", csv);
    f.title = fmt::format("Response spectrum, {:g} % damping: {}", 100.0 * zeta, label(first));
    report::Series s;
    s.title = fmt::format("zeta = {:g}", zeta);
    for (const auto& p : sp[0]) s.x.push_back(p.period_s), s.y.push_back(p.psa_m_s2 / g);
    f.series.push_back(std::move(s));
  } else {
    std::string all = "record,period_s,sa_g,psa_m_s2,psv_m_s,sd_m,peak_time_s\n";
    for (std::size_t r = 0; r < records.size(); ++r)
      for (const auto& p : sp[r])
        fmt::format_to(std::back_inserter(all), "{},{},{},{},{},{},{}\n", label(records[r]), p.period_s,
                       p.psa_m_s2 / g, p.psa_m_s2, p.psv_m_s, p.sd_m, p.peak_time_s);
    io::write_text(dir.staging() / "spectra.csv", all);
    std::string csv = "period_s,records,median_sa_g,p16_sa_g,p84_sa_g,log_std_sa\n";
    for (std::size_t i = 0; i < periods.size(); ++i) {
      std::vector<double> sa;
      for (const auto& one : sp) sa.push_back(one[i].psa_m_s2 / g);
      stats.push_back(core::spread(sa));
      const auto& s = stats.back();
      fmt::format_to(std::back_inserter(csv), "{},{},{},{},{},{}\n", periods[i], s.count, s.median, s.p16, s.p84,
                     s.log_std);
    }
    io::write_text(dir.staging() / "spectrum.csv", csv);
    f.title = fmt::format("Response spectra of {} records, {:g} % damping", records.size(), 100.0 * zeta);
    for (std::size_t r = 0; r < records.size(); ++r) {
      report::Series s;
      s.title = r == 0 ? "each record" : "";
      s.color = "#b0b0b0";
      for (const auto& p : sp[r]) s.x.push_back(p.period_s), s.y.push_back(p.psa_m_s2 / g);
      f.series.push_back(std::move(s));
    }
    report::Series med, lo, hi;
    med.title = "median", med.color = "#000000";
    lo.title = "16th and 84th percentiles", lo.color = hi.color = "#c00000", lo.dash = hi.dash = "2";
    for (std::size_t i = 0; i < periods.size(); ++i) {
      med.x.push_back(periods[i]), med.y.push_back(stats[i].median);
      lo.x.push_back(periods[i]), lo.y.push_back(stats[i].p16);
      hi.x.push_back(periods[i]), hi.y.push_back(stats[i].p84);
    }
    f.series.push_back(std::move(med)), f.series.push_back(std::move(lo)), f.series.push_back(std::move(hi));
  }
  std::string figure_note;
  draw(f, dir.staging(), figure_note);
  dir.commit();

  const std::vector<double> shown = {0.2, 0.5, 1.0, 2.0, 5.0};
  if (!suite) {
    const auto peak = *std::max_element(sp[0].begin(), sp[0].end(),
                                        [](const auto& a, const auto& b) { return a.psa_m_s2 < b.psa_m_s2; });
    fmt::print("{}: response spectrum, damping ratio {:g}, PGA {:.4f} g\n", first.source, zeta, first.pga_m_s2() / g);
    fmt::print("  peak Sa {:.4f} g at T = {:.3g} s\n", peak.psa_m_s2 / g, peak.period_s);
    fmt::print("      T (s)     Sa (g)     Sd (m)\n");
    for (const auto& p : motion::response_spectrum(first, zeta, shown))
      fmt::print("  {:9.3g} {:10.4f} {:10.4g}\n", p.period_s, p.psa_m_s2 / g, p.sd_m);
  } else {
    fmt::print("{} records: response spectra, damping ratio {:g}\n", records.size(), zeta);
    fmt::print("      T (s)  median Sa (g)    16 %     84 %   log-std\n");
    std::vector<std::vector<motion::SpectrumPoint>> at_shown;
    for (const auto& r : records) at_shown.push_back(motion::response_spectrum(r, zeta, shown));
    for (std::size_t i = 0; i < shown.size(); ++i) {
      std::vector<double> sa;
      for (const auto& one : at_shown) sa.push_back(one[i].psa_m_s2 / g);
      const auto s = core::spread(sa);
      fmt::print("  {:9.3g} {:14.4f} {:8.4f} {:8.4f} {:9.3f}\n", shown[i], s.median, s.p16, s.p84, s.log_std);
    }
  }
  fmt::print("  {} periods from {:g} to {:g} s in {}/spectrum.csv{}\n", periods.size(), periods.front(), periods.back(),
             dir.target().string(), figure_note);
  return 0;
}

}  // namespace bridgepound::cli
