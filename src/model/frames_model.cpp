// The model of a bridge of several frames (BridgeSpec::frames, docs/theory.md §2b): each
// frame a mass on its bent (any pier law, its dashpot), the hinges between them and the two
// abutments at the ends, every gap treated as its model says (--model, or the hinge's own):
// a gap spring (1), Newton's impact between the masses (2), the spring with an equivalent
// damper (3). Restrainers are tension-only gap springs across their hinges, yielding with
// their slack growing where they have a yield force.
//
// Dofs, left to right: [the left abutment mass (model 2)], the frames, [the right one].

#include <cmath>
#include <string>

#include "bridgepound/core/error.hpp"
#include "model_parts.hpp"

namespace bridgepound::model::detail {

namespace {

[[noreturn]] void fail(const BridgeSpec& b, const std::string& key, const std::string& expected) {
  throw InputError({b.file, 0, key, "", expected});
}

int add_label(Model& m, std::string name) {
  m.labels.push_back(std::move(name));
  return static_cast<int>(m.labels.size()) - 1;
}

/// Model 3's damper at an abutment (b.left or b.right): given, or a ratio of 2 sqrt(k m), m
/// the frame's on it (model::equivalent_damping).
double abutment_damper(const BridgeSpec& b, const AbutmentSpec& a, const char* side) {
  require(b, a.equivalent_damping_N_s_per_m || a.equivalent_damping_ratio, side, "equivalent_damping",
          "model 3 needs its equivalent damper (N s/m), or equivalent_damping_ratio");
  return equivalent_damping(b, a);
}

void add_abutments(const BridgeSpec& b, ModelKind kind, int first, int last, Model& m) {
  const bool clamp = b.damper == DamperVariant::kCompressionOnly;
  const int left = add_label(m, "abutment_left"), right = add_label(m, "abutment_right");
  if (kind != ModelKind::kClassicalImpact) {
    const bool damper = kind == ModelKind::kEquivalentDamper;
    const double cr = damper ? abutment_damper(b, b.right, "right") : 0.0;
    const double cl = damper ? abutment_damper(b, b.left, "left") : 0.0;
    m.gaps.push_back({last, kGround, b.right.gap_m, b.right.stiffness_N_per_m, cr, damper && clamp, Side::kRight,
                      capacity(b.right), right});
    fill_law(m.gaps.back(), b.right);
    m.gaps.push_back({kGround, first, b.left.gap_m, b.left.stiffness_N_per_m, cl, damper && clamp, Side::kLeft,
                      capacity(b.left), left});
    fill_law(m.gaps.back(), b.left);
    if (damper && clamp && (capacity(b.left) > 0.0 || capacity(b.right) > 0.0))
      fail(b, "abutments.equivalent_damper",
           "\"plain\" with a yielding backfill (the compression-only damper on a yielding fill is not built)");
    return;
  }
  // Model 2: the abutment masses at dofs first - 1 and last + 1 on their soil springs (a
  // yielding fill: a gap of 0 behind the mass with its capacity, the spring's tension branch
  // only), colliding with the end frames.
  const int al = first - 1, ar = last + 1;
  const double pl = capacity(b.left), pr = capacity(b.right);
  m.ground_springs.push_back({al, b.left.tension_stiffness_N_per_m, pl > 0.0 ? 0.0 : b.left.stiffness_N_per_m});
  m.ground_springs.push_back({ar, pr > 0.0 ? 0.0 : b.right.stiffness_N_per_m, b.right.tension_stiffness_N_per_m});
  if (pr > 0.0) {
    m.gaps.push_back({ar, kGround, 0.0, b.right.stiffness_N_per_m, 0.0, false, Side::kRight, pr, right});
    fill_law(m.gaps.back(), b.right);
  }
  if (pl > 0.0) {
    m.gaps.push_back({kGround, al, 0.0, b.left.stiffness_N_per_m, 0.0, false, Side::kLeft, pl, left});
    fill_law(m.gaps.back(), b.left);
  }
  if (b.left.damping_N_s_per_m > 0.0) m.ground_dashpots.push_back({al, b.left.damping_N_s_per_m});
  if (b.right.damping_N_s_per_m > 0.0) m.ground_dashpots.push_back({ar, b.right.damping_N_s_per_m});
  m.impacts.push_back({al, first, b.left.gap_m, *b.left.restitution, Side::kLeft, left});
  m.impacts.push_back({last, ar, b.right.gap_m, *b.right.restitution, Side::kRight, right});
}

void add_hinge(const BridgeSpec& b, ModelKind kind, const HingeSpec& h, std::size_t i, int a, Model& m) {
  const std::string pre = "hinges[" + std::to_string(i + 1) + "].";
  const ModelKind t = h.model ? static_cast<ModelKind>(*h.model) : kind;
  const int label = add_label(m, h.name);
  const double m1 = m.masses[static_cast<std::size_t>(a)].mass_kg, m2 = m.masses[static_cast<std::size_t>(a + 1)].mass_kg;
  if (t == ModelKind::kClassicalImpact) {
    if (!h.restitution)
      fail(b, pre + "restitution", "missing: model 2 at this hinge needs the coefficient of restitution between its frames");
    m.impacts.push_back({a, a + 1, h.gap_m, *h.restitution, Side::kRight, label});
  } else {
    if (h.stiffness_N_per_m < 0.0)
      fail(b, pre + "stiffness", "missing: models 1 and 3 at this hinge need its (pounding) stiffness, N/m");
    double c = 0.0;
    if (t == ModelKind::kEquivalentDamper) {
      if (!h.equivalent_damping_N_s_per_m && !h.equivalent_damping_ratio)
        fail(b, pre + "equivalent_damping",
             "missing: model 3 at this hinge needs its equivalent damper (N s/m), or equivalent_damping_ratio (of 2 "
             "sqrt(k m1 m2 / (m1 + m2)))");
      c = h.equivalent_damping_ratio ? *h.equivalent_damping_ratio * 2.0 * std::sqrt(h.stiffness_N_per_m * m1 * m2 / (m1 + m2))
                                     : *h.equivalent_damping_N_s_per_m;
    }
    const bool clamp = t == ModelKind::kEquivalentDamper && b.damper == DamperVariant::kCompressionOnly;
    m.gaps.push_back({a, a + 1, h.gap_m, h.stiffness_N_per_m, c, clamp, Side::kRight, 0.0, label});
  }
  if (h.restrainer) {
    // Taut while the hinge opens past its slack, x_{i+1} - x_i > slack: a gap spring from the
    // far frame (its u = x_{i+1} - x_i) pulling the two together.
    const RestrainerSpec& r = *h.restrainer;
    m.gaps.push_back({a + 1, a, r.slack_m, r.stiffness_N_per_m, 0.0, false, Side::kRight, r.yield_force_N.value_or(0.0),
                      add_label(m, h.name + "_restrainer"), true});
  }
  if (h.bearing) {
    // A frame's bearings on the other's seat: a spring between them, or sliding at mu N an
    // elastic-perfectly-plastic spring between them.
    const BearingSpec& s = *h.bearing;
    if (s.slip_force_N) {
      m.plastic_springs.push_back({a, s.stiffness_N_per_m, *s.slip_force_N, 0.0, Side::kRight, add_label(m, h.name + "_bearing")});
      m.plastic_springs.back().other = a + 1;
    } else {
      m.springs.push_back({a, a + 1, s.stiffness_N_per_m, 0.0});
    }
  }
  m.tracked_pairs.push_back({a, a + 1});
}

}  // namespace

Model build_frames_model(const BridgeSpec& b, ModelKind kind) {
  Model m;
  m.kind = kind;
  m.damper = b.damper;
  if (b.damping_basis != DampingBasis::kDeckOnAbutment)
    fail(b, "abutments.equivalent_damping_basis",
         "\"deck-on-abutment\" (the default) with [[frames]]: a ratio is of 2 sqrt(k m), k the gap's and m the frame's "
         "on it");
  const bool impacts = kind == ModelKind::kClassicalImpact;
  if (impacts)
    for (const auto* s : {"left", "right"}) {
      const AbutmentSpec& a = std::string(s) == "left" ? b.left : b.right;
      require(b, a.mass_kg.has_value(), s, "mass", "model 2 needs the abutment mass");
      require(b, a.restitution.has_value(), s, "restitution", "model 2 needs the coefficient of restitution");
    }
  if (impacts) m.masses.push_back({"abut_left", *b.left.mass_kg});
  const int first = static_cast<int>(m.masses.size());
  for (const FrameSpec& f : b.frames) {
    m.frames.push_back(static_cast<int>(m.masses.size()));
    m.masses.push_back({f.name, f.mass_kg});
  }
  const int last = static_cast<int>(m.masses.size()) - 1;
  if (impacts) m.masses.push_back({"abut_right", *b.right.mass_kg});
  m.deck = first;
  add_abutments(b, kind, first, last, m);
  for (std::size_t i = 0; i < b.frames.size(); ++i) {
    const FrameSpec& f = b.frames[i];
    const int d = first + static_cast<int>(i);
    add_pier(f.pier, d, m, add_label(m, f.name + "_pier"));
    if (const double c = f.pier.damping(f.mass_kg); c > 0.0) m.ground_dashpots.push_back({d, c});
  }
  for (std::size_t i = 0; i < b.hinges.size(); ++i) add_hinge(b, kind, b.hinges[i], i, first + static_cast<int>(i), m);
  add_bearings(b, first, last, m);
  m.initial_x_m.assign(m.masses.size(), 0.0);
  m.initial_v_m_s.assign(m.masses.size(), 0.0);
  return m;
}

}  // namespace bridgepound::model::detail
