#pragma once
/// Lognormal fragility curves, P(failure | IM = x) = Phi(ln(x / theta) / beta), fitted by
/// maximum likelihood to stripes of analyses (docs/theory.md §15): at intensity x_j, n_j
/// analyses of which z_j failed, the binomial likelihood prod C(n_j, z_j) p_j^z_j
/// (1 - p_j)^(n_j - z_j) (Baker 2015, Earthquake Spectra 31(1)), maximised as the probit
/// regression it is: p_j = Phi(a + b ln x_j), b = 1 / beta, a = -ln(theta) / beta, by
/// Fisher scoring with step halving.

#include <string>
#include <vector>

namespace bridgepound::fragility {

struct Stripe {
  double intensity = 0.0;  ///< IM, > 0 (any unit: theta is in the same)
  long count = 0;          ///< analyses, >= 1
  long failures = 0;       ///< 0 .. count
};

struct Fit {
  double theta = 0.0;             ///< median capacity, in the stripes' intensity unit
  double beta = 0.0;              ///< log-standard deviation
  double se_ln_theta = 0.0;       ///< standard errors from the Fisher information (delta method)
  double se_beta = 0.0;
  double log_likelihood = 0.0;    ///< with the binomial coefficients
  int iterations = 0;
  std::vector<double> fitted;     ///< p_j at each stripe
};

/// The maximum-likelihood fit. Throws InputError (naming `source`) where no finite fit
/// exists: no failure or no survivor at all, failures that do not grow with intensity, or
/// stripes that the failures separate (every analysis below an intensity survives, every
/// one above fails: beta -> 0).
Fit fit_lognormal(const std::vector<Stripe>& stripes, const std::string& source = "");

/// The fit's 95 % intervals from its standard errors: ln theta and beta each normal about
/// its estimate, theta exp(-+1.96 se_ln_theta) and beta -+ 1.96 se_beta.
struct Intervals95 {
  double median_low = 0.0, median_high = 0.0;
  double beta_low = 0.0, beta_high = 0.0;
};
Intervals95 intervals95(const Fit& f);

/// Phi(ln(x / theta) / beta).
double probability(const Fit& f, double intensity);

/// Stripes from CSV text: `intensity,count,failures` per line (commas or whitespace), an
/// optional header line naming those columns, `#` comments. Errors name the file and line.
std::vector<Stripe> parse_stripes(const std::string& text, const std::string& name);

}  // namespace bridgepound::fragility
