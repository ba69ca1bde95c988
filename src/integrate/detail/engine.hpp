#pragma once
/// The engine of one analysis (docs/theory.md §2-5): the model's elements lowered, a
/// linear system per contact state (built on first visit), the general step with event
/// location, the recurrence kernels that take the steps between events, the energy ledger
/// and the extremes. Its parts are defined by concept across src/integrate/:
///   assembly.cpp          the elements lowered, the state systems, time scales
///   general_step.cpp      the run's phases: start, kernel stretches, located steps, finish
///   detail/steps.hpp      the integrators' steps on one state's system
///   detail/switching.hpp  switching functions, their cubics, noise and tolerances (inline)
///   detail/ledger.hpp     the energy ledger and the extremes inside steps (inline)
///   recurrence_build.cpp  a state's step as a recurrence, its forms, its loads refreshed
///   kernels.cpp           the recurrence kernels' dispatch, one translation unit with
///                         detail/kernel_general.hpp, kernel_one_dof.hpp, kernel_lanes.hpp
///   shared_start.cpp      a first kernel run shared among analyses
///   elements/*.cpp        each element type's lowering and crossing rules

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/interrupt.hpp"
#include "bridgepound/integrate/simulate.hpp"
#include "elements.hpp"
#include "extremes.hpp"
#include "history.hpp"
#include "linear_algebra.hpp"
#include "recurrence.hpp"
#include "shared_start.hpp"
#include "state_system.hpp"
#include "steps.hpp"

namespace bridgepound::integrate {
struct DrivenPath;
}

namespace bridgepound::integrate::detail {

class Engine {
 public:
  Engine(const model::Model& m, const motion::GroundMotion& motion, const SolverSettings& s);

  RunResult run();
  /// The elements pushed through a deformation path of dof 0 (drive.cpp; integrate::drive).
  void drive(std::span<const double> path, DrivenPath& res);
  /// The shortest period and the shortest damping time over every contact state.
  std::pair<double, double> time_scales() const;
  /// The shortest period and damping time of one contact state.
  static std::pair<double, double> state_scales(const StateSystem& sys);
  /// With the step split into n sub-steps for the stiffest state: each state's kernel
  /// takes the most sub-steps at once (a divisor of n) its own time scales allow.
  void set_macro(int n);
  /// Sets the step (before run): every n-th step of dt is an output step.
  void set_step(double dt_s, int output_stride) {
    s_.dt_s = dt_s;
    s_.output_stride = output_stride;
    grid_[0].stride = grid_[1].stride = 0;  // the blocks are for the former step
  }

