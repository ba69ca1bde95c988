#include "bridgepound/integrate/simulate.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <fmt/format.h>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "bridgepound/core/error.hpp"

namespace bridgepound::integrate {

using model::kGround;
using model::kMaxDof;

const char* event_kind_name(EventKind kind) {
  switch (kind) {
    case EventKind::kClose: return "close";
    case EventKind::kOpen: return "open";
    case EventKind::kImpact: return "impact";
    case EventKind::kContactBegin: return "contact_begin";
    case EventKind::kContactEnd: return "contact_end";
  }
  return "?";
}

double Energy::residual_J() const {
  return initial_J + input_J - (kinetic_J + strain_J + damping_J + impact_dissipated_J + equivalent_damper_J);
}

namespace {

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using Ldlt = Eigen::LDLT<Mat>;

/// Real roots of A s^2 + B s + C = 0 on a step of length h (a linear equation where the
/// quadratic term is negligible over the step), by the cancellation-free formula.
int quadratic_roots(double A, double B, double C, double h, double roots[2]) {
  int n = 0;
  if (std::abs(A) * h < 1e-12 * (std::abs(B) + std::abs(C) / h)) {
    if (B != 0.0) roots[n++] = -C / B;
    return n;
  }
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0) return 0;
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
  if (q != 0.0) roots[n++] = C / q;
  roots[n++] = q / A;
  return n;
}

/// An element whose state can switch; bit i of the contact-state mask is its state.
enum class SwitchKind : std::uint8_t {
  kGap,    ///< bit set: engaged
  kSoil,   ///< bit set: on the negative (x < 0) branch
  kStick,  ///< bit set: the impact pair moves as one body
};
struct Switch {
  SwitchKind kind;
  int index;  ///< into model.gaps, model.ground_springs or model.impacts
};

/// The linear system of one contact state, in reduced coordinates q (x = T q + s0):
///   Mr q'' + Cr q' + Kr q = fr - mr1 a_g(t)
/// Mr is diagonal because every column of T selects a group of dofs moving together.
struct StateSystem {
  int n = 0;             ///< full dofs
  int r = 0;             ///< reduced dofs
  int group[kMaxDof];    ///< reduced index of each full dof
  Vec s0;                ///< offsets, x = T q + s0
  Vec mr;                ///< diagonal of Mr (= Tᵀ M 1, also the load vector)
  Mat Kr, Cr;
  Vec fr;
  Mat K, C;              ///< full matrices of this state, for contact forces
  Vec f;
  int master[kMaxDof];   ///< a full dof standing for each reduced one
  bool has_full_step = false;
  Ldlt full_step;        ///< factorization of the effective stiffness for the nominal dt
  Eigen::MatrixXd exact_step;  ///< exact integrator: exp of the augmented matrix for dt
  std::vector<Eigen::MatrixXd> exact_nodes;  ///< the same for the Gauss nodes of the energy sums
};

struct Kin {
  Vec x, v, a;  ///< full coordinates
};

struct WilsonCoef {
  double a0, a1, a2, a3, a4, a5, a6, a7, a8, theta, h;
  WilsonCoef(double theta_in, double h_in) : theta(theta_in), h(h_in) {
    const double th = theta * h;
    a0 = 6.0 / (th * th);
    a1 = 3.0 / th;
    a2 = 2.0 * a1;
    a3 = th / 2.0;
    a4 = a0 / theta;
    a5 = -a2 / theta;
    a6 = 1.0 - 3.0 / theta;
    a7 = h / 2.0;
    a8 = h * h / 6.0;
  }
};

class Engine {
 public:
  Engine(const model::Model& m, const motion::GroundMotion& motion, const SolverSettings& s)
      : m_(m), ag_(motion), s_(s), n_(m.dof()), duration_(motion.analysis_end_s()) {
    if (n_ < 1 || n_ > kMaxDof) throw NumericalError("model has an unsupported number of dofs", 0.0);
    for (int i = 0; i < static_cast<int>(m.gaps.size()); ++i) switches_.push_back({SwitchKind::kGap, i});
    for (int i = 0; i < static_cast<int>(m.ground_springs.size()); ++i)
      if (m.ground_springs[i].is_bilinear()) switches_.push_back({SwitchKind::kSoil, i});
    for (int i = 0; i < static_cast<int>(m.impacts.size()); ++i) switches_.push_back({SwitchKind::kStick, i});
    if (switches_.size() > 12) throw NumericalError("too many switching elements", 0.0);
    systems_.resize(std::size_t{1} << switches_.size());
    for (std::uint32_t mask = 0; mask < systems_.size(); ++mask) build_system(mask, systems_[mask]);
    mass_.resize(n_);
    for (int i = 0; i < n_; ++i) mass_[i] = m.masses[i].mass_kg;
    double w = 0.0;
    for (int i = 0; i < n_; ++i) w += mass_[i] * 9.80665;
    force_tol_ = 1e-10 * w;
    for (const auto& sys : systems_) {
      // Gershgorin's bound on the largest eigenvalue of Mr^-1 Kr: cheap, and an upper bound.
      for (int i = 0; i < sys.r; ++i) {
        double row = 0.0;
        for (int j = 0; j < sys.r; ++j) row += std::abs(sys.Kr(i, j));
        omega_max_ = std::max(omega_max_, std::sqrt(row / sys.mr(i)));
      }
    }
  }

  const StateSystem& system(std::uint32_t mask) const { return systems_[mask]; }
  std::size_t system_count() const { return systems_.size(); }

  RunResult run();
  void accumulate(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h);
  bool interior_dip(std::uint32_t mask, int i, const Kin& k0, const Kin& k1, double h, double& at) const;
  void interior_peak(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h, RunResult& out);
  void note_peak(double x, double t, RunResult& out) const {
    out.deck_max_x_m = std::max(out.deck_max_x_m, x);
    out.deck_min_x_m = std::min(out.deck_min_x_m, x);
    if (std::abs(x) > out.deck_peak_abs_x_m) out.deck_peak_abs_x_m = std::abs(x), out.deck_peak_time_s = t;
  }

 private:
  // ---- assembly -------------------------------------------------------------------
  bool bit(std::uint32_t mask, int i) const { return (mask >> i) & 1u; }

  int switch_bit(SwitchKind kind, int index) const {
    for (int i = 0; i < static_cast<int>(switches_.size()); ++i)
      if (switches_[i].kind == kind && switches_[i].index == index) return i;
    return -1;
  }

