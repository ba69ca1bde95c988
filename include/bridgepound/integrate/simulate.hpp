#pragma once
/// One analysis: a model stepped through a prepared ground motion.
///
/// Between events every model is linear with a constant offset force, one system per
/// contact state (docs/theory.md §2-3). The chosen integrator (the exact step by default in
/// a bridge file; Wilson theta, Newmark, HHT) advances a step; where an element's switching
/// function crosses zero inside it (a gap closing or opening, a soil spring changing branch,
/// an impact or the end of persistent contact, a cable going taut, a spring yielding) the
/// crossing is located on the step length (Newton and secant steps in a bracket), the step
/// is split there, the element's rule applied (Newton's impact law, a new branch) and the
/// integration restarted with accelerations from equilibrium. The engine: src/integrate/.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "bridgepound/model/model.hpp"
#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::integrate {

struct Energy;

/// Where output rows go when they are not kept in RunResult::history: called at every
/// output step (and the last) with the full state, so a long record's history can be
/// written to disk as it is made. A virtual call per output row, never per step.
class HistorySink {
 public:
  virtual ~HistorySink() = default;
  virtual void row(double t_s, const double* x_m, const double* v_m_s, double deck_energy_J, const Energy& energy) = 0;
};

struct Event;

/// Where events go when they are not kept in RunResult::events: called with blocks of
/// events in time order as the run makes them (and the rest at its end), so a long record's
/// events can be written to disk as they come. A virtual call per block, never per step.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void events(const Event* events, std::size_t count) = 0;
};

class SharedStart;

/// Instruction sets of the recurrence kernels' builds (SolverSettings::vector_isa).
enum class VectorIsa { kSse2, kAvx, kAvx512 };

/// How simulate() runs: run::solver_settings makes them from a bridge's AnalysisSpec; the
/// defaults here are those of the C++ API (the source study's Wilson theta at dt 0.01 s).
struct SolverSettings {
  model::IntegratorKind integrator = model::IntegratorKind::kWilsonTheta;
  double theta = model::kDefaultTheta;
  double gamma = model::kDefaultGamma;  ///< Newmark
  double beta = model::kDefaultBeta;    ///< Newmark
  double alpha = model::kDefaultAlpha;  ///< HHT
  double dt_s = 0.01;
  int output_stride = 1;        ///< history every n-th step (and the last)
  bool record_history = true;
  /// With record_history: the rows go here as they are made, and RunResult::history stays
  /// empty (memory independent of the record's length). Not owned.
  HistorySink* history_sink = nullptr;
  /// The events go here in blocks as they are made, and RunResult::events keeps none of
  /// them (RunResult::streamed_events counts what the summary needs). Not owned.
  EventSink* event_sink = nullptr;
  bool locate_events = true;    ///< false: switch at step ends only (for the proof that location matters)
  /// Split each step into equal sub-steps where dt exceeds kMaxStepOverPeriod of the
  /// shortest period or kMaxStepOverDampingTime of the shortest damping time m/c over
  /// every contact state; false: run as asked (the summary then flags a coarse step).
  bool auto_substep = true;
  /// false: every step by the general path, none by a contact state's recurrence (for the
  /// proof that the recurrence kernel changes results only at rounding level).
  bool recurrence_kernel = true;
  /// The newest instruction set model 2's lane kernel may use where the CPU has it: AVX-512
  /// (its 32 vector registers; still four-wide vectors), AVX, or only the baseline's SSE2.
  /// The results are the same to the last bit with each (for the test that shows it).
  VectorIsa vector_isa = VectorIsa::kAvx512;
  /// The record sampled on the step grid, a_g(k sampled_dt_s) for k = 0, 1, ...
  /// (sample_record), for the kernels to read instead of interpolating; used where
  /// sampled_dt_s is the engine's step. A study's analyses on one record and dt share one;
  /// it must outlive the analyses that read it.
  std::span<const double> sampled_ag;
  double sampled_dt_s = 0.0;
  /// Analyses that are the same until a gap first closes (SharedStart): their first run of
  /// the recurrence kernel made once. Not owned; outlives the analysis. Not with
  /// track_extremes.
  SharedStart* shared_start = nullptr;
  /// Keep RunResult's extremes of every dof and gap (what a summary reports: the abutments'
  /// displacements, the forces); false: the deck's only (sweeps and calibration scans, which
  /// report the deck, take the AVX lanes then).
  bool track_extremes = false;
};

