// The bridge file's schema: a parsed document (with its overrides merged) read into a
// BridgeSpec (bridge_schema.cpp).

#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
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

/// Where a bearing's keys are: node(k) their value (a side's own table first, then the
/// common one; a hinge's table), key(k) their name as written.
struct BearingKeys {
  std::function<const toml::node*(std::string_view)> node;
  std::function<std::string(std::string_view)> key;
};
/// The bearing_* keys (bearing_schema.cpp): none given, none.
std::optional<model::BearingSpec> read_bearing(const Reader& r, const BearingKeys& at);
inline constexpr std::string_view kBearingKeys[] = {"bearing_stiffness", "bearing_shear_modulus", "bearing_area",
                                                    "bearing_rubber_thickness", "bearing_count", "bearing_friction",
                                                    "bearing_normal_force"};

/// [[frames]] and [[hinges]] into b.frames and b.hinges; a single frame into b's deck and
/// pier (frames_schema.cpp).
void read_frames(const Reader& r, const toml::table& root, model::BridgeSpec& b);

model::BridgeSpec read_bridge(const toml::table& root, const SourceTexts& texts, const std::string& name,
                              const std::string& base_dir);

}  // namespace bridgepound::io::detail
