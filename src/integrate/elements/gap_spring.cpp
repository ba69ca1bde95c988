// A spring behind a gap between ends a and b (models 1 and 3's abutments): with
// u = x_a - x_b it is closed while u > gap and then pushes b forward and a back with
// k (u - gap) + c u' (model 3's damper: equivalent_damper_J). A compression-only damper
// acts only while that force is compressive too. Its bit is set while closed; a crossing
// is a closing or an opening (an event, and a closure counted on its side).

#include "../detail/engine.hpp"
#include "../detail/switching.hpp"

namespace bridgepound::integrate::detail {

namespace {

const model::GapSpring& gap_of(const Engine& engine, int bit) {
  return engine.model().gaps[static_cast<std::size_t>(engine.element(engine.switch_def(bit).element).index)];
}

void cross(Engine& engine, int bit, std::uint32_t& mask, Kinematics& k, double t, RunResult& out) {
  const model::GapSpring& g = gap_of(engine, bit);
  const bool engaging = !((mask >> bit) & 1u);
  // A compression-only damper that goes slack while compressed drops its spring
  // energy (and takes it back when it re-engages): booked to the damper. Without
  // damping it goes slack at u = 0, where the located state's u is rounding only.
  const double u = k.x_at(g.a) - k.x_at(g.b) - g.gap_m;
  if (g.compression_only && g.damping_N_s_per_m > 0.0 && u > 0.0) {
    const double es = 0.5 * g.stiffness_N_per_m * u * u;
    engine.energy().equivalent_damper_J += engaging ? -es : es;
  }
  mask ^= 1u << bit;
  Event ev;
  ev.t_s = t;
  ev.side = g.side;
  ev.kind = g.cable ? (engaging ? EventKind::kTaut : EventKind::kSlack) : (engaging ? EventKind::kClose : EventKind::kOpen);
  ev.closing_speed_m_s = k.v_at(g.a) - k.v_at(g.b);
  if (g.cable) engine.event_ends(ev, g, g.b, g.a, k);  // (its left end is b)
  else engine.event_ends(ev, g, g.a, g.b, k);
  out.events.push_back(ev);
  if (engaging && !Engine::engaged(g.label, out)) (g.side == model::Side::kLeft ? out.closures_left : out.closures_right) += 1;
}

}  // namespace

std::uint32_t start_engaged(const Engine& engine, int element, const Kinematics& k) {
  // Engaged where its engagement (the switching function of the closed state) is > 0.
  const int bit = engine.element(element).first_bit;
  return engine.switch_value(1u << bit, bit, k, 0.0) > 0.0 ? 1u : 0u;
}

void lower_gap_spring(const model::GapSpring& e, int index, Lowering& out) {
  if (e.hyperbolic()) return lower_hyperbolic_gap(e, index, out);     // (elements/hyperbolic_gap.cpp)
  if (e.capacity_N > 0.0) return lower_yielding_gap(e, index, out);  // (elements/yielding_gap.cpp)
  LoweredElement& el = out.add(0, 1, index, e.side);
  Link l;
  l.a = e.a, l.b = e.b, l.k_N_per_m = e.stiffness_N_per_m, l.c_N_s_per_m = e.damping_N_s_per_m;
  l.has_offset = true, l.offset_m = -e.gap_m;
  l.ledger = DashpotLedger::kDamper;
  l.rate = index;
  el.links[1] = {l};
  el.start = start_engaged;
  SwitchDef& d = el.own[0];
  for (int on = 0; on < 2; ++on) {
    // Closed: its engagement u - gap (the lesser of that and the damper's force, in metres,
    // for a compression-only damper) >= 0; open: its negative >= 0.
    SwitchForm& f = d.form[on];
    f.shape = e.compression_only ? SwitchShape::kDamperForce : SwitchShape::kStretch;
    f.sign = on ? 1.0 : -1.0;
    f.a = e.a, f.b = e.b;
    f.has_g = true, f.g_m = e.gap_m;
    if (e.stiffness_N_per_m > 0.0) {
      f.c_over_k_s = e.damping_N_s_per_m / e.stiffness_N_per_m;
    } else {
      f.damper_without_spring = true;
      f.damped = e.damping_N_s_per_m > 0.0;
    }
  }
  d.cross = cross;
}

}  // namespace bridgepound::integrate::detail
