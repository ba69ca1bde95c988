#pragma once
/// The integrators' steps on one contact state's linear system (docs/theory.md §3-4):
/// Wilson's theta method in its total form, Newmark and HHT-alpha (Newmark is HHT at
/// alpha = 0), and the exact step of a linear state under a_g linear over the step (Van
/// Loan's block exponential, or its Taylor series for event location's short probes).
/// Every step is affine in (q, q', q'', a_g0, a_g1, fr): the recurrence kernels are built by
/// applying it to unit vectors (recurrence_build.cpp).

#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "bridgepound/integrate/simulate.hpp"
#include "linear_algebra.hpp"
#include "state_system.hpp"

namespace bridgepound::integrate::detail {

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

/// The chosen integrator's step (settings: the engine's, which set_step changes), with the
/// bounds over every contact state that its exact branch needs: the fastest circular
/// frequency (its energy sums' panels) and the largest c/m (where a series converges fast).
class Stepper {
 public:
  const SolverSettings* settings = nullptr;
  double omega_max = 0.0;  ///< fastest circular frequency over the contact states, rad/s
  double rate_max = 0.0;   ///< Gershgorin bound on the largest c/m over the contact states, 1/s
  double series_rate() const { return omega_max + rate_max; }

  /// The same in reduced coordinates, under the loads fr - mr a_g(s) with a_g linear from
  /// ag0 to ag1 over the step (a plain switch: the choice is made once per run and
  /// predicted perfectly). Affine in (q, q', q'', ag0, ag1, fr): the recurrence kernel is
  /// built by applying it to unit vectors.
  void reduced_step(StateSystem& sys, const Vec& fr, const Vec& q, const Vec& qd, const Vec& qdd, double ag0,
                    double ag1, double h, bool nominal, Vec& q1, Vec& qd1, Vec& qdd1) {
    const SolverSettings& s = *settings;
    switch (s.integrator) {
      case model::IntegratorKind::kWilsonTheta:
        return wilson_step(sys, fr, q, qd, qdd, ag0, ag1, h, nominal, q1, qd1, qdd1);
      case model::IntegratorKind::kNewmark:
        return hht_step(sys, fr, q, qd, qdd, ag0, ag1, h, nominal, 0.0, s.gamma, s.beta, q1, qd1, qdd1);
      case model::IntegratorKind::kHht: {
        const double a = s.alpha;
        return hht_step(sys, fr, q, qd, qdd, ag0, ag1, h, nominal, a, 0.5 * (1.0 - 2.0 * a),
                        0.25 * (1.0 - a) * (1.0 - a), q1, qd1, qdd1);
      }
      case model::IntegratorKind::kExact: {
        if (nominal && sys.exact_step.size() == 0) sys.exact_step = augmented_exp(sys, h);
        if (nominal) return exact_apply(sys, sys.exact_step, fr, q, qd, ag0, ag1, h, h, q1, qd1, qdd1);
        if (series_rate() * h <= 1.0) return exact_series(sys, fr, q, qd, ag0, ag1, h, q1, qd1, qdd1);
        return exact_apply(sys, augmented_exp(sys, h), fr, q, qd, ag0, ag1, h, h, q1, qd1, qdd1);
      }
    }
  }

