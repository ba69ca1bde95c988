#pragma once
// The contact-law engine's integrator (simulate_contact.cpp): Dormand-Prince 5(4) with dense
// output, the branch switches of the contact elements and the soil springs located on it,
// the ledger and the deck's extremes. Included by simulate_contact.cpp only.

#include "bridgepound/contact/simulate_contact.hpp"

#include <boost/math/tools/toms748_solve.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "bridgepound/core/error.hpp"
#include "../integrate/detail/elements.hpp"
#include "../integrate/detail/extremes.hpp"
#include "../integrate/detail/history.hpp"

namespace bridgepound::contact::detail {

using integrate::Energy;
using integrate::Event;
using integrate::EventKind;

constexpr int kMaxPairs = model::kMaxDof;
constexpr int kMaxState = 2 * model::kMaxDof + 2 + kMaxPairs;
constexpr int kMaxFns = 2 * kMaxPairs + model::kMaxDof;
using State = std::array<double, kMaxState>;

// Dormand and Prince (1980), the tableau of Hairer, Norsett and Wanner, Table II.5.2.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784, a76 = 11.0 / 84;
// Error coefficients: 5th-order weights minus the embedded 4th-order ones.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
// Dense output of order 4 (Hairer's DOPRI5 code, CONTD5).
constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;

/// A switching function: phi >= 0 while the current branch holds.
enum class FnKind : std::uint8_t { kPairDelta, kPairAux, kSoil };
struct Fn {
  FnKind kind;
  int index;
};

class Integrator {
 public:
  Integrator(const ContactModel& cm, const motion::GroundMotion& motion, const ContactSettings& s)
      : cm_(cm), m_(cm.model), ag_(motion), motion_(motion), s_(s) {
    n_ = m_.dof();
    np_ = static_cast<int>(cm.elements.size());
    if (n_ < 1 || n_ > model::kMaxDof)
      throw InputError({"", 0, "model", fmt::format("{} masses", n_), "a model of 1 to 8 masses"});
    if (np_ > kMaxPairs)
      throw InputError({"", 0, "contact", fmt::format("{} contact elements", np_), "at most 8 contact elements"});
    if (!m_.gaps.empty())
      throw InputError({"", 0, "contact", "gap springs",
                        "model 2's impact pairs only (gap springs are models 1 and 3's, not contact elements)"});
    if (!(s.rtol > 0.0 && s.rtol < 1e-2))
      throw InputError({"", 0, "--rtol", fmt::format("{}", s.rtol), "a relative tolerance 0 < rtol < 1e-2"});
    N_ = 2 * n_ + 2 + np_;
    double mtot = 0.0;
    for (int i = 0; i < n_; ++i) {
      mass_[i] = m_.masses[i].mass_kg;
      mtot += mass_[i];
    }
    // The springs and dashpots as the engine lowers them (its links; a bilinear soil spring's
    // branch is a switch bit of soil_). Elements with crossing rules of their own (cables,
    // yielding springs) need the engine's event handling: not contact elements.
    if (!m_.cables.empty() || !m_.plastic_springs.empty() || !m_.gaps.empty())
      throw InputError({"", 0, "model", "cables, gaps or elastic-plastic springs",
                        "ground springs, dashpots, springs between masses and impact pairs only in a contact-law "
                        "analysis"});
    for (std::size_t i = 0; i < m_.ground_springs.size(); ++i)
      integrate::detail::lower_ground_spring(m_.ground_springs[i], static_cast<int>(i), links_);
    for (std::size_t i = 0; i < m_.ground_dashpots.size(); ++i)
      integrate::detail::lower_ground_dashpot(m_.ground_dashpots[i], static_cast<int>(i), links_);
    for (std::size_t i = 0; i < m_.springs.size(); ++i)
      integrate::detail::lower_spring_dashpot(m_.springs[i], static_cast<int>(i), links_);
    links_.finish();
    std::size_t most = 0;  // the links of every element in its largest branch: no allocation per switch
    for (const auto& e : links_.elements) {
      std::size_t in_state = 0;
      for (const auto& state : e.links) in_state = std::max(in_state, state.size());
      most += in_state;
    }
    active_.reserve(most);
    for (int i = 0; i < N_; ++i) {
      const double floor = i < n_ ? 1e-3 : i < 2 * n_ ? 1e-2 : 0.5 * mtot * 1e-4;
      atol_[i] = s.rtol * floor;
    }
    deck_ = m_.deck;
  }

