// A hyperbolic backfill behind a gap (OpenSees' HyperbolicGapMaterial, read in its source:
// model::GapSpring::hyperbolic()), its envelope the piecewise-linear fit of
// model::hyperbolic_fit. With d = u - gap the closure (u = x_a - x_b), its states, four bits
// read as one number:
//   0      open: nothing acts; it closes where d reaches the set s (slot A);
//   1      on the unloading line: F = K_ur (d - s) + c u', where F reaches 0 it opens, where
//          d reaches d_max (slot B, where it last left the envelope) it is on the envelope;
//   2 + j  on the envelope's segment j: F = F_j + K_j (d - d_j) + c u'; where u' turns it
//          unloads (s = d - F / K_ur, d_max = d), where d reaches d_{j+1} it is on the next.
// From open it closes onto the line, or onto the envelope where it has never left it. The
// envelope books F_j du as plastic work and K_j (d - d_j)^2 / 2 (plus the segments before)
// as strain energy; where it leaves the envelope the strain energy becomes the line's,
// F^2 / 2 K_ur, and the difference plastic work (and back where it returns), so that off the
// envelope the plastic work is exactly W(d_max) - F(d_max)^2 / 2 K_ur (W the envelope's
// area): the run's end does the same (LoweredElement::end). Closing is counted, and closing,
// opening, unloading and the return to the envelope ("yield") are events; a segment's end
// is not.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "../detail/engine.hpp"

