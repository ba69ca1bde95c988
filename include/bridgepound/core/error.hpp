#pragma once
/// Errors the library throws. The library never prints and never exits: the command line
/// catches these once and maps them to exit codes (InputError -> 2, everything else -> 1).

#include <stdexcept>
#include <string>

namespace bridgepound {

/// Where a bad value came from and what was wrong with it. Every field is optional except
/// `expected`; the message is built from those that are set.
struct InputErrorInfo {
  std::string file;      ///< path of the input file, or "--set", or "command line"
  long line = 0;         ///< 1-based line, 0 if unknown
  std::string key;       ///< bridge-file key or option name, e.g. "abutments.left.gap"
  std::string value;     ///< the offending value as the user wrote it
  std::string expected;  ///< what would have been accepted
};

/// Bad input: a file, key, value or option the user gave. Exit status 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(InputErrorInfo info);
  const InputErrorInfo& info() const noexcept { return info_; }

 private:
  InputErrorInfo info_;
};

/// A failure while computing (a non-finite state, an event that cannot be located):
/// carries the simulated time at which it happened. Exit status 1.
class NumericalError : public std::runtime_error {
 public:
  NumericalError(const std::string& what, double t_s);
  double time_s() const noexcept { return t_s_; }

 private:
  double t_s_;
};

/// Builds the one-line message "FILE:LINE: key 'K' = 'V': expected E".
std::string format_input_error(const InputErrorInfo& info);

}  // namespace bridgepound