  ContactResult run();

 private:
  int iE_in() const { return 2 * n_; }
  int iE_c() const { return 2 * n_ + 1; }
  int iE_d(int p) const { return 2 * n_ + 2 + p; }

  double delta(int p, const State& y) const {
    const auto& el = cm_.elements[p];
    return y[el.a] - y[el.b] - el.gap_m;
  }
  double delta_dot(int p, const State& y) const {
    const auto& el = cm_.elements[p];
    return y[n_ + el.a] - y[n_ + el.b];
  }
  /// The links of every spring and dashpot in its present branch, in element order: f(link).
  template <class F>
  void for_each_link(F&& f) const {
    for (const integrate::detail::Link& l : active_) f(l);
  }
  /// The soil springs' branches (switch bits): the present links gathered from the lowering
  /// and the deck's ground stiffness, once per switch rather than at every evaluation.
  void set_soil(std::uint32_t soil) {
    soil_ = soil;
    active_.clear();
    for (const auto& e : links_.elements)
      for (const integrate::detail::Link& l : e.links[e.state(soil_)]) active_.push_back(l);
    deck_k_ = ground_stiffness(deck_);
  }
  /// u = x_a - x_b of a link (the ground's x is 0), from the positions (or velocities) at y.
  static double pair_u(int a, int b, const double* y) {
    return (a != model::kGround ? y[a] : 0.0) - (b != model::kGround ? y[b] : 0.0);
  }
  /// The stiffness of the springs from dof i to the ground, in their present branch.
  double ground_stiffness(int i) const {
    double k = 0.0;
    for_each_link([&](const integrate::detail::Link& l) {
      if (l.a == i && l.b == model::kGround) k += l.k_N_per_m;
    });
    return k;
  }

  void rhs(double t, const State& y, State& dy) const {
    const double a = ag_(t);
    double pin = 0.0, pc = 0.0;
    std::array<double, model::kMaxDof> f{};
    for (int i = 0; i < n_; ++i) {
      f[i] = -mass_[i] * a;
      pin -= a * mass_[i] * y[n_ + i];
    }
    // Each link's force k u + c u' pushes a back and b forward (each dof's springs, then
    // its dashpots).
    for_each_link([&](const integrate::detail::Link& l) {
      if (l.k_N_per_m != 0.0) {
        const double F = l.k_N_per_m * pair_u(l.a, l.b, y.data());
        if (l.a != model::kGround) f[l.a] -= F;
        if (l.b != model::kGround) f[l.b] += F;
      }
      if (l.c_N_s_per_m != 0.0) {
        const double ud = pair_u(l.a, l.b, y.data() + n_);
        const double F = l.c_N_s_per_m * ud;
        if (l.a != model::kGround) f[l.a] -= F;
        if (l.b != model::kGround) f[l.b] += F;
        pc += F * ud;
      }
    });
    for (int p = 0; p < np_; ++p) {
      dy[iE_d(p)] = 0.0;
      if (phase_[p] == Phase::kOpen) continue;
      const auto& el = cm_.elements[p];
      const double dd = delta_dot(p, y);
      const Force F = contact_force(el, phase_[p], delta(p, y), dd, v0_[p]);
      f[el.a] -= F.total_N;
      f[el.b] += F.total_N;
      dy[iE_d(p)] = (F.total_N - F.elastic_N) * dd;
    }
    for (int i = 0; i < n_; ++i) {
      dy[i] = y[n_ + i];
      dy[n_ + i] = f[i] / mass_[i];
    }
    dy[iE_in()] = pin;
    dy[iE_c()] = pc;
  }

