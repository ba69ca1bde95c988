// A spring behind a gap with a capacity (a backfill that reaches its passive capacity and
// keeps its set: OpenSees' ElasticPPGap with `damage`; model::GapSpring with capacity_N >
// 0). With u = x_a - x_b and the set s (a moving offset of the run, 0 at the start), it
// pushes b forward and a back with k (u - gap - s) + c u' while closed, at most P + c u':
// while at P the fill gives way and s grows with u. Its two bits: bit 0 set while it yields
// (the force P, its work P |du| plastic_J, the spring's P^2 / 2k stored meanwhile), bit 1
// set while the gap is open (nothing acts). Closed and elastic, bit 0's function is the
// margin to the capacity in metres, gap + s + P/k - u, and bit 1's the engagement
// u - gap - s; yielding, bit 0's is u' (still pushing into the fill), where it turns the
// spring unloads, s = u - gap - P/k; open, bit 1's is gap + s - u. Every crossing is an
// event (yield, unload, open, close) on the gap's side; a closing is counted as one.
//
// A fill that recovers its set (GapSpring::recovers: ElasticPPGap without `damage`): where
// its force returns to 0 with a set s > 0 it does not open but recovers, its zero-force
// point following u back towards the original gap (s = u - gap, nothing acting), until
// u' turns (it closes there, s kept) or s reaches 0 (it is open: bits 1 and 0 both set
// while it recovers, bit 1 alone while open). Its functions depend on both bits
// (SwitchDef::by_state): recovering, bit 0's is -u' (still opening) and bit 1's u - gap.

#include <fmt/format.h>

#include "../detail/engine.hpp"

