#pragma once
// Parsing TOML input (bridge and study files) with one error for bad syntax. Private to the
// library: toml++ is not part of its public interface.

#include <string>
#include <toml++/toml.h>

#include "bridgepound/core/error.hpp"

namespace bridgepound::io {

/// Parses `text`; a syntax error is an InputError naming `name` and the line.
inline toml::table parse_toml(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError({name, static_cast<long>(e.source().begin.line), "", "",
                      "not valid TOML: " + std::string(e.description())});
  }
}

}  // namespace bridgepound::io
