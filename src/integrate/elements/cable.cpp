// A tension-only cable (a hinge restrainer) from a to b with slack s: with u = x_b - x_a it
// is taut while u > s and then pulls the two together with k (u - s) + c u' (its dashpot's
// energy: damping_J); slack, it exerts nothing. Its bit is set while taut; a crossing is
// an event (taut, slack). Lowered as a gap spring from b to a, whose u is x_b - x_a.

#include "../detail/engine.hpp"
#include "../detail/switching.hpp"

namespace bridgepound::integrate::detail {

namespace {

void cross(Engine& engine, int bit, std::uint32_t& mask, Kinematics& k, double t, RunResult& out) {
  const LoweredElement& el = engine.element(engine.switch_def(bit).element);
  const model::Cable& c = engine.model().cables[static_cast<std::size_t>(el.index)];
  const bool taking_up = !((mask >> bit) & 1u);
  mask ^= 1u << bit;
  Event ev;
  ev.t_s = t;
  ev.side = c.side;
  ev.kind = taking_up ? EventKind::kTaut : EventKind::kSlack;
  ev.closing_speed_m_s = k.v_at(c.b) - k.v_at(c.a);  // the rate of stretch
  engine.event_ends(ev, c, c.a, c.b, k);
  out.events.push_back(ev);
  if (taking_up) (void)Engine::engaged(c.label, out);
}

}  // namespace

void lower_cable(const model::Cable& e, int index, Lowering& out) {
  LoweredElement& el = out.add(3, 1, index, e.side);
  Link l;
  l.a = e.b, l.b = e.a, l.k_N_per_m = e.stiffness_N_per_m, l.c_N_s_per_m = e.damping_N_s_per_m;
  l.has_offset = true, l.offset_m = -e.slack_m;
  l.ledger = DashpotLedger::kDamping;
  el.links[1] = {l};
  el.start = start_engaged;
  SwitchDef& d = el.own[0];
  for (int on = 0; on < 2; ++on) {
    SwitchForm& f = d.form[on];  // taut: u - s >= 0; slack: s - u >= 0 (as -(u - s))
    f.shape = SwitchShape::kStretch, f.sign = on ? 1.0 : -1.0;
    f.a = e.b, f.b = e.a;
    f.has_g = true, f.g_m = e.slack_m;
  }
  d.cross = cross;
}

}  // namespace bridgepound::integrate::detail
