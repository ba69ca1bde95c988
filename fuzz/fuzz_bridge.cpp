/// libFuzzer target: the bridge-file loader (TOML, units, every validation rule) and its
/// --set overrides.
///
/// The first byte picks what the rest of the input is:
///   'F' a whole bridge file (TOML text), parsed by parse_bridge
///   'O' --set assignments "KEY=VALUE", one a line (at most 16), applied to the example bridge
///   'V' a --set value: the second byte picks a bridge-file key, the rest is its value
/// any other first byte picks one of these by its value modulo 3.
///
/// bridgepound::InputError is the one accepted failure. Anything else -- another exception,
/// a crash, a sanitizer report, a hang -- is a finding, and so is a BridgeSpec that breaks
/// the rules the loader promises (checked below: masses > 0, stiffnesses, gaps and damping
/// >= 0, 0 <= e <= 1, 0 <= damping ratio < 1, theta >= 1.37 for Wilson's method, dt > 0, every number finite).
/// Each accepted bridge is also built into models 1, 2 and 3 (InputError allowed there too),
/// whose every coefficient (pier damping 2 zeta sqrt(k m) included) must be finite.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/report/paper.hpp"

namespace {

namespace bm = bridgepound::model;

[[noreturn]] void contract_broken(const char* what, double value) {
  std::fprintf(stderr, "fuzz_bridge: contract broken: %s (value %.17g)\n", what, value);
  std::abort();
}

void finite(double v, const char* what) {
  if (!std::isfinite(v)) contract_broken(what, v);
}

void at_least(double v, double low, const char* what) {
  finite(v, what);
  if (!(v >= low)) contract_broken(what, v);
}

void check_side(const bm::AbutmentSpec& a) {
  at_least(a.gap_m, 0.0, "gap >= 0");
  at_least(a.stiffness_N_per_m, 0.0, "abutment stiffness >= 0");
  at_least(a.tension_stiffness_N_per_m, 0.0, "tension stiffness >= 0");
  if (a.mass_kg) {
    finite(*a.mass_kg, "abutment mass finite");
    if (!(*a.mass_kg > 0.0)) contract_broken("abutment mass > 0", *a.mass_kg);
  }
  at_least(a.damping_N_s_per_m, 0.0, "abutment damping >= 0");
  if (a.restitution) {
    at_least(*a.restitution, 0.0, "restitution >= 0");
    if (*a.restitution > 1.0) contract_broken("restitution <= 1", *a.restitution);
  }
  if (a.equivalent_damping_N_s_per_m) at_least(*a.equivalent_damping_N_s_per_m, 0.0, "equivalent damping >= 0");
  if (a.equivalent_damping_ratio) at_least(*a.equivalent_damping_ratio, 0.0, "damping ratio >= 0");
  finite(a.initial_velocity_m_s, "initial abutment velocity finite");
  finite(a.initial_displacement_m, "initial abutment displacement finite");
}

void check(const bm::BridgeSpec& b) {
  finite(b.deck_mass_kg, "deck mass finite");
  if (!(b.deck_mass_kg > 0.0)) contract_broken("deck mass > 0", b.deck_mass_kg);
  at_least(b.pier_stiffness_N_per_m, 0.0, "pier stiffness >= 0");
  if (b.pier_damping_N_s_per_m) at_least(*b.pier_damping_N_s_per_m, 0.0, "pier damping >= 0");
  if (b.pier_damping_ratio) {
    at_least(*b.pier_damping_ratio, 0.0, "pier damping ratio >= 0");
    if (!(*b.pier_damping_ratio < 1.0)) contract_broken("pier damping ratio < 1", *b.pier_damping_ratio);
  }
  check_side(b.left);
  check_side(b.right);
  if (b.motion.source.empty()) contract_broken("an empty motion source", 0.0);
  at_least(b.motion.dt_s, 0.0, "motion dt >= 0 (0: not given)");
  finite(b.motion_scale, "motion scale finite");
  at_least(b.motion_duration_s, 0.0, "motion duration >= 0 (0: the whole record)");
  finite(b.initial_deck_displacement_m, "initial deck displacement finite");
  finite(b.initial_deck_velocity_m_s, "initial deck velocity finite");
  if (b.analysis.integrator == bm::IntegratorKind::kWilsonTheta) {
    at_least(b.analysis.theta, 1.37, "theta >= 1.37 (Wilson)");
  }
  finite(b.analysis.theta, "theta finite");
  finite(b.analysis.gamma, "gamma finite");
  finite(b.analysis.beta, "beta finite");
  finite(b.analysis.alpha, "alpha finite");
  at_least(b.analysis.dt_s, 0.0, "analysis dt >= 0 (0: the record's)");
  if (b.analysis.output_stride < 1) contract_broken("output stride >= 1", b.analysis.output_stride);
  for (const bm::ModelKind kind : {bm::ModelKind::kGapSpring, bm::ModelKind::kClassicalImpact,
                                   bm::ModelKind::kEquivalentDamper}) {
    try {
      const bm::Model model = bm::build_model(b, kind);
      if (model.dof() < 1 || model.dof() > bm::kMaxDof) contract_broken("model size", model.dof());
      // Every coefficient the integrator is given is a finite number.
      for (const auto& x : model.masses) finite(x.mass_kg, "model mass finite");
      for (const auto& x : model.ground_springs) {
        finite(x.stiffness_pos_N_per_m, "model spring finite");
        finite(x.stiffness_neg_N_per_m, "model spring finite");
      }
      for (const auto& x : model.ground_dashpots) finite(x.damping_N_s_per_m, "model dashpot finite (pier damping)");
      for (const auto& x : model.gaps) {
        finite(x.gap_m, "model gap finite");
        finite(x.stiffness_N_per_m, "model gap stiffness finite");
        finite(x.damping_N_s_per_m, "model gap damper finite (equivalent damping)");
      }
      // Not checked: initial displacements of +-1e308 m are finite, but their separations
      // overflow; the integrator's non-finite-state guard reports that with its time.
    } catch (const bridgepound::InputError&) {
    }
  }
}

/// Every key a bridge file has, for the 'V' mode.
constexpr const char* kKeys[] = {
    "title", "deck.mass", "pier.stiffness", "pier.damping_ratio", "pier.damping",
    "abutments.gap", "abutments.stiffness", "abutments.tension_stiffness", "abutments.mass",
    "abutments.damping", "abutments.restitution", "abutments.equivalent_damping",
    "abutments.equivalent_damping_ratio", "abutments.equivalent_damper", "abutments.left.gap",
    "abutments.right.stiffness", "abutments.left.mass", "abutments.right.restitution",
    "abutments.left.equivalent_damping_ratio", "motion.source", "motion.format", "motion.units",
    "motion.dt", "motion.scale", "motion.duration", "initial.deck_displacement",
    "initial.deck_velocity", "initial.abutment_velocity", "initial.left.abutment_displacement",
    "analysis.integrator", "analysis.theta", "analysis.dt", "analysis.output_stride",
    "abutments", "deck", "unknown.key", "analysis.gamma", "analysis.beta", "analysis.alpha", "motion.pad",
    "abutments.equivalent_damping_basis"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static constexpr char kModes[] = {'F', 'O', 'V'};
  char mode = static_cast<char>(data[0]);
  if (std::string_view("FOV").find(mode) == std::string_view::npos) {
    mode = kModes[data[0] % sizeof kModes];
  }
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  static const std::string example = bridgepound::report::example_bridge_toml();
  try {
    bm::BridgeSpec b;
    switch (mode) {
      case 'F':
        b = bridgepound::io::parse_bridge(rest, "fuzz.toml");
        break;
      case 'O': {
        std::vector<bridgepound::io::Override> overrides;
        std::size_t start = 0;
        while (start <= rest.size() && overrides.size() < 16) {
          std::size_t end = rest.find('\n', start);
          if (end == std::string::npos) end = rest.size();
          overrides.push_back({rest.substr(start, end - start), ""});
          start = end + 1;
        }
        b = bridgepound::io::parse_bridge(example, "bridge.toml", overrides);
        break;
      }
      case 'V': {
        if (rest.empty()) return 0;
        const char* key = kKeys[static_cast<unsigned char>(rest[0]) % std::size(kKeys)];
        const std::string assignment = std::string(key) + "=" + rest.substr(1);
        b = bridgepound::io::parse_bridge(example, "bridge.toml",
                                          bridgepound::io::set_overrides({assignment}));
        break;
      }
    }
    check(b);
  } catch (const bridgepound::InputError& e) {
    if (std::string_view(e.what()).empty()) std::abort();
  }
  return 0;
}
