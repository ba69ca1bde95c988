#include "bridgepound/core/error.hpp"

#include <sstream>

namespace bridgepound {

std::string format_input_error(const InputErrorInfo& info) {
  std::ostringstream s;
  if (!info.file.empty()) {
    s << info.file;
    if (info.line > 0) s << ':' << info.line;
    s << ": ";
  }
  if (!info.key.empty()) s << "key '" << info.key << "'";
  if (!info.value.empty()) s << (info.key.empty() ? "value '" : " = '") << info.value << "'";
  if (!info.key.empty() || !info.value.empty()) s << ": ";
  s << info.expected;
  return s.str();
}

InputError::InputError(InputErrorInfo info)
    : std::runtime_error(format_input_error(info)), info_(std::move(info)) {}

NumericalError::NumericalError(const std::string& what, double t_s)
    : std::runtime_error(what + " (at t = " + std::to_string(t_s) + " s)"), t_s_(t_s) {}

}  // namespace bridgepound
