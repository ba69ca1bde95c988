#include "bridgepound/report/verify.hpp"

#include <fmt/format.h>

#include <cmath>

#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/report/plot.hpp"

namespace bridgepound::report {

namespace {

double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(y[i] > 0.0)) continue;  // an error of exactly zero has no logarithm
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a, sy += b, sxx += a * a, sxy += a * b, ++n;
  }
  return n > 1 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : 0.0;
}

struct Method {
  const char* label;
  model::IntegratorKind kind;
  double gamma, beta, alpha;
};

}  // namespace

std::vector<VerifyRow> verify(const model::BridgeSpec& bridge, const motion::GroundMotion& motion, int levels) {
  model::refuse_frames(bridge, "verify");
  model::BridgeSpec b = bridge;
  for (auto* a : {&b.left, &b.right})
    if (a->equivalent_damping_N_s_per_m.value_or(0.0) == 0.0 && !a->equivalent_damping_ratio) a->equivalent_damping_N_s_per_m = 2e6;
  const Method methods[] = {
      {"wilson-theta (theta = 1.4)", model::IntegratorKind::kWilsonTheta, 0.5, 0.25, 0.0},
      {"newmark (average acceleration)", model::IntegratorKind::kNewmark, 0.5, 0.25, 0.0},
      {"newmark (linear acceleration)", model::IntegratorKind::kNewmark, 0.5, 1.0 / 6.0, 0.0},
      {"hht (alpha = -0.1)", model::IntegratorKind::kHht, 0.5, 0.25, -0.1},
  };
  std::vector<VerifyRow> rows;
  for (auto kind : {model::ModelKind::kGapSpring, model::ModelKind::kClassicalImpact, model::ModelKind::kEquivalentDamper}) {
    const auto m = model::build_model(b, kind);
    integrate::SolverSettings ex;
    ex.integrator = model::IntegratorKind::kExact;
    ex.dt_s = motion.dt_s;
    ex.record_history = false;
    const auto ref = integrate::simulate(m, motion, ex);
    for (const auto& meth : methods) {
      VerifyRow row;
      row.model = model::model_name(kind);
      row.integrator = meth.label;
      row.exact_peak_m = ref.deck_peak_abs_x_m;
      for (int k = 1; k <= levels; ++k) {
        integrate::SolverSettings s = ex;
        s.integrator = meth.kind;
        s.gamma = meth.gamma, s.beta = meth.beta, s.alpha = meth.alpha;
        s.dt_s = motion.dt_s / std::pow(2.0, k);
        s.auto_substep = false;  // the convergence of the method itself
        const auto r = integrate::simulate(m, motion, s);
        row.dt_s.push_back(s.dt_s);
        row.peak_error_m.push_back(std::abs(r.deck_peak_abs_x_m - ref.deck_peak_abs_x_m));
        row.energy_error_J.push_back(std::abs(r.final_deck_energy_J - ref.final_deck_energy_J));
      }
      // The order is fitted over the finest four halvings: the asymptotic range, where a
      // coarse step's lucky cancellation (an error passing through zero) no longer weighs.
      const std::size_t from = row.dt_s.size() > 5 ? row.dt_s.size() - 5 : 0;
      auto tail = [from](const std::vector<double>& v) { return std::vector<double>(v.begin() + from, v.end()); };
      row.peak_order = slope(tail(row.dt_s), tail(row.peak_error_m));
      row.energy_order = slope(tail(row.dt_s), tail(row.energy_error_J));
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::string write_verify(const std::vector<VerifyRow>& rows, const std::filesystem::path& dir, bool figures) {
  std::string csv = "model,integrator,dt_s,peak_error_m,final_deck_energy_error_J\n";
  std::string table = fmt::format("  {:<19} {:<32} {:>11} {:>13}\n", "model", "integrator", "peak order",
                                  "energy order");
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.dt_s.size(); ++i)
      csv += fmt::format("{},{},{},{},{}\n", r.model, r.integrator, r.dt_s[i], r.peak_error_m[i], r.energy_error_J[i]);
    table += fmt::format("  {:<19} {:<32} {:>11.2f} {:>13.2f}\n", r.model, r.integrator, r.peak_order, r.energy_order);
  }
  io::write_text(dir / "verify.csv", csv);
  for (const char* m : {"gap-spring", "classical-impact", "equivalent-damper"}) {
    Figure f;
    f.name = std::string("convergence_") + m;
    f.title = std::string("Error in peak deck displacement against the exact integrator, ") + m;
    f.xlabel = "time step dt (s)";
    f.ylabel = "|peak - exact peak| (m)";
    f.logx = f.logy = true;
    f.key = "bottom right";
    for (const auto& r : rows) {
      if (r.model != m) continue;
      Series s;
      s.title = fmt::format("{} (order {:.2f})", r.integrator, r.peak_order);
      s.style = "linespoints";
      for (std::size_t i = 0; i < r.dt_s.size(); ++i)
        if (r.peak_error_m[i] > 0) s.x.push_back(r.dt_s[i]), s.y.push_back(r.peak_error_m[i]);
      f.series.push_back(s);
    }
    // A second-order reference line through the first method's coarsest point.
    if (!f.series.empty() && !f.series[0].x.empty()) {
      Series ref;
      ref.title = "slope 2";
      ref.dash = "3";
      ref.color = "#888888";
      const double x0 = f.series[0].x.front(), y0 = f.series[0].y.front();
      for (double x : f.series[0].x) ref.x.push_back(x), ref.y.push_back(y0 * (x / x0) * (x / x0));
      f.series.push_back(ref);
    }
    if (figures && gnuplot_available()) plot(f, dir);
    else write_plot_files(f, dir);
  }
  return table;
}

}  // namespace bridgepound::report