  void build_system(std::uint32_t mask, StateSystem& sys) const {
    sys.n = n_;
    sys.K = Mat::Zero(n_, n_);
    sys.C = Mat::Zero(n_, n_);
    sys.f = Vec::Zero(n_);
    for (int i = 0; i < static_cast<int>(m_.ground_springs.size()); ++i) {
      const auto& g = m_.ground_springs[i];
      const int b = switch_bit(SwitchKind::kSoil, i);
      const bool neg = b >= 0 && bit(mask, b);
      sys.K(g.dof, g.dof) += neg ? g.stiffness_neg_N_per_m : g.stiffness_pos_N_per_m;
    }
    for (const auto& d : m_.ground_dashpots) sys.C(d.dof, d.dof) += d.damping_N_s_per_m;
    for (int i = 0; i < static_cast<int>(m_.gaps.size()); ++i) {
      if (!bit(mask, switch_bit(SwitchKind::kGap, i))) continue;
      const auto& g = m_.gaps[i];
      add_pair(sys.K, g.a, g.b, g.stiffness_N_per_m);
      add_pair(sys.C, g.a, g.b, g.damping_N_s_per_m);
      // k (x_a - x_b - gap): the constant part -k gap moves to the right-hand side.
      if (g.a != kGround) sys.f(g.a) += g.stiffness_N_per_m * g.gap_m;
      if (g.b != kGround) sys.f(g.b) -= g.stiffness_N_per_m * g.gap_m;
    }
    // Constraints of stuck pairs, x_a = x_b + gap, by union of dofs with offsets.
    int parent[kMaxDof];
    double off[kMaxDof];  // x_i = x_parent + off_i
    for (int i = 0; i < n_; ++i) parent[i] = i, off[i] = 0.0;
    auto find = [&](int i, double& o) {
      o = 0.0;
      while (parent[i] != i) o += off[i], i = parent[i];
      return i;
    };
    for (int i = 0; i < static_cast<int>(m_.impacts.size()); ++i) {
      if (!bit(mask, switch_bit(SwitchKind::kStick, i))) continue;
      const auto& p = m_.impacts[i];
      double oa, ob;
      const int ra = find(p.a, oa), rb = find(p.b, ob);
      if (ra == rb) continue;
      parent[ra] = rb;
      off[ra] = ob + p.gap_m - oa;
    }
    sys.r = 0;
    int root_index[kMaxDof];
    for (int i = 0; i < n_; ++i) root_index[i] = -1;
    sys.s0 = Vec::Zero(n_);
    for (int i = 0; i < n_; ++i) {
      double o;
      const int root = find(i, o);
      if (root_index[root] < 0) {
        root_index[root] = sys.r;
        sys.master[sys.r] = root;
        ++sys.r;
      }
      sys.group[i] = root_index[root];
      sys.s0(i) = o;
    }
    Mat T = Mat::Zero(n_, sys.r);
    for (int i = 0; i < n_; ++i) T(i, sys.group[i]) = 1.0;
    sys.mr = Vec::Zero(sys.r);
    for (int i = 0; i < n_; ++i) sys.mr(sys.group[i]) += m_.masses[i].mass_kg;
    sys.Kr = T.transpose() * sys.K * T;
    sys.Cr = T.transpose() * sys.C * T;
    sys.fr = T.transpose() * (sys.f - sys.K * sys.s0);
  }

  static void add_pair(Mat& A, int a, int b, double k) {
    if (a != kGround) A(a, a) += k;
    if (b != kGround) A(b, b) += k;
    if (a != kGround && b != kGround) A(a, b) -= k, A(b, a) -= k;
  }

  // ---- kinematics in one state ----------------------------------------------------
  Vec reduce(const StateSystem& sys, const Vec& x) const {
    Vec q(sys.r);
    for (int j = 0; j < sys.r; ++j) q(j) = x(sys.master[j]);
    return q;
  }
  void expand(const StateSystem& sys, const Vec& q, const Vec& qd, const Vec& qdd, Kin& k) const {
    k.x.resize(n_), k.v.resize(n_), k.a.resize(n_);
    for (int i = 0; i < n_; ++i) {
      k.x(i) = q(sys.group[i]) + sys.s0(i);
      k.v(i) = qd(sys.group[i]);
      k.a(i) = qdd(sys.group[i]);
    }
  }
  /// Accelerations from equilibrium at (x, v, t) in state `mask`.
  void equilibrium(std::uint32_t mask, Kin& k, double t) const { equilibrium_with(mask, k, ag_(t)); }
  void equilibrium_with(std::uint32_t mask, Kin& k, double ag) const {
    const StateSystem& sys = systems_[mask];
    const Vec q = reduce(sys, k.x), qd = reduce(sys, k.v);
    const Vec rhs = sys.fr - sys.mr * ag - sys.Cr * qd - sys.Kr * q;
    Vec qdd(sys.r);
    for (int j = 0; j < sys.r; ++j) qdd(j) = rhs(j) / sys.mr(j);
    expand(sys, q, qd, qdd, k);
  }

  /// One step of length h from `k0` at t in state `mask`, by the chosen integrator (a
  /// plain switch: the choice is made once per run and predicted perfectly).
  void step(std::uint32_t mask, const Kin& k0, double t, double h, Kin& k1, bool nominal) {
    switch (s_.integrator) {
      case model::IntegratorKind::kWilsonTheta: return wilson_step(mask, k0, t, h, k1, nominal);
      case model::IntegratorKind::kNewmark: return hht_step(mask, k0, t, h, k1, nominal, 0.0, s_.gamma, s_.beta);
      case model::IntegratorKind::kHht: {
        const double a = s_.alpha;
        return hht_step(mask, k0, t, h, k1, nominal, a, 0.5 * (1.0 - 2.0 * a), 0.25 * (1.0 - a) * (1.0 - a));
      }
      case model::IntegratorKind::kExact: return exact_step(mask, k0, t, h, k1, nominal);
    }
  }