/// The steps an analysis of duration_s takes at dt_s: ceil(duration / dt) less 1e-9 of a
/// step for rounding, at least 1; the last ends at duration_s (shorter where dt does not
/// divide it). The engine, the sampled record and the OpenSees export count alike.
long step_count(double duration_s, double dt_s);

/// The motion sampled on the step grid of dt_s over its whole length, for
/// SolverSettings::sampled_ag: the values the engine would interpolate itself.
std::vector<double> sample_record(const motion::GroundMotion& motion, double dt_s);

/// Sub-steps keep h <= T_min / 20 and h <= m/c of the stiffest state.
inline constexpr double kMaxStepOverPeriod = 0.05;
inline constexpr double kMaxStepOverDampingTime = 0.1;

enum class EventKind {
  kClose,         ///< a gap spring engages
  kOpen,          ///< a gap spring disengages
  kImpact,        ///< Newton's law applied (model 2)
  kContactBegin,  ///< deck and abutment move as one body from here (e = 0 or chatter)
  kContactEnd,    ///< the contact force reached zero: they part
  kTaut,          ///< a cable takes up its slack
  kSlack,         ///< a cable goes slack
  kYield,         ///< an elastic-plastic spring yields
  kUnload,        ///< ... and unloads elastically
};
const char* event_kind_name(EventKind kind);

/// One row of events.csv. Velocities are of the deck and of that side's abutment mass (a
/// bridge of frames, model::Model::frames: of the element's ends a and b, "deck" a).
struct Event {
  double t_s = 0.0;
  model::Side side = model::Side::kRight;
  EventKind kind = EventKind::kClose;
  double closing_speed_m_s = 0.0;
  double deck_v_before_m_s = 0.0;
  double abut_v_before_m_s = 0.0;
  double deck_v_after_m_s = 0.0;
  double abut_v_after_m_s = 0.0;
  double dissipated_J = 0.0;
  double deck_loss_J = 0.0;
  int element = -1;  ///< the element's label (model::Model::labels), or -1
};

/// Cumulative energies from t = 0 (physics.md, Energy).
struct Energy {
  double initial_J = 0.0;            ///< kinetic + strain energy of the initial state
  double input_J = 0.0;
  double kinetic_J = 0.0;
  double strain_J = 0.0;
  double damping_J = 0.0;            ///< pier and soil dashpots
  double impact_dissipated_J = 0.0;  ///< model 2
  double deck_impact_loss_J = 0.0;   ///< model 2, L2
  double equivalent_damper_J = 0.0;  ///< model 3, L3
  double plastic_J = 0.0;            ///< yielding springs' plastic work
  /// E_0 + E_in - (E_k + E_s + E_c + E_imp + E_eq + E_p)
  double residual_J() const;
};

/// History, one row per output step. x and v hold dof() values per row.
struct History {
  int dof = 0;
  std::vector<double> t_s;
  std::vector<double> x_m;
  std::vector<double> v_m_s;
  std::vector<double> deck_energy_J;
  std::vector<Energy> energy;
};

/// What the summaries say of a run's events, however they were kept (tally_events).
struct EventTally {
  long count = 0;
  long contact_begins = 0;             ///< persistent contacts (model 2)
  double max_deck_dv_m_s = 0.0;        ///< the largest |deck velocity change| of an impact or contact begin
  double max_impact_closing_m_s = 0.0; ///< the largest closing speed of an impact
  void add(const Event* events, std::size_t count);
};