namespace bridgepound::integrate::detail {

namespace {

constexpr int kBits = 4;
constexpr int kOpen = 0, kLine = 1, kEnvelope = 2;

struct Fill {
  const LoweredElement& el;
  const model::GapSpring& g;
  double d(const Kinematics& k) const { return k.x_at(g.a) - k.x_at(g.b) - g.gap_m; }
  int segments() const { return static_cast<int>(g.envelope_m.size()) - 1; }
  /// The segment of closure d on the envelope.
  int segment(double d) const {
    int j = 0;
    while (j + 1 < segments() && d >= g.envelope_m[static_cast<std::size_t>(j + 1)]) ++j;
    return j;
  }
  /// The envelope's strain energy in the ledger on segment j at d (see the file's head).
  /// (Its link's: the segments before it are the link's stored_J.)
  double envelope_strain(int j, double d) const {
    const Link& l = el.links[kEnvelope + j].front();
    const double h = d - g.envelope_m[static_cast<std::size_t>(j)];
    return l.stored_J + 0.5 * l.k_N_per_m * h * h;
  }
  double line_strain(double f) const { return 0.5 * f * f / g.unload_stiffness_N_per_m; }
};

Fill fill_of(const Engine& engine, int element) {
  const LoweredElement& el = engine.element(element);
  return {el, engine.model().gaps[static_cast<std::size_t>(el.index)]};
}

void cross(Engine& engine, int bit, std::uint32_t& mask, Kinematics& k, double t, RunResult& out) {
  const Fill f = fill_of(engine, engine.switch_def(bit).element);
  const int state = f.el.state(mask), which = bit - f.el.first_bit;
  const double d = f.d(k);
  const int a_slot = f.el.slot, b_slot = static_cast<int>(f.el.param[0]);
  Event ev;
  ev.t_s = t;
  ev.side = f.g.side;
  ev.closing_speed_m_s = k.v_at(f.g.a) - k.v_at(f.g.b);
  engine.event_ends(ev, f.g, f.g.a, f.g.b, k);
  int to = state;
  bool event = true;
  if (state == kOpen) {  // closes: onto the envelope where it never left it, else the line
    ev.kind = EventKind::kClose;
    to = engine.offset(b_slot) > 0.0 ? kLine : kEnvelope;
    if (!Engine::engaged(f.g.label, out)) (f.g.side == model::Side::kLeft ? out.closures_left : out.closures_right) += 1;
  } else if (state == kLine && which == 0) {  // back on the envelope where it left it
    ev.kind = EventKind::kYield;
    const int j = f.segment(engine.offset(b_slot));
    to = kEnvelope + j;
    const double fl = f.g.unload_stiffness_N_per_m * (d - engine.offset(a_slot));
    engine.energy().plastic_J -= f.envelope_strain(j, d) - f.line_strain(fl);
  } else if (state == kLine) {
    ev.kind = EventKind::kOpen, to = kOpen;
  } else if (which == 0) {  // unloads: the line through here at K_ur
    ev.kind = EventKind::kUnload, to = kLine;
    const int j = state - kEnvelope;
    const double fe = model::envelope_force(f.g, d);
    engine.set_offset(a_slot, d - fe / f.g.unload_stiffness_N_per_m);
    engine.set_offset(b_slot, d);
    engine.energy().plastic_J += f.envelope_strain(j, d) - f.line_strain(fe);
  } else {  // the next segment
    to = state + 1, event = false;
  }
  mask = (mask & ~(((1u << kBits) - 1u) << f.el.first_bit)) | (static_cast<std::uint32_t>(to) << f.el.first_bit);
  engine.system(mask);
  if (event) out.events.push_back(ev);
}

double offset_now(const Engine& engine, int element, std::uint32_t mask, const Kinematics& k) {
  // The set: where the fill would be left if it unloaded now.
  const Fill f = fill_of(engine, element);
  if (f.el.state(mask) < kEnvelope) return engine.offset(f.el.slot);
  const double d = f.d(k);
  return d - model::envelope_force(f.g, d) / f.g.unload_stiffness_N_per_m;
}

void end(const Engine& engine, int element, std::uint32_t mask, const Kinematics& k, RunResult& out) {
  // Its plastic work W(d_max) - F(d_max)^2 / 2 K_ur; on the envelope now, the ledger's strain
  // energy there made the line's (what it would give back).
  const Fill f = fill_of(engine, element);
  const int state = f.el.state(mask);
  const double d = f.d(k);
  const double d_max = state >= kEnvelope ? d : engine.offset(static_cast<int>(f.el.param[0]));
  const double fm = model::envelope_force(f.g, d_max);
  if (f.g.label >= 0)
    out.plastic_work_J[static_cast<std::size_t>(f.g.label)] += model::envelope_work(f.g, d_max) - f.line_strain(fm);
  if (state >= kEnvelope) {
    const double moved = f.envelope_strain(state - kEnvelope, d) - f.line_strain(fm);
    out.energy.strain_J -= moved;
    out.energy.plastic_J += moved;
  }
}

std::uint32_t start(const Engine& engine, int element, const Kinematics& k) {
  const Fill f = fill_of(engine, element);
  const double d = f.d(k);
  return d > 0.0 ? static_cast<std::uint32_t>(kEnvelope + f.segment(d)) : 0u;
}

SwitchForm never() {  // 1 m >= 0, whatever the state
  SwitchForm f;
  f.shape = SwitchShape::kSeparation, f.a = kGround, f.b = kGround;
  f.has_g = true, f.g_m = 1.0;
  return f;
}

}  // namespace

void lower_hyperbolic_gap(const model::GapSpring& e, int index, Lowering& out) {
  const int segments = static_cast<int>(e.envelope_m.size()) - 1;
  if (!(e.stiffness_N_per_m > 0.0) || !(e.unload_stiffness_N_per_m > 0.0) || e.compression_only || e.cable ||
      e.recovers || segments < 1 || kEnvelope + segments > (1 << kBits) || e.envelope_N.size() != e.envelope_m.size())
    throw InputError({"", 0, "gap", "", fmt::format("a hyperbolic fill: K_max and K_ur > 0, 1 to {} segments, a plain "
                                                    "damper, its set kept", (1 << kBits) - kEnvelope)});
  LoweredElement& el = out.add(0, kBits, index, e.side);
  el.slot = out.new_offset(0.0);                               // A: the set s
  el.param[0] = static_cast<double>(out.new_offset(0.0));     // B: d_max, where it last left the envelope
  const int b_slot = static_cast<int>(el.param[0]);
  el.offset_now = offset_now, el.end = end, el.label = e.label, el.start = start;
  Link base;
  base.a = e.a, base.b = e.b, base.c_N_s_per_m = e.damping_N_s_per_m;
  base.ledger = DashpotLedger::kDamper, base.rate = index;
  Link line = base;  // K_ur (d - s)
  line.k_N_per_m = e.unload_stiffness_N_per_m;
  line.has_offset = true, line.offset_m = -e.gap_m, line.offset_slot = el.slot, line.offset_scale = -1.0;
  el.links[kLine] = {line};
  double stored = 0.0;  // the segments before each: K_i h_i^2 / 2 summed
  for (int j = 0; j < segments; ++j) {  // F_j + K_j (d - d_j)
    const auto i = static_cast<std::size_t>(j);
    Link seg = base;
    const double h = e.envelope_m[i + 1] - e.envelope_m[i];
    seg.k_N_per_m = (e.envelope_N[i + 1] - e.envelope_N[i]) / h;
    seg.has_offset = true, seg.offset_m = -(e.gap_m + e.envelope_m[i]);
    seg.force_N = e.envelope_N[i];
    seg.stored_J = stored;
    stored += 0.5 * seg.k_N_per_m * h * h;
    el.links[kEnvelope + j] = {seg};
  }
  const SwitchForm none = never();
  SwitchForm closes;  // d - s >= 0 (open: apart until then; on the line: its force >= 0)
  closes.shape = SwitchShape::kStretch, closes.sign = 1.0, closes.a = e.a, closes.b = e.b;
  closes.has_g = true, closes.g_m = e.gap_m, closes.g_slot = el.slot, closes.g_scale = 1.0;
  SwitchForm below_max;  // d_max - d >= 0
  below_max.shape = SwitchShape::kSeparation, below_max.a = e.a, below_max.b = e.b;
  below_max.has_g = true, below_max.g_m = e.gap_m, below_max.g_slot = b_slot, below_max.g_scale = 1.0;
  SwitchForm loading;  // u' >= 0
  loading.shape = SwitchShape::kRate, loading.sign = 1.0, loading.a = e.a, loading.b = e.b;
  for (int b = 0; b < kBits; ++b) {
    SwitchDef& def = el.own[static_cast<std::size_t>(b)];
    def.cross = cross;
    def.by_state.assign(1u << kBits, none);
  }
  // Open: bit 0 closes it ("apart" is -(d - s): the open state's function is d - s <= 0, so
  // it holds while s - d >= 0).
  SwitchForm apart = closes;
  apart.shape = SwitchShape::kSeparation;
  el.own[0].by_state[kOpen] = apart;
  el.own[0].by_state[kLine] = below_max, el.own[1].by_state[kLine] = closes;
  for (int j = 0; j < segments; ++j) {
    el.own[0].by_state[static_cast<std::size_t>(kEnvelope + j)] = loading;
    if (j + 1 < segments) {
      SwitchForm next;  // gap + d_{j+1} - u >= 0
      next.shape = SwitchShape::kSeparation, next.a = e.a, next.b = e.b;
      next.has_g = true, next.g_m = e.gap_m + e.envelope_m[static_cast<std::size_t>(j + 1)];
      el.own[1].by_state[static_cast<std::size_t>(kEnvelope + j)] = next;
    }
  }
}

}  // namespace bridgepound::integrate::detail