  /// Newmark (alpha = 0) and Hilber-Hughes-Taylor, solved for the increment d = q1 - q:
  ///   M q1'' + (1+a) C q1' - a C q' + (1+a) K q1 - a K q = (1+a) R1 - a R0,
  ///   q1 = q + h q' + h^2 ((1/2 - b) q'' + b q1''),  q1' = q' + h ((1 - g) q'' + g q1'').
  /// (Hilber, Hughes and Taylor 1977; Newmark 1959; alpha in [-1/3, 0], g = (1 - 2a)/2,
  /// b = (1 - a)^2 / 4 for HHT.)
  void hht_step(std::uint32_t mask, const Kin& k0, double t, double h, Kin& k1, bool nominal, double a, double g,
                double b) {
    StateSystem& sys = systems_[mask];
    const Vec q = reduce(sys, k0.x), qd = reduce(sys, k0.v), qdd = reduce(sys, k0.a);
    const double ag0 = ag_(t), ag1 = ag_(t + h);
    const Vec u = qd / (b * h) + (0.5 / b - 1.0) * qdd;  // q1'' = d / (b h^2) - u
    const Vec r1 = sys.fr - sys.mr * ag1, r0 = sys.fr - sys.mr * ag0;
    Vec rhs = (1.0 + a) * r1 - a * r0 - sys.Cr * qd - sys.Kr * q;
    rhs += (sys.mr.array() * u.array()).matrix();
    rhs -= (1.0 + a) * (sys.Cr * (h * (1.0 - g) * qdd - g * h * u));
    auto effective_hht = [&] {
      Mat k = (1.0 + a) * (sys.Kr + g / (b * h) * sys.Cr);
      for (int j = 0; j < sys.r; ++j) k(j, j) += sys.mr(j) / (b * h * h);
      return k;
    };
    Vec d(sys.r);
    if (nominal) {
      if (!sys.has_full_step) {
        sys.full_step.compute(effective_hht());
        sys.has_full_step = true;
      }
      d = sys.full_step.solve(rhs);
    } else {
      Ldlt f(effective_hht());
      d = f.solve(rhs);
    }
    const Vec qdd1 = d / (b * h * h) - u;
    const Vec qd1 = qd + h * ((1.0 - g) * qdd + g * qdd1);
    expand(sys, q + d, qd1, qdd1, k1);
  }

  /// The exact step of a linear state under a_g linear over the step (the Nigam-Jennings
  /// idea for several dofs): with z = (q, q'), z' = A z + c0 + c1 s, and
  ///   exp([[A, I, 0], [0, 0, I], [0, 0, 0]] h) = [[Phi, G0, G1], ...],
  /// z(h) = Phi z0 + G0 c0 + G1 c1 (Van Loan's block exponential). Accelerations at the
  /// end from equilibrium.
  void exact_step(std::uint32_t mask, const Kin& k0, double t, double h, Kin& k1, bool nominal) {
    StateSystem& sys = systems_[mask];
    if (nominal && sys.exact_step.size() == 0) sys.exact_step = augmented_exp(sys, h);
    if (nominal) return exact_apply(mask, sys.exact_step, k0, t, h, h, k1);
    const Eigen::MatrixXd fresh = augmented_exp(sys, h);
    exact_apply(mask, fresh, k0, t, h, h, k1);
  }

  /// The exact state at s <= h into a step of length h (a_g linear over the whole step),
  /// with E = the augmented exponential for s.
  void exact_apply(std::uint32_t mask, const Eigen::MatrixXd& E, const Kin& k0, double t, double h, double s,
                   Kin& k1) {
    const StateSystem& sys = systems_[mask];
    const int r = sys.r, n2 = 2 * r;
    const double ag0 = ag_(t), ag1 = ag_(t + h);
    double z0[2 * kMaxDof], c0[2 * kMaxDof], c1[2 * kMaxDof];
    const Vec q = reduce(sys, k0.x), qd = reduce(sys, k0.v);
    for (int j = 0; j < r; ++j) {
      z0[j] = q(j), z0[r + j] = qd(j);
      c0[j] = 0.0, c0[r + j] = sys.fr(j) / sys.mr(j) - ag0;
      c1[j] = 0.0, c1[r + j] = -(ag1 - ag0) / h;
    }
    Vec q1(r), qd1(r);
    for (int i = 0; i < n2; ++i) {
      double zi = 0.0;
      for (int j = 0; j < n2; ++j) zi += E(i, j) * z0[j] + E(i, n2 + j) * c0[j] + E(i, 2 * n2 + j) * c1[j];
      (i < r ? q1(i) : qd1(i - r)) = zi;
    }
    expand(sys, q1, qd1, Vec::Zero(r), k1);
    equilibrium_with(mask, k1, ag0 + (ag1 - ag0) * (s / h));
  }

  static Eigen::MatrixXd augmented_exp(const StateSystem& sys, double h) {
    const int r = sys.r, n2 = 2 * r;
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(3 * n2, 3 * n2);
    for (int i = 0; i < r; ++i) {
      B(i, r + i) = 1.0;
      for (int j = 0; j < r; ++j) {
        B(r + i, j) = -sys.Kr(i, j) / sys.mr(i);
        B(r + i, r + j) = -sys.Cr(i, j) / sys.mr(i);
      }
    }
    for (int i = 0; i < n2; ++i) B(i, n2 + i) = 1.0, B(n2 + i, 2 * n2 + i) = 1.0;
    return (B * h).exp();
  }

  /// One Wilson-theta step of length h from `k0` at t in state `mask` (total form).
  void wilson_step(std::uint32_t mask, const Kin& k0, double t, double h, Kin& k1, bool nominal) {
    StateSystem& sys = systems_[mask];
    const WilsonCoef c(s_.theta, h);
    const Vec q = reduce(sys, k0.x), qd = reduce(sys, k0.v), qdd = reduce(sys, k0.a);
    const double ag0 = ag_(t), ag1 = ag_(t + h);
    const double ag_theta = ag0 + s_.theta * (ag1 - ag0);
    // The total form solved for its increment d = q(t + theta h) - q(t):
    //   Khat d = R(t + theta h) - K q + M (a2 q' + 2 q'') + C (2 q' + a3 q''),
    // which is Bathe's Khat q_theta = R_hat less Khat q, exact in arithmetic but free of
    // the cancellation of the a0 M q terms that would ruin very short sub-steps.
    Vec rhs = sys.fr - sys.mr * ag_theta - sys.Kr * q;
    rhs += (sys.mr.array() * (c.a2 * qd + 2.0 * qdd).array()).matrix();
    rhs += sys.Cr * (2.0 * qd + c.a3 * qdd);
    Vec d(sys.r);
    if (nominal) {
      if (!sys.has_full_step) {
        sys.full_step.compute(effective(sys, c));
        sys.has_full_step = true;
      }
      d = sys.full_step.solve(rhs);
    } else {
      Ldlt f(effective(sys, c));
      d = f.solve(rhs);
    }
    const Vec qdd1 = c.a4 * d + c.a5 * qd + c.a6 * qdd;
    const Vec qd1 = qd + c.a7 * (qdd1 + qdd);
    const Vec q1 = q + h * qd + c.a8 * (qdd1 + 2.0 * qdd);
    expand(sys, q1, qd1, qdd1, k1);
  }

