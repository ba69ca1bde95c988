// Two masses that collide by Newton's law (model 2's deck and abutment; physics.md, Model
// 2): separation d = gap - (x_a - x_b) >= 0; at d = 0 with closing speed w = x_a' - x_b' > 0
// the relative velocity is reversed and scaled by e, momentum conserved. Rebounds that
// would die away within kChatterTime (and e = 0) collapse plastically into persistent
// contact: the pair moves as one body (its bit set, a constraint) while the contact force
// presses it together, and parts where that force reaches zero.

#include <utility>

#include "../detail/engine.hpp"
#include "../detail/switching.hpp"

namespace bridgepound::integrate::detail {

namespace {

/// The ends an event reports as "deck" and "abut": the deck and the other (the source
/// study's bridge), or a and b (a bridge of frames).
std::pair<int, int> reported(const Engine& engine, const model::ImpactPair& p) {
  if (!engine.model().frames.empty()) return {p.a, p.b};
  const int deck = engine.deck();
  return {deck, p.a == deck ? p.b : p.a};
}

/// The deck's kinetic energy lost from `before` to `after`: the deck's (the source study's
/// bridge), or every frame's (a bridge of frames).
double deck_loss(const Engine& engine, const Vec& before, const Vec& after) {
  auto lost = [&](int i) { return 0.5 * engine.mass(i) * (before(i) * before(i) - after(i) * after(i)); };
  if (engine.model().frames.empty()) return lost(engine.deck());
  double sum = 0.0;
  for (const int i : engine.model().frames) sum += lost(i);
  return sum;
}

const model::ImpactPair& pair_of(const Engine& engine, int bit) {
  return engine.model().impacts[static_cast<std::size_t>(engine.element(engine.switch_def(bit).element).index)];
}

/// Persistent contact from k if the pair would press together: the state with bit set,
/// k projected onto its constraint; false (nothing changed) where it would pull apart.
bool try_stick(Engine& engine, std::uint32_t& mask, int bit, Kinematics& k, double t) {
  const std::uint32_t stuck = mask | (1u << bit);
  engine.system(stuck);
  Kinematics trial = k;
  engine.equilibrium(stuck, trial, t);
  // Stick unless the bodies would pull apart: a contact force of zero (to the tolerance
  // that ends a contact) counts as pressing, so touching bodies that start to press at rest
  // (a gap of 0 at t = 0) stick instead of colliding at zero speed again and again.
  if (engine.contact_force(stuck, trial, t, engine.switch_def(bit).element) < -engine.force_tolerance()) return false;
  mask = stuck;
  // Project onto the constraint so the separation is zero to rounding.
  const StateSystem& sys = engine.system(mask);
  const Vec q = engine.reduce(sys, k.x), qd = engine.reduce(sys, k.v);
  Kinematics proj;
  engine.expand(sys, q, qd, Vec::Zero(sys.r), proj);
  k.x = proj.x;
  k.v = proj.v;
  return true;
}

void impact(Engine& engine, int bit, std::uint32_t& mask, Kinematics& k, double t, RunResult& out) {
  // The colliding bodies are the groups of masses that move together in this state: a
  // deck already in persistent contact with one abutment hits the other with both masses.
  const model::ImpactPair& p = pair_of(engine, bit);
  const StateSystem& sys = engine.system(mask);
  const int n = sys.n;
  const int ga = sys.group[p.a], gb = sys.group[p.b];
  const double ma = sys.mr(ga), mb = sys.mr(gb);
  auto kick = [&](Kinematics& state, int group, double dv) {
    for (int j = 0; j < n; ++j)
      if (sys.group[j] == group) state.v(j) += dv;
  };
  const auto [deck, abut] = reported(engine, p);
  Energy& energy = engine.energy();
  Event ev;
  ev.t_s = t;
  ev.side = p.side;
  ev.kind = EventKind::kImpact;
  ev.element = p.label;
  const double w = k.v(p.a) - k.v(p.b);  // closing speed
  ev.closing_speed_m_s = w;
  ev.deck_v_before_m_s = k.v(deck);
  ev.abut_v_before_m_s = k.v(abut);
  const Vec v_before = k.v;
  if (w > 0.0) {
    const double e = p.restitution;
    kick(k, ga, -(1.0 + e) * mb / (ma + mb) * w);
    kick(k, gb, (1.0 + e) * ma / (ma + mb) * w);
    ev.dissipated_J = (1.0 - e * e) * ma * mb * w * w / (2.0 * (ma + mb));
    ev.deck_loss_J = deck_loss(engine, v_before, k.v);
  }
  ev.deck_v_after_m_s = k.v(deck);
  ev.abut_v_after_m_s = k.v(abut);
  energy.impact_dissipated_J += ev.dissipated_J;
  energy.deck_impact_loss_J += ev.deck_loss_J;
  if (!Engine::engaged(p.label, out)) (p.side == model::Side::kLeft ? out.impacts_left : out.impacts_right) += 1;
  out.events.push_back(ev);
  const int impacts = ++engine.impacts_this_step();

  // Persistent contact: e = 0, or rebounds that would die away within a tiny time
  // (chatter), become one body while the contact force is compressive.
  const double ws = -(k.v(p.a) - k.v(p.b));  // separating speed after the impact
  bool collapse = p.restitution == 0.0 || ws <= 0.0 || impacts > Engine::kMaxEventsPerStep / 2;
  if (!collapse) {
    Kinematics free = k;
    engine.equilibrium(mask, free, t);
    const double dd = -(free.a(p.a) - free.a(p.b));  // separation acceleration
    if (dd < 0.0) {
      const double t_next = 2.0 * ws / -dd;
      const double t_chatter = t_next / (1.0 - p.restitution + 1e-300);
      // An absolute threshold, the same at every dt: a threshold tied to dt would resolve
      // more of each chatter at finer steps and make the impact sequence converge at first
      // order only.
      collapse = t_chatter < Engine::kChatterTime;
    }
  }
  if (!collapse) return;
  const Kinematics before = k;
  std::uint32_t m2 = mask;
  // Plastic collapse of the remaining relative velocity, then stick if pressed together.
  const double wr = k.v(p.a) - k.v(p.b);
  Kinematics plastic = k;
  kick(plastic, ga, -mb / (ma + mb) * wr);
  kick(plastic, gb, ma / (ma + mb) * wr);
  if (!try_stick(engine, m2, bit, plastic, t)) return;
  Event c;
  c.t_s = t;
  c.side = p.side;
  c.kind = EventKind::kContactBegin;
  c.element = p.label;
  c.closing_speed_m_s = wr;
  c.deck_v_before_m_s = before.v(deck);
  c.abut_v_before_m_s = before.v(abut);
  c.deck_v_after_m_s = plastic.v(deck);
  c.abut_v_after_m_s = plastic.v(abut);
  c.dissipated_J = engine.kinetic(before.v) - engine.kinetic(plastic.v);
  c.deck_loss_J = deck_loss(engine, before.v, plastic.v);
  energy.impact_dissipated_J += c.dissipated_J;
  energy.deck_impact_loss_J += c.deck_loss_J;
  out.events.push_back(c);
  mask = m2;
  k = plastic;
}

void cross(Engine& engine, int bit, std::uint32_t& mask, Kinematics& k, double t, RunResult& out) {
  if (!((mask >> bit) & 1u)) {
    impact(engine, bit, mask, k, t, out);
    return;
  }
  mask ^= 1u << bit;  // contact force reached zero: part
  const model::ImpactPair& p = pair_of(engine, bit);
  Event ev;
  ev.t_s = t;
  ev.side = p.side;
  ev.kind = EventKind::kContactEnd;
  ev.element = p.label;
  const auto [deck, abut] = reported(engine, p);
  ev.deck_v_before_m_s = ev.deck_v_after_m_s = k.v(deck);
  ev.abut_v_before_m_s = ev.abut_v_after_m_s = k.v(abut);
  out.events.push_back(ev);
}

std::uint32_t start(const Engine& engine, int element, const Kinematics& k) {
  const int bit = engine.element(element).first_bit;
  const double separation = engine.switch_value(0u, bit, k, 0.0);
  if (separation < -Engine::kPositionTol) model::throw_initial_overlap("", engine.element(element).side, separation);
  return 0u;
}

}  // namespace

void lower_impact_pair(const model::ImpactPair& e, int index, Lowering& out) {
  LoweredElement& el = out.add(2, 1, index, e.side);
  el.constraints[1] = {Constraint{e.a, e.b, e.gap_m}};
  el.start = start;
  SwitchDef& d = el.own[0];
  SwitchForm& apart = d.form[0];  // gap - (x_a - x_b) >= 0
  apart.shape = SwitchShape::kSeparation, apart.a = e.a, apart.b = e.b, apart.has_g = true, apart.g_m = e.gap_m;
  SwitchForm& stuck = d.form[1];  // the contact force >= 0
  stuck.shape = SwitchShape::kContactForce, stuck.constraint = 0;
  d.cross = cross;
}

}  // namespace bridgepound::integrate::detail
