// The engine's assembly: the model's elements lowered, one linear system per contact state
// (the links of every element in its state, the stuck pairs' constraints by union of dofs,
// reduced to the groups that move together), and the time scales over the states.

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <numbers>

#include "detail/engine.hpp"

namespace bridgepound::integrate::detail {

namespace {

/// States up to this many are all assembled at the start, so the bounds over every state
/// (the fastest frequency, the largest c/m, each state's macro step) are exact; beyond,
/// states are assembled on first visit and the bounds come from every link at once.
constexpr std::size_t kEagerStates = 64;
/// The most switch bits a model may have: 2^20 states, of which those visited are made.
constexpr std::size_t kMaxSwitches = 20;

}  // namespace

Engine::Engine(const model::Model& m, const motion::GroundMotion& motion, const SolverSettings& s)
    : m_(m), ag_(motion), s_(s), n_(m.dof()), duration_(motion.analysis_end_s()) {
  if (n_ < 1 || n_ > kMaxDof) throw NumericalError("model has an unsupported number of dofs", 0.0);
  lower_elements(m, low_);
  if (low_.switches.size() > kMaxSwitches)
    throw InputError({"", 0, "model", fmt::format("{} switch bits", low_.switches.size()),
                      fmt::format("a model whose elements have at most {} switch bits (each gap, impact pair, cable "
                                  "and bilinear soil spring 1, each yielding spring or fill 2): fewer frames or yielding "
                                  "elements",
                                  kMaxSwitches)});
  offsets_ = low_.initial_offsets;
  stepper_.settings = &s_;
  mass_.resize(n_);
  for (int i = 0; i < n_; ++i) mass_(i) = m.masses[i].mass_kg;
  systems_.resize(std::size_t{1} << low_.switches.size());
  const bool eager = systems_.size() <= kEagerStates;
  if (eager)
    for (std::uint32_t mask = 0; mask < systems_.size(); ++mask) build_system(mask, systems_[mask]);
  recurrences_.resize(systems_.size());
  macro_recurrences_.resize(systems_.size());
  double w = 0.0;
  for (int i = 0; i < n_; ++i) w += mass_(i) * 9.80665;
  force_tol_ = 1e-10 * w;
  track_all_ = s.track_extremes;
  if (track_all_)
    x_range_.resize(n_), v_range_.resize(n_), gap_rate_.assign(m.gaps.size(), 0.0),
        pair_range_.resize(m.tracked_pairs.size());
  // Gershgorin's bound on the largest eigenvalue of Mr^-1 Kr (and of Mr^-1 Cr): cheap, and
  // an upper bound; over every state, or over every link at once (a bound on each state's:
  // a group's row sums and mass are sums over its dofs).
  auto bound = [&](const StateSystem& sys) {
    for (int i = 0; i < sys.r; ++i) {
      double row = 0.0;
      for (int j = 0; j < sys.r; ++j) row += std::abs(sys.Kr(i, j));
      stepper_.omega_max = std::max(stepper_.omega_max, std::sqrt(row / sys.mr(i)));
      double damp = 0.0;
      for (int j = 0; j < sys.r; ++j) damp += std::abs(sys.Cr(i, j));
      stepper_.rate_max = std::max(stepper_.rate_max, damp / sys.mr(i));
    }
  };
  if (eager) {
    for (const auto& sys : systems_) bound(sys);
  } else {
    StateSystem all;
    all.r = n_;
    all.mr = mass_;
    all.Kr = Mat::Zero(n_, n_), all.Cr = Mat::Zero(n_, n_);
    for (const auto& e : low_.elements)
      for (const auto& links : e.links)
        for (const Link& l : links) add_pair(all.Kr, l.a, l.b, std::abs(l.k_N_per_m)), add_pair(all.Cr, l.a, l.b, l.c_N_s_per_m);
    bound(all);
  }
}

void Engine::build_system(std::uint32_t mask, StateSystem& sys) const {
  sys.n = n_;
  sys.K = Mat::Zero(n_, n_);
  sys.C = Mat::Zero(n_, n_);
  // Each entry sums its terms in element order: the springs', then the dashpots'.
  sys.springs.clear(), sys.dashpots.clear(), sys.dampers.clear(), sys.forces.clear(), sys.rates.clear();
  for_each_link(mask, [&](const Link& l) {
    if (l.k_N_per_m != 0.0) add_pair(sys.K, l.a, l.b, l.k_N_per_m), sys.springs.push_back(l);
    if (l.c_N_s_per_m != 0.0) {
      add_pair(sys.C, l.a, l.b, l.c_N_s_per_m);
      (l.ledger == DashpotLedger::kDamping ? sys.dashpots : sys.dampers).push_back(l);
    }
    if (l.force_N != 0.0 || l.stored_J != 0.0) sys.forces.push_back(l);
    if (l.rate >= 0) sys.rates.push_back(l);
  });
  // Constraints of stuck pairs, x_a = x_b + gap, by union of dofs with offsets.
  int parent[kMaxDof];
  double off[kMaxDof];  // x_i = x_parent + off_i
  for (int i = 0; i < n_; ++i) parent[i] = i, off[i] = 0.0;
  auto find = [&](int i, double& o) {
    o = 0.0;
    while (parent[i] != i) o += off[i], i = parent[i];
    return i;
  };
  for (const auto& e : low_.elements)
    for (const Constraint& p : e.constraints[e.state(mask)]) {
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
  assemble_loads(mask, sys);
  sys.diagonal = true;
  for (int i = 0; i < sys.r; ++i)
    for (int j = 0; j < sys.r; ++j)
      if (i != j && (sys.Kr(i, j) != 0.0 || sys.Cr(i, j) != 0.0)) sys.diagonal = false;
  sys.built = true;
}

void Engine::assemble_loads(std::uint32_t mask, StateSystem& sys) const {
  // The constant forces: k o of each offset spring (o = -gap: the closed gap's k gap) and
  // the constant forces themselves, -F on a and +F on b.
  sys.f = Vec::Zero(n_);
  for_each_link(mask, [&](const Link& l) {
    if (l.has_offset && l.k_N_per_m != 0.0) {
      const double ko = l.k_N_per_m * link_offset(l);
      if (l.a != kGround) sys.f(l.a) -= ko;
      if (l.b != kGround) sys.f(l.b) += ko;
    }
    if (l.force_N != 0.0) {
      if (l.a != kGround) sys.f(l.a) -= l.force_N;
      if (l.b != kGround) sys.f(l.b) += l.force_N;
    }
  });
  Mat T = Mat::Zero(n_, sys.r);
  for (int i = 0; i < n_; ++i) T(i, sys.group[i]) = 1.0;
  sys.fr = T.transpose() * (sys.f - sys.K * sys.s0);
  sys.offsets_version = offsets_version_;
}

void Engine::refresh_loads(std::uint32_t mask, StateSystem& sys) const { assemble_loads(mask, sys); }

void Engine::equilibrium_with(std::uint32_t mask, Kinematics& k, double ag) const {
  const StateSystem& sys = systems_[mask];
  const Vec q = reduce(sys, k.x), qd = reduce(sys, k.v);
  // (Coefficient-wise products: a general matrix-vector kernel costs more than a 3 x 3.)
  const Vec rhs = sys.fr - sys.mr * ag - sys.Cr.lazyProduct(qd) - sys.Kr.lazyProduct(q);
  Vec qdd(sys.r);
  for (int j = 0; j < sys.r; ++j) qdd(j) = rhs(j) / sys.mr(j);
  expand(sys, q, qd, qdd, k);
}

namespace {

/// Largest eigenvalue of a small symmetric matrix (of a diagonal one, as every state of
/// models 1 to 3 has, its largest diagonal entry without a solver).
double largest_eigenvalue(const Mat& a) {
  if (a.isDiagonal(0.0)) return a.diagonal().maxCoeff();
  const Eigen::MatrixXd m = a;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff();
}

}  // namespace

/// The fastest time scales over every contact state: the shortest period 2 pi / omega_max
/// and the shortest damping time 1 / lambda_max of Mr^-1/2 Cr Mr^-1/2.
std::pair<double, double> Engine::state_scales(const StateSystem& sys) {
  Mat k = sys.Kr, c = sys.Cr;
  for (int i = 0; i < sys.r; ++i)
    for (int j = 0; j < sys.r; ++j) {
      const double w = std::sqrt(sys.mr(i) * sys.mr(j));
      k(i, j) /= w;
      c(i, j) /= w;
    }
  const double omega2 = largest_eigenvalue(k), rate = largest_eigenvalue(c);
  const double inf = std::numeric_limits<double>::infinity();
  return {omega2 > 0.0 ? 2.0 * std::numbers::pi / std::sqrt(omega2) : inf, rate > 0.0 ? 1.0 / rate : inf};
}

std::pair<double, double> Engine::time_scales() const {
  const double inf = std::numeric_limits<double>::infinity();
  if (systems_.size() > kEagerStates) {
    // Every state within the bounds over every link at once.
    return {stepper_.omega_max > 0.0 ? 2.0 * std::numbers::pi / stepper_.omega_max : inf,
            stepper_.rate_max > 0.0 ? 1.0 / stepper_.rate_max : inf};
  }
  std::pair<double, double> out{inf, inf};
  for (const auto& sys : systems_) {
    const auto [period, damping_time] = state_scales(sys);
    out.first = std::min(out.first, period);
    out.second = std::min(out.second, damping_time);
  }
  return out;
}

void Engine::set_macro(int n) {
  // (States assembled on first visit take the fine step throughout.)
  if (systems_.size() > kEagerStates) return;
  macro_.assign(systems_.size(), 1);
  if (n <= 1) return;
  const double h = s_.dt_s;  // dt / n
  for (std::size_t mask = 0; mask < systems_.size(); ++mask) {
    const auto [period, damping_time] = state_scales(systems_[mask]);
    const double h_max = std::min(kMaxStepOverPeriod * period, kMaxStepOverDampingTime * damping_time);
    for (int d = 1; d <= n; ++d)
      if (n % d == 0 && d * h <= h_max * (1.0 + 1e-12)) macro_[mask] = d;
  }
}

}  // namespace bridgepound::integrate::detail
