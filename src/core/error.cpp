#include "bridgepound/core/error.hpp"

#include <limits>
#include <sstream>

#include "bridgepound/core/input_file.hpp"

namespace bridgepound {

std::string format_input_error(const InputErrorInfo& info) {
  // A value may be anything a file held (binary, a UTF-16 record, a title with a line
  // break): the message shows it printable, one line.
  constexpr std::size_t kAll = std::numeric_limits<std::size_t>::max();
  std::ostringstream s;
  if (!info.file.empty()) {
    s << core::printable(info.file, 300);
    if (info.line > 0) s << ':' << info.line;
    s << ": ";
  }
  if (!info.key.empty()) s << "key '" << core::printable(info.key, 200) << "'";
  if (!info.value.empty()) s << (info.key.empty() ? "value '" : " = '") << core::printable(info.value, 200) << "'";
  if (!info.key.empty() || !info.value.empty()) s << ": ";
  s << core::printable(info.expected, kAll);
  return s.str();
}

InputError::InputError(InputErrorInfo info)
    : std::runtime_error(format_input_error(info)), info_(std::move(info)) {}

NumericalError::NumericalError(const std::string& what, double t_s)
    : std::runtime_error(what + " (at t = " + std::to_string(t_s) + " s)"), t_s_(t_s) {}

}  // namespace bridgepound
