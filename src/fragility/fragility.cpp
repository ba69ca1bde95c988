// Lognormal fragility by binomial maximum likelihood (include/bridgepound/fragility/fragility.hpp).

#include "bridgepound/fragility/fragility.hpp"

#include <boost/math/special_functions/erf.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "bridgepound/core/error.hpp"

namespace bridgepound::fragility {

namespace {

/// Phi(e) and 1 - Phi(e), each without cancellation.
double cdf(double e) { return 0.5 * std::erfc(-e / std::numbers::sqrt2); }
double upper(double e) { return 0.5 * std::erfc(e / std::numbers::sqrt2); }
double pdf(double e) { return std::exp(-0.5 * e * e) / std::sqrt(2.0 * std::numbers::pi); }

/// Log-likelihood of (a, b), the binomial coefficients left out.
double log_likelihood(const std::vector<Stripe>& s, double a, double b) {
  constexpr double tiny = std::numeric_limits<double>::min();
  double l = 0.0;
  for (const auto& x : s) {
    const double e = a + b * std::log(x.intensity);
    if (x.failures > 0) l += static_cast<double>(x.failures) * std::log(std::max(cdf(e), tiny));
    if (x.count > x.failures) l += static_cast<double>(x.count - x.failures) * std::log(std::max(upper(e), tiny));
  }
  return l;
}

double log_binomial(long n, long k) {
  return std::lgamma(static_cast<double>(n) + 1.0) - std::lgamma(static_cast<double>(k) + 1.0) -
         std::lgamma(static_cast<double>(n - k) + 1.0);
}

}  // namespace

Fit fit_lognormal(const std::vector<Stripe>& s, const std::string& source) {
  auto fail = [&](const std::string& why) { throw InputError({source, 0, "stripes", "", why}); };
  if (s.empty()) fail("at least one stripe (intensity, count, failures)");
  long n = 0, z = 0;
  double lx_min = std::numeric_limits<double>::infinity(), lx_max = -lx_min;
  for (const auto& x : s) {
    if (!(x.intensity > 0.0) || !std::isfinite(x.intensity) || x.count < 1 || x.failures < 0 || x.failures > x.count)
      fail(fmt::format("stripes with intensity > 0, count >= 1 and 0 <= failures <= count (one has {}, {}, {})",
                       x.intensity, x.count, x.failures));
    n += x.count, z += x.failures;
    lx_min = std::min(lx_min, std::log(x.intensity)), lx_max = std::max(lx_max, std::log(x.intensity));
  }
  if (z == 0 || z == n)
    fail(z == 0 ? "some failures: with none, the median is beyond every intensity and no curve is fitted"
                : "some survivors: with none, the median is below every intensity and no curve is fitted");
  // Separated: every stripe below some intensity without failure, every one above all failed.
  {
    double last_clear = -std::numeric_limits<double>::infinity(), first_full = std::numeric_limits<double>::infinity();
    bool mixed = false;
    for (const auto& x : s) {
      const double lx = std::log(x.intensity);
      if (x.failures == 0) last_clear = std::max(last_clear, lx);
      else if (x.failures == x.count) first_full = std::min(first_full, lx);
      else mixed = true;
    }
    if (!mixed && last_clear < first_full)
      fail(fmt::format("stripes that the failures separate: every analysis at or below {:g} survives and every "
                       "one from {:g} fails, so beta -> 0 (no finite fit); add stripes between them",
                       std::exp(last_clear), std::exp(first_full)));
  }
  if (lx_max == lx_min) fail("stripes at two intensities at least (one intensity fits no slope)");
  // Start: the fraction failed's probit against ln x by least squares (clipped fractions).
  double sx = 0, sy = 0, sxx = 0, sxy = 0, w = 0;
  for (const auto& x : s) {
    const double f = std::clamp((static_cast<double>(x.failures) + 0.5) / (static_cast<double>(x.count) + 1.0), 1e-3,
                                1.0 - 1e-3);
    const double y = -std::numbers::sqrt2 * boost::math::erfc_inv(2.0 * f);  // probit(f)
    const double lx = std::log(x.intensity), wt = static_cast<double>(x.count);
    sx += wt * lx, sy += wt * y, sxx += wt * lx * lx, sxy += wt * lx * y, w += wt;
  }
  double b = (w * sxy - sx * sy) / (w * sxx - sx * sx);
  if (!(b > 0.0)) b = 1.0 / (lx_max - lx_min);
  double a = (sy - b * sx) / w;
  double l = log_likelihood(s, a, b);
  Fit fit;
  double i_aa = 0, i_ab = 0, i_bb = 0;
  for (int it = 1; it <= 200; ++it) {
    double ua = 0, ub = 0;
    i_aa = i_ab = i_bb = 0;
    for (const auto& x : s) {
      const double lx = std::log(x.intensity), e = a + b * lx;
      const double p = cdf(e), q = upper(e), d = pdf(e);
      const double pq = std::max(p * q, std::numeric_limits<double>::min());
      const double r = (static_cast<double>(x.failures) - static_cast<double>(x.count) * p) * d / pq;
      const double wt = static_cast<double>(x.count) * d * d / pq;
      ua += r, ub += r * lx;
      i_aa += wt, i_ab += wt * lx, i_bb += wt * lx * lx;
    }
    const double det = i_aa * i_bb - i_ab * i_ab;
    if (!(det > 0.0)) fail("stripes whose likelihood has no finite maximum (the information is singular)");
    const double da = (i_bb * ua - i_ab * ub) / det, db = (i_aa * ub - i_ab * ua) / det;
    // Where the step's predicted gain is below the likelihood's rounding the scoring step is
    // taken whole (the quadratic region: comparing likelihoods there compares rounding);
    // elsewhere halved until the likelihood does not fall.
    const double gain = 0.5 * (ua * da + ub * db);
    double step = 1.0, na = a + da, nb = b + db, nl = log_likelihood(s, na, nb);
    if (gain > 1e-12 * (1.0 + std::abs(l))) {
      while (!(nl >= l) && step > 1e-10) {
        step *= 0.5, na = a + step * da, nb = b + step * db;
        nl = log_likelihood(s, na, nb);
      }
      if (!(nl >= l)) break;  // (no ascent left to take)
    }
    a = na, b = nb, l = nl;
    fit.iterations = it;
    if (std::abs(step * da) <= 1e-14 * (1.0 + std::abs(a)) && std::abs(step * db) <= 1e-14 * (1.0 + std::abs(b))) break;
    if (!(b < 1e8)) fail("stripes whose likelihood grows without bound as beta -> 0 (the failures separate)");
  }
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(l))
    fail("stripes whose likelihood the fit could not follow to a maximum (values beyond double range)");
  if (!(b > 0.0))
    fail("failures that grow with intensity: the fit's slope is not positive (fewer failures at higher intensity)");
  fit.beta = 1.0 / b;
  fit.theta = std::exp(-a / b);
  // The slope tending to 0 (failures that do not grow with intensity, the best curve flat):
  // beta beyond 100 is a curve flat over 40 decades, and theta follows it out of range.
  if (!(fit.beta <= 100.0) || !std::isfinite(fit.theta) || !(fit.theta > 0.0))
    fail(fmt::format("failures that grow with intensity: the best lognormal here is flat (beta {:.3g}, theta {:.3g}): "
                     "no fragility curve",
                     fit.beta, fit.theta));
  // cov(a, b) = I^-1; ln theta = -a / b, beta = 1 / b (delta method).
  const double det = i_aa * i_bb - i_ab * i_ab;
  const double c_aa = i_bb / det, c_ab = -i_ab / det, c_bb = i_aa / det;
  const double ga = -1.0 / b, gb = a / (b * b);
  fit.se_ln_theta = std::sqrt(std::max(0.0, ga * ga * c_aa + 2.0 * ga * gb * c_ab + gb * gb * c_bb));
  fit.se_beta = std::sqrt(std::max(0.0, c_bb)) / (b * b);
  fit.log_likelihood = l;
  for (const auto& x : s) fit.log_likelihood += log_binomial(x.count, x.failures);
  for (const auto& x : s) fit.fitted.push_back(probability(fit, x.intensity));
  return fit;
}