  // ---- what the elements' crossing and start rules use (elements/*.cpp) ---------------
  const model::Model& model() const { return m_; }
  const LoweredElement& element(int e) const { return low_.elements[static_cast<std::size_t>(e)]; }
  const SwitchDef& switch_def(int bit) const { return low_.switches[static_cast<std::size_t>(bit)]; }
  /// The system of contact state `mask`, assembled on first visit, its loads current with
  /// the moving offsets.
  StateSystem& system(std::uint32_t mask) {
    StateSystem& sys = systems_[mask];
    if (!sys.built) build_system(mask, sys);
    if (sys.offsets_version != offsets_version_) refresh_loads(mask, sys);
    return sys;
  }
  /// The events made so far to SolverSettings::event_sink, tallied, and out.events emptied
  /// (every kEventBlock of them, and at the end of the run).
  static constexpr std::size_t kEventBlock = 4096;
  void stream_events(RunResult& out) {
    out.streamed_events.add(out.events.data(), out.events.size());
    s_.event_sink->events(out.events.data(), out.events.size());
    out.events.clear();
  }
  double offset(int slot) const { return offsets_[static_cast<std::size_t>(slot)]; }
  /// Moves an offset (at an event): every state's loads are formed anew on their next visit.
  void set_offset(int slot, double value) {
    offsets_[static_cast<std::size_t>(slot)] = value;
    ++offsets_version_;
  }
  double mass(int i) const { return mass_(i); }
  int deck() const { return m_.deck; }
  /// An event's velocities where the rule has no pair of its own to report: the deck's; on
  /// a bridge of frames, the element's ends a and b (the ground's 0) as "deck" and "abut".
  /// And its label.
  template <class Element>
  void event_ends(Event& ev, const Element& e, int a, int b, const Kinematics& k) const {
    ev.element = e.label;
    if (m_.frames.empty()) {
      ev.deck_v_before_m_s = ev.deck_v_after_m_s = k.v(m_.deck);
      return;
    }
    ev.deck_v_before_m_s = ev.deck_v_after_m_s = k.v_at(a);
    ev.abut_v_before_m_s = ev.abut_v_after_m_s = k.v_at(b);
  }
  /// Counts an engagement of a labelled element (RunResult::engagements); false for one
  /// without a label, which its side's count takes.
  static bool engaged(int label, RunResult& out) {
    if (label < 0) return false;
    ++out.engagements[static_cast<std::size_t>(label)];
    return true;
  }
  Energy& energy() { return energy_; }
  int& impacts_this_step() { return impacts_this_step_; }
  /// Accelerations from equilibrium at (x, v, t) in state `mask`.
  void equilibrium(std::uint32_t mask, Kinematics& k, double t) const { equilibrium_with(mask, k, ag_(t)); }
  void equilibrium_with(std::uint32_t mask, Kinematics& k, double ag) const;
  Vec reduce(const StateSystem& sys, const Vec& x) const {
    Vec q(sys.r);
    for (int j = 0; j < sys.r; ++j) q(j) = x(sys.master[j]);
    return q;
  }
  void expand(const StateSystem& sys, const Vec& q, const Vec& qd, const Vec& qdd, Kinematics& k) const {
    k.x.resize(n_), k.v.resize(n_), k.a.resize(n_);
    for (int i = 0; i < n_; ++i) {
      k.x(i) = q(sys.group[i]) + sys.s0(i);
      k.v(i) = qd(sys.group[i]);
      k.a(i) = qdd(sys.group[i]);
    }
  }
  /// The force pressing stuck pair `constraint` of element `e` together (> 0), from the
  /// full residual of state `mask`.
  double contact_force(std::uint32_t mask, const Kinematics& k, double t, int e) const {
    return contact_force_with(mask, k, ag_(t), e);
  }
  double contact_force_with(std::uint32_t mask, const Kinematics& k, double ag, int e) const;
  double switch_value(std::uint32_t mask, int i, const Kinematics& k, double t) const;
  double kinetic(const Vec& v) const { return kinetic_of([&](int i) { return v(i); }); }
  /// The force below which a stuck pair parts, N.
  double force_tolerance() const { return force_tol_; }
  static constexpr double kPositionTol = 1e-13;  ///< m (m/s for a rate's switching function)
  static constexpr int kMaxEventsPerStep = 2000;
  /// Rebounds whose whole remaining chatter would last less than this become contact.
  static constexpr double kChatterTime = 1e-7;  ///< s

 private:
  bool bit(std::uint32_t mask, int i) const { return (mask >> i) & 1u; }
  const SwitchForm& form(std::uint32_t mask, int i) const {
    const SwitchDef& d = low_.switches[i];
    if (d.by_state.empty()) return d.form[bit(mask, i)];
    return d.by_state[(mask >> d.first_bit) & ((1u << d.bits) - 1u)];
  }
  /// The links of every element in state `mask`, in element order: f(link).
  template <class F>
  void for_each_link(std::uint32_t mask, F&& f) const {
    for (const auto& e : low_.elements)
      for (const Link& l : e.links[e.state(mask)]) f(l);
  }
  double link_offset(const Link& l) const {
    return l.offset_slot >= 0 ? l.offset_m + l.offset_scale * offsets_[static_cast<std::size_t>(l.offset_slot)]
                              : l.offset_m;
  }
  double form_g(const SwitchForm& f) const {
    return f.g_slot >= 0 ? f.g_m + f.g_scale * offsets_[static_cast<std::size_t>(f.g_slot)] : f.g_m;
  }
  /// The force of the links of state `mask` on dof 0, resisting its displacement (drive.cpp).
  double driven_force(std::uint32_t mask, const Kinematics& k) const;
  static double pair_u(int a, int b, const Vec& y) {
    return (a != kGround ? y(a) : 0.0) - (b != kGround ? y(b) : 0.0);
  }

