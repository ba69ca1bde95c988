// One element of a bridge as a model of one dof whose displacement is the element's
// deformation (model::element_model, for integrate::drive: `bridgepound hysteresis`).

#include <fmt/format.h>

#include "bridgepound/core/error.hpp"
#include "bridgepound/model/model.hpp"
#include "model_parts.hpp"

namespace bridgepound::model {

std::vector<std::string> element_names(const BridgeSpec& b) {
  std::vector<std::string> names;
  if (b.frames.empty()) names.push_back("pier");
  for (const FrameSpec& f : b.frames) names.push_back(f.name);
  names.push_back("abutment_left"), names.push_back("abutment_right");
  for (const HingeSpec& h : b.hinges) {
    names.push_back(h.name);
    if (h.restrainer) names.push_back(h.name + "_restrainer");
    if (h.bearing) names.push_back(h.name + "_bearing");
  }
  if (b.left.bearing) names.push_back("bearing_left");
  if (b.right.bearing) names.push_back("bearing_right");
  return names;
}

Model element_model(const BridgeSpec& b, const std::string& name) {
  Model m;
  m.masses = {{name, 1.0}};
  m.initial_x_m = {0.0}, m.initial_v_m_s = {0.0};
  auto pier = [&](const PierSpec& p) { detail::add_pier(p, 0, m, -1); };
  auto fill = [&](const AbutmentSpec& a, Side side) {
    m.gaps.push_back({0, kGround, a.gap_m, a.stiffness_N_per_m, 0.0, false, side, detail::capacity(a)});
    detail::fill_law(m.gaps.back(), a);
  };
  auto bearing = [&](const BearingSpec& s, Side side) {
    if (s.slip_force_N) m.plastic_springs.push_back({0, s.stiffness_N_per_m, *s.slip_force_N, 0.0, side, -1});
    else m.ground_springs.push_back({0, s.stiffness_N_per_m, s.stiffness_N_per_m});
  };
  if (name == "pier" && b.frames.empty()) pier(b.pier());
  else if (name == "abutment_left") fill(b.left, Side::kLeft);
  else if (name == "abutment_right") fill(b.right, Side::kRight);
  else if (name == "bearing_left" && b.left.bearing) bearing(*b.left.bearing, Side::kLeft);
  else if (name == "bearing_right" && b.right.bearing) bearing(*b.right.bearing, Side::kRight);
  for (const FrameSpec& f : b.frames)
    if (f.name == name) pier(f.pier);
  for (const HingeSpec& h : b.hinges) {
    if (h.name == name) {
      if (h.stiffness_N_per_m < 0.0)
        throw InputError({b.file, 0, "hinges.stiffness", "", "the hinge's (pounding) stiffness, N/m: its gap spring"});
      m.gaps.push_back({0, kGround, h.gap_m, h.stiffness_N_per_m, 0.0, false, Side::kRight, 0.0});
    }
    if (h.bearing && h.name + "_bearing" == name) bearing(*h.bearing, Side::kRight);
    if (h.restrainer && h.name + "_restrainer" == name) {
      const RestrainerSpec& r = *h.restrainer;
      m.gaps.push_back({0, kGround, r.slack_m, r.stiffness_N_per_m, 0.0, false, Side::kRight,
                        r.yield_force_N.value_or(0.0), -1, true});
    }
  }
  if (m.ground_springs.empty() && m.gaps.empty() && m.plastic_springs.empty()) {
    std::string known;
    for (const std::string& n : element_names(b)) known += (known.empty() ? "" : ", ") + n;
    throw InputError({b.file, 0, "--element", name, "an element of this bridge: " + known});
  }
  return m;
}

}  // namespace bridgepound::model