  static Mat effective(const StateSystem& sys, const WilsonCoef& c) {
    Mat k = sys.Kr + c.a1 * sys.Cr;
    for (int j = 0; j < sys.r; ++j) k(j, j) += c.a0 * sys.mr(j);
    return k;
  }

  // ---- switching functions: >= 0 while the state `mask` is valid ------------------
  double gap_u(const model::GapSpring& g, const Vec& x) const {
    return (g.a != kGround ? x(g.a) : 0.0) - (g.b != kGround ? x(g.b) : 0.0);
  }
  double gap_ud(const model::GapSpring& g, const Vec& v) const { return gap_u(g, v); }

  double gap_engage(const model::GapSpring& g, const Kin& k) const {
    const double u = gap_u(g, k.x) - g.gap_m;
    if (!g.compression_only) return u;
    const double force = g.stiffness_N_per_m * u + g.damping_N_s_per_m * gap_ud(g, k.v);
    // In metres, so one tolerance serves; a spring of zero stiffness scales by c x 1 s.
    const double scale = g.stiffness_N_per_m > 0.0 ? g.stiffness_N_per_m
                         : g.damping_N_s_per_m > 0.0 ? g.damping_N_s_per_m : 1.0;
    return std::min(u, force / scale);
  }

  /// Contact force of stuck pair i (> 0: compressive), from the full residual.
  double contact_force(std::uint32_t mask, const Kin& k, double t, int pair) const {
    const StateSystem& sys = systems_[mask];
    // residual r = M a + C v + K x - f + M 1 a_g = G lambda, G columns e_b - e_a.
    Vec res = sys.C * k.v + sys.K * k.x - sys.f;
    for (int i = 0; i < n_; ++i) res(i) += mass_[i] * (k.a(i) + ag_(t));
    int idx[kMaxDof];
    int ns = 0;
    int self = -1;
    for (int i = 0; i < static_cast<int>(m_.impacts.size()); ++i)
      if (bit(mask, switch_bit(SwitchKind::kStick, i))) {
        if (i == pair) self = ns;
        idx[ns++] = i;
      }
    Mat G = Mat::Zero(n_, ns);
    for (int j = 0; j < ns; ++j) {
      G(m_.impacts[idx[j]].a, j) -= 1.0;
      G(m_.impacts[idx[j]].b, j) += 1.0;
    }
    const Mat gtg = G.transpose() * G;
    const Vec lambda = gtg.ldlt().solve(G.transpose() * res);
    return lambda(self);
  }

  double switch_value(std::uint32_t mask, int i, const Kin& k, double t) const {
    const Switch& sw = switches_[i];
    const bool on = bit(mask, i);
    switch (sw.kind) {
      case SwitchKind::kGap: {
        const double e = gap_engage(m_.gaps[sw.index], k);
        return on ? e : -e;
      }
      case SwitchKind::kSoil: {
        const double x = k.x(m_.ground_springs[sw.index].dof);
        return on ? -x : x;
      }
      case SwitchKind::kStick: {
        if (on) return contact_force(mask, k, t, sw.index);
        const auto& p = m_.impacts[sw.index];
        return p.gap_m - (k.x(p.a) - k.x(p.b));
      }
    }
    return 0.0;
  }
  double tolerance(std::uint32_t mask, int i) const {
    const Switch& sw = switches_[i];
    if (sw.kind == SwitchKind::kStick && bit(mask, i)) return force_tol_;
    return kPositionTol;
  }

  // ---- energies -------------------------------------------------------------------
  double strain(std::uint32_t mask, const Vec& x) const {
    double e = 0.0;
    for (int i = 0; i < static_cast<int>(m_.ground_springs.size()); ++i) {
      const auto& g = m_.ground_springs[i];
      const int b = switch_bit(SwitchKind::kSoil, i);
      const bool neg = b >= 0 ? bit(mask, b) : false;
      const double k = neg ? g.stiffness_neg_N_per_m : g.stiffness_pos_N_per_m;
      e += 0.5 * k * x(g.dof) * x(g.dof);
    }
    for (int i = 0; i < static_cast<int>(m_.gaps.size()); ++i) {
      if (!bit(mask, switch_bit(SwitchKind::kGap, i))) continue;
      const double u = gap_u(m_.gaps[i], x) - m_.gaps[i].gap_m;
      e += 0.5 * m_.gaps[i].stiffness_N_per_m * u * u;
    }
    return e;
  }
  double kinetic(const Vec& v) const {
    double e = 0.0;
    for (int i = 0; i < n_; ++i) e += 0.5 * mass_[i] * v(i) * v(i);
    return e;
  }
  double deck_energy(const Kin& k) const {
    const int d = m_.deck;
    double e = 0.5 * mass_[d] * k.v(d) * k.v(d);
    for (const auto& g : m_.ground_springs)
      if (g.dof == d) e += 0.5 * g.stiffness_pos_N_per_m * k.x(d) * k.x(d);
    return e;
  }
  /// Power of the pier and soil dashpots, and of the engaged gap dampers.
  double dashpot_power(const Vec& v) const {
    double p = 0.0;
    for (const auto& d : m_.ground_dashpots) p += d.damping_N_s_per_m * v(d.dof) * v(d.dof);
    return p;
  }
  double damper_power(std::uint32_t mask, const Vec& v) const {
    double p = 0.0;
    for (int i = 0; i < static_cast<int>(m_.gaps.size()); ++i) {
      if (!bit(mask, switch_bit(SwitchKind::kGap, i))) continue;
      const double ud = gap_ud(m_.gaps[i], v);
      p += m_.gaps[i].damping_N_s_per_m * ud * ud;
    }
    return p;
  }
  double input_power(const Vec& v, double ag) const {
    double s = 0.0;
    for (int i = 0; i < n_; ++i) s += mass_[i] * v(i);
    return -s * ag;
  }

  // ---- event handling ---------------------------------------------------------------
  void apply_switch(std::uint32_t& mask, int i, Kin& k, double t, RunResult& out);
  void impact(std::uint32_t& mask, int i, Kin& k, double t, RunResult& out);
  bool try_stick(std::uint32_t& mask, int i, Kin& k, double t);

