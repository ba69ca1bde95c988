// The plan of an OpenSees script (plan.hpp): the model OpenSees runs (model 2's impact
// pairs as stiff spring-dashpot gaps), its parameters, approximations and initial state.

#include "plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/run/run.hpp"

namespace bridgepound::opensees::detail {

namespace {

const model::GapSpring& gap_of(const model::Model& m, model::Side side) {
  for (const auto& g : m.gaps)
    if (g.side == side) return g;
  throw std::logic_error("model without a gap on each side");
}

}  // namespace

std::vector<double> equilibrium_accel(const model::Model& m, double ag0) {
  const int n = m.dof();
  std::vector<double> f(n, 0.0);
  const auto& x = m.initial_x_m;
  const auto& v = m.initial_v_m_s;
  for (const auto& s : m.ground_springs)
    f[s.dof] -= (x[s.dof] > 0.0 ? s.stiffness_pos_N_per_m : s.stiffness_neg_N_per_m) * x[s.dof];
  for (const auto& d : m.ground_dashpots) f[d.dof] -= d.damping_N_s_per_m * v[d.dof];
  auto at = [](const std::vector<double>& q, int i) { return i == model::kGround ? 0.0 : q[i]; };
  for (const auto& g : m.gaps) {
    const double u = at(x, g.a) - at(x, g.b);
    if (!(u > g.gap_m)) continue;
    const double F = g.stiffness_N_per_m * (u - g.gap_m) + g.damping_N_s_per_m * (at(v, g.a) - at(v, g.b));
    if (g.a != model::kGround) f[g.a] -= F;
    if (g.b != model::kGround) f[g.b] += F;
  }
  std::vector<double> a(n);
  for (int i = 0; i < n; ++i) a[i] = f[i] / m.masses[i].mass_kg - ag0;
  return a;
}

void sign_note(std::vector<std::string>& h) {
  add(h, "Signs. x is each node's displacement relative to the ground, positive toward the right abutment;");
  add(h, "the record loads every mass by -m a_g(t) (pattern UniformExcitation). A zeroLength element's");
  add(h, "deformation is u(jNode) - u(iNode) (SRC/element/zeroLength/ZeroLength.cpp, setTran1d). Every");
  add(h, "abutment element runs from its left end (iNode) to its right end (jNode), so closing a gap");
  add(h, "shortens it: a negative deformation, and the gap materials act in compression only with a");
  add(h, "negative gap (OpenSees' convention: EPPGapMaterial.cpp with Fy < 0, ViscoelasticGap.cpp).");
}

void integrator_plan(const integrate::SolverSettings& s, Plan& p) {
  auto& n = p.integrator_note;
  switch (s.integrator) {
    case model::IntegratorKind::kWilsonTheta:
      p.integrator = "WilsonTheta";
      p.integrator_args = {s.theta};
      add(n, "Wilson's theta method, theta = {} (analysis.theta), in the total form bridgepound uses", num(s.theta));
      add(n, "(SRC/analysis/integrator/WilsonTheta.cpp: equilibrium at t + theta h, the acceleration at t + h");
      add(n, "interpolated back). OpenSees reads the load at t + theta h from the record; bridgepound");
      add(n, "extrapolates a_g linearly from t and t + h. They differ where t + theta h lies past a sample.");
      return;
    case model::IntegratorKind::kNewmark:
      p.integrator = "Newmark";
      p.integrator_args = {s.gamma, s.beta};
      add(n, "Newmark's method, gamma = {}, beta = {} (analysis.gamma, analysis.beta; OpenSees takes", num(s.gamma),
          num(s.beta));
      add(n, "gamma first: SRC/analysis/integrator/Newmark.cpp).");
      return;
    case model::IntegratorKind::kHht:
      p.integrator = "HHT";
      p.integrator_args = {1.0 + s.alpha};
      add(n, "Hilber-Hughes-Taylor, bridgepound's alpha = {} (analysis.alpha, in [-1/3, 0]). OpenSees' HHT", num(s.alpha));
      add(n, "takes alpha shifted by 1: alpha_OpenSees = 1 + alpha = {}, and then gamma = 1.5 - alpha_OpenSees", num(1.0 + s.alpha));
      add(n, "= (1 - 2 alpha)/2 and beta = (2 - alpha_OpenSees)^2/4 = (1 - alpha)^2/4, bridgepound's values");
      add(n, "(SRC/analysis/integrator/HHT.cpp). OpenSees reads the load at t + alpha_OpenSees h from the record;");
      add(n, "bridgepound weights the loads at t and t + h alike: the same within a sample interval.");
      return;
    case model::IntegratorKind::kExact:
      p.integrator = "Newmark";
      p.integrator_args = {0.5, 0.25};
      add(n, "bridgepound's exact integrator (the state transition exp(A h)) has no OpenSees counterpart:");
      add(n, "Newmark's average acceleration (gamma 1/2, beta 1/4) instead: second order, unconditionally");
      add(n, "stable, no numerical damping.");
      return;
  }
  throw std::logic_error("unknown integrator");
}

void steps_plan(const model::BridgeSpec& b, const model::Model& ops, const integrate::SolverSettings& s,
                const motion::GroundMotion& mo, Plan& p) {
  p.dt = s.dt_s;
  p.end_s = mo.analysis_end_s();
  try {
    p.nsub = integrate::substeps_needed(ops, s.dt_s);
  } catch (const InputError& e) {
    throw run::with_origin(b, e);
  }
  p.h = s.dt_s / p.nsub;
  p.nsteps = integrate::step_count(p.end_s, p.h);
  p.values = mo.accel_m_s2;
  p.record_dt = mo.dt_s;
  p.factor = b.motion_scale;
  integrator_plan(s, p);
}

namespace {

std::string integrator_title(const integrate::SolverSettings& s) {
  switch (s.integrator) {
    case model::IntegratorKind::kWilsonTheta: return fmt::format("Wilson theta, theta = {}", num(s.theta));
    case model::IntegratorKind::kNewmark: return fmt::format("Newmark, gamma = {}, beta = {}", num(s.gamma), num(s.beta));
    case model::IntegratorKind::kHht: return fmt::format("HHT, alpha = {}", num(s.alpha));
    case model::IntegratorKind::kExact: return "exact (exported as Newmark average acceleration)";
  }
  return "?";
}

/// The model OpenSees runs, in bridgepound's terms: model 2's impact pairs become stiff
/// spring-dashpot gaps; model 3's damper is plain (ViscoelasticGap cannot clamp). Used for
/// the sub-steps and the initial accelerations.
model::Model opensees_model(const model::Model& m, const model::BridgeSpec& b, double kc, double c_left,
                            double c_right) {
  model::Model o = m;
  for (auto& g : o.gaps) g.compression_only = false;
  if (m.kind != model::ModelKind::kClassicalImpact) return o;
  o.impacts.clear();
  o.gaps.clear();  // (but for the yielding fills', which stay as they are)
  for (const auto& g : m.gaps)
    if (g.capacity_N > 0.0) o.gaps.push_back(g);
  // dofs 0 = left abutment, 1 = deck, 2 = right abutment; u = x_a - x_b closes at u > g.
  o.gaps.push_back({0, 1, b.left.gap_m, kc, c_left, false, model::Side::kLeft});
  o.gaps.push_back({1, 2, b.right.gap_m, kc, c_right, false, model::Side::kRight});
  return o;
}

}  // namespace

Material hyperbolic_material(const model::GapSpring& g, int tag, const std::string& what) {
  Material mat{tag, "HyperbolicGapMaterial",
               {g.stiffness_N_per_m, g.unload_stiffness_N_per_m, g.failure_ratio, -g.capacity_N, -g.gap_m}, {}};
  add(mat.note, "{}: hyperbolic backfill, Kmax = {} N/m, Kur = {} N/m, Rf = {}, Fult = {} N, gap = {} m (its set is kept)",
      what, num(g.stiffness_N_per_m), num(g.unload_stiffness_N_per_m), num(g.failure_ratio), num(-g.capacity_N),
      num(-g.gap_m));
  return mat;
}

void hyperbolic_note(const model::Model& m, std::vector<std::string>& header) {
  for (const auto& g : m.gaps)
    if (g.hyperbolic()) {
      const auto fit = model::hyperbolic_fit(g.stiffness_N_per_m, g.failure_ratio, g.capacity_N);
      add(header, "- The hyperbolic backfill is HyperbolicGapMaterial's smooth hyperbola here; bridgepound's envelope is");
      add(header, "  its {}-segment fit, within {} N ({:.2g} of Fult) up to a closure of {} m (APPROXIMATE by that much).",
          model::kHyperbolicSegments, num(fit.max_error_N), fit.max_error_N / g.capacity_N, num(fit.end_m));
      return;
    }
}

Material pier_material(const model::PierSpec& b, int tag) {
  const double kp = b.stiffness_N_per_m;
  if (!b.yield_force_N) return {tag, "Elastic", {kp}, {fmt::format("pier spring k_p = {} N/m", num(kp))}};
  const double fy = *b.yield_force_N, hr = b.post_yield_ratio;
  if (b.law == model::PierLaw::kElastoplastic)
    return {tag, "ElasticPP", {kp, fy / kp},
            {fmt::format("pier spring, elastic-perfectly plastic: k_p = {} N/m, F_y = {} N (ElasticPP E epsyP, "
                         "epsyP = u_y = F_y / k_p)",
                         num(kp), num(fy))}};
  return {tag, "Steel01", {fy, kp, hr},
          {fmt::format("pier spring, bilinear with kinematic hardening: F_y = {} N, k_p = {} N/m, b = {} (Steel01 "
                       "Fy E0 b, no isotropic hardening)",
                       num(fy), num(kp), num(hr))}};
}

namespace {

struct Context {
  const model::BridgeSpec& bridge;
  const model::Model& model;
  const Options& options;
  const integrate::SolverSettings& settings;
  const motion::GroundMotion& motion;  ///< truncated, unscaled
};

void generated_by(const Context& c, std::vector<std::string>& h) {
  add(h, "Generated by {} (bridgepound export opensees).", c.options.generator);
  add(h, "Bridge: {}", c.bridge.title.empty() ? c.bridge.file : c.bridge.title + " (" + c.bridge.file + ")");
  add(h, "{}", "");
}

void parameters_header(const Context& c, Plan& p, double kc, double xi_l, double xi_r,
                       double cl, double cr) {
  const auto& b = c.bridge;
  const auto& m = c.model;
  auto& h = p.header;
  add(h, "Parameters (SI: kg, m, s, N)");
  add(h, "  deck mass                      m_d  = {} kg", num(b.deck_mass_kg));
  add(h, "  pier stiffness                 k_p  = {} N/m", num(b.pier_stiffness_N_per_m));
  if (b.pier_yield_force_N) {
    add(h, "  pier yield force               F_y  = {} N (u_y = {} m; {})", num(*b.pier_yield_force_N),
        num(b.pier_yield_displacement()), model::pier_law_name(b.pier_law));
    if (b.pier_law == model::PierLaw::kBilinear)
      add(h, "  pier post-yield ratio          b    = {}", num(b.pier_post_yield_ratio));
  }
  const double cp = b.pier_damping();
  if (b.pier_damping_ratio)
    add(h, "  pier damping                   c_p  = {} N s/m  (2 zeta sqrt(k_p m_d), zeta = {})", num(cp),
        num(*b.pier_damping_ratio));
  else
    add(h, "  pier damping                   c_p  = {} N s/m", num(cp));
  add(h, "  left gap, right gap            g_L  = {} m, g_R = {} m", num(b.left.gap_m), num(b.right.gap_m));
  if (m.kind == model::ModelKind::kClassicalImpact) {
    add(h, "  abutment masses                m_L  = {} kg, m_R = {} kg", num(*b.left.mass_kg), num(*b.right.mass_kg));
    add(h, "  soil, compression              k_L  = {} N/m, k_R = {} N/m", num(b.left.stiffness_N_per_m),
        num(b.right.stiffness_N_per_m));
    add(h, "  soil, tension                  kt_L = {} N/m, kt_R = {} N/m", num(b.left.tension_stiffness_N_per_m),
        num(b.right.tension_stiffness_N_per_m));
    add(h, "  soil dashpots                  c_L  = {} N s/m, c_R = {} N s/m", num(b.left.damping_N_s_per_m),
        num(b.right.damping_N_s_per_m));
    add(h, "  restitution                    e_L  = {}, e_R = {}", num(*b.left.restitution), num(*b.right.restitution));
    if (c.options.contact == contact::ContactLaw::kHertzdamp) {
      add(h, "  contact law                    hertzdamp, as ImpactMaterial on each side (below)");
    } else {
    add(h, "  contact stiffness (this export) k_c = {} N/m{}", num(kc),
        c.options.contact == contact::ContactLaw::kKelvinVoigt ? std::string(" (abutments.impact_stiffness, --contact kelvin-voigt)")
        : c.options.contact_stiffness_N_per_m > 0.0
            ? std::string(" (given)")
            : fmt::format(" ({:g} x the stiffest spring)", kContactStiffnessFactor));
    add(h, "  contact damping ratio          xi_L = {}, xi_R = {}  (-ln e / sqrt(pi^2 + ln^2 e))", num(xi_l), num(xi_r));
    add(h, "  contact dashpots               cc_L = {} N s/m, cc_R = {} N s/m", num(cl), num(cr));
    add(h, "                                 (2 xi sqrt(k_c m_d m_a / (m_d + m_a)))");
    }
  } else {
    add(h, "  abutment stiffness             k_L  = {} N/m, k_R = {} N/m", num(b.left.stiffness_N_per_m),
        num(b.right.stiffness_N_per_m));
    if (m.kind == model::ModelKind::kEquivalentDamper) {
      const auto& gl = gap_of(m, model::Side::kLeft);
      const auto& gr = gap_of(m, model::Side::kRight);
      add(h, "  equivalent dampers             c_eq,L = {} N s/m, c_eq,R = {} N s/m", num(gl.damping_N_s_per_m),
          num(gr.damping_N_s_per_m));
      if (c.options.calibration) {
        const auto& cal = *c.options.calibration;
        add(h, "                                 (equivalent_damping_N_s_m of {}{})", cal.file,
            cal.reached ? "" : "; NOT REACHED there: the closest value, not a root");
      } else {
        add(h, "                                 (abutments.equivalent_damping or _ratio of the bridge file)");
      }
      add(h, "  damper variant                 {}", m.damper == model::DamperVariant::kPlain ? "plain" : "compression-only");
    }
  }
  // Initial state.
  bool at_rest = true;
  for (int i = 0; i < m.dof(); ++i)
    if (m.initial_x_m[i] != 0.0 || m.initial_v_m_s[i] != 0.0) at_rest = false;
  if (at_rest) {
    add(h, "  initial state                  at rest, x = 0, gaps open");
  } else {
    for (int i = 0; i < m.dof(); ++i)
      add(h, "  initial {:<22} x = {} m, v = {} m/s", m.masses[i].name, num(m.initial_x_m[i]), num(m.initial_v_m_s[i]));
  }
  const auto& mo = c.motion;
  add(h, "Record: {}", mo.source);
  if (!mo.description.empty()) add(h, "  {}", mo.description);
  add(h, "  dt = {} s; the first {} samples (to t = {} s) in m/s2, scale {} (motion.scale, as -factor)", num(mo.dt_s),
      mo.points(), num(mo.duration_s()), num(b.motion_scale));
  add(h, "Analysis: {} s; {}; dt = {} s{}", num(p.end_s), integrator_title(c.settings), num(p.dt),
      p.nsub > 1 ? fmt::format(" in {} sub-steps of h = {} s", p.nsub, num(p.h)) : std::string());
}

void common_approximations(const Context& c, Plan& p) {
  auto& h = p.header;
  add(h, "- Gap closings and openings are not located inside a step as bridgepound does (it splits the step");
  add(h, "  there and restarts from equilibrium): Newton's iterations find the contact state at the step's");
  add(h, "  end, so near a switch the response is first order in h. Steps are split into sub-steps keeping");
  add(h, "  h <= 1/20 of the shortest period and 1/10 of the shortest damping time m/c of any contact state,");
  add(h, "  as bridgepound's automatic sub-steps do.");
  if (c.settings.integrator == model::IntegratorKind::kWilsonTheta) {
    add(h, "- WilsonTheta reads the load at t + theta h from the record; bridgepound extrapolates it from");
    add(h, "  a_g(t) and a_g(t + h). bridgepound restarts the accelerations from equilibrium after each event;");
    add(h, "  OpenSees carries them through.");
  }
  if (c.settings.integrator == model::IntegratorKind::kExact)
    add(h, "- bridgepound's exact integrator is exported as Newmark's average acceleration.");
  add(h, "- After the last sample the record holds its last value (-useLast), as bridgepound's does.");
}

Plan plan_gap_models(const Context& c) {
  const auto& m = c.model;
  const bool damper = m.kind == model::ModelKind::kEquivalentDamper;
  Plan p;
  auto& h = p.header;
  if (damper) {
    add(h, "bridgepound model 3 (equivalent-damper) as an OpenSees model: the deck (one mass) on a {} pier",
        c.bridge.pier_yield_force_N ? "yielding" : "linear");
    add(h, "spring and dashpot; at each abutment a spring behind the gap with a viscous damper in parallel,");
    add(h, "both acting only while the gap is closed (physics.md, Model 3).");
  } else {
    add(h, "bridgepound model 1 (gap-spring) as an OpenSees model: the deck (one mass) on a {} pier spring",
        c.bridge.pier_yield_force_N ? "yielding" : "linear");
    add(h, "and dashpot; at each abutment a linear spring that acts only while the gap is closed");
    add(h, "(physics.md, Model 1).");
  }
  generated_by(c, h);

  p.nodes = {{kDeckNode, m.masses[0].mass_kg, "deck"},
             {kLeftNode, 0.0, "left abutment (fixed: this model has no abutment mass)"},
             {kRightNode, 0.0, "right abutment (fixed)"},
             {kGroundNode, 0.0, "ground under the pier (fixed)"}};

  int tag = 0;
  Element pier{1, kGroundNode, kDeckNode, {}, {}};
  add(pier.note, "pier: ground (iNode {}) to deck (jNode {}); deformation = x_deck", kGroundNode, kDeckNode);
  p.materials.push_back(pier_material(c.bridge.pier(), ++tag));
  pier.mats.push_back(tag);
  if (!m.ground_dashpots.empty()) {
    const double cp = m.ground_dashpots[0].damping_N_s_per_m;
    p.materials.push_back({++tag, "Viscous", {cp, 1.0},
                           {fmt::format("pier dashpot c_p = {} N s/m (Viscous with alpha = 1: exactly linear)", num(cp))}});
    pier.mats.push_back(tag);
  }
  p.elements.push_back(pier);

  const char* kind = damper ? "ViscoelasticGap" : "ElasticPPGap";
  int etag = 1;
  for (const model::Side side : {model::Side::kLeft, model::Side::kRight}) {
    const auto& g = gap_of(m, side);
    const bool left = side == model::Side::kLeft;
    const char* sname = left ? "left" : "right";
    const char* s = left ? "L" : "R";
    ++etag;
    if (!damper && !(g.stiffness_N_per_m > 0.0)) {
      // ElasticPPGap with E = 0 would take E = |Fy|/0.002 (EPPGapMaterial.cpp): leave it out.
      add(p.element_note, "k_{} = 0: no {} abutment element (an abutment without stiffness does nothing)", s, sname);
      continue;
    }
    Material mat{++tag, kind, {}, {}};
    if (damper) {
      mat.args = {g.stiffness_N_per_m, g.damping_N_s_per_m, -g.gap_m};
      add(mat.note, "{} abutment: K = k_{} = {} N/m, C = c_eq,{} = {} N s/m, gap = -g_{} = {} m", sname, s,
          num(g.stiffness_N_per_m), s, num(g.damping_N_s_per_m), s, num(-g.gap_m));
    } else if (g.hyperbolic()) {
      mat = hyperbolic_material(g, tag, std::string(sname) + " abutment");
    } else if (g.capacity_N > 0.0) {
      mat.args = {g.stiffness_N_per_m, -g.capacity_N, -g.gap_m, 0.0};
      if (!g.recovers) mat.flags = {"damage"};
      add(mat.note, "{} abutment: E = k_{} = {} N/m, Fy = -P_{} = {} N (the backfill's passive capacity), gap = -g_{} = "
          "{} m, eta = 0, {}", sname, s, num(g.stiffness_N_per_m), s, num(-g.capacity_N), s, num(-g.gap_m),
          g.recovers ? "without damage (the fill recovers its set: backfill_set = \"recovered\")"
                     : "damage (the gap grows by the set and keeps it)");
    } else {
      mat.args = {g.stiffness_N_per_m, -kNeverYield_N, -g.gap_m};
      add(mat.note, "{} abutment: E = k_{} = {} N/m, Fy = {} N (never reached: elastic), gap = -g_{} = {} m", sname, s,
          num(g.stiffness_N_per_m), num(-kNeverYield_N), s, num(-g.gap_m));
    }
    p.materials.push_back(mat);
    Element e{etag, left ? kLeftNode : kDeckNode, left ? kDeckNode : kRightNode, {tag}, {}};
    if (left)
      add(e.note, "left abutment (iNode {}) to deck (jNode {}): deformation = x_deck, closed while x_deck < -g_L",
          kLeftNode, kDeckNode);
    else
      add(e.note, "deck (iNode {}) to right abutment (jNode {}): deformation = -x_deck, closed while x_deck > g_R",
          kDeckNode, kRightNode);
    p.elements.push_back(e);
  }
  abutment_bearings(c.bridge, kDeckNode, kDeckNode, kGroundNode, p, tag, etag);
  if (damper) {
    add(p.element_note, "ViscoelasticGap (OpenSees 3.5.0 or later) is model 3's abutment exactly for the plain damper:");
    add(p.element_note, "spring and dashpot act only while the gap is closed and the dashpot may pull. With an older");
    add(p.element_note, "OpenSees, the closest is `uniaxialMaterial Parallel` of an ElasticPPGap and a Viscous material,");
    add(p.element_note, "but then the dashpot acts all the time, also while the gap is open: not the model.");
    add(p.element_note, "ViscoelasticGap's tangent omits C (ViscoelasticGap.cpp): Newton converges linearly while a gap is");
    add(p.element_note, "closed, the mass term dominating the tangent.");
  }
  return p;
}

Plan plan_impact_model(const Context& c, double kc, double cl, double cr, const std::vector<Material>& contacts) {
  const auto& m = c.model;
  const auto& b = c.bridge;
  Plan p;
  auto& h = p.header;
  add(h, "bridgepound model 2 (classical-impact) as an OpenSees model, APPROXIMATELY: the deck and the two");
  add(h, "abutment masses, each abutment on its soil spring; the classical (stereomechanical) impact with");
  add(h, "restitution e is replaced by a stiff contact element (physics.md, Model 2; literature.md 1.3).");
  generated_by(c, h);

  p.nodes = {{kDeckNode, m.masses[1].mass_kg, "deck"},
             {kLeftNode, m.masses[0].mass_kg, "left abutment mass"},
             {kRightNode, m.masses[2].mass_kg, "right abutment mass"},
             {kGroundNode, 0.0, "ground (fixed)"}};
  int tag = 0;
  Element pier{1, kGroundNode, kDeckNode, {}, {}};
  add(pier.note, "pier: ground (iNode {}) to deck (jNode {}); deformation = x_deck", kGroundNode, kDeckNode);
  p.materials.push_back(pier_material(b.pier(), ++tag));
  pier.mats.push_back(tag);
  const double cp = b.pier_damping();
  if (cp > 0.0) {
    p.materials.push_back({++tag, "Viscous", {cp, 1.0},
                           {fmt::format("pier dashpot c_p = {} N s/m (Viscous with alpha = 1: exactly linear)", num(cp))}});
    pier.mats.push_back(tag);
  }
  p.elements.push_back(pier);

  // Contacts.
  {
    Material ml{++tag, "ViscoelasticGap", {kc, cl, -b.left.gap_m}, {}};
    add(ml.note, "left contact: K = k_c = {} N/m, C = cc_L = {} N s/m (from e_L = {}), gap = -g_L = {} m", num(kc),
        num(cl), num(*b.left.restitution), num(-b.left.gap_m));
    if (!contacts.empty()) ml = contacts[0], ml.tag = tag;  // a contact law's own (contact_laws.cpp)
    p.materials.push_back(ml);
    Element e{2, kLeftNode, kDeckNode, {tag}, {}};
    add(e.note, "left abutment (iNode {}) to deck (jNode {}): deformation = x_deck - x_L = -(g_L - d_L),", kLeftNode,
        kDeckNode);
    add(e.note, "in contact while the separation d_L = g_L - (x_L - x_deck) < 0");
    p.elements.push_back(e);
    Material mr{++tag, "ViscoelasticGap", {kc, cr, -b.right.gap_m}, {}};
    add(mr.note, "right contact: K = k_c = {} N/m, C = cc_R = {} N s/m (from e_R = {}), gap = -g_R = {} m", num(kc),
        num(cr), num(*b.right.restitution), num(-b.right.gap_m));
    if (!contacts.empty()) mr = contacts[1], mr.tag = tag;
    p.materials.push_back(mr);
    Element f{3, kDeckNode, kRightNode, {tag}, {}};
    add(f.note, "deck (iNode {}) to right abutment (jNode {}): deformation = x_R - x_deck = -(g_R - d_R),", kDeckNode,
        kRightNode);
    add(f.note, "in contact while the separation d_R = g_R - (x_deck - x_R) < 0");
    p.elements.push_back(f);
  }
  // Soil springs: bridgepound's GroundSpring k_pos for x > 0, k_neg for x < 0 is Elastic's
  // E (strain >= 0) and Eneg (strain < 0) on a ground-to-abutment element (strain = x).
  int etag = 3;
  for (const model::Side side : {model::Side::kLeft, model::Side::kRight}) {
    const bool left = side == model::Side::kLeft;
    const auto& gs = m.ground_springs.at(left ? 0 : 2);
    const auto& a = left ? b.left : b.right;
    const int node = left ? kLeftNode : kRightNode;
    Material s{++tag, "Elastic", {gs.stiffness_pos_N_per_m, 0.0, gs.stiffness_neg_N_per_m}, {}};
    if (left)
      add(s.note, "left soil: E = kt_L = {} N/m for x_L >= 0 (pulled away from the fill), eta = 0, Eneg = k_L = {} N/m",
          num(gs.stiffness_pos_N_per_m), num(gs.stiffness_neg_N_per_m));
    else
      add(s.note, "right soil: E = k_R = {} N/m for x_R >= 0 (into the fill), eta = 0, Eneg = kt_R = {} N/m",
          num(gs.stiffness_pos_N_per_m), num(gs.stiffness_neg_N_per_m));
    p.materials.push_back(s);
    Element e{++etag, kGroundNode, node, {tag}, {}};
    add(e.note, "{} soil: ground (iNode {}) to the abutment mass (jNode {}); deformation = x_{}", left ? "left" : "right",
        kGroundNode, node, left ? "L" : "R");
    if (a.damping_N_s_per_m > 0.0) {
      p.materials.push_back({++tag, "Viscous", {a.damping_N_s_per_m, 1.0},
                             {fmt::format("{} soil dashpot c_{} = {} N s/m", left ? "left" : "right", left ? "L" : "R",
                                          num(a.damping_N_s_per_m))}});
      e.mats.push_back(tag);
    }
    p.elements.push_back(e);
    if (a.backfill == model::BackfillLaw::kHyperbolic) {
      // Compression only: strain x_L from the ground on the left, -x_R to it on the right.
      const model::GapSpring* fill = nullptr;
      for (const auto& g : m.gaps)
        if (g.side == side && g.hyperbolic()) fill = &g;
      p.materials.push_back(hyperbolic_material(*fill, ++tag, std::string(left ? "left" : "right") + " fill, gap 0"));
      Element fe{++etag, left ? kGroundNode : node, left ? node : kGroundNode, {tag}, {}};
      add(fe.note, "{} fill: iNode {} to jNode {}; deformation = {}x_{} (< 0 into the fill)", left ? "left" : "right",
          fe.i, fe.j, left ? "" : "-", left ? "L" : "R");
      p.elements.push_back(fe);
    } else if (a.backfill != model::BackfillLaw::kLinear) {
      // The fill in compression: ElasticPPGap from the ground, strain x (into the fill x_R > 0,
      // x_L < 0): Fy = +-P with gap 0, damage.
      const double cap = *a.passive_capacity_N;
      Material f{++tag, "ElasticPPGap", {a.stiffness_N_per_m, left ? -cap : cap, 0.0, 0.0}, {}, {}};
      if (!a.backfill_recovers) f.flags = {"damage"};
      add(f.note, "{} fill in compression: E = k_{} = {} N/m, Fy = {} N (its passive capacity), gap 0, eta 0, {}; the "
          "soil spring above is its tension branch only", left ? "left" : "right", left ? "L" : "R",
          num(a.stiffness_N_per_m), num(left ? -cap : cap),
          a.backfill_recovers ? "without damage (the set is recovered)" : "damage (the set is kept)");
      p.materials.push_back(f);
      Element fe{++etag, kGroundNode, node, {tag}, {}};
      add(fe.note, "{} fill: ground (iNode {}) to the abutment mass (jNode {}); deformation = x_{}", left ? "left" : "right",
          kGroundNode, node, left ? "L" : "R");
      p.elements.push_back(fe);
    }
  }
  abutment_bearings(b, kDeckNode, kDeckNode, kGroundNode, p, tag, etag);
  add(p.element_note, "ViscoelasticGap (OpenSees 3.5.0 or later): K (strain - gap) + C strainRate while strain < gap");
  add(p.element_note, "(gap < 0), else 0. It may pull briefly at the end of a contact, as its documentation warns; that");
  add(p.element_note, "is what restores e exactly for an isolated collision. Its tangent omits C: Newton converges");
  add(p.element_note, "linearly there, the mass term dominating the tangent at these sub-steps.");
  return p;
}

void impact_approximations(const Context& c, Plan& p, double kc) {
  const auto& b = c.bridge;
  auto& h = p.header;
  auto duration = [&](const model::AbutmentSpec& a) {
    const double meff = b.deck_mass_kg * *a.mass_kg / (b.deck_mass_kg + *a.mass_kg);
    return kPi * std::sqrt(meff / kc);
  };
  add(h, "- MODEL 2 IS APPROXIMATED. OpenSees has no classical (instantaneous, Newton's law) impact between");
  add(h, "  two nodes. Each deck-abutment contact is a ViscoelasticGap, a spring k_c and a dashpot in parallel");
  add(h, "  acting only while the gap is closed, c = 2 xi sqrt(k_c m_eff), m_eff = m_d m_a / (m_d + m_a),");
  add(h, "  xi = -ln e / sqrt(pi^2 + ln^2 e) (Anagnostopoulos 1988): an isolated collision of the two masses");
  add(h, "  then rebounds with e exactly. A contact lasts about pi sqrt(m_eff / k_c) = {} s (left), {} s",
      fmt::format("{:.3g}", duration(b.left)), fmt::format("{:.3g}", duration(b.right)));
  add(h, "  (right) instead of an instant, with a penetration of about v / sqrt(k_c / m_eff); the pier, soil");
  add(h, "  and record act during it. Persistent contact (e = 0, chatter) is the masses held together by the");
  add(h, "  contact spring (xi = 1 at e = 0), not bridgepound's plastic collapse. k_c is this export's choice");
  add(h, "  (--contact-stiffness): stiffer is closer to the classical impact and needs shorter steps.");
  add(h, "  OpenSees' ImpactMaterial (bilinear Hertz-damp) is another stiff contact; it needs an estimate of");
  add(h, "  the largest penetration and gives e only approximately. Newton may cycle between open and closed");
  add(h, "  at a contact: the analysis loop then halves the step.");
}

}  // namespace

Plan make_plan(const model::BridgeSpec& bridge, model::ModelKind kind, const motion::GroundMotion& record,
               const Options& options) {
  if (!bridge.frames.empty()) {
    if (options.contact != contact::ContactLaw::kClassical)
      throw InputError({"command line", 0, "--contact", contact::contact_law_name(options.contact),
                        "a bridge of one frame: the contact laws do not run on frames yet (drop --contact)"});
    return frames_plan(bridge, kind, record, options);
  }
  model::BridgeSpec b = bridge;
  if (options.calibration) {
    if (kind != model::ModelKind::kEquivalentDamper)
      throw InputError({"command line", 0, "--calibration", options.calibration->file,
                        "expected --model 3 (equivalent-damper) with --calibration: a calibration is model 3's damper"});
    for (auto* side : {&b.left, &b.right}) {
      side->equivalent_damping_ratio.reset();
      side->equivalent_damping_N_s_per_m = options.calibration->equivalent_damping_N_s_per_m;
    }
    if (options.calibration->damper) b.damper = *options.calibration->damper;
  }
  if (options.contact_stiffness_N_per_m < 0.0 || !std::isfinite(options.contact_stiffness_N_per_m))
    throw InputError({"command line", 0, "--contact-stiffness", num(options.contact_stiffness_N_per_m),
                      "expected a contact stiffness > 0 N/m"});
  if (kind == model::ModelKind::kEquivalentDamper)
    for (const auto* a : {&b.left, &b.right})
      if (a->backfill != model::BackfillLaw::kLinear)
        throw InputError({b.file, 0, "abutments.backfill", model::backfill_law_name(a->backfill),
                          "a linear backfill to export model 3: OpenSees' ViscoelasticGap, its abutment, does not "
                          "yield (export model 1 or 2)"});
  const model::Model m = model::build_model(b, kind);
  motion::GroundMotion mo;
  try {
    mo = motion::prepare(record, 1.0, b.motion_duration_s, b.motion_pad_s);
  } catch (const InputError& e) {
    throw run::with_origin(b, e);
  }
  const integrate::SolverSettings s = run::solver_settings(b, mo);
  const Context c{b, m, options, s, mo};

  double kc = 0.0, xi_l = 0.0, xi_r = 0.0, cl = 0.0, cr = 0.0;
  ContactExport law;
  const bool contact_law = options.contact != contact::ContactLaw::kClassical;
  if (contact_law && kind != model::ModelKind::kClassicalImpact)
    throw InputError({"command line", 0, "--contact", contact::contact_law_name(options.contact),
                      "contact laws belong to model 2 (classical-impact): export --model 2, or drop --contact"});
  if (contact_law) {
    law = contact_export(b, record, options);
    kc = law.kc, cl = law.cl, cr = law.cr;
    xi_l = kelvin_damping_ratio(*b.left.restitution), xi_r = kelvin_damping_ratio(*b.right.restitution);
  } else if (kind == model::ModelKind::kClassicalImpact) {
    kc = contact_stiffness(b, options);
    auto cc = [&](const model::AbutmentSpec& a, double xi) {
      const double meff = b.deck_mass_kg * *a.mass_kg / (b.deck_mass_kg + *a.mass_kg);
      return 2.0 * xi * std::sqrt(kc * meff);
    };
    xi_l = kelvin_damping_ratio(*b.left.restitution);
    xi_r = kelvin_damping_ratio(*b.right.restitution);
    cl = cc(b.left, xi_l);
    cr = cc(b.right, xi_r);
  }
  const model::Model ops = opensees_model(m, b, kc, cl, cr);

  Plan p = kind == model::ModelKind::kClassicalImpact ? plan_impact_model(c, kc, cl, cr, law.materials)
                                                      : plan_gap_models(c);
  steps_plan(b, ops, s, mo, p);

  parameters_header(c, p, kc, xi_l, xi_r, cl, cr);
  add(p.header, "{}", "");
  sign_note(p.header);
  add(p.header, "{}", "");
  add(p.header, "Approximations and differences from bridgepound's analysis:");
  if (contact_law) p.header.insert(p.header.end(), law.notes.begin(), law.notes.end());
  else if (kind == model::ModelKind::kClassicalImpact) impact_approximations(c, p, kc);
  if (kind == model::ModelKind::kEquivalentDamper && m.damper == model::DamperVariant::kCompressionOnly) {
    add(p.header, "- bridgepound's COMPRESSION-ONLY damper (total abutment force clamped at >= 0, released when it");
    add(p.header, "  would pull) cannot be expressed: no OpenSees material gives max(0, k (u - g) + c u') behind a");
    add(p.header, "  gap. The closest, used here, is the plain damper (ViscoelasticGap), which may pull.");
  }
  hyperbolic_note(m, p.header);
  if (kind == model::ModelKind::kGapSpring &&
      std::none_of(m.gaps.begin(), m.gaps.end(), [](const model::GapSpring& g) { return g.hyperbolic(); }))
    add(p.header, "- None in the model itself: ElasticPPGap with a yield force never reached is a linear spring behind a gap.");
  if (kind == model::ModelKind::kEquivalentDamper && m.damper == model::DamperVariant::kPlain)
    add(p.header, "- None in the model itself: ViscoelasticGap is the plain damper (spring + dashpot while closed).");
  common_approximations(c, p);
  add(p.header, "{}", "");
  add(p.header, "Output, in the folder OpenSees runs in, a row at t = 0 and after every step of h:");
  add(p.header, "  deck_disp.out, deck_vel.out    time, deck x (m) or v (m/s): history.csv's deck_x_m, deck_v_m_s");
  if (kind == model::ModelKind::kClassicalImpact)
    add(p.header, "  abutment_disp.out              time, x_L, x_R (m): history.csv's abut_left_x_m, abut_right_x_m");

  // Record note.
  add(p.record_note, "Ground acceleration, m/s2, sample i at t = i dt, linear in between (PathSeries.cpp), times");
  add(p.record_note, "-factor (motion.scale). UniformExcitation loads every mass by -m a_g(t), direction 1.");

  // Initial state: set after the elements (a zeroLength element created on displaced nodes would
  // take that offset as its zero: ZeroLength::setDomain) and committed.
  const double ag0 = b.motion_scale * mo.accel_m_s2.front();
  const std::vector<double> a0 = equilibrium_accel(ops, ag0);
  const std::vector<int> node_of =
      kind == model::ModelKind::kClassicalImpact ? std::vector<int>{kLeftNode, kDeckNode, kRightNode}
                                                 : std::vector<int>{kDeckNode};
  for (int i = 0; i < m.dof(); ++i) {
    const Initial in{node_of[i], m.initial_x_m[i], m.initial_v_m_s[i], a0[i]};
    if (in.x != 0.0 || in.v != 0.0 || in.a != 0.0) p.initial.push_back(in);
  }
  std::sort(p.initial.begin(), p.initial.end(), [](const Initial& x, const Initial& y) { return x.node < y.node; });
  add(p.initial_note, "Initial state ([initial]), set after the elements (ZeroLength::setDomain takes the nodes'");
  add(p.initial_note, "displacement then as its zero) and committed; the accelerations from equilibrium at t = 0,");
  add(p.initial_note, "M a = -M a_g(0) - C v - K x - gap forces, as bridgepound starts.");

  p.recorders.push_back({"deck_disp.out", {kDeckNode}, "disp", "deck displacement"});
  p.recorders.push_back({"deck_vel.out", {kDeckNode}, "vel", "deck velocity"});
  if (kind == model::ModelKind::kClassicalImpact)
    p.recorders.push_back({"abutment_disp.out", {kLeftNode, kRightNode}, "disp", "abutment displacements"});
  return p;
}

}  // namespace bridgepound::opensees::detail
