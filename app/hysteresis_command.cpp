#include "hysteresis_command.hpp"

#include "warnings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/integrate/drive.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/report/plot.hpp"
#include "bridgepound/units/units.hpp"

namespace bridgepound::cli {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxPathPoints = 1000000;

/// A length: "1.5 in", or a bare number in `unit` (a length unit's factor, m).
double length_of(const std::string& text, double unit_m, const std::string& file, int line, const std::string& key) {
  try {
    const units::Quantity q = units::parse_quantity(text);
    if (q.dimension == units::kDimensionless) return q.value_si * unit_m;
    if (q.dimension == units::kLength) return q.value_si;
    throw std::invalid_argument(fmt::format("'{}' is not a length", text));
  } catch (const std::invalid_argument& e) {
    throw InputError({file, line, key, text, std::string("a deformation: a length such as 0.01, 25 mm or 1.5 in (") +
                                                 e.what() + ")"});
  }
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

/// Each non-empty item of a comma-separated list, trimmed, to f.
template <class F>
void each_item(const std::string& list, F&& f) {
  for (std::size_t from = 0; from <= list.size();) {
    std::size_t comma = list.find(',', from);
    if (comma == std::string::npos) comma = list.size();
    const std::string item = trim(list.substr(from, comma - from));
    from = comma + 1;
    if (!item.empty()) f(item);
  }
}

/// The path file: deformations one per line or separated by commas, # comments.
std::vector<double> read_path(const std::string& file, double unit_m) {
  const std::string text = core::read_input_file(file, limits::kStudyFileBytes, "--path", "the deformation path");
  std::vector<double> u;
  std::size_t pos = 0;
  for (int line = 1; pos <= text.size(); ++line) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(pos, end - pos);
    pos = end + 1;
    if (const auto hash = l.find('#'); hash != std::string::npos) l.resize(hash);
    each_item(l, [&](const std::string& item) {
      if (u.size() >= kMaxPathPoints)
        throw InputError({file, line, "--path", item, fmt::format("at most {} points", kMaxPathPoints)});
      u.push_back(length_of(item, unit_m, file, line, "--path"));
      if (!(std::abs(u.back()) <= limits::kGap_m))
        throw InputError({file, line, "--path", item, fmt::format("a deformation within +-{} m", limits::kGap_m)});
    });
  }
  if (u.size() < 2) throw InputError({file, 0, "--path", fmt::format("{} points", u.size()), "at least 2 points"});
  return u;
}

/// Cycles 0 -> +A -> -A -> 0 at each amplitude in turn, `per_leg` points each quarter.
std::vector<double> cycles(const std::string& list, double unit_m, int per_leg) {
  std::vector<double> amps;
  each_item(list, [&](const std::string& item) {
    const double a = length_of(item, unit_m, "command line", 0, "--amplitudes");
    if (!(a > 0.0 && a <= limits::kGap_m))
      throw InputError({"command line", 0, "--amplitudes", item, fmt::format("an amplitude > 0, at most {} m", limits::kGap_m)});
    amps.push_back(a);
  });
  if (amps.empty() || amps.size() > 1000)
    throw InputError({"command line", 0, "--amplitudes", list, "1 to 1000 amplitudes separated by commas"});
  if (amps.size() * 4 * static_cast<std::size_t>(per_leg) + 1 > kMaxPathPoints)
    throw InputError({"command line", 0, "--amplitudes", list,
                      fmt::format("at most {} path points: fewer amplitudes or --points", kMaxPathPoints)});
  std::vector<double> u{0.0};
  for (const double a : amps)
    for (const double to : {a, 0.0, -a, 0.0}) {
      const double from_u = u.back();
      for (int j = 1; j <= per_leg; ++j) u.push_back(from_u + (to - from_u) * j / per_leg);
    }
  return u;
}

struct Args {
  std::string bridge, element, path, amplitudes, unit = "m", out;
  int per_leg = 50;
  bool force = false;
  std::vector<std::string> sets;
  const CLI::Option* points = nullptr;  ///< (given or not)
};

int cmd_hysteresis(const Args& a) {
  double unit_m = 1.0;
  try {
    unit_m = units::parse_si("1 " + a.unit, units::kLength);
  } catch (const std::invalid_argument& e) {
    throw InputError({"command line", 0, "--unit", a.unit, std::string("a length unit: m, mm, in, ft (") + e.what() + ")"});
  }
  if (a.path.empty() == a.amplitudes.empty())
    throw InputError({"command line", 0, a.path.empty() ? "--path" : "--amplitudes", "",
                      "exactly one of --path FILE and --amplitudes LIST"});
  if (!a.path.empty() && a.points->count() > 0)
    throw InputError({"command line", 0, "--points", std::to_string(a.per_leg),
                      "--points only with --amplitudes (a --path file gives its own points)"});
  if (a.per_leg < 1 || a.per_leg > 10000)
    throw InputError({"command line", 0, "--points", std::to_string(a.per_leg), "1 to 10000 points a quarter cycle"});
  std::vector<io::Override> overrides;
  for (const auto& s : a.sets) overrides.push_back({s, "--set " + s});
  const auto bridge = io::load_bridge_file(a.bridge, overrides);
  print_warnings(bridge.warnings);
  const model::Model m = model::element_model(bridge, a.element);
  const std::vector<double> path = a.path.empty() ? cycles(a.amplitudes, unit_m, a.per_leg) : read_path(a.path, unit_m);
  const integrate::DrivenPath res = integrate::drive(m, path);

  const fs::path target = a.out.empty() ? io::default_output_dir(a.bridge, "hysteresis") : fs::path(a.out);
  std::vector<fs::path> inputs{a.bridge};
  if (!a.path.empty()) inputs.push_back(a.path);
  io::OutputDir dir(target, a.force, inputs);
  std::string csv = "u_m,force_N,path_index,event\n";
  double fmax = 0.0, fmin = 0.0;
  report::Series loop, events;
  loop.title = "force against deformation";
  events.title = "events (yield, unload, close, open, taut, slack)";
  events.style = "points";
  for (const auto& p : res.points) {
    fmt::format_to(std::back_inserter(csv), "{},{},{},{}\n", p.u_m, p.force_N, p.path_index,
                   p.event ? integrate::event_kind_name(p.kind) : "");
    fmax = std::max(fmax, p.force_N), fmin = std::min(fmin, p.force_N);
    loop.x.push_back(p.u_m / unit_m), loop.y.push_back(p.force_N / 1e3);
    if (p.event) events.x.push_back(p.u_m / unit_m), events.y.push_back(p.force_N / 1e3);
  }
  io::write_text(dir.staging() / "hysteresis.csv", csv);
  nlohmann::json j;
  j["bridge"] = a.bridge;
  j["element"] = a.element;
  j["path"] = a.path.empty() ? "--amplitudes " + a.amplitudes : a.path;
  j["path_points"] = path.size();
  j["events"] = res.events;
  j["max_force_N"] = fmax;
  j["min_force_N"] = fmin;
  j["work_J"] = res.work_J;
  j["stored_J"] = res.stored_J;
  j["dissipated_J"] = res.plastic_J;
  j["force_sign"] = "resisting the deformation u (> 0 against u > 0; a backfill's and a hinge's u is its closure, a restrainer's the hinge's opening)";
  io::write_text(dir.staging() / "hysteresis.json", j.dump(2) + "\n");
  report::Figure f;
  f.name = "hysteresis";
  f.title = fmt::format("{}: {} events, {:.4g} J dissipated", report::literal(a.element), res.events, res.plastic_J);
  f.key = "top left";
  f.xlabel = fmt::format("deformation u ({})", a.unit);
  f.ylabel = "force (kN)";
  f.series = {loop, events};
  std::string note;
  if (report::gnuplot_available()) report::plot(f, dir.staging());
  else report::write_plot_files(f, dir.staging()), note = " (gnuplot was not found: hysteresis.gp, no PNG)";
  dir.commit();
  fmt::print("{} of {}: {} path points, {} events\n", a.element, a.bridge, path.size(), res.events);
  fmt::print("  force {:.6g} .. {:.6g} N; work {:.6g} J, stored at the end {:.6g} J, dissipated {:.6g} J\n", fmin, fmax,
             res.work_J, res.stored_J, res.plastic_J);
  fmt::print("  results in {}/{}\n", dir.target().string(), note);
  return 0;
}

}  // namespace

