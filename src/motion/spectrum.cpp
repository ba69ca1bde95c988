// The exact response spectrum of a record: Nigam and Jennings' recurrence for a linear
// SDOF under a load linear over each step (literature.md §5.3, Chopra §5.2), and the peak
// inside a step where the velocity changes sign, found on the exact trajectory.

#include "bridgepound/motion/spectrum.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/interrupt.hpp"

namespace bridgepound::motion {

namespace {

/// The step of length h from (u, v) under a load per unit mass p(s) = p0 + (p1 - p0) s / h
/// (here p = -a_g): (u, v) at its end, by the recurrence's coefficients for h.
struct Step {
  double A, B, C, D, Ad, Bd, Cd, Dd;  // u1 = A u + B v + C p0 + D p1; v1 = Ad u + Bd v + Cd p0 + Dd p1
  Step(double w, double zeta, double h) {
    const double r = std::sqrt(1.0 - zeta * zeta), wd = w * r, E = std::exp(-zeta * w * h);
    const double s = std::sin(wd * h), c = std::cos(wd * h), k = w * w;  // (unit mass: k = w^2)
    A = E * (zeta / r * s + c);
    B = E * s / wd;
    C = (2.0 * zeta / (w * h) + E * (((1.0 - 2.0 * zeta * zeta) / (wd * h) - zeta / r) * s -
                                      (1.0 + 2.0 * zeta / (w * h)) * c)) / k;
    D = (1.0 - 2.0 * zeta / (w * h) + E * ((2.0 * zeta * zeta - 1.0) / (wd * h) * s + 2.0 * zeta / (w * h) * c)) / k;
    Ad = -E * w / r * s;
    Bd = E * (c - zeta / r * s);
    Cd = (-1.0 / h + E * ((w / r + zeta / (h * r)) * s + c / h)) / k;
    Dd = (1.0 - E * (zeta / r * s + c)) / (k * h);
  }
};

/// The peak |u| inside the step [0, h] from (u0, v0) with load p0 .. p1 (slope q = (p1 - p0) / h),
/// where v changes sign: the root of v by bisection on the exact solution, refined by the
/// secant; returns |u| there and its time from the step's start.
std::pair<double, double> interior_peak(double w, double zeta, double h, double u0, double v0, double p0,
                                        double p1) {
  const double q = (p1 - p0) / h;
  auto at = [&](double tau, double& u, double& v) {
    const Step s(w, zeta, tau);
    const double pt = p0 + q * tau;
    u = s.A * u0 + s.B * v0 + s.C * p0 + s.D * pt;
    v = s.Ad * u0 + s.Bd * v0 + s.Cd * p0 + s.Dd * pt;
  };
  double lo = 0.0, hi = h, u = 0.0, v = 0.0;
  const bool rising = v0 > 0.0;  // v goes from v0's sign to the other
  // (u is stationary there: a root to 1e-9 of the step leaves |u| exact to rounding.)
  for (int it = 0; it < 100 && hi - lo > 1e-9 * h; ++it) {
    const double mid = 0.5 * (lo + hi);
    at(mid, u, v);
    if ((v > 0.0) == rising && v != 0.0) lo = mid;
    else hi = mid;
  }
  const double tau = 0.5 * (lo + hi);
  if (w * tau < 1e-3) {
    // So close to the step's start that the coefficients' 1/(w tau) terms would cancel:
    // u's Taylor series there instead (a = p - 2 zeta w v - w^2 u, a' = q - 2 zeta w a - w^2 v,
    // a'' = -2 zeta w a' - w^2 a; the rest below 1e-17 of u).
    const double a0 = p0 - 2.0 * zeta * w * v0 - w * w * u0, j0 = q - 2.0 * zeta * w * a0 - w * w * v0;
    const double s0 = -2.0 * zeta * w * j0 - w * w * a0;
    u = u0 + tau * (v0 + tau * (a0 / 2.0 + tau * (j0 / 6.0 + tau * s0 / 24.0)));
  } else {
    at(tau, u, v);
  }
  return {std::abs(u), tau};
}

}  // namespace

std::vector<double> default_spectrum_periods() {
  std::vector<double> p;
  constexpr int n = 120;
  for (int i = 0; i < n; ++i) p.push_back(0.02 * std::pow(10.0 / 0.02, static_cast<double>(i) / (n - 1)));
  return p;
}

std::vector<SpectrumPoint> response_spectrum(const GroundMotion& record, double zeta,
                                             const std::vector<double>& periods_s) {
  if (!(zeta >= 0.0 && zeta < 1.0))
    throw InputError({"", 0, "--damping", fmt::format("{}", zeta), "a damping ratio in [0, 1)"});
  const auto& a = record.accel_m_s2;
  if (a.size() < 2 || !(record.dt_s > 0.0))
    throw InputError({"", 0, "motion.source", record.source, "a record of at least two samples"});
  const double h = record.dt_s;
  std::vector<SpectrumPoint> out;
  out.reserve(periods_s.size());
  for (const double T : periods_s) {
    if (!(T > 0.0) || !std::isfinite(T))
      throw InputError({"", 0, "period", fmt::format("{}", T), "periods > 0 s"});
    const double w = 2.0 * std::numbers::pi / T;
    const Step s(w, zeta, h);
    SpectrumPoint pt;
    pt.period_s = T;
    double u = 0.0, v = 0.0, peak = 0.0, when = 0.0;
    for (std::size_t i = 0; i + 1 < a.size(); ++i) {
      if ((i & 0xfffff) == 0) core::check_stop();  // (a signal stops a long record's spectrum)
      const double p0 = -a[i], p1 = -a[i + 1];
      const double u1 = s.A * u + s.B * v + s.C * p0 + s.D * p1;
      const double v1 = s.Ad * u + s.Bd * v + s.Cd * p0 + s.Dd * p1;
      if (std::abs(u1) > peak) peak = std::abs(u1), when = static_cast<double>(i + 1) * h;
      if (v * v1 < 0.0) {
        const auto [ui, tau] = interior_peak(w, zeta, h, u, v, p0, p1);
        if (ui > peak) peak = ui, when = static_cast<double>(i) * h + tau;
      }
      u = u1, v = v1;
    }
    pt.sd_m = peak;
    pt.psv_m_s = w * peak;
    pt.psa_m_s2 = w * w * peak;
    pt.peak_time_s = when;
    out.push_back(pt);
  }
  return out;
}

}  // namespace bridgepound::motion
