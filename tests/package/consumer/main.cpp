// A tiny program built against the installed bridgepound package: reads a bridge file,
// runs model 1 and prints the deck's peak displacement as summary.json writes it.
#include <cstdio>
#include <exception>

#include "bridgepound/core/error.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/run/run.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer BRIDGE.toml\n");
    return 2;
  }
  try {
    const auto bridge = bridgepound::io::load_bridge_file(argv[1]);
    const auto a = bridgepound::run::analyze(bridge, bridgepound::model::ModelKind::kGapSpring, false);
    const auto summary = bridgepound::io::summary_json(a);
    std::printf("model 1 peak deck displacement: %s m at t = %.3f s\n",
                summary["deck"]["peak_abs_displacement_m"].dump().c_str(), a.result.deck_peak_time_s);
    return 0;
  } catch (const bridgepound::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
