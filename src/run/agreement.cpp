#include "bridgepound/run/agreement.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace bridgepound::run {

namespace {

struct Pair {
  double rms_rel, corr;
};

Pair compare(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = a.size();
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= static_cast<double>(n), mb /= static_cast<double>(n);
  double d2 = 0, a2 = 0, sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    d2 += (b[i] - a[i]) * (b[i] - a[i]);
    a2 += a[i] * a[i];
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return {a2 > 0 ? std::sqrt(d2 / a2) : 0.0, saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0};
}

std::vector<double> deck_x(const integrate::RunResult& r, int deck) {
  const auto& h = r.history;
  std::vector<double> x(h.t_s.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = h.x_m[i * h.dof + deck];
  return x;
}

}  // namespace

Agreement agreement(const integrate::RunResult& a, int deck_a, const integrate::RunResult& b, int deck_b) {
  if (a.history.t_s.size() != b.history.t_s.size() || a.history.t_s.empty())
    throw std::invalid_argument("agreement needs two histories on the same output times");
  for (std::size_t i = 0; i < a.history.t_s.size(); ++i)
    if (std::abs(a.history.t_s[i] - b.history.t_s[i]) > 1e-9)
      throw std::invalid_argument("agreement needs two histories on the same output times");
  Agreement g;
  g.peak_ratio = a.deck_peak_abs_x_m > 0 ? b.deck_peak_abs_x_m / a.deck_peak_abs_x_m : 0.0;
  const Pair x = compare(deck_x(a, deck_a), deck_x(b, deck_b));
  g.rms_error_rel = x.rms_rel;
  g.correlation = x.corr;
  const Pair e = compare(a.history.deck_energy_J, b.history.deck_energy_J);
  g.energy_rms_error_rel = e.rms_rel;
  g.energy_correlation = e.corr;
  return g;
}

}  // namespace bridgepound::run