namespace bridgepound::integrate::detail {

namespace {

void cross(Engine& engine, int bit, std::uint32_t& mask, Kinematics& k, double t, RunResult& out) {
  const LoweredElement& el = engine.element(engine.switch_def(bit).element);
  const model::GapSpring& g = engine.model().gaps[static_cast<std::size_t>(el.index)];
  const bool was_set = (mask >> bit) & 1u;
  Event ev;
  ev.t_s = t;
  ev.side = g.side;
  ev.closing_speed_m_s = k.v_at(g.a) - k.v_at(g.b);
  if (g.cable) engine.event_ends(ev, g, g.b, g.a, k);  // (its left end is b)
  else engine.event_ends(ev, g, g.a, g.b, k);
  if (bit == el.first_bit) {
    ev.kind = was_set ? EventKind::kUnload : EventKind::kYield;
    if (was_set) {  // the set where the force is P: continuous into the elastic state
      const double now = k.x_at(g.a) - k.x_at(g.b) - g.gap_m - g.capacity_N / g.stiffness_N_per_m;
      if (g.label >= 0) out.plastic_work_J[static_cast<std::size_t>(g.label)] += g.capacity_N * std::abs(now - engine.offset(el.slot));
      engine.set_offset(el.slot, now);
    }
  } else {
    ev.kind = g.cable ? (was_set ? EventKind::kTaut : EventKind::kSlack) : (was_set ? EventKind::kClose : EventKind::kOpen);
    if (was_set && !Engine::engaged(g.label, out)) (g.side == model::Side::kLeft ? out.closures_left : out.closures_right) += 1;
  }
  mask ^= 1u << bit;
  engine.system(mask);
  out.events.push_back(ev);
}

/// A recovering fill's crossings: from closed (0) to yielding (1) or, its force at 0, to
/// recovering (3) or open (2); yielding to closed where u' turns; recovering to closed
/// where u' turns (s = u - gap kept) or to open where s reaches 0; open to closed.
void cross_recovering(Engine& engine, int bit, std::uint32_t& mask, Kinematics& k, double t, RunResult& out) {
  const LoweredElement& el = engine.element(engine.switch_def(bit).element);
  const model::GapSpring& g = engine.model().gaps[static_cast<std::size_t>(el.index)];
  const int state = el.state(mask);
  const double u = k.x_at(g.a) - k.x_at(g.b);
  Event ev;
  ev.t_s = t;
  ev.side = g.side;
  ev.closing_speed_m_s = k.v_at(g.a) - k.v_at(g.b);
  engine.event_ends(ev, g, g.a, g.b, k);
  int to = state;
  bool event = true;
  if (state == 0 && bit == el.first_bit) {
    ev.kind = EventKind::kYield, to = 1;
  } else if (state == 0) {
    ev.kind = EventKind::kOpen;
    to = engine.offset(el.slot) > Engine::kPositionTol ? 3 : 2;
    if (to == 2 && engine.offset(el.slot) != 0.0) engine.set_offset(el.slot, 0.0);  // (a set within rounding)
  } else if (state == 1) {
    ev.kind = EventKind::kUnload, to = 0;
    const double now = u - g.gap_m - g.capacity_N / g.stiffness_N_per_m;
    if (g.label >= 0) out.plastic_work_J[static_cast<std::size_t>(g.label)] += g.capacity_N * std::abs(now - engine.offset(el.slot));
    engine.set_offset(el.slot, now);
  } else if (state == 3 && bit == el.first_bit) {
    ev.kind = EventKind::kClose, to = 0;
    engine.set_offset(el.slot, std::max(0.0, u - g.gap_m));
  } else if (state == 3) {
    to = 2, event = false;  // (fully recovered: open behind the original gap)
    engine.set_offset(el.slot, 0.0);
  } else {
    ev.kind = EventKind::kClose, to = 0;
  }
  if (event && ev.kind == EventKind::kClose && !Engine::engaged(g.label, out))
    (g.side == model::Side::kLeft ? out.closures_left : out.closures_right) += 1;
  mask = (mask & ~(3u << el.first_bit)) | (static_cast<std::uint32_t>(to) << el.first_bit);
  engine.system(mask);
  if (event) out.events.push_back(ev);
}

double offset_now(const Engine& engine, int element, std::uint32_t mask, const Kinematics& k) {
  const LoweredElement& el = engine.element(element);
  const model::GapSpring& g = engine.model().gaps[static_cast<std::size_t>(el.index)];
  const double u = k.x_at(g.a) - k.x_at(g.b);
  if (el.state(mask) == 1) return u - g.gap_m - g.capacity_N / g.stiffness_N_per_m;  // yielding
  if (el.state(mask) == 3) return std::max(0.0, u - g.gap_m);                       // recovering
  return engine.offset(el.slot);
}

std::uint32_t start(const Engine& engine, int element, const Kinematics& k) {
  const LoweredElement& el = engine.element(element);
  const model::GapSpring& g = engine.model().gaps[static_cast<std::size_t>(el.index)];
  const double closure = k.x_at(g.a) - k.x_at(g.b) - g.gap_m;
  if (g.stiffness_N_per_m * closure > g.capacity_N * (1.0 + 1e-12))
    throw InputError({"", 0, "initial", fmt::format("{} N", g.stiffness_N_per_m * closure),
                      fmt::format("a backfill's initial force within its capacity, {} N", g.capacity_N)});
  return closure > 0.0 ? 0u : 2u;  // closed and elastic, or open
}

}  // namespace

void lower_yielding_gap(const model::GapSpring& e, int index, Lowering& out) {
  if (!(e.stiffness_N_per_m > 0.0) || e.compression_only)
    throw InputError({"", 0, "gap", "", "a gap spring with a capacity: stiffness > 0, and a plain damper"});
  LoweredElement& el = out.add(0, 2, index, e.side);
  el.slot = out.new_offset(0.0);
  el.offset_now = offset_now, el.plastic_force_N = e.capacity_N, el.label = e.label;
  const double xy = e.capacity_N / e.stiffness_N_per_m;
  Link elastic;  // k (u - gap - s) + c u'
  elastic.a = e.a, elastic.b = e.b, elastic.k_N_per_m = e.stiffness_N_per_m, elastic.c_N_s_per_m = e.damping_N_s_per_m;
  elastic.has_offset = true, elastic.offset_m = -e.gap_m, elastic.offset_slot = el.slot, elastic.offset_scale = -1.0;
  elastic.ledger = DashpotLedger::kDamper;
  elastic.rate = index;
  Link yielding = elastic;  // P + c u'
  yielding.k_N_per_m = 0.0, yielding.has_offset = false, yielding.offset_m = 0.0, yielding.offset_slot = -1;
  yielding.offset_scale = 0.0;
  yielding.force_N = e.capacity_N, yielding.stored_J = 0.5 * e.capacity_N * xy;
  el.links[0] = {elastic};
  el.links[1] = {yielding};
  el.start = start;
  SwitchDef& y = el.own[0];
  SwitchForm& margin = y.form[0];  // gap + s + P/k - u >= 0
  margin.shape = SwitchShape::kSeparation, margin.a = e.a, margin.b = e.b;
  margin.has_g = true, margin.g_m = e.gap_m + xy, margin.g_slot = el.slot, margin.g_scale = 1.0;
  SwitchForm& loading = y.form[1];  // u' >= 0
  loading.shape = SwitchShape::kRate, loading.a = e.a, loading.b = e.b, loading.sign = 1.0;
  y.cross = cross;
  SwitchDef& o = el.own[1];
  SwitchForm& engaged = o.form[0];  // u - gap - s >= 0
  engaged.shape = SwitchShape::kStretch, engaged.sign = 1.0, engaged.a = e.a, engaged.b = e.b;
  engaged.has_g = true, engaged.g_m = e.gap_m, engaged.g_slot = el.slot, engaged.g_scale = 1.0;
  SwitchForm& apart = o.form[1];  // gap + s - u >= 0
  apart = engaged;
  apart.shape = SwitchShape::kSeparation;
  o.cross = cross;
  if (!e.recovers) return;
  // By state (bit 0, bit 1): closed, yielding, open, recovering.
  y.cross = o.cross = cross_recovering;
  SwitchForm opening = loading;  // -u' >= 0
  opening.sign = -1.0;
  SwitchForm set_left = engaged;  // u - gap >= 0
  set_left.has_g = true, set_left.g_m = e.gap_m, set_left.g_slot = -1, set_left.g_scale = 0.0;
  y.by_state = {margin, loading, margin, opening};
  o.by_state = {engaged, engaged, apart, set_left};
}

}  // namespace bridgepound::integrate::detail