double probability(const Fit& f, double intensity) { return cdf(std::log(intensity / f.theta) / f.beta); }

std::vector<Stripe> parse_stripes(const std::string& text, const std::string& name) {
  std::vector<Stripe> out;
  std::istringstream in(text);
  std::string line;
  long no = 0;
  constexpr std::size_t kMaxStripes = 100000;
  while (std::getline(in, line)) {
    ++no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    if (f.empty()) continue;
    if (out.empty() && f.size() == 3 && f[0] == "intensity" && f[1] == "count" && f[2] == "failures") continue;
    auto bad = [&](const std::string& what, const std::string& value) {
      throw InputError({name, no, "stripe", value, what});
    };
    if (f.size() != 3) bad("three values per line: intensity, count, failures (or the header intensity,count,failures)", line);
    double x = 0.0;
    long n = 0, z = 0;
    auto num = [&](const std::string& t, auto& v, const char* what) {
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (r.ec != std::errc() || r.ptr != t.data() + t.size()) bad(what, t);
    };
    num(f[0], x, "an intensity (a number > 0)");
    num(f[1], n, "a count of analyses (a whole number >= 1)");
    num(f[2], z, "a count of failures (a whole number from 0 to the count)");
    if (!(x > 0.0) || !std::isfinite(x)) bad("an intensity > 0", f[0]);
    if (n < 1 || n > 1000000000L) bad("a count of analyses from 1 to 1e9", f[1]);
    if (z < 0 || z > n) bad(fmt::format("failures from 0 to the count ({})", n), f[2]);
    if (out.size() == kMaxStripes) bad(fmt::format("at most {} stripes", kMaxStripes), "");
    out.push_back({x, n, z});
  }
  if (out.empty()) throw InputError({name, 0, "stripes", "", "at least one line intensity,count,failures"});
  return out;
}

Intervals95 intervals95(const Fit& f) {
  constexpr double kZ95 = 1.959963984540054;  // the normal's 97.5th percentile
  return {f.theta * std::exp(-kZ95 * f.se_ln_theta), f.theta * std::exp(kZ95 * f.se_ln_theta),
          f.beta - kZ95 * f.se_beta, f.beta + kZ95 * f.se_beta};
}

}  // namespace bridgepound::fragility
