#pragma once
// `bridgepound hysteresis BRIDGE.toml --element NAME (--path FILE | --amplitudes LIST)`:
// one element of the bridge pushed through a deformation path (integrate::drive), as a
// cyclic test of a material: hysteresis.csv (every path point and every event where it
// is), hysteresis.json (work, stored, dissipated) and hysteresis.png in --out.

#include "subcommand.hpp"

namespace bridgepound::cli {

Subcommand add_hysteresis_command(CLI::App& app);

}  // namespace bridgepound::cli