  // ---- assembly (assembly.cpp) ---------------------------------------------------------
  void build_system(std::uint32_t mask, StateSystem& sys) const;
  /// The system's f and fr from the moving offsets as they are now.
  void refresh_loads(std::uint32_t mask, StateSystem& sys) const;
  void assemble_loads(std::uint32_t mask, StateSystem& sys) const;
  static void add_pair(Mat& A, int a, int b, double k) {
    if (a != kGround) A(a, a) += k;
    if (b != kGround) A(b, b) += k;
    if (a != kGround && b != kGround) A(a, b) -= k, A(b, a) -= k;
  }

  // ---- one step in one state (general_step.cpp) -----------------------------------------
  /// One step of length h from `k0` at t in state `mask`, by the chosen integrator.
  void step(std::uint32_t mask, const Kinematics& k0, double t, double h, Kinematics& k1, bool nominal);
  /// The reduced state z = (q, q', q''), r values each, in full coordinates.
  void expand_reduced(const StateSystem& sys, int r, const double* z, Kinematics& k) const {
    k.x.resize(n_), k.v.resize(n_), k.a.resize(n_);
    for (int i = 0; i < n_; ++i) {
      const int j = sys.group[i];
      k.x(i) = z[j] + sys.s0(i), k.v(i) = z[r + j], k.a(i) = z[2 * r + j];
    }
  }

  // ---- the run's phases (general_step.cpp) ----------------------------------------------
  std::uint32_t start_state(Kinematics& k, RunResult& out);
  /// Whole steps by the state's recurrence from step n while clear of every event.
  long kernel_stretch(std::uint32_t mask, Kinematics& k, double& t, long n, long nsteps, RunResult& out);
  /// Step n by the general path: a trial step, the first event in it located, stepped to
  /// and switched, until the step's end.
  void located_step(std::uint32_t& mask, Kinematics& k, double& t, long n, long nsteps, RunResult& out);
  /// Where in a step of h from k (trial: the step's end) switch i first crosses: its
  /// located point in (0, h], or -1 for none. probe holds the last probe step taken, to
  /// `probed` (-1: none).
  double locate_switch(std::uint32_t mask, int i, const Kinematics& k, const Kinematics& trial, double t, double h,
                       Kinematics& probe, double& probed);
  void finish(std::uint32_t mask, const Kinematics& k, RunResult& out);
  /// What every step end and event does: the state finite, the deck's peak, the ranges, the
  /// stored energies, the running maxima.
  void note_step_end(const Kinematics& k, double t, std::uint32_t mask, RunResult& out) {
    const double x = k.x(m_.deck);
    if (!std::isfinite(x) || !std::isfinite(k.v(m_.deck)))
      throw NumericalError("the deck's state is no longer finite", t);
    note_peak(x, t, out);
    if (track_all_) note_state(mask, k);
    energy_.kinetic_J = kinetic(k.v);
    energy_.strain_J = strain(mask, k.x);
    out.max_abs_input_J = std::max(out.max_abs_input_J, std::abs(energy_.input_J));
    max_residual_ = std::max(max_residual_, std::abs(energy_.residual_J()));
  }
  /// One history row of the state k at t; energy_ is current (note_step_end or the kernel's
  /// write-back has just set its kinetic and strain parts from k).
  void record(const Kinematics& k, double t, RunResult& out) {
    if (s_.history_sink) {
      s_.history_sink->row(t, k.x.data(), k.v.data(), deck_energy(k), energy_);
      return;
    }
    append_row(out.history, t, k.x.data(), k.v.data(), n_, deck_energy(k), energy_);
  }