  void record(const Kin& k, double t, std::uint32_t mask, RunResult& out) {
    History& h = out.history;
    h.t_s.push_back(t);
    for (int i = 0; i < n_; ++i) h.x_m.push_back(k.x(i)), h.v_m_s.push_back(k.v(i));
    h.deck_energy_J.push_back(deck_energy(k));
    Energy e = energy_;
    e.kinetic_J = kinetic(k.v);
    e.strain_J = strain(mask, k.x);
    h.energy.push_back(e);
  }

  void track(const Kin& k, double t, std::uint32_t mask, RunResult& out) {
    const double x = k.x(m_.deck);
    if (!std::isfinite(x) || !std::isfinite(k.v(m_.deck)))
      throw NumericalError("the deck's state is no longer finite", t);
    out.deck_max_x_m = std::max(out.deck_max_x_m, x);
    out.deck_min_x_m = std::min(out.deck_min_x_m, x);
    if (std::abs(x) > out.deck_peak_abs_x_m) out.deck_peak_abs_x_m = std::abs(x), out.deck_peak_time_s = t;
    energy_.kinetic_J = kinetic(k.v);
    energy_.strain_J = strain(mask, k.x);
    out.max_abs_input_J = std::max(out.max_abs_input_J, std::abs(energy_.input_J));
    max_residual_ = std::max(max_residual_, std::abs(energy_.residual_J()));
  }

  static constexpr double kPositionTol = 1e-13;  ///< m
  static constexpr int kMaxEventsPerStep = 2000;
  /// Rebounds whose whole remaining chatter would last less than this become contact.
  static constexpr double kChatterTime = 1e-7;  ///< s

