// The bridge file's schema: a parsed document (with its overrides merged) read into a
// BridgeSpec (bridge_schema.cpp).

#pragma once

#include <map>
#include <string>
#include <toml++/toml.h>

#include "bridgepound/model/model.hpp"
#include "toml_reader.hpp"

namespace bridgepound::io::detail {

/// The bridge of `root`, parsed from `name` (its texts for quoting values in errors);
/// a relative motion.source is taken from `base_dir`.
/// A pier's table (prefix "pier." or a frame's "frames[2].pier.") into p, with where each
/// key was written (bridge_schema.cpp).
void read_pier_table(const Reader& r, const toml::table& pier, const std::string& prefix, model::PierSpec& p,
                     std::map<std::string, model::Origin>& origins);

/// [[frames]] and [[hinges]] into b.frames and b.hinges; a single frame into b's deck and
/// pier (frames_schema.cpp).
void read_frames(const Reader& r, const toml::table& root, model::BridgeSpec& b);

model::BridgeSpec read_bridge(const toml::table& root, const SourceTexts& texts, const std::string& name,
                              const std::string& base_dir);

}  // namespace bridgepound::io::detail
