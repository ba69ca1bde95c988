#include "bridgepound/model/model.hpp"

#include <cmath>

#include "bridgepound/core/error.hpp"
#include "model_parts.hpp"

namespace bridgepound::model {

const char* model_name(ModelKind kind) {
  switch (kind) {
    case ModelKind::kGapSpring: return "gap-spring";
    case ModelKind::kClassicalImpact: return "classical-impact";
    case ModelKind::kEquivalentDamper: return "equivalent-damper";
  }
  return "?";
}

const char* side_name(Side side) { return side == Side::kLeft ? "left" : "right"; }

ModelKind parse_model_kind(const std::string& text) {
  if (text == "1" || text == "gap-spring") return ModelKind::kGapSpring;
  if (text == "2" || text == "classical-impact") return ModelKind::kClassicalImpact;
  if (text == "3" || text == "equivalent-damper") return ModelKind::kEquivalentDamper;
  throw InputError({"command line", 0, "--model", text,
                    "expected 1, 2, 3, gap-spring, classical-impact or equivalent-damper"});
}

bool yields(const Model& m) {
  if (!m.plastic_springs.empty()) return true;
  for (const auto& g : m.gaps)
    if (g.capacity_N > 0.0) return true;
  return false;
}

double equivalent_damping(const BridgeSpec& bridge, const AbutmentSpec& side) {
  if (side.equivalent_damping_ratio && !bridge.frames.empty()) {  // (the frame on that abutment's m)
    const double m = (&side == &bridge.left ? bridge.frames.front() : bridge.frames.back()).mass_kg;
    return *side.equivalent_damping_ratio * 2.0 * std::sqrt(side.stiffness_N_per_m * m);
  }
  if (side.equivalent_damping_ratio) {
    const double kp = bridge.pier_stiffness_N_per_m, ka = side.stiffness_N_per_m;
    const double k = bridge.damping_basis == DampingBasis::kDeckOnAbutment ? ka
                     : bridge.damping_basis == DampingBasis::kDeckOnPier  ? kp
                                                                          : kp + ka;
    return *side.equivalent_damping_ratio * 2.0 * std::sqrt(k * bridge.deck_mass_kg);
  }
  return side.equivalent_damping_N_s_per_m.value_or(0.0);
}

namespace detail {

void require(const BridgeSpec& bridge, bool present, const char* side, const char* key,
             const char* why) {
  if (present) return;
  throw InputError({bridge.file, 0, std::string("abutments.") + side + "." + key, "",
                    std::string("missing: ") + why + " (give abutments." + key +
                        " for both sides, or abutments." + side + "." + key + ")"});
}

/// An abutment's passive capacity, N: 0 for a linear backfill.
double capacity(const AbutmentSpec& a) {
  return a.backfill == BackfillLaw::kLinear ? 0.0 : a.passive_capacity_N.value_or(0.0);
}

void fill_law(GapSpring& g, const AbutmentSpec& a) {
  g.recovers = a.backfill_recovers;
  if (a.backfill != BackfillLaw::kHyperbolic) return;
  const HyperbolicFit fit = hyperbolic_fit(a.stiffness_N_per_m, a.failure_ratio.value_or(0.7), *a.passive_capacity_N);
  g.envelope_m = fit.d_m, g.envelope_N = fit.force_N;
  g.unload_stiffness_N_per_m = a.unload_stiffness_N_per_m.value_or(a.stiffness_N_per_m);
  g.failure_ratio = a.failure_ratio.value_or(0.7);
}

void add_pier(const PierSpec& p, int d, Model& m, int label) {
  const double k = p.stiffness_N_per_m;
  if (!p.yield_force_N) {
    m.ground_springs.push_back({d, k, k});
    return;
  }
  const double b = p.post_yield_ratio;
  m.ground_springs.push_back({d, b * k, b * k});
  m.plastic_springs.push_back({d, (1.0 - b) * k, (1.0 - b) * *p.yield_force_N, 0.0, Side::kRight, label});
}

void add_bearings(const BridgeSpec& b, int left_dof, int right_dof, Model& m) {
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const auto& bearing = (side == Side::kLeft ? b.left : b.right).bearing;
    if (!bearing) continue;
    m.labels.push_back(side == Side::kLeft ? "bearing_left" : "bearing_right");
    const int label = static_cast<int>(m.labels.size()) - 1, d = side == Side::kLeft ? left_dof : right_dof;
    const double k = bearing->stiffness_N_per_m;
    if (bearing->slip_force_N) m.plastic_springs.push_back({d, k, *bearing->slip_force_N, 0.0, side, label});
    else m.ground_springs.push_back({d, k, k});
  }
}

}  // namespace detail

using detail::add_bearings;
using detail::add_pier;
using detail::capacity;
using detail::fill_law;
using detail::require;