  // ---- switching functions (detail/switching.hpp) -----------------------------------------
  /// A switching function linear in the displacements on the step's cubic interpolant from
  /// k0 to k1: g(s) = g[0] + g[1] s + g[2] s^2 + g[3] s^3 (a rate's: its quadratic, the
  /// acceleration linear on the step); false for a contact force. stretch: a
  /// compression-only damper's gap gives its stretch's cubic (the function itself is the
  /// lesser of that and the damper's force; equal to it without damping), for a first guess.
  bool switch_cubic(std::uint32_t mask, int i, const Kinematics& k0, const Kinematics& k1, double h, double g[4],
                    bool stretch = false) const;
  bool interior_dip(std::uint32_t mask, int i, const Kinematics& k0, const Kinematics& k1, double h,
                    double& at) const;
  /// The rounding of switch i's function on states k0 and k1 (0: none known).
  double switch_noise(std::uint32_t mask, int i, const Kinematics& k0, const Kinematics& k1) const;
  double tolerance(std::uint32_t mask, int i) const {
    return form(mask, i).shape == SwitchShape::kContactForce ? force_tol_ : kPositionTol;
  }
  /// A crossing: the element's rule, then the new state's system current.
  void apply_switch(std::uint32_t& mask, int i, Kinematics& k, double t, RunResult& out);

  // ---- the ledger and the extremes (detail/ledger.hpp) -------------------------------------
  void accumulate(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h);
  double strain(std::uint32_t mask, const Vec& x) const;
  /// Sum over the dofs of m_i v_i^2 / 2, v_i = v_of(i).
  template <class V>
  double kinetic_of(V&& v_of) const {
    double e = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double v = v_of(i);
      e += 0.5 * mass_(i) * v * v;
    }
    return e;
  }
  double deck_energy(const Kinematics& k) const {
    const int d = m_.deck;
    double e = 0.5 * mass_(d) * k.v(d) * k.v(d);
    for (const auto& g : m_.ground_springs)
      if (g.dof == d) e += 0.5 * g.stiffness_pos_N_per_m * k.x(d) * k.x(d);
    return e;
  }
  /// Power of the links' dashpots into damping_J, and into equivalent_damper_J.
  double dashpot_power(std::uint32_t mask, const Vec& v) const;
  double damper_power(std::uint32_t mask, const Vec& v) const;
  /// Sum over the links of c u'^2.
  static double power_of(const std::vector<Link>& links, const Vec& v);
  double input_power(const Vec& v, double ag) const {
    double s = 0.0;
    for (int i = 0; i < n_; ++i) s += mass_(i) * v(i);
    return -s * ag;
  }
  void interior_peak(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h,
                     RunResult& out);
  /// The exact trajectory's extreme of a dof's displacement inside a step in which its
  /// velocity changes sign, noted as note(x, t).
  template <class Note>
  void exact_interior_extreme(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h,
                              int dof, Note&& note);
  /// The same for a quantity of the state, of(y) of its x, v and a (linear in y: a pair's
  /// relative displacement); probe(s, x, v, a) gives them at s into the step where it can
  /// (true), else they are of() of the whole state's sub-step.
  template <class Of, class Note, class Probe = bool (*)(double, double&, double&, double&)>
  void exact_interior_extreme_of(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h,
                                 Of&& of, Note&& note, Probe&& probe = no_probe);
  static bool no_probe(double, double&, double&, double&) { return false; }
  /// SolverSettings::track_extremes: every dof's displacement and velocity and every
  /// tracked link's rate at a state (note_state), and inside a step from k0 to k1 in `mask`
  /// (note_interior; the deck's displacement is interior_peak's).
  void note_state(std::uint32_t mask, const Kinematics& k);
  void note_interior(std::uint32_t mask, const Kinematics& k0, const Kinematics& k1, double t, double h);
  void cubic_peak(double x0, double v0, double a0, double a1, double t, double h, RunResult& out) const;
  void note_peak(double x, double t, RunResult& out) const {
    DeckExtremes e(out);
    e.note(x, t);
    e.to(out);
  }

