#include "spectrum_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/motion/spectrum.hpp"
#include "bridgepound/report/plot.hpp"
#include "bridgepound/units/units.hpp"

namespace bridgepound::cli {

namespace fs = std::filesystem;

int write_spectrum(const motion::GroundMotion& record, double zeta, const std::string& out, bool force) {
  if (!(zeta >= 0.0 && zeta < 1.0))
    throw InputError({"command line", 0, "--damping", fmt::format("{}", zeta), "a damping ratio in [0, 1)"});
  const auto periods = motion::default_spectrum_periods();
  const auto sp = motion::response_spectrum(record, zeta, periods);
  const double g = units::kStandardGravity_m_s2;
  const bool builtin = record.source.rfind("builtin:", 0) == 0;
  const std::string name = builtin ? "builtin-" + record.source.substr(8, record.source.find('?') - 8) : record.source;
  const fs::path target = out.empty() ? io::default_output_dir(name, "spectrum") : fs::path(out);
  std::vector<fs::path> inputs;
  if (!builtin) inputs.push_back(record.source);
  io::OutputDir dir(target, force, inputs);

  std::string csv = "period_s,sa_g,psa_m_s2,psv_m_s,sd_m,peak_time_s\n";
  for (const auto& p : sp)
    fmt::format_to(std::back_inserter(csv), "{},{},{},{},{},{}\n", p.period_s, p.psa_m_s2 / g, p.psa_m_s2, p.psv_m_s,
                   p.sd_m, p.peak_time_s);
  io::write_text(dir.staging() / "spectrum.csv", csv);

  report::Figure f;
  f.name = "spectrum";
  f.title = fmt::format("Response spectrum, {:g} % damping: {}", 100.0 * zeta,
                        builtin ? record.source : fs::path(record.source).filename().string());
  f.xlabel = "period T (s)";
  f.ylabel = "pseudo-acceleration Sa (g)";
  f.logx = true;
  report::Series s;
  s.title = fmt::format("zeta = {:g}", zeta);
  for (const auto& p : sp) s.x.push_back(p.period_s), s.y.push_back(p.psa_m_s2 / g);
  f.series.push_back(std::move(s));
  std::string figure_note;
  if (report::gnuplot_available()) {
    report::plot(f, dir.staging());
  } else {
    report::write_plot_files(f, dir.staging());
    figure_note = " (gnuplot was not found: spectrum.gp and spectrum.dat written, no PNG)";
  }
  dir.commit();

  const auto peak = *std::max_element(sp.begin(), sp.end(), [](const auto& a, const auto& b) { return a.psa_m_s2 < b.psa_m_s2; });
  fmt::print("{}: response spectrum, damping ratio {:g}, PGA {:.4f} g\n", record.source, zeta, record.pga_m_s2() / g);
  fmt::print("  peak Sa {:.4f} g at T = {:.3g} s\n", peak.psa_m_s2 / g, peak.period_s);
  fmt::print("      T (s)     Sa (g)     Sd (m)\n");
  for (const double T : {0.2, 0.5, 1.0, 2.0, 5.0}) {
    const auto one = motion::response_spectrum(record, zeta, {T});
    fmt::print("  {:9.3g} {:10.4f} {:10.4g}\n", T, one[0].psa_m_s2 / g, one[0].sd_m);
  }
  fmt::print("  {} periods from {:g} to {:g} s in {}/spectrum.csv{}\n", sp.size(), periods.front(), periods.back(),
             dir.target().string(), figure_note);
  return 0;
}

}  // namespace bridgepound::cli