  /// One Dormand-Prince step of length h from (t, y) with k_[0] = f(t, y); fills k_[1..6]
  /// and y1, returns the RMS norm of the scaled error estimate.
  double step(double t, double h, const State& y, State& y1) {
    State w;
    auto stage = [&](int out, double c, std::initializer_list<double> a) {
      for (int i = 0; i < N_; ++i) {
        double s = 0.0;
        int j = 0;
        for (double aj : a) s += aj * k_[j++][i];
        w[i] = y[i] + h * s;
      }
      rhs(t + c * h, w, k_[out]);
    };
    stage(1, c2, {a21});
    stage(2, c3, {a31, a32});
    stage(3, c4, {a41, a42, a43});
    stage(4, c5, {a51, a52, a53, a54});
    stage(5, 1.0, {a61, a62, a63, a64, a65});
    for (int i = 0; i < N_; ++i)
      y1[i] = y[i] + h * (a71 * k_[0][i] + a73 * k_[2][i] + a74 * k_[3][i] + a75 * k_[4][i] + a76 * k_[5][i]);
    rhs(t + h, y1, k_[6]);
    double sum = 0.0;
    for (int i = 0; i < N_; ++i) {
      const double err = h * (e1 * k_[0][i] + e3 * k_[2][i] + e4 * k_[3][i] + e5 * k_[4][i] + e6 * k_[5][i] +
                              e7 * k_[6][i]);
      const double sc = atol_[i] + s_.rtol * std::max(std::abs(y[i]), std::abs(y1[i]));
      sum += (err / sc) * (err / sc);
    }
    return std::sqrt(sum / N_);
  }

  /// Coefficients of the dense output of the last step (y0 -> y1 over h).
  void prepare_dense(double h, const State& y0, const State& y1) {
    for (int i = 0; i < N_; ++i) {
      const double ydiff = y1[i] - y0[i];
      const double bspl = h * k_[0][i] - ydiff;
      rc_[0][i] = y0[i];
      rc_[1][i] = ydiff;
      rc_[2][i] = bspl;
      rc_[3][i] = ydiff - h * k_[6][i] - bspl;
      rc_[4][i] = h * (d1 * k_[0][i] + d3 * k_[2][i] + d4 * k_[3][i] + d5 * k_[4][i] + d6 * k_[5][i] +
                       d7 * k_[6][i]);
    }
  }
  /// Component i of the dense output at theta in [0, 1].
  double dense(int i, double th) const {
    const double th1 = 1.0 - th;
    return rc_[0][i] + th * (rc_[1][i] + th1 * (rc_[2][i] + th * (rc_[3][i] + th1 * rc_[4][i])));
  }
  /// The positions and velocities of the dense output (energies are not needed there).
  void dense_state(double th, State& out) const {
    for (int i = 0; i < 2 * n_; ++i) out[i] = dense(i, th);
  }

  /// Aux switching value of pair p in its phase (0 if it has none): kelvin-voigt's
  /// delta + (c/k) delta' (m), hertzdamp's 1 + xi_bar delta'/v0, jankowski's delta'.
  double aux_raw(int p, const State& y) const {
    const auto& el = cm_.elements[p];
    const double d = delta(p, y), dd = delta_dot(p, y);
    switch (el.law) {
      case ContactLaw::kKelvinVoigt: return d + el.damping_N_s_per_m / el.stiffness * dd;
      case ContactLaw::kHertzdamp:
      case ContactLaw::kHertzdampMd2006: return 1.0 + el.xi_bar * dd / v0_[p];
      case ContactLaw::kJankowski: return dd;
      default: return 0.0;
    }
  }
  bool has_aux(int p) const {
    if (phase_[p] == Phase::kOpen) return false;
    const auto& el = cm_.elements[p];
    return el.can_clip() || el.law == ContactLaw::kJankowski;
  }