  const model::Model& m_;
  motion::Excitation ag_;
  SolverSettings s_;
  int n_;
  double duration_;
  std::vector<Switch> switches_;
  std::vector<StateSystem> systems_;
  Vec mass_;
  double force_tol_ = 0.0;
  double omega_max_ = 0.0;  ///< fastest circular frequency over the contact states, rad/s
  Energy energy_;
  double max_residual_ = 0.0;
  int impacts_this_step_ = 0;
};

bool Engine::try_stick(std::uint32_t& mask, int i, Kin& k, double t) {
  const std::uint32_t stuck = mask | (1u << i);
  Kin trial = k;
  equilibrium(stuck, trial, t);
  // Stick unless the bodies would pull apart: a contact force of zero (to the tolerance
  // that ends a contact) counts as pressing, so touching bodies that start to press at rest
  // (a gap of 0 at t = 0) stick instead of colliding at zero speed again and again.
  if (contact_force(stuck, trial, t, switches_[i].index) < -force_tol_) return false;
  mask = stuck;
  // Project onto the constraint so the separation is zero to rounding.
  const StateSystem& sys = systems_[mask];
  const Vec q = reduce(sys, k.x), qd = reduce(sys, k.v);
  Kin proj;
  expand(sys, q, qd, Vec::Zero(sys.r), proj);
  k.x = proj.x;
  k.v = proj.v;
  return true;
}

void Engine::impact(std::uint32_t& mask, int i, Kin& k, double t, RunResult& out) {
  // The colliding bodies are the groups of masses that move together in this state: a
  // deck already in persistent contact with one abutment hits the other with both masses.
  const auto& p = m_.impacts[switches_[i].index];
  const StateSystem& sys = systems_[mask];
  const int ga = sys.group[p.a], gb = sys.group[p.b];
  const double ma = sys.mr(ga), mb = sys.mr(gb);
  auto kick = [&](Kin& state, int group, double dv) {
    for (int j = 0; j < n_; ++j)
      if (sys.group[j] == group) state.v(j) += dv;
  };
  const int abut = p.a == m_.deck ? p.b : p.a;
  const int deck = m_.deck;
  Event ev;
  ev.t_s = t;
  ev.side = p.side;
  ev.kind = EventKind::kImpact;
  const double w = k.v(p.a) - k.v(p.b);  // closing speed
  ev.closing_speed_m_s = w;
  ev.deck_v_before_m_s = k.v(deck);
  ev.abut_v_before_m_s = k.v(abut);
  const double vd_before = k.v(deck);
  if (w > 0.0) {
    const double e = p.restitution;
    kick(k, ga, -(1.0 + e) * mb / (ma + mb) * w);
    kick(k, gb, (1.0 + e) * ma / (ma + mb) * w);
    ev.dissipated_J = (1.0 - e * e) * ma * mb * w * w / (2.0 * (ma + mb));
    ev.deck_loss_J = 0.5 * mass_[deck] * (vd_before * vd_before - k.v(deck) * k.v(deck));
  }
  ev.deck_v_after_m_s = k.v(deck);
  ev.abut_v_after_m_s = k.v(abut);
  energy_.impact_dissipated_J += ev.dissipated_J;
  energy_.deck_impact_loss_J += ev.deck_loss_J;
  (p.side == model::Side::kLeft ? out.impacts_left : out.impacts_right) += 1;
  out.events.push_back(ev);
  ++impacts_this_step_;

  // Persistent contact: e = 0, or rebounds that would die away within a tiny time
  // (chatter), become one body while the contact force is compressive.
  const double ws = -(k.v(p.a) - k.v(p.b));  // separating speed after the impact
  bool collapse = p.restitution == 0.0 || ws <= 0.0 || impacts_this_step_ > kMaxEventsPerStep / 2;
  if (!collapse) {
    Kin free = k;
    equilibrium(mask, free, t);
    const double dd = -(free.a(p.a) - free.a(p.b));  // separation acceleration
    if (dd < 0.0) {
      const double t_next = 2.0 * ws / -dd;
      const double t_chatter = t_next / (1.0 - p.restitution + 1e-300);
      // An absolute threshold, the same at every dt: a threshold tied to dt would resolve
      // more of each chatter at finer steps and make the impact sequence converge at first
      // order only.
      collapse = t_chatter < kChatterTime;
    }
  }
  if (!collapse) return;
  const Kin before = k;
  std::uint32_t m2 = mask;
  // Plastic collapse of the remaining relative velocity, then stick if pressed together.
  const double wr = k.v(p.a) - k.v(p.b);
  Kin plastic = k;
  kick(plastic, ga, -mb / (ma + mb) * wr);
  kick(plastic, gb, ma / (ma + mb) * wr);
  if (!try_stick(m2, i, plastic, t)) return;
  Event c;
  c.t_s = t;
  c.side = p.side;
  c.kind = EventKind::kContactBegin;
  c.closing_speed_m_s = wr;
  c.deck_v_before_m_s = before.v(deck);
  c.abut_v_before_m_s = before.v(abut);
  c.deck_v_after_m_s = plastic.v(deck);
  c.abut_v_after_m_s = plastic.v(abut);
  c.dissipated_J = kinetic(before.v) - kinetic(plastic.v);
  c.deck_loss_J = 0.5 * mass_[deck] * (before.v(deck) * before.v(deck) - plastic.v(deck) * plastic.v(deck));
  energy_.impact_dissipated_J += c.dissipated_J;
  energy_.deck_impact_loss_J += c.deck_loss_J;
  out.events.push_back(c);
  mask = m2;
  k = plastic;
}

void Engine::apply_switch(std::uint32_t& mask, int i, Kin& k, double t, RunResult& out) {
  const Switch& sw = switches_[i];
  switch (sw.kind) {
    case SwitchKind::kGap: {
      const auto& g = m_.gaps[sw.index];
      const bool engaging = !bit(mask, i);
      // A compression-only damper that goes slack while compressed drops its spring
      // energy (and takes it back when it re-engages): booked to the damper.
      const double u = gap_u(g, k.x) - g.gap_m;
      if (g.compression_only && u > 0.0) {
        const double es = 0.5 * g.stiffness_N_per_m * u * u;
        energy_.equivalent_damper_J += engaging ? -es : es;
      }
      mask ^= 1u << i;
      Event ev;
      ev.t_s = t;
      ev.side = g.side;
      ev.kind = engaging ? EventKind::kClose : EventKind::kOpen;
      ev.closing_speed_m_s = gap_ud(g, k.v);
      ev.deck_v_before_m_s = ev.deck_v_after_m_s = k.v(m_.deck);
      out.events.push_back(ev);
      if (engaging) (g.side == model::Side::kLeft ? out.closures_left : out.closures_right) += 1;
      break;
    }
    case SwitchKind::kSoil:
      mask ^= 1u << i;
      break;
    case SwitchKind::kStick: {
      const auto& p = m_.impacts[sw.index];
      if (bit(mask, i)) {
        mask ^= 1u << i;  // contact force reached zero: part
        Event ev;
        ev.t_s = t;
        ev.side = p.side;
        ev.kind = EventKind::kContactEnd;
        const int abut = p.a == m_.deck ? p.b : p.a;
        ev.deck_v_before_m_s = ev.deck_v_after_m_s = k.v(m_.deck);
        ev.abut_v_before_m_s = ev.abut_v_after_m_s = k.v(abut);
        out.events.push_back(ev);
      } else {
        impact(mask, i, k, t, out);
      }
      break;
    }
  }
}

RunResult Engine::run() {
  RunResult out;
  out.history.dof = n_;
  const double T = duration_;
  const double dt = s_.dt_s;
  const long nsteps = std::max(1L, static_cast<long>(std::ceil(T / dt - 1e-9)));
  out.duration_s = T;
  out.steps = nsteps;

  Kin k;
  k.x = Vec::Zero(n_), k.v = Vec::Zero(n_), k.a = Vec::Zero(n_);
  for (int i = 0; i < n_; ++i) k.x(i) = m_.initial_x_m[i], k.v(i) = m_.initial_v_m_s[i];
  std::uint32_t mask = 0;
  for (int i = 0; i < static_cast<int>(switches_.size()); ++i) {
    const Switch& sw = switches_[i];
    if (sw.kind == SwitchKind::kGap && gap_engage(m_.gaps[sw.index], k) > 0.0) mask |= 1u << i;
    if (sw.kind == SwitchKind::kSoil && k.x(m_.ground_springs[sw.index].dof) < 0.0) mask |= 1u << i;
    if (sw.kind == SwitchKind::kStick && switch_value(0, i, k, 0.0) < -kPositionTol)
      throw InputError({"", 0, "initial", "", std::string("the initial state closes the ") +
                                                  model::side_name(m_.impacts[sw.index].side) +
                                                  " gap beyond contact; expected separations >= 0"});
  }
  equilibrium(mask, k, 0.0);
  energy_.initial_J = kinetic(k.v) + strain(mask, k.x);
  track(k, 0.0, mask, out);
  const bool history = s_.record_history;
  if (history) {
    const std::size_t rows = static_cast<std::size_t>(nsteps / s_.output_stride + 2);
    out.history.t_s.reserve(rows);
    out.history.x_m.reserve(rows * n_);
    out.history.v_m_s.reserve(rows * n_);
    out.history.deck_energy_J.reserve(rows);
    out.history.energy.reserve(rows);
    record(k, 0.0, mask, out);
  }

  double t = 0.0;
  Kin trial, located, probe;
  const int nsw = static_cast<int>(switches_.size());
  for (long n = 0; n < nsteps; ++n) {
    const double t_next = n + 1 == nsteps ? T : static_cast<double>(n + 1) * dt;
    impacts_this_step_ = 0;
    int events = 0;
    bool nominal = n + 1 < nsteps;  // a whole step of length dt: cached factorization
    while (true) {
      const double h = nominal ? dt : t_next - t;
      step(mask, k, t, h, trial, nominal);
      int first = -1;
      double tau_first = h;
      for (int i = 0; i < nsw; ++i) {
        double end = h;  // the bracket's far end: the step end, or an interior dip
        if (switch_value(mask, i, trial, t + h) >= -tolerance(mask, i)) {
          // Valid at both ends; a grazing crossing may still dip inside the step.
          if (!s_.locate_events || !interior_dip(mask, i, k, trial, h, end)) continue;
        }
        if (!s_.locate_events) {
          if (first < 0) first = i;
          continue;
        }
        const double offset = std::min(switch_value(mask, i, k, t), 0.0);
        auto f = [&](double tau) {
          step(mask, k, t, tau, probe, false);
          return switch_value(mask, i, probe, t + tau) - offset;
        };
        double f0 = switch_value(mask, i, k, t) - offset, fh = f(end);
        double lo = 0.0, hi = 0.0;
        if (!(f0 > 0.0) && fh < 0.0) {
          // Starting on the boundary (just after this element's own event): if the motion
          // first moves into the valid side, the crossing is a later one; look for a point
          // inside the bracket on the valid side.
          for (double sfrac = 0.5; sfrac > 1e-9; sfrac *= 0.5) {
            const double fs = f(sfrac * end);
            if (fs > 0.0) {
              lo = sfrac * end, f0 = fs;
              break;
            }
          }
        }
        if (f0 > 0.0 && fh < 0.0) {
          std::uintmax_t iters = 200;
          const auto tol = [h](double a, double b) { return std::abs(b - a) <= 4e-16 * h; };
          const auto r = boost::math::tools::toms748_solve(f, lo, end, f0, fh, tol, iters);
          if (iters >= 200 && !tol(r.first, r.second))
            throw NumericalError("an event could not be located within its step", t);
          hi = r.second;
        } else if (fh >= 0.0) {
          continue;  // violated only within rounding of the bracket: not an event
        }
        if (first < 0 || hi < tau_first) first = i, tau_first = hi;
      }
      if (first < 0) {
        accumulate(mask, k, trial, t, h);
        interior_peak(mask, k, trial, t, h, out);
        k = trial;
        t = t_next;
        track(k, t, mask, out);
        break;
      }
      if (!s_.locate_events) tau_first = h;
      if (tau_first > 0.0) {
        step(mask, k, t, tau_first, located, tau_first == dt);
        accumulate(mask, k, located, t, tau_first);
        interior_peak(mask, k, located, t, tau_first, out);
        k = located;
        t = tau_first == h ? t_next : t + tau_first;
        ++out.substeps;
        track(k, t, mask, out);
      }
      apply_switch(mask, first, k, t, out);
      equilibrium(mask, k, t);
      track(k, t, mask, out);
      nominal = false;
      if (++events > kMaxEventsPerStep)
        throw NumericalError("more than " + std::to_string(kMaxEventsPerStep) +
                                 " contact events in one step; the step cannot be completed",
                             t);
      if (t >= t_next) break;
    }
    if (history && ((n + 1) % s_.output_stride == 0 || n + 1 == nsteps)) record(k, t, mask, out);
  }
  out.energy = energy_;
  out.energy.kinetic_J = kinetic(k.v);
  out.energy.strain_J = strain(mask, k.x);
  out.final_deck_energy_J = deck_energy(k);
  const double scale = std::max(out.max_abs_input_J, energy_.initial_J);
  out.balance_error_rel = scale > 0.0 ? max_residual_ / scale : 0.0;
  return out;
}

bool Engine::interior_dip(std::uint32_t mask, int i, const Kin& k0, const Kin& k1, double h, double& at) const {
  // Switching functions that are linear in the displacements follow the step's cubic
  // interpolant, g(s) = g0 + g1 s + g2 s^2 + g3 s^3; a minimum below -tol inside the step
  // is a crossing that both step ends miss (a gap that closes and opens within one step).
  double c[kMaxDof];
  for (int j = 0; j < n_; ++j) c[j] = 0.0;
  const Switch& sw = switches_[i];
  const bool on = bit(mask, i);
  switch (sw.kind) {
    case SwitchKind::kGap: {
      const auto& g = m_.gaps[sw.index];
      if (g.compression_only) return false;
      const double sign = on ? 1.0 : -1.0;
      if (g.a != kGround) c[g.a] += sign;
      if (g.b != kGround) c[g.b] -= sign;
      break;
    }
    case SwitchKind::kSoil:
      c[m_.ground_springs[sw.index].dof] = on ? -1.0 : 1.0;
      break;
    case SwitchKind::kStick: {
      if (on) return false;
      const auto& p = m_.impacts[sw.index];
      c[p.a] -= 1.0;
      c[p.b] += 1.0;
      break;
    }
  }
  double g1 = 0.0, g2 = 0.0, g3 = 0.0;
  for (int j = 0; j < n_; ++j) {
    g1 += c[j] * k0.v(j);
    g2 += c[j] * 0.5 * k0.a(j);
    g3 += c[j] * (k1.a(j) - k0.a(j)) / (6.0 * h);
  }
  const double g0 = switch_value(mask, i, k0, 0.0);
  // Stationary points: 3 g3 s^2 + 2 g2 s + g1 = 0.
  double roots[2];
  const int nr = quadratic_roots(3.0 * g3, 2.0 * g2, g1, h, roots);
  const double tol = tolerance(mask, i);
  for (int r = 0; r < nr; ++r) {
    const double s = roots[r];
    if (!(s > 0.0 && s < h)) continue;
    if (g0 + s * (g1 + s * (g2 + s * g3)) < -tol) {
      at = s;
      return true;
    }
  }
  return false;
}

void Engine::interior_peak(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h, RunResult& out) {
  const int dd = m_.deck;
  if (s_.integrator == model::IntegratorKind::kExact) {
    // The exact trajectory's extreme: where the deck's velocity changes sign in the step,
    // found by TOMS 748 on exact sub-steps.
    if (!(k0.v(dd) * k1.v(dd) < 0.0)) return;
    Kin p;
    auto f = [&](double tau) {
      step(mask, k0, t, tau, p, false);
      return p.v(dd);
    };
    std::uintmax_t iters = 100;
    const auto tol = [h](double a, double b) { return std::abs(b - a) <= 4e-16 * h; };
    const auto r = boost::math::tools::toms748_solve(f, 0.0, h, k0.v(dd), k1.v(dd), tol, iters);
    const double tau = 0.5 * (r.first + r.second);
    step(mask, k0, t, tau, p, false);
    note_peak(p.x(dd), t + tau, out);
    return;
  }
  // Within a step the method's displacement is the cubic
  //   x(s) = x0 + v0 s + a0 s^2/2 + (a1 - a0) s^3 / (6h),
  // which meets the step's end values exactly; its extremes where v(s) = 0 are the peaks.
  const int d = m_.deck;
  const double x0 = k0.x(d), v0 = k0.v(d), a0 = k0.a(d), a1 = k1.a(d);
  double roots[2];
  const int nr = quadratic_roots((a1 - a0) / (2.0 * h), a0, v0, h, roots);
  for (int i = 0; i < nr; ++i) {
    const double s = roots[i];
    if (!(s > 0.0 && s < h)) continue;
    note_peak(x0 + s * (v0 + s * (0.5 * a0 + s * (a1 - a0) / (6.0 * h))), t + s, out);
  }
}

void Engine::accumulate(std::uint32_t mask, const Kin& k0, const Kin& k1, double t, double h) {
  // Simpson's rule on the method's own interpolant: within a step the acceleration is
  // linear, so v(s) is quadratic and v(h/2) = v0 + h (3 a0 + a1) / 8. With a_g linear too,
  // the input power is a cubic and Simpson integrates it exactly; the dashpot powers
  // (quartics) to O(h^5). What is left in the balance is the integrator's own error.
  // The load is the one the integrator saw: a_g linear between the step's ends.
  const double ag0 = ag_(t), ag1 = ag_(t + h);
  if (s_.integrator == model::IntegratorKind::kExact) {
    // Three-point Gauss-Legendre on the exact trajectory (error O(h^7)), so the ledger of
    // the exact integrator is exact to about the precision of its events.
    static constexpr double kNode[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
    static constexpr double kWeight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    // The step is cut into panels short enough for the fastest mode (omega h_panel <= 1/2).
    StateSystem& sys = systems_[mask];
    const bool nominal = h == s_.dt_s;
    const int panels = std::max(1, static_cast<int>(std::ceil(2.0 * omega_max_ * h)));
    const int nodes = 3 * panels;
    if (nominal && static_cast<int>(sys.exact_nodes.size()) != nodes) {
      sys.exact_nodes.resize(nodes);
      for (int j = 0; j < nodes; ++j) sys.exact_nodes[j] = augmented_exp(sys, (j / 3 + kNode[j % 3]) * h / panels);
    }
    Kin p;
    for (int j = 0; j < nodes; ++j) {
      const double f = (j / 3 + kNode[j % 3]) / panels;  // fraction of the step
      if (nominal) exact_apply(mask, sys.exact_nodes[j], k0, t, h, f * h, p);
      else exact_apply(mask, augmented_exp(sys, f * h), k0, t, h, f * h, p);
      const double w = kWeight[j % 3] * h / panels;
      const double ag = ag0 + (ag1 - ag0) * f;
      energy_.input_J += w * input_power(p.v, ag);
      energy_.damping_J += w * dashpot_power(p.v);
      energy_.equivalent_damper_J += w * damper_power(mask, p.v);
    }
    return;
  }
  Vec vm = k0.v + (h / 8.0) * (3.0 * k0.a + k1.a);
  energy_.input_J += h / 6.0 * (input_power(k0.v, ag0) + 4.0 * input_power(vm, 0.5 * (ag0 + ag1)) +
                                input_power(k1.v, ag1));
  energy_.damping_J += h / 6.0 * (dashpot_power(k0.v) + 4.0 * dashpot_power(vm) + dashpot_power(k1.v));
  energy_.equivalent_damper_J +=
      h / 6.0 * (damper_power(mask, k0.v) + 4.0 * damper_power(mask, vm) + damper_power(mask, k1.v));
}

}  // namespace

}  // namespace bridgepound::integrate

