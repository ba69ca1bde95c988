#pragma once
// The record readers of readers.cpp that ground_motion.cpp's read_motion calls; not part
// of the public interface.

#include <string>

#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::motion::detail {

/// A PEER AT2 record; `default_units` where its header names none.
GroundMotion parse_at2_with_default_units(const std::string& text, const std::string& name,
                                          AccelUnits default_units);
/// The format of a record's text (at2, two-column or single-column).
Format detect_format(const std::string& text);

}  // namespace bridgepound::motion::detail