Model build_model(const BridgeSpec& bridge, ModelKind kind) {
  if (!bridge.frames.empty()) return detail::build_frames_model(bridge, kind);
  Model m;
  m.kind = kind;
  m.damper = bridge.damper;
  const double c_pier = bridge.pier_damping();

  if (kind == ModelKind::kGapSpring || kind == ModelKind::kEquivalentDamper) {
    // One degree of freedom: the deck on its pier, the abutments as gap springs to ground.
    m.masses = {{"deck", bridge.deck_mass_kg}};
    m.deck = 0;
    add_pier(bridge.pier(), 0, m, -1);
    if (c_pier > 0.0) m.ground_dashpots = {{0, c_pier}};
    const bool damper = kind == ModelKind::kEquivalentDamper;
    // Model 3 without its damper would run as model 1 without a word.
    if (damper)
      for (const auto* s : {"left", "right"}) {
        const AbutmentSpec& a = std::string(s) == "left" ? bridge.left : bridge.right;
        require(bridge, a.equivalent_damping_N_s_per_m || a.equivalent_damping_ratio, s, "equivalent_damping",
                "model 3 needs its equivalent damper (N s/m), or equivalent_damping_ratio; `bridgepound "
                "calibrate` finds it, and equivalent_damping = 0 runs model 3 as model 1");
      }
    const bool clamp = damper && bridge.damper == DamperVariant::kCompressionOnly;
    // Right: u = x_d - 0 closes at g_R; left: u = 0 - x_d closes at g_L.
    m.gaps.push_back({0, kGround, bridge.right.gap_m, bridge.right.stiffness_N_per_m,
                      damper ? equivalent_damping(bridge, bridge.right) : 0.0, clamp, Side::kRight,
                      capacity(bridge.right)});
    fill_law(m.gaps.back(), bridge.right);
    m.gaps.push_back({kGround, 0, bridge.left.gap_m, bridge.left.stiffness_N_per_m,
                      damper ? equivalent_damping(bridge, bridge.left) : 0.0, clamp, Side::kLeft,
                      capacity(bridge.left)});
    fill_law(m.gaps.back(), bridge.left);
    if (clamp && (m.gaps[0].capacity_N > 0.0 || m.gaps[1].capacity_N > 0.0))
      throw InputError({bridge.file, 0, "abutments.equivalent_damper", "compression-only",
                        "\"plain\" with a yielding backfill (the compression-only damper on a yielding fill is not "
                        "built)"});
    add_bearings(bridge, 0, 0, m);
    m.initial_x_m = {bridge.initial_deck_displacement_m};
    m.initial_v_m_s = {bridge.initial_deck_velocity_m_s};
    return m;
  }

  // Model 2: dofs 0 = left abutment, 1 = deck, 2 = right abutment.
  for (const auto* s : {"left", "right"}) {
    const AbutmentSpec& a = std::string(s) == "left" ? bridge.left : bridge.right;
    require(bridge, a.mass_kg.has_value(), s, "mass", "model 2 needs the abutment mass");
    require(bridge, a.restitution.has_value(), s, "restitution",
            "model 2 needs the coefficient of restitution");
  }
  m.masses = {{"abut_left", *bridge.left.mass_kg},
              {"deck", bridge.deck_mass_kg},
              {"abut_right", *bridge.right.mass_kg}};
  m.deck = 1;
  // Soil springs: compression is x_R > 0 on the right and x_L < 0 on the left.
  // A yielding fill (its capacity > 0) is a gap of 0 behind the abutment mass with that
  // capacity, the ground spring keeping the tension branch only.
  const double pl = capacity(bridge.left), pr = capacity(bridge.right);
  m.ground_springs.push_back({0, bridge.left.tension_stiffness_N_per_m, pl > 0.0 ? 0.0 : bridge.left.stiffness_N_per_m});
  add_pier(bridge.pier(), 1, m, -1);
  m.ground_springs.push_back({2, pr > 0.0 ? 0.0 : bridge.right.stiffness_N_per_m, bridge.right.tension_stiffness_N_per_m});
  if (pr > 0.0) {
    m.gaps.push_back({2, kGround, 0.0, bridge.right.stiffness_N_per_m, 0.0, false, Side::kRight, pr});
    fill_law(m.gaps.back(), bridge.right);
  }
  if (pl > 0.0) {
    m.gaps.push_back({kGround, 0, 0.0, bridge.left.stiffness_N_per_m, 0.0, false, Side::kLeft, pl});
    fill_law(m.gaps.back(), bridge.left);
  }
  if (bridge.left.damping_N_s_per_m > 0.0) m.ground_dashpots.push_back({0, bridge.left.damping_N_s_per_m});
  if (c_pier > 0.0) m.ground_dashpots.push_back({1, c_pier});
  if (bridge.right.damping_N_s_per_m > 0.0) m.ground_dashpots.push_back({2, bridge.right.damping_N_s_per_m});
  // Right pair: the deck (a) pushes the right abutment (b); left: the left abutment (a)
  // meets the deck (b), d_L = g_L - (x_L - x_d).
  m.impacts.push_back({0, 1, bridge.left.gap_m, *bridge.left.restitution, Side::kLeft});
  m.impacts.push_back({1, 2, bridge.right.gap_m, *bridge.right.restitution, Side::kRight});
  add_bearings(bridge, 1, 1, m);
  m.initial_x_m = {bridge.left.initial_displacement_m, bridge.initial_deck_displacement_m,
                   bridge.right.initial_displacement_m};
  m.initial_v_m_s = {bridge.left.initial_velocity_m_s, bridge.initial_deck_velocity_m_s,
                     bridge.right.initial_velocity_m_s};
  for (const auto& p : m.impacts) {
    const double d = p.gap_m - (m.initial_x_m[p.a] - m.initial_x_m[p.b]);
    if (d < 0.0) throw_initial_overlap(bridge.file, p.side, d);
  }
  return m;
}

void refuse_frames(const BridgeSpec& bridge, const std::string& what) {
  if (bridge.frames.empty()) return;
  throw InputError({bridge.file, 0, "frames", std::to_string(bridge.frames.size()) + " frames",
                    "one deck ([deck] and [pier], or a single [[frames]] entry): " + what +
                        " is not built for a bridge of several frames yet; `bridgepound run` analyses it (`calibrate` "
                        "and `export opensees` too)"});
}

void throw_initial_overlap(const std::string& file, Side side, double separation_m) {
  throw InputError({file, 0, "initial", std::to_string(separation_m) + " m",
                    std::string("the initial displacements close the ") + side_name(side) +
                        " gap beyond contact (separation < 0); expected separations >= 0"});
}

}  // namespace bridgepound::model
