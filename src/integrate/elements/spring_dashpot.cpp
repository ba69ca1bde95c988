// A spring and a dashpot between two masses (or a mass and the ground): with u = x_a - x_b,
// force k u + c u' (a bearing; a column between two frames). No switch; its dashpot's
// energy is damping_J. Between two masses it couples their dofs: the states take the
// general kernel (dense recurrence) rather than the lanes.

#include "../detail/elements.hpp"

namespace bridgepound::integrate::detail {

void lower_spring_dashpot(const model::SpringDashpot& e, int index, Lowering& out) {
  Link l;
  l.a = e.a, l.b = e.b, l.k_N_per_m = e.stiffness_N_per_m, l.c_N_s_per_m = e.damping_N_s_per_m;
  l.ledger = DashpotLedger::kDamping;
  out.add(5, 0, index, model::Side::kRight).links[0] = {l};
}

}  // namespace bridgepound::integrate::detail