  /// Newmark (alpha = 0) and Hilber-Hughes-Taylor, solved for the increment d = q1 - q:
  ///   M q1'' + (1+a) C q1' - a C q' + (1+a) K q1 - a K q = (1+a) R1 - a R0,
  ///   q1 = q + h q' + h^2 ((1/2 - b) q'' + b q1''),  q1' = q' + h ((1 - g) q'' + g q1'').
  /// (Hilber, Hughes and Taylor 1977; Newmark 1959; alpha in [-1/3, 0], g = (1 - 2a)/2,
  /// b = (1 - a)^2 / 4 for HHT.)
  void hht_step(StateSystem& sys, const Vec& fr, const Vec& q, const Vec& qd, const Vec& qdd, double ag0,
                double ag1, double h, bool nominal, double a, double g, double b, Vec& q1, Vec& qd1, Vec& qdd1) const {
    if (sys.diagonal) {
      // The same equations, one dof at a time (the effective stiffness is diagonal).
      const int r = sys.r;
      q1.resize(r), qd1.resize(r), qdd1.resize(r);
      for (int j = 0; j < r; ++j) {
        const double k = sys.Kr(j, j), c = sys.Cr(j, j), m = sys.mr(j);
        const double u = qd(j) / (b * h) + (0.5 / b - 1.0) * qdd(j);
        const double r1 = fr(j) - m * ag1, r0 = fr(j) - m * ag0;
        const double rhs = (1.0 + a) * r1 - a * r0 - c * qd(j) - k * q(j) + m * u -
                           (1.0 + a) * (c * (h * (1.0 - g) * qdd(j) - g * h * u));
        const double d = rhs / ((1.0 + a) * (k + g / (b * h) * c) + m / (b * h * h));
        qdd1(j) = d / (b * h * h) - u;
        qd1(j) = qd(j) + h * ((1.0 - g) * qdd(j) + g * qdd1(j));
        q1(j) = q(j) + d;
      }
      return;
    }
    const Vec u = qd / (b * h) + (0.5 / b - 1.0) * qdd;  // q1'' = d / (b h^2) - u
    const Vec r1 = fr - sys.mr * ag1, r0 = fr - sys.mr * ag0;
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
    } else if (sys.r > 3 || !solve_small_spd(effective_hht(), rhs, d)) {
      Ldlt f(effective_hht());
      d = f.solve(rhs);
    }
    qdd1 = d / (b * h * h) - u;
    qd1 = qd + h * ((1.0 - g) * qdd + g * qdd1);
    q1 = q + d;
  }

  /// The exact step of a linear state under a_g linear over the step (the Nigam-Jennings
  /// idea for several dofs): with z = (q, q'), z' = A z + c0 + c1 s, and
  ///   exp([[A, I, 0], [0, 0, I], [0, 0, 0]] h) = [[Phi, G0, G1], ...],
  /// z(h) = Phi z0 + G0 c0 + G1 c1 (Van Loan's block exponential). This is the state at
  /// s <= h into a step of length h (E = the augmented exponential for s); accelerations
  /// at s from equilibrium.
  static void exact_apply(const StateSystem& sys, const Eigen::MatrixXd& E, const Vec& fr, const Vec& q,
                          const Vec& qd, double ag0, double ag1, double h, double s, Vec& q1, Vec& qd1, Vec& qdd1) {
    const int r = sys.r, n2 = 2 * r;
    double z0[2 * kMaxDof], c0[2 * kMaxDof], c1[2 * kMaxDof];
    for (int j = 0; j < r; ++j) {
      z0[j] = q(j), z0[r + j] = qd(j);
      c0[j] = 0.0, c0[r + j] = fr(j) / sys.mr(j) - ag0;
      c1[j] = 0.0, c1[r + j] = -(ag1 - ag0) / h;
    }
    q1.resize(r), qd1.resize(r);
    if (sys.diagonal) {
      // Row i of a decoupled state's exponential is zero but in its own dof's columns, a
      // and r + a of each block (augmented_exp): the same sum without its exact zeros
      // (which, added to a sum that starts at +0, change nothing).
      for (int i = 0; i < n2; ++i) {
        const int a = i < r ? i : i - r;
        double zi = 0.0;
        for (const int j : {a, r + a}) zi += E(i, j) * z0[j] + E(i, n2 + j) * c0[j] + E(i, 2 * n2 + j) * c1[j];
        (i < r ? q1(i) : qd1(i - r)) = zi;
      }
    } else {
      for (int i = 0; i < n2; ++i) {
        double zi = 0.0;
        for (int j = 0; j < n2; ++j) zi += E(i, j) * z0[j] + E(i, n2 + j) * c0[j] + E(i, 2 * n2 + j) * c1[j];
        (i < r ? q1(i) : qd1(i - r)) = zi;
      }
    }
    const double ag = ag0 + (ag1 - ag0) * (s / h);
    const Vec rhs = fr - sys.mr * ag - sys.Cr * qd1 - sys.Kr * q1;
    qdd1.resize(r);
    for (int j = 0; j < r; ++j) qdd1(j) = rhs(j) / sys.mr(j);
  }

