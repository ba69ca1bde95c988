#pragma once
// `bridgepound fragility DATA.csv [--out DIR] [--force]`: a lognormal fragility curve fitted
// by maximum likelihood to the user's stripes (include/bridgepound/fragility/fragility.hpp):
// fragility.json, fragility.csv (the curve) and fragility.png in DIR, a summary on stdout.

#include "subcommand.hpp"

namespace bridgepound::cli {

Subcommand add_fragility_command(CLI::App& app);

}  // namespace bridgepound::cli