Subcommand add_hysteresis_command(CLI::App& app) {
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("hysteresis",
                               "One element of a bridge pushed through a deformation path (a cyclic test of its law, "
                               "as OpenSees' testUniaxialMaterial does): force against deformation, every yield, "
                               "unloading, closing and opening located where it is");
  c->add_option("BRIDGE", a->bridge, "Bridge file (TOML)")->required();
  c->add_option("--element", a->element,
                "The element: pier (or a frame's name: its pier), abutment_left, abutment_right (the backfill behind its "
                "gap), a hinge's name (its pounding spring), HINGE_restrainer, HINGE_bearing, bearing_left, bearing_right")
      ->required();
  c->add_option("--path", a->path, "File of deformations u, one per line or separated by commas (# comments)");
  c->add_option("--amplitudes", a->amplitudes,
                "Cycles 0 -> +A -> -A -> 0 at each amplitude in turn, e.g. \"0.5 in, 1 in, 2 in\"");
  a->points = c->add_option("--points", a->per_leg, "Points per quarter cycle with --amplitudes (default 50)");
  c->add_option("--unit", a->unit, "Length unit of bare numbers in --path and --amplitudes, and of the figure (default m)");
  c->add_option("--set", a->sets, "Override any bridge-file key: KEY=VALUE (repeatable)")->type_name("KEY=VALUE");
  c->add_option("--out", a->out, "Results folder (default: a new folder named after the bridge file)");
  c->add_flag("--force", a->force, "Replace an existing results folder given with --out");
  return {c, [a] { return cmd_hysteresis(*a); }};
}

}  // namespace bridgepound::cli