  /// Gauss-Legendre nodes and weights of the exact integrator's energy sums, per panel.
  static constexpr double kNode[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
  static constexpr double kWeight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  /// The step is cut into panels short enough for the fastest mode (omega h_panel <= 1/2).
  int exact_panels(double h) const { return std::max(1, static_cast<int>(std::ceil(2.0 * omega_max * h))); }
  void ensure_exact_nodes(StateSystem& sys, double h) const {
    const int panels = exact_panels(h), nodes = 3 * panels;
    if (static_cast<int>(sys.exact_nodes.size()) == nodes) return;
    sys.exact_nodes.resize(nodes);
    for (int j = 0; j < nodes; ++j) sys.exact_nodes[j] = augmented_exp(sys, (j / 3 + kNode[j % 3]) * h / panels);
  }

  /// The same exact step by its Taylor series, for the short probe steps of event location
  /// (no matrix exponential): with z' = A z + c0 + c1 s, z(h) = sum d_k h^k / k! where
  /// d_0 = z0, d_1 = A z0 + c0, d_2 = A d_1 + c1, d_k+1 = A d_k. Used where a bound on |A|
  /// (omega_max + the largest c/m) times h is <= 1, so the terms fall at least as 1/k!;
  /// summed until two in a row no longer change the result.
  static void exact_series(const StateSystem& sys, const Vec& fr, const Vec& q, const Vec& qd, double ag0,
                           double ag1, double h, Vec& q1, Vec& qd1, Vec& qdd1) {
    const int r = sys.r;
    q1.resize(r), qd1.resize(r), qdd1.resize(r);
    if (sys.diagonal) {
      // The dofs do not interact: each one's series on its own (series_dof), h^k / k!
      // formed once for all of them.
      SeriesScales scales;
      for (int i = 0; i < r; ++i)
        series_dof(sys, i, fr(i), q(i), qd(i), ag0, ag1, h, q1(i), qd1(i), qdd1(i), scales);
      return;
    }
    double dq[kMaxDof], dv[kMaxDof], nq[kMaxDof], nv[kMaxDof], sq[kMaxDof], sv[kMaxDof];
    for (int j = 0; j < r; ++j) dq[j] = sq[j] = q(j), dv[j] = sv[j] = qd(j);
    double scale = 1.0;  // h^k / k!
    int unchanged = 0;
    for (int k = 0; k < 60 && unchanged < 2; ++k) {
      // d_k+1 = A d_k (+ c0 for k = 0, + c1 for k = 1)
      bool same = true;
      for (int i = 0; i < r; ++i) {
        double f = 0.0;  // (a coupled state: the decoupled ones took series_dof above)
        for (int j = 0; j < r; ++j) f += sys.Kr(i, j) * dq[j] + sys.Cr(i, j) * dv[j];
        nq[i] = dv[i];
        nv[i] = -f / sys.mr(i);
        if (k == 0) nv[i] += fr(i) / sys.mr(i) - ag0;
        if (k == 1) nv[i] += -(ag1 - ag0) / h;
      }
      scale *= h / (k + 1);
      for (int i = 0; i < r; ++i) {
        const double oq = sq[i], ov = sv[i];
        sq[i] += scale * nq[i], sv[i] += scale * nv[i];
        same = same && sq[i] == oq && sv[i] == ov;
        dq[i] = nq[i], dv[i] = nv[i];
      }
      unchanged = k >= 1 && same ? unchanged + 1 : 0;
    }
    for (int i = 0; i < r; ++i) q1(i) = sq[i], qd1(i) = sv[i];
    for (int i = 0; i < r; ++i) {
      double f = fr(i) - sys.mr(i) * ag1;
      for (int j = 0; j < r; ++j) f -= sys.Cr(i, j) * sv[j] + sys.Kr(i, j) * sq[j];
      qdd1(i) = f / sys.mr(i);
    }
  }

  /// Reduced dof i of a diagonal state's exact step by its Taylor series (exact_series),
  /// in scalars, with k/m and c/m formed once (no division in the chain from one term to
  /// the next), summed until two of its own terms in a row change nothing. The same for the
  /// dof whether or not the others are stepped with it.
  /// h^(k+1) / (k+1)! for k < n, as series_dof forms them (each the last times h / (k + 1)),
  /// shared by the dofs of one step (the same values: the same operations).
  struct SeriesScales {
    double at[60];
    int n = 0;
  };
  static void series_dof(const StateSystem& sys, int i, double fr, double q, double qd, double ag0, double ag1,
                         double h, double& q1, double& qd1, double& qdd1, SeriesScales& scales) {
    const double m = sys.mr(i), kd = sys.Kr(i, i) / m, cd = sys.Cr(i, i) / m;
    double dq = q, dv = qd, sq = dq, sv = dv;
    double scale = 1.0;  // h^k / k!
    for (int k = 0, unchanged = 0; k < 60 && unchanged < 2; ++k) {
      double nv = -(kd * dq + cd * dv);
      if (k == 0) nv += fr / m - ag0;
      if (k == 1) nv += -(ag1 - ag0) / h;
      if (k < scales.n) {
        scale = scales.at[k];
      } else {
        scale *= h / (k + 1);
        scales.at[scales.n++] = scale;
      }
      const double oq = sq, ov = sv;
      sq += scale * dv, sv += scale * nv;
      unchanged = k >= 1 && sq == oq && sv == ov ? unchanged + 1 : 0;
      dq = dv, dv = nv;
    }
    q1 = sq, qd1 = sv;
    qdd1 = (fr - m * ag1 - (sys.Cr(i, i) * sv + sys.Kr(i, i) * sq)) / m;
  }

  /// The last few exponentials a thread made, by their inputs bit for bit (r, whether
  /// decoupled, Kr, Cr, mr, h): a sweep's cases that differ only in what no state's
  /// matrices hold (a restitution, a seat width) have the same states, and the matrix
  /// exponential is most of what building a state's recurrence costs. The same inputs give
  /// the same matrix; a miss computes it as before.
  class ExpCache {
   public:
    const Eigen::MatrixXd* find(const StateSystem& sys, double h) const {
      for (const Entry& e : entries_)
        if (e.used && e.r == sys.r && e.diagonal == sys.diagonal && same(e.h, h) && same_inputs(e, sys)) return &e.E;
      return nullptr;
    }
    void keep(const StateSystem& sys, double h, const Eigen::MatrixXd& E) {
      Entry& e = entries_[next_];
      next_ = (next_ + 1) % kEntries;
      e.used = true, e.r = sys.r, e.diagonal = sys.diagonal, e.h = h;
      e.K = sys.Kr, e.C = sys.Cr, e.m = sys.mr;
      e.E = E;
    }

   private:
    static constexpr int kEntries = 16;
    struct Entry {
      bool used = false, diagonal = false;
      int r = 0;
      double h = 0.0;
      Mat K, C;
      Vec m;
      Eigen::MatrixXd E;
    };
    static bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
    static bool same_values(const double* a, const double* b, Eigen::Index n) {
      return std::memcmp(a, b, static_cast<std::size_t>(n) * sizeof(double)) == 0;
    }
    static bool same_inputs(const Entry& e, const StateSystem& sys) {
      const Eigen::Index rr = static_cast<Eigen::Index>(sys.r) * sys.r;
      return e.K.size() == rr && sys.Kr.size() == rr && e.C.size() == rr && sys.Cr.size() == rr &&
             e.m.size() == sys.r && sys.mr.size() == sys.r && same_values(e.K.data(), sys.Kr.data(), rr) &&
             same_values(e.C.data(), sys.Cr.data(), rr) && same_values(e.m.data(), sys.mr.data(), sys.r);
    }
    Entry entries_[kEntries];
    int next_ = 0;
  };

  static Eigen::MatrixXd augmented_exp(const StateSystem& sys, double h) {
    thread_local ExpCache cache;
    if (const Eigen::MatrixXd* E = cache.find(sys, h)) return *E;
    Eigen::MatrixXd E = augmented_exp_of(sys, h);
    cache.keep(sys, h, E);
    return E;
  }

  static Eigen::MatrixXd augmented_exp_of(const StateSystem& sys, double h) {
    const int r = sys.r, n2 = 2 * r;
    if (sys.diagonal && r > 1) {
      // The dofs do not interact: the augmented matrix is block diagonal under a
      // permutation, one 6 x 6 block (q_j, q_j', and their two load entries) per dof, and
      // so is its exponential.
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(3 * n2, 3 * n2);
      for (int j = 0; j < r; ++j) {
        Eigen::Matrix<double, 6, 6> b = Eigen::Matrix<double, 6, 6>::Zero();
        b(0, 1) = 1.0;
        b(1, 0) = -sys.Kr(j, j) / sys.mr(j);
        b(1, 1) = -sys.Cr(j, j) / sys.mr(j);
        b(0, 2) = b(1, 3) = b(2, 4) = b(3, 5) = 1.0;
        const Eigen::Matrix<double, 6, 6> e = (b * h).exp();
        const int at[6] = {j, r + j, n2 + j, n2 + r + j, 2 * n2 + j, 2 * n2 + r + j};
        for (int a = 0; a < 6; ++a)
          for (int c = 0; c < 6; ++c) E(at[a], at[c]) = e(a, c);
      }
      return E;
    }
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

  /// Reduced dof j of a diagonal state's Wilson step (Khat diagonal: dof by dof).
  static void wilson_dof(const StateSystem& sys, int j, const WilsonCoef& c, double ag_theta, double fr, double q,
                         double qd, double qdd, double& q1, double& qd1, double& qdd1) {
    const double k = sys.Kr(j, j), cj = sys.Cr(j, j), m = sys.mr(j);
    const double rhs = fr - m * ag_theta - k * q + m * (c.a2 * qd + 2.0 * qdd) + cj * (2.0 * qd + c.a3 * qdd);
    const double d = rhs / (k + c.a1 * cj + c.a0 * m);
    qdd1 = c.a4 * d + c.a5 * qd + c.a6 * qdd;
    qd1 = qd + c.a7 * (qdd1 + qdd);
    q1 = q + c.h * qd + c.a8 * (qdd1 + 2.0 * qdd);
  }

  /// One Wilson-theta step of length h (total form).
  void wilson_step(StateSystem& sys, const Vec& fr, const Vec& q, const Vec& qd, const Vec& qdd, double ag0,
                   double ag1, double h, bool nominal, Vec& q1, Vec& qd1, Vec& qdd1) const {
    const SolverSettings& s = *settings;
    const WilsonCoef c(s.theta, h);
    const double ag_theta = ag0 + s.theta * (ag1 - ag0);
    if (sys.diagonal) {
      // The same equations, one dof at a time (Khat is diagonal).
      const int r = sys.r;
      q1.resize(r), qd1.resize(r), qdd1.resize(r);
      for (int j = 0; j < r; ++j)
        wilson_dof(sys, j, c, ag_theta, fr(j), q(j), qd(j), qdd(j), q1(j), qd1(j), qdd1(j));
      return;
    }
    // The total form solved for its increment d = q(t + theta h) - q(t):
    //   Khat d = R(t + theta h) - K q + M (a2 q' + 2 q'') + C (2 q' + a3 q''),
    // which is Bathe's Khat q_theta = R_hat less Khat q, exact in arithmetic but free of
    // the cancellation of the a0 M q terms that would ruin very short sub-steps.
    Vec rhs = fr - sys.mr * ag_theta - sys.Kr * q;
    rhs += (sys.mr.array() * (c.a2 * qd + 2.0 * qdd).array()).matrix();
    rhs += sys.Cr * (2.0 * qd + c.a3 * qdd);
    Vec d(sys.r);
    if (nominal) {
      if (!sys.has_full_step) {
        sys.full_step.compute(effective(sys, c));
        sys.has_full_step = true;
      }
      d = sys.full_step.solve(rhs);
    } else if (sys.r > 3 || !solve_small_spd(effective(sys, c), rhs, d)) {
      Ldlt f(effective(sys, c));
      d = f.solve(rhs);
    }
    qdd1 = c.a4 * d + c.a5 * qd + c.a6 * qdd;
    qd1 = qd + c.a7 * (qdd1 + qdd);
    q1 = q + h * qd + c.a8 * (qdd1 + 2.0 * qdd);
  }

  static Mat effective(const StateSystem& sys, const WilsonCoef& c) {
    Mat k = sys.Kr + c.a1 * sys.Cr;
    for (int j = 0; j < sys.r; ++j) k(j, j) += c.a0 * sys.mr(j);
    return k;
  }
};

}  // namespace bridgepound::integrate::detail
