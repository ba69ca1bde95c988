// An elastic-perfectly-plastic spring from a mass to the ground (a yielding column, a
// sliding bearing on a seat) or between two masses (a hinge's sliding bearing; x is then
// x_dof - x_other): with the plastic offset x_p (a moving offset of the run), the
// force is k (x - x_p) while |k (x - x_p)| < F_y. Its two bits are the yielding states:
// bit 0 yielding in +x, bit 1 in -x (never both). Elastic, each bit's function is the
// margin to yield in metres, F_y/k -+ (x - x_p); yielding, the force is the constant +-F_y
// (its work F_y |dx| is plastic_J, the spring's energy F_y^2 / 2k stored meanwhile) and the
// bit's function is the velocity in the yielding direction, which unloads the spring where
// it turns: x_p = x -+ F_y/k, so the force is continuous. Yield and unloading are events.
//
// Between events its states run in the recurrence kernels like any other: the kernel's
// loads are formed anew after the offset moves, and the constant force's work is booked
// there as a potential (Recurrence::loads_move, has_forces; the Rate kernels).

#include <fmt/format.h>

#include "../detail/engine.hpp"

namespace bridgepound::integrate::detail {

namespace {

void cross(Engine& engine, int bit, std::uint32_t& mask, Kinematics& k, double t, RunResult& out) {
  const int e = engine.switch_def(bit).element;
  const LoweredElement& el = engine.element(e);
  const model::ElastoPlasticSpring& s = engine.model().plastic_springs[static_cast<std::size_t>(el.index)];
  const bool positive = bit == el.first_bit;
  const bool yielding = !((mask >> bit) & 1u);
  const double xy = s.yield_force_N / s.stiffness_N_per_m;
  if (!yielding) {
    const double now = k.x_at(s.dof) - k.x_at(s.other) - (positive ? xy : -xy);
    if (s.label >= 0) out.plastic_work_J[static_cast<std::size_t>(s.label)] += s.yield_force_N * std::abs(now - engine.offset(el.slot));
    engine.set_offset(el.slot, now);
  }
  mask ^= 1u << bit;
  engine.system(mask);
  Event ev;
  ev.t_s = t;
  ev.side = s.side;
  ev.kind = yielding ? EventKind::kYield : EventKind::kUnload;
  ev.closing_speed_m_s = k.v_at(s.dof) - k.v_at(s.other);
  engine.event_ends(ev, s, s.dof, s.other, k);
  out.events.push_back(ev);
  if (yielding) (void)Engine::engaged(s.label, out);
}

double offset_now(const Engine& engine, int element, std::uint32_t mask, const Kinematics& k) {
  const LoweredElement& el = engine.element(element);
  const model::ElastoPlasticSpring& s = engine.model().plastic_springs[static_cast<std::size_t>(el.index)];
  const double xy = s.yield_force_N / s.stiffness_N_per_m, x = k.x_at(s.dof) - k.x_at(s.other);
  switch (el.state(mask)) {
    case 1: return x - xy;  // yielding in +x
    case 2: return x + xy;  // ... in -x
    default: return engine.offset(el.slot);
  }
}

std::uint32_t start(const Engine& engine, int element, const Kinematics& k) {
  const LoweredElement& el = engine.element(element);
  const model::ElastoPlasticSpring& s = engine.model().plastic_springs[static_cast<std::size_t>(el.index)];
  const double force = s.stiffness_N_per_m * (k.x_at(s.dof) - k.x_at(s.other) - engine.offset(el.slot));
  if (std::abs(force) > s.yield_force_N * (1.0 + 1e-12))
    throw InputError({"", 0, "initial", fmt::format("{} N", force),
                      fmt::format("an elastic-plastic spring's initial force within its yield force, {} N",
                                  s.yield_force_N)});
  return 0u;  // elastic (at the yield force exactly, it yields at its first step)
}

}  // namespace

void lower_elastoplastic_spring(const model::ElastoPlasticSpring& e, int index, Lowering& out) {
  if (!(e.stiffness_N_per_m > 0.0) || !(e.yield_force_N > 0.0))
    throw InputError({"", 0, "plastic spring", "", "an elastic-plastic spring with stiffness > 0 and yield force > 0"});
  LoweredElement& el = out.add(4, 2, index, e.side);
  el.slot = out.new_offset(e.initial_offset_m);
  el.offset_now = offset_now, el.plastic_force_N = e.yield_force_N, el.label = e.label;
  const double xy = e.yield_force_N / e.stiffness_N_per_m;
  Link elastic;  // k (x - x_p)
  elastic.a = e.dof, elastic.b = e.other, elastic.k_N_per_m = e.stiffness_N_per_m;
  elastic.has_offset = true, elastic.offset_slot = el.slot, elastic.offset_scale = -1.0;
  el.links[0] = {elastic};
  for (int sign : {1, -1}) {  // yielding in +x (state 1) and -x (state 2): the force +-F_y
    Link y;
    y.a = e.dof, y.b = e.other, y.force_N = sign * e.yield_force_N, y.stored_J = 0.5 * e.yield_force_N * xy;
    el.links[sign > 0 ? 1 : 2] = {y};
  }
  el.start = start;
  for (int b = 0; b < 2; ++b) {
    SwitchDef& d = el.own[static_cast<std::size_t>(b)];
    SwitchForm& margin = d.form[0];
    margin.a = e.dof, margin.b = e.other, margin.has_g = true, margin.g_slot = el.slot, margin.g_scale = 1.0;
    if (b == 0) {
      margin.shape = SwitchShape::kSeparation, margin.g_m = xy;  // (x_p + F_y/k) - x >= 0
    } else {
      margin.shape = SwitchShape::kStretch, margin.g_m = -xy;  // x - (x_p - F_y/k) >= 0
    }
    SwitchForm& loading = d.form[1];  // still moving into yield: +-x' >= 0
    loading.shape = SwitchShape::kRate, loading.a = e.dof, loading.b = e.other, loading.sign = b == 0 ? 1.0 : -1.0;
    d.cross = cross;
  }
}

}  // namespace bridgepound::integrate::detail