  // ---- the recurrence kernels (recurrence_build.cpp, kernels.cpp, detail/kernel_*.hpp) -------
  void build_recurrence(std::uint32_t mask, Recurrence& f, double h, bool nominal);
  /// Its parts: the step's columns (A, b0, b1, c, and the exact ledger's node velocities),
  /// the energy forms of the links, the switching functions' forms.
  void recurrence_steps(StateSystem& sys, Recurrence& f, double h, bool nominal);
  void recurrence_energy(std::uint32_t mask, const StateSystem& sys, Recurrence& f) const;
  void recurrence_switches(std::uint32_t mask, const StateSystem& sys, Recurrence& f) const;
  void build_lanes(Recurrence& f);
  /// A recurrence's loads (c, l, e0, g0, the exact nodes' constants) formed anew after an
  /// offset moved (Recurrence::loads_move).
  void refresh_recurrence_loads(std::uint32_t mask, Recurrence& f);
  /// Steps n.. by the state's recurrence (its macro step where it has one); returns the
  /// first step it did not take.
  long kernel_steps(std::uint32_t mask, Kinematics& k, double& t, long n, long n_end, RunResult& out);
  /// The kernel for the recurrence's shape (dofs, switches, integrator, lanes).
  long run_kernel(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k, double& t, long n, long n_end,
                  RunResult& out);
  template <int R, int S, bool E, bool Rate>
  long kernel_general(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k, double& t, long n, long n_end,
                      RunResult& out);
  template <int R, bool Exact, int Deck>
  long kernel_lanes(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k, double& t, long n, long n_end,
                    RunResult& out);
#if BRIDGEPOUND_AVX_LANES
  template <int R, bool Exact, int Deck>
  [[gnu::target("avx")]] long kernel_lanes_avx(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k,
                                               double& t, long n, long n_end, RunResult& out);
  template <int R, bool Exact, int Deck>
  [[gnu::target("avx512f,avx512vl")]] long kernel_lanes_avx512(const Recurrence& f, int m, std::uint32_t mask,
                                                               Kinematics& k, double& t, long n, long n_end,
                                                               RunResult& out);
#endif
  template <bool Exact, bool Combine, bool Damp, bool Track>
  long kernel_one_dof(const Recurrence& f, int m, std::uint32_t mask, Kinematics& k, double& t, long n, long n_end,
                      RunResult& out);
  /// A kernel run's extremes of each reduced dof's q and q' (and each tracked link's rate,
  /// by its Recurrence::gap_w) into the engine's, full dof by full dof: x_i = q + s0_i.
  void merge_kernel_ranges(std::uint32_t mask, const Range* q, const Range* v, const Range* gaps,
                           const Recurrence& f);
  /// A kernel run's velocity ranges to start from (track_extremes): reduced dof j's the
  /// narrowest of its full dofs' ranges so far, and each tracked gap's rate +-its largest
  /// so far; with rate_from_v (the one-dof kernel, whose gaps' rates are |w| times its
  /// velocity's extremes) the velocity's also within what leaves every gap's rate as it is.
  /// Merged back (merge_kernel_ranges) they change nothing; started so, the screens of
  /// Range::note_hermite skip the steps whose interpolant stays inside what is already
  /// known, where from empty ranges every step that sets a new local extreme reaches the
  /// root finding.
  void kernel_ranges_start(std::uint32_t mask, const Recurrence& f, int r, Range* v, Range* gaps,
                           bool rate_from_v) const;
  /// A kernel step from y to y1 into its ranges (track_extremes).
  template <int R>
  void kernel_track_step(std::uint32_t mask, const Recurrence& f, const double* y, const double* y1, double t,
                         double h, Range* q, Range* v, Range* gaps);
  /// A kernel's state z and energy sums back into k and energy_; for a history row also
  /// the kinetic and strain energy from k (on leaving the kernel the general step's
  /// note_step_end sets them before anything reads them).
  void kernel_write_back(std::uint32_t mask, int r, const double* z, double e_in, double e_dash, double e_damp,
                         double max_res, double max_in, Kinematics& k, RunResult& out, bool for_record) {
    energy_.input_J = e_in, energy_.damping_J = e_dash, energy_.equivalent_damper_J = e_damp;
    max_residual_ = max_res, out.max_abs_input_J = max_in;
    const StateSystem& sys = systems_[mask];
    expand_reduced(sys, r, z, k);
    if (for_record) {
      // From z, not from the values just stored in k.v: paired loads of those would wait
      // for the stores to retire (no store forwarding across two stores).
      energy_.kinetic_J = kinetic_of([&](int i) { return z[r + sys.group[i]]; });
      energy_.strain_J = strain(mask, k.x);
    }
  }
  /// The exact integrator's kernels: a step from z0 to z1 over [t, t + h] in which the
  /// deck's velocity changes sign (rare: twice a period) has its extreme found by root
  /// finding through the general path, the kernel's extremes handed over and back.
  void kernel_interior_peak(std::uint32_t mask, int r, const double* z0, const double* z1, double t, double h,
                            DeckExtremes& ext, RunResult& out);
  /// The record on the kernels' step grid: p[j] = ag_((n + j m) dt) for j < avail, so a
  /// kernel step reads one value instead of interpolating the record (the same values:
  /// Excitation::sample). From the caller's sampled record (SolverSettings::sampled_ag)
  /// where it is for this dt, else from one of the engine's two blocks (steps of dt, and
  /// macro steps), each filled with up to kGridBlock values at a time, as far as `last`.
  const double* grid_from(long n, long m, long last, long& avail) {
    core::check_stop();  // (at most every kSharedBlock steps: the kernels' only check)
    const auto& shared = s_.sampled_ag;
    if (m == 1 && s_.sampled_dt_s == s_.dt_s && n < static_cast<long>(shared.size())) {
      avail = std::min(static_cast<long>(shared.size()) - n, kSharedBlock);
      return shared.data() + n;
    }
    GridBlock& b = grid_[m == 1 ? 0 : 1];
    const long j = n - b.first;
    if (m != b.stride || j < 0 || j % m != 0 || j / m >= b.count) {
      b.first = n, b.stride = m, b.count = std::min(kGridBlock, std::max(1L, (last - n) / m + 1));
      ag_.sample(s_.dt_s, n, m, b.count, b.ag.data());
      avail = b.count;
      return b.ag.data();
    }
    avail = b.count - j / m;
    return b.ag.data() + j / m;
  }