namespace bridgepound::integrate {

namespace {

/// Largest eigenvalue of a small symmetric matrix.
double largest_eigenvalue(const Mat& a) {
  const Eigen::MatrixXd m = a;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff();
}

/// The fastest time scales over every contact state: the shortest period 2 pi / omega_max
/// and the shortest damping time 1 / lambda_max of Mr^-1/2 Cr Mr^-1/2.
std::pair<double, double> time_scales(const model::Model& model) {
  motion::GroundMotion quiet;
  quiet.dt_s = 1.0;
  quiet.accel_m_s2 = {0.0, 0.0};
  SolverSettings s;
  s.dt_s = 1.0;
  Engine engine(model, quiet, s);
  double omega2_max = 0.0, rate_max = 0.0;
  for (std::uint32_t mask = 0; mask < engine.system_count(); ++mask) {
    const auto& sys = engine.system(mask);
    Mat k = sys.Kr, c = sys.Cr;
    for (int i = 0; i < sys.r; ++i)
      for (int j = 0; j < sys.r; ++j) {
        const double w = std::sqrt(sys.mr(i) * sys.mr(j));
        k(i, j) /= w;
        c(i, j) /= w;
      }
    omega2_max = std::max(omega2_max, largest_eigenvalue(k));
    rate_max = std::max(rate_max, largest_eigenvalue(c));
  }
  const double inf = std::numeric_limits<double>::infinity();
  return {omega2_max > 0.0 ? 2.0 * std::numbers::pi / std::sqrt(omega2_max) : inf,
          rate_max > 0.0 ? 1.0 / rate_max : inf};
}

}  // namespace

int substeps_needed(const model::Model& model, double dt_s) {
  const auto [period, damping_time] = time_scales(model);
  const double h_max = std::min(kMaxStepOverPeriod * period, kMaxStepOverDampingTime * damping_time);
  if (!(dt_s > h_max)) return 1;
  const double n = std::ceil(dt_s / h_max * (1.0 - 1e-12));
  if (n > 1e6) throw NumericalError("the step would need more than a million sub-steps", 0.0);
  return static_cast<int>(n);
}

RunResult simulate(const model::Model& model, const motion::GroundMotion& motion,
                   const SolverSettings& settings) {
  if (!(settings.dt_s > 0.0)) throw NumericalError("the time step must be > 0", 0.0);
  if (motion.points() < 2) throw NumericalError("the ground motion has fewer than two samples", 0.0);
  // Steps too long for the fastest contact state are split into equal sub-steps; the
  // history is still written at the requested dt.
  const bool exact = settings.integrator == model::IntegratorKind::kExact;
  if (exact) {
    // Exact only where every step lies between two samples of the record.
    const double k = motion.dt_s / settings.dt_s;
    if (std::abs(k - std::round(k)) > 1e-9 * k || std::round(k) < 1.0)
      throw InputError({"", 0, "analysis.dt", fmt::format("{}", settings.dt_s),
                        fmt::format("the exact integrator needs dt = the record's dt ({} s) divided by a whole number",
                                    motion.dt_s)});
  }
  // The exact integrator is exact at any step; the others are split where too coarse.
  const int n = settings.auto_substep && !exact ? substeps_needed(model, settings.dt_s) : 1;
  SolverSettings inner = settings;
  inner.dt_s = settings.dt_s / n;
  inner.output_stride = settings.output_stride * n;
  Engine engine(model, motion, inner);
  RunResult r = engine.run();
  const auto [period, damping_time] = time_scales(model);
  r.shortest_period_s = period;
  r.shortest_damping_time_s = damping_time;
  r.substeps_per_step = n;
  r.steps = (r.steps + n - 1) / n;
  return r;
}

double shortest_period(const model::Model& model) { return time_scales(model).first; }

}  // namespace bridgepound::integrate
