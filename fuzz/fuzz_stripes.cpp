/// libFuzzer target: the fragility command's stripes file (fragility::parse_stripes) and
/// the fit of what it reads (fragility::fit_lognormal).
///
/// bridgepound::InputError is the one accepted failure. Anything else is a finding, and so
/// is a fit whose theta or beta is not a finite number > 0, or whose fitted probabilities
/// are not in [0, 1].

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bridgepound/core/error.hpp"
#include "bridgepound/fragility/fragility.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto stripes = bridgepound::fragility::parse_stripes(text, "fuzz.csv");
    const auto fit = bridgepound::fragility::fit_lognormal(stripes, "fuzz.csv");
    if (!(fit.theta > 0.0) || !std::isfinite(fit.theta) || !(fit.beta > 0.0) || !std::isfinite(fit.beta)) {
      std::fprintf(stderr, "fuzz_stripes: contract broken: theta %g, beta %g\n", fit.theta, fit.beta);
      std::abort();
    }
    for (const double p : fit.fitted)
      if (!(p >= 0.0 && p <= 1.0)) {
        std::fprintf(stderr, "fuzz_stripes: contract broken: a fitted probability %g\n", p);
        std::abort();
      }
  } catch (const bridgepound::InputError&) {
  }
  return 0;
}
