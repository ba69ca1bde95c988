// A spring from a mass to the ground, bilinear about x = 0 (physics.md: the abutment's
// soil, stiffer in compression than in tension; the pier, linear): force k_pos x for
// x > 0 and k_neg x for x < 0. A bilinear one has a switch bit, set on the negative
// branch; its crossing changes the branch and nothing else (no event).

#include "../detail/engine.hpp"

namespace bridgepound::integrate::detail {

namespace {

void cross(Engine&, int bit, std::uint32_t& mask, Kinematics&, double, RunResult&) { mask ^= 1u << bit; }

std::uint32_t start(const Engine& engine, int element, const Kinematics& k) {
  return k.x(engine.model().ground_springs[static_cast<std::size_t>(engine.element(element).index)].dof) < 0.0 ? 1u
                                                                                                               : 0u;
}

}  // namespace

void lower_ground_spring(const model::GroundSpring& e, int index, Lowering& out) {
  auto link = [&](double k) {
    Link l;
    l.a = e.dof, l.k_N_per_m = k;
    return l;
  };
  if (!e.is_bilinear()) {
    out.add(1, 0, index, model::Side::kRight).links[0] = {link(e.stiffness_pos_N_per_m)};
    return;
  }
  LoweredElement& el = out.add(1, 1, index, model::Side::kRight);
  el.links[0] = {link(e.stiffness_pos_N_per_m)};
  el.links[1] = {link(e.stiffness_neg_N_per_m)};
  el.start = start;
  SwitchDef& d = el.own[0];
  for (int on = 0; on < 2; ++on) {
    SwitchForm& f = d.form[on];
    f.shape = SwitchShape::kStretch, f.a = e.dof, f.sign = on ? -1.0 : 1.0;  // x >= 0, then -x >= 0
  }
  d.cross = cross;
}

}  // namespace bridgepound::integrate::detail