  // ---- a first kernel run shared among analyses (shared_start.cpp) ---------------------------
  /// SolverSettings::shared_start where this analysis may use it from `mask`, the initial
  /// state: no history, and every gap open (no damper acts).
  SharedStart* shared_start(std::uint32_t mask) const;
  void start_key(std::uint32_t mask, const Kinematics& k, StartState& st) const;
  /// What the kernel run changed, into st (key set) and back.
  void capture(const Kinematics& k, double t, long n, const RunResult& out, StartState& st) const;
  void resume(const StartState& st, Kinematics& k, double& t, long& n, RunResult& out);

  static constexpr long kGridBlock = 1024;
  static constexpr long kSharedBlock = 65536;  ///< of the caller's sampled record at a time
  struct GridBlock {
    std::array<double, kGridBlock> ag;  ///< (not cleared: only the first `count` are read)
    long first = 0, stride = 0, count = 0;  ///< stride 0: empty
  };

  const model::Model& m_;
  motion::Excitation ag_;
  GridBlock grid_[2];
  SolverSettings s_;
  int n_;
  double duration_;
  Lowering low_;
  std::vector<double> offsets_;  ///< the moving offsets (Lowering::initial_offsets at t = 0)
  long offsets_version_ = 0;     ///< bumped at each move (StateSystem::offsets_version)
  StateTable systems_;
  Stepper stepper_;
  Vec mass_;
  double force_tol_ = 0.0;
  Energy energy_;
  double max_residual_ = 0.0;
  /// SolverSettings::track_extremes: each dof's displacement (the deck's aside: DeckExtremes)
  /// and velocity, and each tracked link's |u'| while it acts.
  bool track_all_ = false;
  std::vector<Range> x_range_, v_range_;
  std::vector<Range> pair_range_;  ///< model::Model::tracked_pairs' x_a - x_b
  std::vector<double> gap_rate_;
  int impacts_this_step_ = 0;
  std::vector<std::unique_ptr<Recurrence>> recurrences_;  ///< per contact state, built on first visit
  /// Where the step is sub-stepped for the stiffest state only: each state's kernel takes
  /// macro_[mask] sub-steps at once (a step that state's own time scales allow), with its
  /// recurrence for that length in macro_recurrences_.
  std::vector<int> macro_;
  std::vector<std::unique_ptr<Recurrence>> macro_recurrences_;
};

}  // namespace bridgepound::integrate::detail