  /// The active switching functions in the current branches.
  int active_fns(std::array<Fn, kMaxFns>& fns) const {
    int k = 0;
    for (int p = 0; p < np_; ++p) {
      fns[k++] = {FnKind::kPairDelta, p};
      if (has_aux(p)) fns[k++] = {FnKind::kPairAux, p};
    }
    for (int b = 0; b < static_cast<int>(links_.switches.size()); ++b) fns[k++] = {FnKind::kSoil, b};
    return k;
  }
  double phi(const Fn& f, const State& y) const {
    switch (f.kind) {
      case FnKind::kPairDelta: return phase_[f.index] == Phase::kOpen ? -delta(f.index, y) : delta(f.index, y);
      case FnKind::kPairAux: {
        const double r = aux_raw(f.index, y);
        const Phase ph = phase_[f.index];
        return (ph == Phase::kClipped || ph == Phase::kRestitution) ? -r : r;
      }
      case FnKind::kSoil: {  // the soil spring's branch: x >= 0, or -x >= 0 on the negative one
        const int dof = links_.switches[static_cast<std::size_t>(f.index)].form[0].a;
        return (soil_ >> f.index) & 1u ? -y[dof] : y[dof];
      }
    }
    return 0.0;
  }
  /// How far below 0 a switching function must go to count as crossed: 1e-13 m, m/s or
  /// (hertzdamp's factor) 1e-13.
  static double tol(const Fn&) { return 1e-13; }

  /// The earliest switch on the dense output of the step just taken, as theta in (0, 1],
  /// or none (returns false). `fn` gets which.
  bool locate(const State& y0, double& theta, Fn& which) {
    std::array<Fn, kMaxFns> fns;
    const int nf = active_fns(fns);
    constexpr int kSamples = 8;
    State ys;
    std::array<std::array<double, kSamples + 1>, kMaxFns> fv;
    std::array<double, kMaxFns> off;
    for (int j = 0; j < nf; ++j) {
      const double p0 = phi(fns[j], y0);
      off[j] = std::min(p0, 0.0);
      fv[j][0] = p0 - off[j];
    }
    for (int s = 1; s <= kSamples; ++s) {
      dense_state(static_cast<double>(s) / kSamples, ys);
      for (int j = 0; j < nf; ++j) fv[j][s] = phi(fns[j], ys) - off[j];
    }
    bool found = false;
    for (int j = 0; j < nf; ++j) {
      int hit = -1;
      for (int s = 1; s <= kSamples; ++s)
        if (fv[j][s] < -tol(fns[j])) {
          hit = s;
          break;
        }
      if (hit < 0) continue;
      const Fn fnj = fns[j];
      const double offj = off[j];
      auto f = [&](double th) {
        State q;
        dense_state(th, q);
        return phi(fnj, q) - offj;
      };
      // The last sample before the hit where f > 0.
      int lo = -1;
      for (int s = hit - 1; s >= 0; --s)
        if (fv[j][s] > 0.0) {
          lo = s;
          break;
        }
      double a = 0.0, fa = 0.0, b = static_cast<double>(hit) / kSamples, fb = fv[j][hit];
      if (lo >= 0) {
        a = static_cast<double>(lo) / kSamples, fa = fv[j][lo];
        b = static_cast<double>(lo + 1) / kSamples, fb = fv[j][lo + 1];
        if (fb == 0.0) {
          if (!found || b < theta) theta = b, which = fnj, found = true;
          continue;
        }
      } else {
        // f(0) = 0 and no positive sample: look for f > 0 closer to the start (the motion
        // first enters the valid side); without one the switch is at theta = 0.
        double t = b;
        bool pos = false;
        for (int it = 0; it < 60; ++it) {
          t *= 0.5;
          const double v = f(t);
          if (v > 0.0) {
            a = t, fa = v, pos = true;
            break;
          }
          if (v < 0.0) b = t, fb = v;
        }
        if (!pos) {
          if (!found || 0.0 < theta) theta = 0.0, which = fnj, found = true;
          continue;
        }
      }
      std::uintmax_t iters = 200;
      const auto r = boost::math::tools::toms748_solve(
          f, a, b, fa, fb, [](double x, double y) { return std::abs(y - x) <= 1e-15; }, iters);
      if (iters >= 200) throw NumericalError("a contact switch could not be located (TOMS 748 did not converge)", t_);
      if (!found || r.second < theta) theta = r.second, which = fnj, found = true;
    }
    return found;
  }

