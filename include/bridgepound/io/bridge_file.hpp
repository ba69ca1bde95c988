#pragma once
/// Bridge files (TOML, interface.md): reading, --set overrides and every validation rule.

#include <memory>
#include <string>
#include <vector>

#include "bridgepound/model/bridge_spec.hpp"

namespace bridgepound::io {

/// One override of a bridge-file key: "KEY=VALUE", and where it came from for messages
/// (default "--set KEY=VALUE"; the command line's --duration etc. name themselves).
struct Override {
  std::string assignment;
  std::string origin;
};
/// Overrides from --set options.
std::vector<Override> set_overrides(const std::vector<std::string>& assignments);

/// Reads `path`, applies each override "KEY=VALUE" in order (VALUE is TOML; a value that
/// is not valid TOML is taken as a string), and validates. Throws InputError naming the
/// file (or "--set KEY=VALUE"), the line, the key, the value and what was expected, for
/// unknown keys, wrong types, missing required values and impossible values.
model::BridgeSpec load_bridge_file(const std::string& path,
                                   const std::vector<Override>& overrides = {});

/// The same on text in memory; `name` stands for the file in messages and `base_dir`
/// is where a relative motion path is taken from.
model::BridgeSpec parse_bridge(const std::string& text, const std::string& name,
                               const std::vector<Override>& overrides = {},
                               const std::string& base_dir = ".");

/// One bridge file for many cases that differ only in their overrides (a sweep): the text
/// is parsed and the overrides every case shares are applied once, and instantiate(o)
/// equals parse_bridge(text, name, shared followed by o, base_dir), error messages and
/// their line numbers included. Each case's own overrides are applied to the table and
/// taken back afterwards, so an object serves one thread at a time.
class BridgeCases {
 public:
  /// Throws InputError for a file that is not valid TOML, or a shared override that
  /// parse_bridge would reject as it applies it.
  BridgeCases(const std::string& text, const std::string& name, const std::string& base_dir = ".",
              const std::vector<Override>& shared = {});
  ~BridgeCases();
  BridgeCases(const BridgeCases&) = delete;
  BridgeCases& operator=(const BridgeCases&) = delete;
  model::BridgeSpec instantiate(const std::vector<Override>& overrides);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bridgepound::io