struct RunResult {
  History history;
  std::vector<Event> events;
  EventTally streamed_events;       ///< of the events sent to SolverSettings::event_sink
  Energy energy;                    ///< final values
  double max_abs_input_J = 0.0;     ///< max over t of |E_in(t)|
  double balance_error_rel = 0.0;   ///< |residual| / max|E_in| (max over t)
  double deck_max_x_m = 0.0;
  double deck_min_x_m = 0.0;
  double deck_peak_abs_x_m = 0.0;
  double deck_peak_time_s = 0.0;
  double final_deck_energy_J = 0.0;
  /// The moving offsets at the end: each elastic-plastic spring's x_p (model.plastic_springs'
  /// order) and each gap's set s, the growth of its gap (model.gaps' order; 0 without a
  /// capacity).
  std::vector<double> plastic_offsets_m, gap_sets_m;
  int closures_left = 0;
  int closures_right = 0;
  /// Per label (model::Model::labels): how often that element engaged, a gap closing, a
  /// pair colliding, a cable going taut or a spring yielding (the labelled elements count
  /// here only, not in closures_* and impacts_*).
  std::vector<int> engagements;
  /// ... and its plastic work, J (a yielding element's, F |d offset| summed; 0 for others).
  std::vector<double> plastic_work_J;
  int impacts_left = 0;
  int impacts_right = 0;
  long steps = 0;                   ///< steps of the requested dt
  long substeps = 0;                ///< extra steps from splitting at events
  double duration_s = 0.0;
  double shortest_period_s = 0.0;   ///< over every contact state
  double shortest_damping_time_s = 0.0;  ///< 1 / largest eigenvalue of M^-1 C, every state
  int substeps_per_step = 1;        ///< equal sub-steps each step of dt was split into
  /// Of the engine's (sub-)steps, those a contact state's recurrence kernel took, and of
  /// these the ones its AVX lanes took (model 2 between impacts, on a CPU with AVX).
  long kernel_steps = 0;
  long wide_kernel_steps = 0;
  /// With SolverSettings::track_extremes, per dof (model.masses' order): the extremes of its
  /// displacement and velocity over the run, at step ends, events and inside the steps (the
  /// displacement as the deck's; the velocity at the stationary points of its step's cubic
  /// Hermite interpolant, within about (omega h)^4 / 384 of the exact trajectory's). The
  /// deck's displacement extremes are deck_max_x_m and deck_min_x_m. Empty otherwise.
  std::vector<double> x_max_m, x_min_m, v_max_m_s, v_min_m_s;
  /// ... and per gap (model.gaps): the largest |u'| while it is engaged, its damper's force
  /// being c times that (0 if it never engaged).
  std::vector<double> gap_rate_max_m_s;
  /// ... and per model::Model::tracked_pairs: the extremes of x_a - x_b (a hinge's closure
  /// and opening), at step ends, events and inside steps as the dofs' displacements.
  std::vector<double> pair_max_m, pair_min_m;
};

/// The tally of every event of a run: those streamed and those kept.
EventTally tally_events(const RunResult& r);

/// Where analyses' first run of the recurrence kernel ended, for others that would make
/// the same run: analyses of models that differ only in their gaps' dampers (which act only
/// once a gap closes; a calibration's model-3 runs), on one prepared record with the same
/// settings, no history, every gap open at the start. The caller vouches for that; the step
/// (a sub-stepped analysis has its own), the integrator and the initial state are checked.
/// The first analysis on each step keeps its state where its kernel stopped, the others
/// take it from there: the same numbers as making that stretch themselves. Thread-safe.
class SharedStart {
 public:
  SharedStart();
  ~SharedStart();
  SharedStart(const SharedStart&) = delete;
  SharedStart& operator=(const SharedStart&) = delete;
  /// How many analyses started from a kept state.
  long reused() const;
  /// The kept states (the engine's: src/integrate/detail/shared_start.hpp).
  struct Kept;
  Kept& kept() { return *kept_; }

 private:
  std::unique_ptr<Kept> kept_;
};

/// What simulate() refuses before it starts, as InputError naming analysis.dt or
/// analysis.output_stride (the caller adds the file and line): a step that is not > 0, is
/// longer than the analysis, or (exact integrator) does not divide the record's dt; more than
/// limits::kSteps steps; with history, more than limits::kHistoryRows rows.
void check_run(const motion::GroundMotion& motion, const SolverSettings& settings);

/// Runs the analysis from t = 0 to the end of `motion` (already scaled and truncated).
/// Throws NumericalError (with the time) for a non-finite state or an event that cannot
/// be located, InputError for what check_run refuses, for an initial state that violates
/// a contact constraint and (as substeps_needed) for a step that would need more than a
/// million sub-steps, core::Interrupted where a stop is requested (core/interrupt.hpp).
RunResult simulate(const model::Model& model, const motion::GroundMotion& motion,
                   const SolverSettings& settings);

/// Shortest natural period over every contact state of the model, s.
double shortest_period(const model::Model& model);

/// How many equal sub-steps a step of dt_s needs (1 if none); InputError (key analysis.dt)
/// where it would be more than a million: the model's masses are far too light for its
/// springs, or its dashpots far too strong.
int substeps_needed(const model::Model& model, double dt_s);

}  // namespace bridgepound::integrate
