// What the Tcl and the Python writers share: comment lines, lists of numbers, the
// layout of the record and the analysis loop's bound.

#pragma once

#include <string>
#include <vector>

#include "bridgepound/core/input_file.hpp"
#include "plan.hpp"

namespace bridgepound::opensees::detail {

/// Comment lines: each one line (core::one_line: a user's title cannot end the comment and
/// start a command, nor continue it onto the next line).
inline void comment_lines(std::string& out, const std::vector<std::string>& lines, const std::string& indent = "") {
  for (const auto& l : lines) out += l.empty() ? indent + "#\n" : indent + "# " + core::one_line(l) + "\n";
}

template <typename T>
std::string join_ints(const std::vector<T>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + std::to_string(v[i]);
  return s;
}

inline constexpr int kValuesPerLine = 6;  ///< record samples per line
inline constexpr int kMaxHalvings = 10;   ///< halvings of a step that does not converge

}  // namespace bridgepound::opensees::detail
