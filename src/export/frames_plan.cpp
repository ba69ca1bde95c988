// The plan of an OpenSees script of a bridge of several frames (plan.hpp; theory.md §2b):
// a node per frame and per model-2 abutment mass, each bent a zeroLength from the ground
// (its pier law's material beside a Viscous dashpot), each gap a zeroLength between its two
// ends with its gap material (ElasticPPGap in compression for models 1's gaps and the
// backfills, ViscoelasticGap for model 3's and as model 2's stiff contact), each restrainer
// ElasticPPGap in tension with damage.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/run/run.hpp"
#include "plan.hpp"

namespace bridgepound::opensees::detail {

namespace {

/// The model OpenSees runs: each impact pair a stiff spring-dashpot gap, k_c and
/// c = 2 xi sqrt(k_c m_a m_b / (m_a + m_b)) with xi from its e; plain dampers.
model::Model contact_model(const model::Model& m, double kc) {
  model::Model o = m;
  for (auto& g : o.gaps) g.compression_only = false;
  o.impacts.clear();
  for (const auto& p : m.impacts) {
    const double ma = m.masses[static_cast<std::size_t>(p.a)].mass_kg, mb = m.masses[static_cast<std::size_t>(p.b)].mass_kg;
    const double c = 2.0 * kelvin_damping_ratio(p.restitution) * std::sqrt(kc * ma * mb / (ma + mb));
    o.gaps.push_back({p.a, p.b, p.gap_m, kc, c, false, p.side, 0.0, p.label});
  }
  return o;
}

/// The stiffest spring of the model, for model 2's contact stiffness (unless given).
double stiffest(const model::Model& m) {
  double k = 0.0;
  for (const auto& s : m.ground_springs) k = std::max({k, s.stiffness_pos_N_per_m, s.stiffness_neg_N_per_m});
  for (const auto& g : m.gaps) k = std::max(k, g.stiffness_N_per_m);
  for (const auto& s : m.plastic_springs) k = std::max(k, s.stiffness_N_per_m);
  return k;
}

struct Builder {
  const model::Model& m;  ///< the model OpenSees runs (contact_model)
  int ground = 0;
  Plan& p;
  int tag = 0, etag = 0;

  int node(int dof) const { return dof == model::kGround ? ground : dof + 1; }
  const std::string& label(int l) const { return m.labels[static_cast<std::size_t>(l)]; }

  void element(int i, int j, std::vector<Material> mats, const std::string& what) {
    Element e{++etag, node(i), node(j), {}, {}};
    add(e.note, "{}: iNode {} to jNode {}, deformation = x_{} - x_{}", what, e.i, e.j, e.j, e.i);
    for (Material& mat : mats) {
      mat.tag = ++tag;
      e.mats.push_back(mat.tag);
      p.materials.push_back(std::move(mat));
    }
    p.elements.push_back(std::move(e));
  }

