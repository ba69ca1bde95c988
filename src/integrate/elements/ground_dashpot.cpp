// A linear dashpot from a mass to the ground (the pier's damping, the soil's): force c x'.
// No switch; its energy is damping_J.

#include "../detail/elements.hpp"

namespace bridgepound::integrate::detail {

void lower_ground_dashpot(const model::GroundDashpot& e, int index, Lowering& out) {
  Link l;
  l.a = e.dof, l.c_N_s_per_m = e.damping_N_s_per_m, l.ledger = DashpotLedger::kDamping;
  out.add(1, 0, index, model::Side::kRight).links[0] = {l};
}

}  // namespace bridgepound::integrate::detail