  void book_step(double h, const State& y0, const State& y1, ContactResult& out);
  void switch_branch(const Fn& f, ContactResult& out);
  void record(ContactResult& out);
  /// The initial state (and its history row), checked.
  void start(ContactResult& out, long nout);
  /// Steps to tb, each switch located and taken; h is carried from break to break.
  void advance_to(double tb, double T, double& h, long& same_time_events, ContactResult& out);
  /// The open episodes booked, the events in time order, the summary figures.
  void finish(ContactResult& out, double T);
  double kinetic(const State& y) const {
    double e = 0.0;
    for (int i = 0; i < n_; ++i) e += 0.5 * mass_[i] * y[n_ + i] * y[n_ + i];
    return e;
  }
  double strain(const State& y) const {
    double e = 0.0;
    for_each_link([&](const integrate::detail::Link& l) {
      if (l.k_N_per_m == 0.0) return;
      const double u = pair_u(l.a, l.b, y.data());
      e += 0.5 * l.k_N_per_m * u * u;
    });
    for (int p = 0; p < np_; ++p)
      if (phase_[p] != Phase::kOpen) e += contact_potential_J(cm_.elements[p], delta(p, y));
    return e;
  }
  Energy energy(const State& y) const {
    Energy e;
    e.initial_J = e0_;
    e.input_J = y[iE_in()];
    e.damping_J = y[iE_c()];
    for (int p = 0; p < np_; ++p) e.impact_dissipated_J += y[iE_d(p)];
    e.deck_impact_loss_J = deck_loss_;
    e.kinetic_J = kinetic(y);
    e.strain_J = strain(y);
    return e;
  }
  double deck_energy(const State& y) const {
    const int d = deck_;
    return 0.5 * mass_[d] * y[n_ + d] * y[n_ + d] + 0.5 * deck_k_ * y[d] * y[d];
  }
  void track_peak(double t, double x) {
    integrate::detail::DeckExtremes e(*run_);  // (the engine's)
    e.note(x, t);
    e.to(*run_);
  }
  void end_episode(int p, bool complete, ContactResult& out);

  const ContactModel& cm_;
  const model::Model& m_;
  motion::Excitation ag_;
  const motion::GroundMotion& motion_;
  ContactSettings s_;
  int n_ = 0, np_ = 0, N_ = 0, deck_ = 0;
  std::array<double, model::kMaxDof> mass_{};
  integrate::detail::Lowering links_;  ///< the springs and dashpots, lowered
  std::uint32_t soil_ = 0;             ///< their switch bits: set on a soil spring's x < 0 branch
  std::vector<integrate::detail::Link> active_;  ///< the links of the present branches (set_soil)
  double deck_k_ = 0.0;                          ///< the deck's ground stiffness in them
  std::array<Phase, kMaxPairs> phase_{};
  std::array<double, kMaxPairs> v0_{};
  std::array<int, kMaxPairs> open_episode_{};
  State atol_{}, y_{};
  std::array<State, 7> k_{};
  std::array<State, 5> rc_{};
  double t_ = 0.0, e0_ = 0.0, deck_loss_ = 0.0, max_residual_ = 0.0;
  integrate::RunResult* run_ = nullptr;
};

}  // namespace bridgepound::contact::detail
