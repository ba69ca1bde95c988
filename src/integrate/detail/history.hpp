#pragma once
/// One history row (RunResult::history): the engine's and the contact-law engine's.

#include "bridgepound/integrate/simulate.hpp"

namespace bridgepound::integrate::detail {

/// Appends the row of time t: n displacements x, n velocities v, the deck's energy and the
/// ledger.
inline void append_row(History& h, double t, const double* x, const double* v, int n, double deck_energy_J,
                       const Energy& e) {
  h.t_s.push_back(t);
  h.x_m.insert(h.x_m.end(), x, x + n);
  h.v_m_s.insert(h.v_m_s.end(), v, v + n);
  h.deck_energy_J.push_back(deck_energy_J);
  h.energy.push_back(e);
}

}  // namespace bridgepound::integrate::detail
