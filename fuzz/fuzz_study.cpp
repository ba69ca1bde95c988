/// libFuzzer target: the study-file loader (parse_study), and what `sweep` does with a study
/// before it runs anything: the cartesian product of cases, and the first and last case's
/// overrides applied to the example bridge.
///
/// The input is the study file's text.
///
/// bridgepound::InputError is the one accepted failure. Anything else -- another exception,
/// a crash, a sanitizer report, a hang, an allocation beyond -rss_limit_mb -- is a finding,
/// and so is a StudySpec that breaks what the loader promises (checked below): at least one
/// model, every varied key with at least one value, a finite duration >= 0, a product of
/// cases small enough to enumerate, and every value of a range (log or linear) a finite
/// number between its two ends.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <toml++/toml.h>

#include "bridgepound/core/error.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/report/paper.hpp"
#include "bridgepound/study/study.hpp"

namespace {

namespace bs = bridgepound::study;

/// More cases than this in a study accepted by parse_study is a finding: sweep builds every
/// case's bridge before it runs one, so the product must be bounded when the file is read.
constexpr double kMaxCases = 1.0e6;
/// Enumerate with cases() only products up to this (to keep the fuzzer fast).
constexpr double kEnumerate = 2.0e4;

[[noreturn]] void contract_broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_study: contract broken: %s (%s)\n", what, detail.c_str());
  std::abort();
}

std::optional<double> number_of(const std::string& text) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<double> toml_number(const toml::node* n) {
  if (!n) return std::nullopt;
  if (auto i = n->as_integer()) return static_cast<double>(i->get());
  if (auto f = n->as_floating_point()) return f->get();
  return std::nullopt;
}

/// The range table of a varied key in the study's [vary], if it is one (dotted keys were
/// flattened by the loader; a quoted key "a.b" is one key, so look both ways).
const toml::table* range_of(const toml::table& vary, const std::string& key) {
  if (const toml::node* n = vary.get(key); n && n->is_table()) return n->as_table();
  const toml::table* t = &vary;
  std::size_t start = 0;
  while (t) {
    const std::size_t dot = key.find('.', start);
    const toml::node* n = t->get(key.substr(start, dot == std::string::npos ? dot : dot - start));
    if (!n || !n->is_table()) return nullptr;
    if (dot == std::string::npos) return n->as_table();
    t = n->as_table();
    start = dot + 1;
  }
  return nullptr;
}

void check_ranges(const std::string& text, const bs::StudySpec& s) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view("study.toml"));
  } catch (const toml::parse_error&) {
    contract_broken("parse_study accepted text that toml++ rejects", "");
  }
  const toml::table* vary = root["vary"].as_table();
  if (!vary) return;
  for (const bs::Parameter& p : s.vary) {
    const toml::table* range = range_of(*vary, p.key);
    if (!range) continue;
    const toml::node* ends = range->get("log") ? range->get("log") : range->get("linear");
    const toml::array* arr = ends ? ends->as_array() : nullptr;
    if (!arr || arr->size() != 2) continue;
    const auto a = toml_number(arr->get(0));
    const auto b = toml_number(arr->get(1));
    if (!a || !b) continue;
    const double lo = std::fmin(*a, *b), hi = std::fmax(*a, *b);
    for (const std::string& v : p.values) {
      const auto x = number_of(v);
      if (!x || !std::isfinite(*x)) contract_broken("a range value that is not a finite number", p.key + " = " + v);
      // Rounding may step an ulp or so outside the ends; more than that is wrong.
      const double slack = 1e-12 * std::fmax(std::fabs(lo), std::fabs(hi));
      if (*x < lo - slack || *x > hi + slack)
        contract_broken("a range value outside the range's ends", p.key + " = " + v);
    }
  }
}

/// The overrides run_study applies for one case (see src/study/study.cpp).
std::vector<bridgepound::io::Override> overrides_of(const bs::StudySpec& s, const bs::Case& c) {
  std::vector<bridgepound::io::Override> o;
  for (const auto& [k, v] : s.set) o.push_back({k + "=" + v, "study.toml: [set] " + k});
  if (!s.motions.empty()) {
    std::ostringstream quoted;
    quoted << toml::value<std::string>(s.motions[c.motion]);
    o.push_back({"motion.source=" + quoted.str(), "study.toml: motions"});
  }
  for (std::size_t p = 0; p < s.vary.size(); ++p) {
    const std::string& v = s.vary[p].values[c.values[p]];
    o.push_back({s.vary[p].key + "=" + v, "study.toml: [vary] " + s.vary[p].key});
  }
  return o;
}

void check(const std::string& text, const bs::StudySpec& s) {
  if (s.models.empty()) contract_broken("no models", "");
  if (!std::isfinite(s.duration_s) || s.duration_s < 0.0) contract_broken("duration", std::to_string(s.duration_s));
  double product = static_cast<double>(s.models.size()) * static_cast<double>(std::max<std::size_t>(1, s.motions.size()));
  for (std::size_t i = 0; i < s.vary.size(); ++i) {
    const bs::Parameter& p = s.vary[i];
    if (p.values.empty()) contract_broken("a varied key without values", p.key);
    // A [[together]] group is one dimension of the product: its keys have as many values.
    if (i > 0 && p.dimension == s.vary[i - 1].dimension) {
      if (p.values.size() != s.vary[i - 1].values.size()) contract_broken("a [[together]] group of unequal lengths", p.key);
      continue;
    }
    product *= static_cast<double>(p.values.size());
  }
  if (product > kMaxCases) {
    contract_broken("a study of more cases than sweep can hold was accepted", std::to_string(product));
  }
  check_ranges(text, s);
  if (product > kEnumerate) return;
  const std::vector<bs::Case> all = bs::cases(s);
  if (static_cast<double>(all.size()) != product) contract_broken("cases() size", std::to_string(all.size()));
  for (std::size_t i = 0; i < all.size(); ++i) {
    const bs::Case& c = all[i];
    if (c.index != i || c.values.size() != s.vary.size()) contract_broken("case index", std::to_string(i));
    for (std::size_t p = 0; p < s.vary.size(); ++p) {
      if (c.values[p] >= s.vary[p].values.size()) contract_broken("case value index", std::to_string(i));
    }
  }
  static const std::string example = bridgepound::report::example_bridge_toml();
  for (const std::size_t i : {std::size_t{0}, all.size() - 1}) {
    try {
      (void)bridgepound::io::parse_bridge(example, "bridge.toml", overrides_of(s, all[i]));
    } catch (const bridgepound::InputError&) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const bs::StudySpec s = bs::parse_study(text, "study.toml", "/fuzz/studies");
    check(text, s);
  } catch (const bridgepound::InputError& e) {
    if (std::string_view(e.what()).empty()) std::abort();
  }
  return 0;
}
