#pragma once
/// Values as the text of an override (study_file.cpp reads the values, study.cpp applies
/// them): a TOML value with strings quoted, and numbers, in their shortest form.

#include <fmt/format.h>

#include <sstream>
#include <string>
#include <toml++/toml.h>

namespace bridgepound::study {

inline std::string as_toml(const toml::node& n) {
  if (auto f = n.as_floating_point()) return fmt::format("{}", f->get());
  std::ostringstream o;
  o << toml::toml_formatter{n};
  return o.str();
}

inline std::string number_text(double v) { return fmt::format("{}", v); }

/// A TOML string's text without its quotes ("..." or '...'); other values as they are.
inline std::string unquoted(const std::string& v) {
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) return v.substr(1, v.size() - 2);
  return v;
}

}  // namespace bridgepound::study
