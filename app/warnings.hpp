#pragma once
// Values the user set that cannot take effect (BridgeSpec::warnings): printed to stderr,
// once each, before the results.

#include <cstdio>
#include <string>
#include <vector>

namespace bridgepound::cli {

inline void print_warnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::fprintf(stderr, "bridgepound: warning: %s\n", w.c_str());
}

}  // namespace bridgepound::cli
