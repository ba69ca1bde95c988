#pragma once
/// The integrator of model 2 with contact elements (docs/theory.md, section 14).
///
/// Method: explicit Dormand-Prince 5(4) (Dormand and Prince 1980; Hairer, Norsett and Wanner,
/// Solving ODEs I, II.4 and II.6) with its 4th-order dense output, adaptive step with the
/// error of the embedded 4th-order solution held below rtol (mixed absolute/relative,
/// RMS norm). The state is (x, x', E_in, E_c, E_d per pair): the energy terms are
/// integrated as ODE states by the same steps, so the energy balance closes to the
/// integrator's tolerance. Steps end at every record sample (a_g is linear between samples,
/// so each step sees a smooth load) and at every output time. Every switch of a contact
/// element between smooth branches (contact begins: delta crosses 0 upward; ends: delta
/// crosses 0 downward; kelvin-voigt and hertzdamp force formula crossing 0; jankowski's
/// delta' = 0) and of a bilinear soil spring (x = 0) is located on the dense output by
/// Boost.Math TOMS 748, the step retaken to exactly that time and the branch switched there.

#include <vector>

#include "bridgepound/contact/contact.hpp"
#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::contact {

struct ContactSettings {
  /// Relative tolerance of the local error. Absolute floors: rtol x 1 mm on displacements,
  /// rtol x 1 cm/s on velocities, rtol x (kinetic energy of all masses at 1 cm/s) on energies.
  double rtol = 1e-10;
  double output_dt_s = 0.0;     ///< history grid (0: the record's dt); steps also end there
  int output_stride = 1;        ///< history every n-th grid point (and the last)
  bool record_history = true;
  long max_steps = 20'000'000;  ///< a NumericalError beyond
  /// hertzdamp: a contact that begins slower than this uses it as v0 (the law divides by
  /// v0); counted in ContactResult::slow_starts.
  double hertzdamp_min_v0_m_s = 1e-3;
};

/// One contact episode of a pair: from delta crossing 0 upward to delta crossing 0 downward.
struct Episode {
  int pair = 0;
  model::Side side = model::Side::kRight;
  bool complete = false;             ///< false: still in contact at the end of the run
  double t_begin_s = 0.0;
  double t_end_s = 0.0;              ///< the run's end if not complete
  double closing_speed_m_s = 0.0;    ///< delta' at the start (> 0)
  double separation_speed_m_s = 0.0; ///< -delta' at the end
  double restitution = 0.0;          ///< separation / closing speed (complete episodes)
  double max_penetration_m = 0.0;    ///< at accepted step ends and events
  double peak_force_N = 0.0;         ///< likewise
  double dissipated_J = 0.0;         ///< the element's damping work over the episode
  double deck_loss_J = 0.0;          ///< 1/2 m_d (v_d(begin)^2 - v_d(end)^2)
  double a_v_before_m_s = 0.0, b_v_before_m_s = 0.0;  ///< velocities of the pair's ends
  double a_v_after_m_s = 0.0, b_v_after_m_s = 0.0;
};

struct ContactResult {
  /// The fields simulate() fills, with these meanings: events = one kImpact per episode
  /// (t at its start, velocities before at the start and after at the end, dissipated_J the
  /// element's damping work, deck_loss_J as in Episode); impacts_left/right = episodes
  /// begun; energy.impact_dissipated_J = the contact elements' damping work; strain_J
  /// includes their elastic potential; steps = accepted Runge-Kutta steps, substeps = events.
  integrate::RunResult run;
  std::vector<Episode> episodes;
  long accepted_steps = 0;
  long rejected_steps = 0;
  long events = 0;
  int slow_starts = 0;               ///< hertzdamp contacts that began below hertzdamp_min_v0_m_s
};

/// Runs `model` under `motion` (already prepared) from its initial state. Throws
/// NumericalError (with the time) for a non-finite state, a step size that underflows,
/// more than max_steps steps or an event that cannot be located.
ContactResult simulate_contact(const ContactModel& model, const motion::GroundMotion& motion,
                               const ContactSettings& settings);

}  // namespace bridgepound::contact
