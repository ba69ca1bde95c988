// summary.json's parts for a bridge of several frames (BridgeSpec::frames): the frames and
// hinges as read (with where each value was written), and what each frame, hinge and
// abutment did (run::frames_response).

#include <fmt/format.h>

#include "bridgepound/run/frames_response.hpp"
#include "outputs_detail.hpp"

namespace bridgepound::io::detail {

using nlohmann::json;

json frames_bridge_json(const model::BridgeSpec& b) {
  json j = json::object();
  auto from = [&](const std::string& key, const char* otherwise = "default") { return origin_text(b, key, otherwise); };
  auto put = [&](const std::string& key, json value, const char* unit, std::string origin) {
    put_echo(j, key, std::move(value), unit, std::move(origin));
  };
  for (std::size_t i = 0; i < b.frames.size(); ++i) {
    const model::FrameSpec& f = b.frames[i];
    const std::string p = fmt::format("frames[{}].", i + 1), q = p + "pier.";
    put(p + "name", f.name, "", from(p + "name", "default"));
    put(p + "mass", f.mass_kg, "kg", from(p + "mass"));
    if (f.length_m) put(p + "length", *f.length_m, "m", from(p + "length"));
    put(q + "stiffness", f.pier.stiffness_N_per_m, "N/m", from(q + "stiffness"));
    put(q + "damping", f.pier.damping(f.mass_kg), "N s/m",
        f.pier.damping_N_s_per_m ? from(q + "damping")
        : f.pier.damping_ratio   ? fmt::format("2 zeta sqrt(k m) from {}damping_ratio = {}", q, *f.pier.damping_ratio)
                                 : std::string("default (no damping)"));
    put(q + "law", model::pier_law_name(f.pier.law), "", from(q + "law"));
    if (f.pier.yield_force_N) {
      put(q + "yield_force", *f.pier.yield_force_N, "N",
          b.origins.count(q + "yield_force") ? from(q + "yield_force") : "k u_y from " + q + "yield_displacement");
      if (f.pier.law == model::PierLaw::kBilinear) put(q + "post_yield_ratio", f.pier.post_yield_ratio, "", from(q + "post_yield_ratio"));
    }
    if (f.pier.height_m) put(q + "height", *f.pier.height_m, "m", from(q + "height"));
  }
  for (std::size_t i = 0; i < b.hinges.size(); ++i) {
    const model::HingeSpec& h = b.hinges[i];
    const std::string p = fmt::format("hinges[{}].", i + 1);
    auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
    put(p + "name", h.name, "", from(p + "name", "default"));
    put(p + "gap", h.gap_m, "m", from(p + "gap"));
    put(p + "stiffness", h.stiffness_N_per_m >= 0.0 ? json(h.stiffness_N_per_m) : json(nullptr), "N/m",
        from(p + "stiffness", "not given"));
    put(p + "restitution", opt(h.restitution), "", from(p + "restitution", "not given"));
    if (h.equivalent_damping_ratio) put(p + "equivalent_damping_ratio", *h.equivalent_damping_ratio, "", from(p + "equivalent_damping_ratio"));
    if (h.equivalent_damping_N_s_per_m) put(p + "equivalent_damping", *h.equivalent_damping_N_s_per_m, "N s/m", from(p + "equivalent_damping"));
    put(p + "model", h.model ? json(model::model_name(static_cast<model::ModelKind>(*h.model))) : json("--model"), "",
        from(p + "model", "default (the run's --model)"));
    if (h.restrainer) {
      put(p + "restrainer.stiffness", h.restrainer->stiffness_N_per_m, "N/m", from(p + "restrainer"));
      put(p + "restrainer.slack", h.restrainer->slack_m, "m", from(p + "restrainer"));
      put(p + "restrainer.yield_force", opt(h.restrainer->yield_force_N), "N", from(p + "restrainer"));
    }
    if (h.seat_width_m)
      put(p + "seat_width", *h.seat_width_m, "m",
          h.seat_width_minimum ? "the AASHTO minimum with L the two frames' lengths, H their piers' mean height and the "
                                 "hinge's skew"
                               : from(p + "seat_width"));
    if (h.skew_deg) put(p + "skew", *h.skew_deg, "degrees", from(p + "skew"));
    if (h.bearing) {
      put(p + "bearing_stiffness", h.bearing->stiffness_N_per_m, "N/m", from(p + "bearing_stiffness", "n G A / h_rt from the bearing_* keys"));
      if (h.bearing->slip_force_N)
        put(p + "bearing_slip_force", *h.bearing->slip_force_N, "N", "mu N from bearing_friction and bearing_normal_force");
    }
  }
  return j;
}

namespace {

json seat_json(const run::SeatCheck& s, const char* what) {
  return {{"width_m", s.width_m},
          {"width_from", s.minimum ? "the AASHTO minimum (305 + 2.5 L + 10 H)(1 + 0.000125 S^2) mm" : "given"},
          {what, s.displacement_m},
          {"margin_m", s.margin_m},
          {"unseated", s.unseated}};
}

json frame_json(const run::FrameResponse& f) {
  json o = {{"name", f.name},
            {"period_s", f.period_s},
            {"max_displacement_m", f.max_x_m},
            {"min_displacement_m", f.min_x_m},
            {"peak_abs_displacement_m", f.peak_abs_x_m},
            {"peak_velocity_m_s", f.peak_velocity_m_s},
            {"pier_spring_N", f.pier_spring_N},
            {"pier_damper_N", f.pier_damper_N}};
  if (f.yield)
    o["pier"] = {{"yield_displacement_m", f.yield->yield_displacement_m},
                 {"yielded", f.yield->yielded},
                 {"ductility", f.yield->ductility},
                 {"residual_displacement_m", f.yield->residual_displacement_m},
                 {"plastic_work_J", f.yield->plastic_work_J}};
  return o;
}

json hinge_json(const run::HingeResponse& h) {
  const bool impacts = h.treatment == model::ModelKind::kClassicalImpact;
  json o = {{"name", h.name},
            {"model", model::model_name(h.treatment)},
            {"gap_m", h.gap_m},
            {"max_closure_m", h.max_closure_m},
            {"max_opening_m", h.max_opening_m},
            {impacts ? "impacts" : "closings", h.engagements},
            {"frame_period_ratio", h.period_ratio}};
  if (!impacts) {
    o["closure_beyond_gap_m"] = h.penetration_m;
    o["spring_N"] = h.spring_N;
    if (h.treatment == model::ModelKind::kEquivalentDamper) o["damper_N"] = h.damper_N;
  }
  if (h.restrainer) {
    const run::RestrainerResponse& r = *h.restrainer;
    o["restrainer"] = {{"slack_m", r.slack_m}, {"force_N", r.force_N}, {"taut", r.taut},
                       {"set_m", r.set_m}, {"plastic_work_J", r.plastic_work_J}};
  }
  if (h.bearing) o["bearing"] = bearing_json(*h.bearing);
  if (h.seat) o["seat"] = seat_json(*h.seat, "opening_m");
  return o;
}

}  // namespace

void frames_summary(const run::Analysis& a, json& j) {
  const bool impacts = a.model.kind == model::ModelKind::kClassicalImpact;
  const run::FramesResponse p = run::frames_response(a);
  json frames = json::array(), hinges = json::array();
  for (const auto& f : p.frames) frames.push_back(frame_json(f));
  for (const auto& h : p.hinges) hinges.push_back(hinge_json(h));
  j["frames"] = frames;
  j["hinges"] = hinges;
  json abutments;
  for (const auto& [name, s, n] : {std::tuple{"left", &p.left, p.left_engagements}, std::tuple{"right", &p.right, p.right_engagements}}) {
    json o = abutment_json(*s, a.model.kind);
    o[impacts ? "impacts" : "closings"] = n;
    if (s->seat) o["seat"] = seat_json(*s->seat, "frame_displacement_away_m");
    abutments[name] = o;
  }
  j["abutments"] = abutments;
  if (p.max_closing_speed_m_s) j["max_closing_speed_m_s"] = *p.max_closing_speed_m_s;
  j["note"] = "x_i - x_{i+1} is a hinge's closure (> 0) or opening (< 0); magnitudes over the run, inside steps "
              "too; each frame's plastic work is its own, F_y |dx_p| summed";
}

}  // namespace bridgepound::io::detail
