// The bridge file's schema: a parsed document (with its overrides merged) read into a
// BridgeSpec (bridge_schema.cpp).

#pragma once

#include <string>
#include <toml++/toml.h>

#include "bridgepound/model/model.hpp"
#include "toml_reader.hpp"

namespace bridgepound::io::detail {

/// The bridge of `root`, parsed from `name` (its texts for quoting values in errors);
/// a relative motion.source is taken from `base_dir`.
model::BridgeSpec read_bridge(const toml::table& root, const SourceTexts& texts, const std::string& name,
                              const std::string& base_dir);

}  // namespace bridgepound::io::detail