  /// A gap spring (u = x_a - x_b closed past its gap): its element runs from its left end to
  /// its right one, so a gap that closes is compressed (Fy < 0, gap < 0) and a restrainer
  /// that goes taut is stretched (Fy > 0, gap > 0).
  void gap(const model::GapSpring& g) {
    const std::string& name = label(g.label);
    if (g.cable) {  // a = the far (right) frame: the element from b to a, stretched as the hinge opens
      const double fy = g.capacity_N > 0.0 ? g.capacity_N : kNeverYield_N;
      Material r{0, "ElasticPPGap", {g.stiffness_N_per_m, fy, g.gap_m, 0.0}, {}, {"damage"}};
      add(r.note, "{}: E = {} N/m, Fy = {} N{}, gap = slack = {} m, damage (its slack grows by what it yields)", name,
          num(g.stiffness_N_per_m), num(fy), g.capacity_N > 0.0 ? "" : " (never reached: elastic)", num(g.gap_m));
      element(g.b, g.a, {r}, name + " (tension only)");
      return;
    }
    Material mat{0, "", {}, {}};
    if (g.hyperbolic()) {
      mat = hyperbolic_material(g, 0, name);
    } else if (g.damping_N_s_per_m > 0.0) {
      mat.type = "ViscoelasticGap";
      mat.args = {g.stiffness_N_per_m, g.damping_N_s_per_m, -g.gap_m};
      add(mat.note, "{}: K = {} N/m, C = {} N s/m, gap = {} m (spring and dashpot while closed)", name,
          num(g.stiffness_N_per_m), num(g.damping_N_s_per_m), num(-g.gap_m));
    } else {
      const bool yields = g.capacity_N > 0.0;
      mat.type = "ElasticPPGap";
      mat.args = {g.stiffness_N_per_m, -(yields ? g.capacity_N : kNeverYield_N), -g.gap_m, 0.0};
      if (yields && !g.recovers) mat.flags = {"damage"};
      add(mat.note, "{}: E = {} N/m, Fy = {} N{}, gap = {} m", name, num(g.stiffness_N_per_m), num(mat.args[1]),
          !yields       ? " (never reached)"
          : g.recovers ? " (its passive capacity; without damage: the fill recovers its set)"
                       : " (its passive capacity; damage: the gap grows by the set)",
          num(-g.gap_m));
    }
    // The left end first: a (x_a - x_b closes it) is the left one but for the right
    // abutment's fill and gap, whose b is the ground on the right.
    element(g.a, g.b, {mat}, name);
  }
};

}  // namespace

Material bearing_material(const model::BearingSpec& b, int tag, const std::string& what) {
  const double k = b.stiffness_N_per_m;
  if (!b.slip_force_N) return {tag, "Elastic", {k}, {fmt::format("{}: elastomeric bearings, k = n G A / h_rt = {} N/m", what, num(k))}};
  return {tag, "ElasticPP", {k, *b.slip_force_N / k},
          {fmt::format("{}: elastomeric bearings k = {} N/m sliding at mu N = {} N (ElasticPP E epsyP, epsyP = mu N / k)",
                       what, num(k), num(*b.slip_force_N))}};
}

void abutment_bearings(const model::BridgeSpec& b, int left_node, int right_node, int ground, Plan& p, int& tag,
                       int& etag) {
  for (const bool left : {true, false}) {
    const auto& bearing = (left ? b.left : b.right).bearing;
    if (!bearing) continue;
    const char* name = left ? "bearings on the left seat" : "bearings on the right seat";
    p.materials.push_back(bearing_material(*bearing, ++tag, name));
    Element e{++etag, ground, left ? left_node : right_node, {tag}, {}};
    add(e.note, "{}: ground (iNode {}) to the deck (jNode {}); deformation = x", name, e.i, e.j);
    p.elements.push_back(std::move(e));
  }
}

Plan frames_plan(const model::BridgeSpec& b, model::ModelKind kind, const motion::GroundMotion& record,
                 const Options& options) {
  if (options.calibration)
    throw InputError({"command line", 0, "--calibration", options.calibration->file,
                      "no --calibration with [[frames]]: give each gap's equivalent damper in the bridge file"});
  const model::Model m = model::build_model(b, kind);
  bool impacts = !m.impacts.empty();
  for (const auto& g : m.gaps)
    if (g.capacity_N > 0.0 && g.damping_N_s_per_m > 0.0)
      throw InputError({b.file, 0, "abutments.backfill", model::backfill_law_name(b.left.backfill),
                        "a linear backfill with model 3's damper: OpenSees' ViscoelasticGap does not yield"});
  if (options.contact_stiffness_N_per_m < 0.0 || !std::isfinite(options.contact_stiffness_N_per_m))
    throw InputError({"command line", 0, "--contact-stiffness", num(options.contact_stiffness_N_per_m),
                      "expected a contact stiffness > 0 N/m"});
  const double kc = options.contact_stiffness_N_per_m > 0.0 ? options.contact_stiffness_N_per_m
                                                             : kContactStiffnessFactor * stiffest(m);
  const model::Model ops = contact_model(m, kc);
  motion::GroundMotion mo;
  try {
    mo = motion::prepare(record, 1.0, b.motion_duration_s, b.motion_pad_s);
  } catch (const InputError& e) {
    throw run::with_origin(b, e);
  }
  const integrate::SolverSettings s = run::solver_settings(b, mo);

  Plan p;
  auto& h = p.header;
  add(h, "bridgepound's bridge of {} frames ({}: every gap as --model {} says, a hinge as its own model)",
      b.frames.size(), model::model_name(kind), static_cast<int>(kind));
  add(h, "as an OpenSees model: a node per frame{}, each on its bent; the hinges and abutments as", impacts ? " and per abutment mass" : "");
  add(h, "zeroLength elements between their ends (docs/theory.md 2b).");
  add(h, "Generated by {} (bridgepound export opensees).", options.generator);
  add(h, "Bridge: {}", b.title.empty() ? b.file : b.title + " (" + b.file + ")");
  add(h, "{}", "");
  add(h, "Nodes (x = 0 each), SI units:");
  const int ground = m.dof() + 1;
  for (int i = 0; i < m.dof(); ++i)
    add(h, "  node {}: {}, {} kg", i + 1, m.masses[static_cast<std::size_t>(i)].name, num(m.masses[static_cast<std::size_t>(i)].mass_kg));
  add(h, "  node {}: the ground (fixed)", ground);
  for (int i = 0; i < m.dof(); ++i) p.nodes.push_back({i + 1, m.masses[static_cast<std::size_t>(i)].mass_kg, m.masses[static_cast<std::size_t>(i)].name});
  p.nodes.push_back({ground, 0.0, "ground (fixed)"});

  Builder e{ops, ground, p};
  // Bents and soil: a zeroLength from the ground to each mass with its springs and dashpots.
  for (std::size_t i = 0; i < b.frames.size(); ++i) {
    const model::FrameSpec& f = b.frames[i];
    const int d = m.frames[i];
    std::vector<Material> mats{pier_material(f.pier, 0)};
    if (const double c = f.pier.damping(f.mass_kg); c > 0.0)
      mats.push_back({0, "Viscous", {c, 1.0}, {fmt::format("{}'s bent dashpot c = {} N s/m", f.name, num(c))}});
    e.element(model::kGround, d, mats, f.name + "'s bent");
  }
  if (kind == model::ModelKind::kClassicalImpact) {
    for (const int d : {0, m.dof() - 1}) {
      const bool left = d == 0;
      const model::AbutmentSpec& a = left ? b.left : b.right;
      const model::GroundSpring* gs = nullptr;
      for (const auto& g : m.ground_springs)
        if (g.dof == d) gs = &g;
      std::vector<Material> mats{{0, "Elastic", {gs->stiffness_pos_N_per_m, 0.0, gs->stiffness_neg_N_per_m},
                                  {fmt::format("{} soil: E = {} N/m (x > 0), Eneg = {} N/m (x < 0)", left ? "left" : "right",
                                               num(gs->stiffness_pos_N_per_m), num(gs->stiffness_neg_N_per_m))}}};
      if (a.damping_N_s_per_m > 0.0)
        mats.push_back({0, "Viscous", {a.damping_N_s_per_m, 1.0}, {fmt::format("soil dashpot {} N s/m", num(a.damping_N_s_per_m))}});
      e.element(model::kGround, d, mats, std::string(left ? "left" : "right") + " abutment mass's soil");
    }
  }
  for (const auto& g : ops.gaps) e.gap(g);
  abutment_bearings(b, m.frames.front() + 1, m.frames.back() + 1, ground, p, e.tag, e.etag);
  for (std::size_t i = 0; i < b.hinges.size(); ++i)
    if (const auto& bearing = b.hinges[i].bearing)
      e.element(m.frames[i], m.frames[i] + 1, {bearing_material(*bearing, 0, b.hinges[i].name + "'s bearings")},
                b.hinges[i].name + "'s bearings");

  steps_plan(b, ops, s, mo, p);
  add(h, "Record: {}; dt = {} s, {} samples, scale {}", mo.source, num(mo.dt_s), mo.points(), num(b.motion_scale));
  add(h, "Analysis: {} s at dt = {} s{}", num(p.end_s), num(p.dt),
      p.nsub > 1 ? fmt::format(" in {} sub-steps of h = {} s", p.nsub, num(p.h)) : std::string());
  add(h, "{}", "");
  sign_note(h);
  add(h, "{}", "");
  add(h, "Approximations and differences from bridgepound's analysis:");
  if (impacts) {
    add(h, "- Each classical impact (Newton's law with e) is a ViscoelasticGap, k_c = {} N/m{} and", num(kc),
        options.contact_stiffness_N_per_m > 0.0 ? " (given)" : fmt::format(" ({:g} x the stiffest spring)", kContactStiffnessFactor));
    add(h, "  c = 2 xi sqrt(k_c m_a m_b / (m_a + m_b)), xi = -ln e / sqrt(pi^2 + ln^2 e): an isolated collision");
    add(h, "  rebounds with e, over a contact time instead of an instant (APPROXIMATE).");
  }
  if (m.damper == model::DamperVariant::kCompressionOnly && kind == model::ModelKind::kEquivalentDamper)
    add(h, "- The compression-only damper is exported plain (ViscoelasticGap), which may pull.");
  hyperbolic_note(m, h);
  add(h, "- Gap closings, yields and unloadings are found by Newton's iterations at the step's end, not");
  add(h, "  located inside the step as bridgepound does; steps are split into sub-steps as bridgepound's are.");
  if (s.integrator == model::IntegratorKind::kExact)
    add(h, "- bridgepound's exact integrator is exported as Newmark's average acceleration.");
  add(h, "{}", "");
  add(h, "Output: frames_disp.out (time, then each frame's x in order){}.", impacts ? ", abutment_disp.out (x_L, x_R)" : "");
  add(p.record_note, "Ground acceleration, m/s2, sample i at t = i dt, linear in between, times -factor (motion.scale).");
  const double ag0 = b.motion_scale * mo.accel_m_s2.front();
  const std::vector<double> a0 = equilibrium_accel(ops, ag0);
  for (int i = 0; i < m.dof(); ++i)
    if (a0[static_cast<std::size_t>(i)] != 0.0) p.initial.push_back({i + 1, 0.0, 0.0, a0[static_cast<std::size_t>(i)]});
  add(p.initial_note, "At rest; the accelerations from equilibrium at t = 0, a = -a_g(0), as bridgepound starts.");
  std::vector<int> frames;
  for (const int d : m.frames) frames.push_back(d + 1);
  p.recorders.push_back({"frames_disp.out", frames, "disp", "frame displacements"});
  if (impacts && kind == model::ModelKind::kClassicalImpact)
    p.recorders.push_back({"abutment_disp.out", {1, m.dof()}, "disp", "abutment displacements"});
  return p;
}

}  // namespace bridgepound::opensees::detail
