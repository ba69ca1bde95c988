#pragma once
/// The state SharedStart keeps (include/bridgepound/integrate/simulate.hpp): where an
/// analysis' first kernel run ended, and the key that says which analyses may start there.

#include <array>
#include <mutex>
#include <vector>

#include "bridgepound/integrate/simulate.hpp"

namespace bridgepound::integrate::detail {

struct StartState {
  double dt_s = 0.0;  ///< the key: the engine's step, its macro step, the integrator
  int macro = 0;      ///< (and the exact one's bound on its series), the initial state
  int integrator = 0;
  double series_rate = 0.0;
  std::array<double, 2 * model::kMaxDof> initial{};
  long n = 0;  ///< the rest: where the kernel stopped, and what it had changed
  double t_s = 0.0;
  std::array<double, 3 * model::kMaxDof> xva{};
  Energy energy;
  double max_residual_J = 0.0, max_abs_input_J = 0.0;
  double deck_max_x_m = 0.0, deck_min_x_m = 0.0, deck_peak_abs_x_m = 0.0, deck_peak_time_s = 0.0;
  long wide_kernel_steps = 0;
};

}  // namespace bridgepound::integrate::detail

namespace bridgepound::integrate {

struct SharedStart::Kept {
  /// The state kept for `key`'s key fields, into key; false where none is.
  bool find(detail::StartState& key);
  /// Keeps s unless one with its key is kept already (up to 16 keys).
  void keep(const detail::StartState& s);
  mutable std::mutex mutex;
  std::vector<detail::StartState> states;
  long reused = 0;
};

}  // namespace bridgepound::integrate
