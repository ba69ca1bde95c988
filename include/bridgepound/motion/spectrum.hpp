#pragma once
/// The linear elastic response spectrum of a record (docs/theory.md §10a): for each period
/// T the peak |u| of a damped single-degree-of-freedom oscillator, u'' + 2 zeta w u' + w^2 u
/// = -a_g(t), from rest, w = 2 pi / T, with a_g linear between samples as every analysis
/// applies it. Integrated exactly (Nigam and Jennings' recurrence, literature.md §5.3) from
/// sample to sample, and the peak found inside the steps too (where u' changes sign, its
/// root on the exact trajectory), so no step size enters the answer.

#include <vector>

#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::motion {

struct SpectrumPoint {
  double period_s = 0.0;
  double sd_m = 0.0;          ///< peak |u|, relative displacement
  double psv_m_s = 0.0;       ///< pseudo-velocity w Sd
  double psa_m_s2 = 0.0;      ///< pseudo-acceleration w^2 Sd
  double peak_time_s = 0.0;   ///< when |u| peaks
};

/// The spectrum at each period (each > 0), damping ratio zeta in [0, 1). Throws
/// InputError for a period <= 0 or zeta out of range.
std::vector<SpectrumPoint> response_spectrum(const GroundMotion& record, double zeta,
                                             const std::vector<double>& periods_s);

/// The periods a spectrum is drawn at by default: 0.02 to 10 s, 120 log-spaced.
std::vector<double> default_spectrum_periods();

}  // namespace bridgepound::motion
