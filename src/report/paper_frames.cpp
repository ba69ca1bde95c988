// The report's section on a bridge of several frames: the source study's question (how much
// does the impact change the response?) asked of examples/two-frame-bridge.toml, models 1-3
// with its yielding bents and with the same bents linear, under the report's El Centro.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "../core/parallel.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/run/frames_response.hpp"
#include "paper_detail.hpp"

namespace bridgepound::report::detail {

namespace {

using model::ModelKind;

struct Case {
  ModelKind kind;
  bool yielding;
  run::FramesResponse response;
  std::vector<double> t, x1, x2;
  double impact_loss_J = 0.0, plastic_J = 0.0, input_J = 0.0;
};

model::BridgeSpec frames_bridge(bool yielding) {
  model::BridgeSpec b = io::parse_bridge(two_frame_bridge_toml(), "examples/two-frame-bridge.toml");
  b.motion_scale = 1.0, b.motion_duration_s = 0.0;  // (the report's record as it is)
  if (!yielding)
    for (auto& f : b.frames) f.pier.law = model::PierLaw::kElastic, f.pier.yield_force_N.reset(), f.pier.post_yield_ratio = 0.0;
  return b;
}

}  // namespace

void several_frames(PaperContext& c) {
  std::vector<Case> cases;
  for (const bool y : {true, false})
    for (const auto kind : {ModelKind::kGapSpring, ModelKind::kClassicalImpact, ModelKind::kEquivalentDamper})
      cases.push_back({kind, y, {}, {}, {}, {}});
  core::for_each_index(cases.size(), c.threads(), [&](std::size_t i, int) {
    Case& k = cases[i];
    const run::Analysis a = run::analyze(frames_bridge(k.yielding), k.kind, c.el_centro().motion, true);
    k.response = run::frames_response(a);
    const auto& h = a.result.history;
    for (std::size_t r = 0; r < h.t_s.size(); ++r) {
      k.t.push_back(h.t_s[r]);
      k.x1.push_back(1000 * h.x_m[r * h.dof + a.model.frames[0]]);
      k.x2.push_back(1000 * h.x_m[r * h.dof + a.model.frames[1]]);
    }
    k.impact_loss_J = a.result.energy.impact_dissipated_J;
    k.plastic_J = a.result.energy.plastic_J;
    k.input_J = a.result.energy.input_J;
  });
  c.count(static_cast<int>(cases.size()));

  std::string table =
      "| bents | model | frame 1 peak (mm) | frame 2 peak (mm) | ductility 1 / 2 | hinge closings or impacts | hinge "
      "opening (mm) | restrainer (kN) | impact loss / input | plastic work / input |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Case& k : cases) {
    const auto& p = k.response;
    const auto& f = p.frames;
    const std::string ductility = k.yielding ? fmt::format("{:.2f} / {:.2f}", f[0].yield->ductility, f[1].yield->ductility)
                                             : std::string("(linear)");
    table += fmt::format("| {} | {} | {:.1f} | {:.1f} | {} | {} | {:.1f} | {:.0f} | {:.3f} | {:.3f} |\n",
                         k.yielding ? "yielding" : "linear", model::model_name(k.kind), 1000 * f[0].peak_abs_x_m,
                         1000 * f[1].peak_abs_x_m, ductility, p.hinges[0].engagements, 1000 * p.hinges[0].max_opening_m,
                         p.hinges[0].restrainer->force_N / 1000, k.impact_loss_J / k.input_J, k.plastic_J / k.input_J);
  }
  auto at = [&](ModelKind kind, bool y) -> const Case& {
    return *std::find_if(cases.begin(), cases.end(), [&](const Case& k) { return k.kind == kind && k.yielding == y; });
  };
  // The impact's effect on each frame: model 2's peak over model 1's, yielding and linear.
  auto effect = [&](bool y, int frame) {
    return at(ModelKind::kClassicalImpact, y).response.frames[frame].peak_abs_x_m /
           at(ModelKind::kGapSpring, y).response.frames[frame].peak_abs_x_m;
  };
  auto damper = [&](bool y, int frame) {
    return at(ModelKind::kEquivalentDamper, y).response.frames[frame].peak_abs_x_m /
           at(ModelKind::kClassicalImpact, y).response.frames[frame].peak_abs_x_m;
  };
  Figure fig;
  fig.name = "fig17_two_frames";
  fig.title = "Two-frame bridge, yielding bents: each frame's displacement, " + c.el_centro().name;
  fig.xlabel = "time t (s)";
  fig.ylabel = "frame displacement (mm)";
  const Case& g = at(ModelKind::kGapSpring, true);
  const Case& i = at(ModelKind::kClassicalImpact, true);
  fig.series = {{"frame 1, model 1 (gap springs)", g.t, g.x1, "lines", "2", "#1f77b4", {}},
                {"frame 1, model 2 (impacts)", i.t, i.x1, "lines", "", "#1f77b4", {}},
                {"frame 2, model 1", g.t, g.x2, "lines", "2", "#d62728", {}},
                {"frame 2, model 2", i.t, i.x2, "lines", "", "#d62728", {}}};
  c.figure(fig, "Each frame's displacement, models 1 and 2, yielding bents",
           fmt::format("Model 2's peak over model 1's: frame 1 {:.3f}, frame 2 {:.3f} with yielding bents; {:.3f} and "
                       "{:.3f} with linear ones.",
                       effect(true, 0), effect(true, 1), effect(false, 0), effect(false, 1)),
           table);
  c.section({"A bridge of two frames",
             fmt::format("The source study's question asked of examples/two-frame-bridge.toml (illustrative values: a "
                         "flexible frame of 2400 kip on 500 kip/in beside a stiff one of 1600 kip on 1200 kip/in, a "
                         "period ratio of 0.53, an in-span hinge with a 1.5 in gap, 25,000 kip/in pounding stiffness "
                         "or e = 0.6, and a yielding restrainer; Caltrans SDC 2.0 abutments), under {}, with its "
                         "bilinear bents and with the same bents linear; every gap (the hinge and both abutments) "
                         "treated by each model in turn, the exact integrator. The equivalent damper is the example's "
                         "assumed 10 % at each gap, not a calibrated one.",
                         c.el_centro().name),
             {"fig17_two_frames"}});
  c.finding(4, fmt::format(
      "(i, of two frames) *The impact changes the response.* On the two-frame bridge, the impact (model 2 against "
      "model 1) moves frame 1's peak by a factor {:.3f} and frame 2's by {:.3f} with yielding bents, and {:.3f} and "
      "{:.3f} with linear ones; model 3 with the assumed 10 % dampers gives {:.3f} and {:.3f} times model 2's frame "
      "peaks (yielding). Under one record, with illustrative values (figure 17).",
      effect(true, 0), effect(true, 1), effect(false, 0), effect(false, 1), damper(true, 0), damper(true, 1)));
}

}  // namespace bridgepound::report::detail
