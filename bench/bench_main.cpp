// Google Benchmark suite: the stepping rate over a long run, whole analyses of every model with
// every integrator, a calibration and sweep throughput, on the example bridge.
//   ./build/bench/bridgepound_bench --benchmark_counters_tabular=true   (every benchmark, counters as columns)
// Uses the first 10 s of El Centro 1940 from ../shared where present, else the built-in
// synthetic record (the benchmark's label says which).

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/motion/ground_motion.hpp"
#include "bridgepound/study/sensitivity.hpp"
#include "bridgepound/study/study.hpp"

namespace {

namespace bp = bridgepound;

bp::model::BridgeSpec example_bridge() {
  bp::model::BridgeSpec b;
  b.deck_mass_kg = 8.0e5;
  b.pier_stiffness_N_per_m = 4.93e7;
  b.pier_damping_ratio = 0.05;
  bp::model::AbutmentSpec a;
  a.gap_m = 0.025;
  a.stiffness_N_per_m = a.tension_stiffness_N_per_m = 1.5e8;
  a.mass_kg = 2.0e5;
  a.restitution = 0.6;
  a.equivalent_damping_N_s_per_m = 3.4e6;
  b.left = b.right = a;
  b.analysis.dt_s = 0.005;
  return b;
}

/// El Centro 1940 from ../shared where present, else the built-in synthetic record, up to
/// duration_s (0: the whole record).
bp::motion::GroundMotion el_centro(double duration_s) {
  const std::string path = std::string(BRIDGEPOUND_SHARED_MOTIONS) + "/elcentro-1940-ns-peer-i-elc180.at2";
  bp::motion::MotionRequest r;
  r.source = std::filesystem::exists(path) ? path : "builtin:synthetic";
  return bp::motion::prepare(bp::motion::read_motion(r), 1.0, duration_s);
}

const bp::motion::GroundMotion& record() {
  static const bp::motion::GroundMotion g = el_centro(10.0);
  return g;
}

/// Analyses of one model without history, events located and the energy ledger kept;
/// reports steps/s and analyses/s.
void analyses(benchmark::State& state, bp::model::ModelKind kind, bp::model::IntegratorKind integrator,
              const bp::motion::GroundMotion& motion, double dt_s) {
  const auto m = bp::model::build_model(example_bridge(), kind);
  bp::integrate::SolverSettings s;
  s.integrator = integrator;
  s.dt_s = dt_s;
  s.record_history = false;
  long steps = 0;
  for (auto _ : state) {
    const auto r = bp::integrate::simulate(m, motion, s);
    benchmark::DoNotOptimize(r.deck_peak_abs_x_m);
    steps += r.steps;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["analyses_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(fmt::format("{}, {}, {} {:g} s, dt {:g}", bp::model::model_name(kind),
                             bp::model::integrator_name(integrator),
                             motion.source.rfind("builtin:", 0) == 0 ? "synthetic" : "El Centro",
                             motion.analysis_end_s(), dt_s));
}

void BM_Model1Analysis(benchmark::State& s) {
  analyses(s, bp::model::ModelKind::kGapSpring, bp::model::IntegratorKind::kWilsonTheta, record(), 0.005);
}
void BM_Model2Analysis(benchmark::State& s) {
  analyses(s, bp::model::ModelKind::kClassicalImpact, bp::model::IntegratorKind::kWilsonTheta, record(), 0.005);
}
void BM_Model3Analysis(benchmark::State& s) {
  analyses(s, bp::model::ModelKind::kEquivalentDamper, bp::model::IntegratorKind::kWilsonTheta, record(), 0.005);
}

/// Every model with every integrator, 10 s at dt = 0.005: range(0) = model 1..3,
/// range(1) = integrator (0 Wilson theta, 1 Newmark, 2 HHT, 3 exact).
void BM_ModelIntegrator(benchmark::State& s) {
  analyses(s, static_cast<bp::model::ModelKind>(s.range(0)), static_cast<bp::model::IntegratorKind>(s.range(1)),
           record(), 0.005);
}

/// The stepping rate over a long run: the whole El Centro record (40 s; or the synthetic
/// one) at dt = 0.0005, so that the per-analysis set-up and the events weigh little;
/// range(0) = model 1..3, range(1) = integrator (0 Wilson theta, 3 exact).
void BM_Steps(benchmark::State& s) {
  static const bp::motion::GroundMotion whole = el_centro(0.0);
  analyses(s, static_cast<bp::model::ModelKind>(s.range(0)), static_cast<bp::model::IntegratorKind>(s.range(1)),
           whole, 0.0005);
}
BENCHMARK(BM_Steps)->ArgsProduct({{1, 2, 3}, {0, 3}})->Unit(benchmark::kMillisecond);

/// One calibration of the example bridge on 10 s of El Centro at dt = 0.005, the scan on
/// range(0) threads with range(1) points (0: the default, 13; 49 was the default before
/// the scan refined its extrema).
void BM_Calibration(benchmark::State& state) {
  const auto b = example_bridge();
  bp::calibrate::Settings settings;
  settings.jobs = static_cast<int>(state.range(0));
  if (state.range(1) > 0) settings.scan_points = static_cast<int>(state.range(1));
  int runs = 0;
  for (auto _ : state) {
    const auto c = bp::calibrate::calibrate(b, record(), settings);
    benchmark::DoNotOptimize(c.c_eq_N_s_per_m);
    runs = c.model3_runs;
  }
  state.counters["model3_runs"] = runs;
  state.counters["scan_points"] = settings.scan_points;
  state.counters["calibrations_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_Model1Analysis)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Model2Analysis)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Model3Analysis)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Calibration)->ArgsProduct({{1, 2}, {0, 49}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ModelIntegrator)->ArgsProduct({{1, 2, 3}, {0, 1, 2, 3}})->Unit(benchmark::kMicrosecond);

/// A sweep of 200 model-2 analyses (10 s at dt = 0.005) on 1 and 2 threads.
void BM_Sweep(benchmark::State& state) {
  const std::string bridge = std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-span-overcrossing.toml";
  const auto study = bp::study::parse_study(
      "bridge = \"" + bridge + "\"\nmodels = [2]\nduration = 10.0\n[vary]\n"
      "\"abutments.stiffness\" = { log = [1e7, 1e9], points = 20 }\n"
      "\"abutments.restitution\" = { linear = [0.3, 0.9], points = 10 }\n[set]\n\"analysis.dt\" = 0.005\n",
      "bench-study.toml", ".");
  bp::study::Options o;
  o.jobs = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(bp::study::run_study(study, o).size());
  state.counters["analyses_per_s"] = benchmark::Counter(200.0 * static_cast<double>(state.iterations()),
                                                        benchmark::Counter::kIsRate);
  state.SetLabel(std::to_string(state.range(0)) + " thread(s)");
}
BENCHMARK(BM_Sweep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// A sensitivity study of 100,000 model-2 analyses (issue 24's target: under 30 s on two
/// cores): three factors (gap, backfill stiffness, restitution), N = 20,000, so N (k + 2) =
/// 100,000 analyses of 10 s of El Centro at dt = 0.005, built, run on 2 threads and reduced
/// to indices with 1,000 bootstrap resamples. One iteration (it takes seconds).
void BM_Sensitivity100k(benchmark::State& state) {
  const std::string bridge = std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-span-overcrossing.toml";
  const std::string path = std::string(BRIDGEPOUND_SHARED_MOTIONS) + "/elcentro-1940-ns-peer-i-elc180.at2";
  const std::string motion = std::filesystem::exists(path) ? path : "builtin:synthetic";
  const auto study = bp::study::parse_study(
      "bridge = \"" + bridge + "\"\nmodels = [2]\nmotions = [\"" + motion + "\"]\nduration = 10.0\n[vary]\n"
      "\"abutments.gap\" = { linear = [\"0.5 in\", \"3 in\"], points = 2 }\n"
      "\"abutments.stiffness\" = { log = [3e7, 6.5e8], points = 2 }\n"
      "\"abutments.restitution\" = { linear = [0.2, 1.0], points = 2 }\n[set]\n\"analysis.dt\" = 0.005\n",
      "bench-sensitivity.toml", ".");
  bp::study::SensitivityOptions o;
  o.samples = 20000;
  bp::study::Options run;
  run.jobs = 2;
  for (auto _ : state) {
    const auto d = bp::study::sensitivity_design(study, o);
    bp::study::PreparedStudy p(d.spec, run.jobs);
    const auto f = bp::study::design_outputs(d, o, bp::study::run_study(p, run));
    benchmark::DoNotOptimize(bp::study::sobol_indices(f, d.factors.size(), d.n, o.bootstrap).variance);
  }
  state.counters["analyses_per_s"] = benchmark::Counter(100000.0 * static_cast<double>(state.iterations()),
                                                        benchmark::Counter::kIsRate);
  state.SetLabel(motion == path ? "El Centro, 2 threads" : "builtin:synthetic (no ../shared), 2 threads");
}
BENCHMARK(BM_Sensitivity100k)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The event-dense run of issue 25: the example bridge under a 1.5 Hz sine at dt 0.005,
/// exact integrator, every extreme tracked (as `run` does), no history, 2000 s (400 000
/// steps); range(0) = model 1 or 2, range(1) = the sine's amplitude in m/s2 (3: a closing
/// every 67 steps for model 1, an impact every 6 for model 2; 0.1: no contact at all, the
/// same steps by the kernels alone). Reports steps/s and events/s; the time per event is
/// the difference of the two amplitudes' times over the events (docs/validation.md).
void BM_EventDense(benchmark::State& state) {
  const auto kind = static_cast<bp::model::ModelKind>(state.range(0));
  const auto m = bp::model::build_model(example_bridge(), kind);
  const double amplitude = state.range(1) == 0 ? 0.1 : static_cast<double>(state.range(1));
  bp::motion::MotionRequest req;
  req.source = fmt::format("builtin:sine?amplitude={}&frequency=1.5&duration=2000&dt=0.005", amplitude);
  const auto motion = bp::motion::prepare(bp::motion::read_motion(req), 1.0, 0.0);
  bp::integrate::SolverSettings s;
  s.dt_s = 0.005;
  s.record_history = false;
  s.track_extremes = true;
  long steps = 0, events = 0;
  for (auto _ : state) {
    const auto r = bp::integrate::simulate(m, motion, s);
    benchmark::DoNotOptimize(r.deck_peak_abs_x_m);
    steps += r.steps;
    events += static_cast<long>(r.events.size());
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["events_per_s"] = benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
  state.counters["events"] = static_cast<double>(events) / static_cast<double>(state.iterations());
  state.SetLabel(fmt::format("{}, sine {} m/s2", bp::model::model_name(kind), amplitude));
}
BENCHMARK(BM_EventDense)->ArgsProduct({{1, 2}, {0, 3}})->Unit(benchmark::kMillisecond);

/// history.csv's writer alone: the rows of a model-2 analysis with history (10 s at dt
/// 0.0005, 20 001 rows of 16 columns, El Centro's values), written again and again to a
/// file in the temporary folder; reports rows/s.
void BM_HistoryRows(benchmark::State& state) {
  const auto m = bp::model::build_model(example_bridge(), bp::model::ModelKind::kClassicalImpact);
  bp::integrate::SolverSettings s;
  s.dt_s = 0.0005;
  static const auto r = bp::integrate::simulate(m, record(), s);
  const auto& h = r.history;
  const auto file = std::filesystem::temp_directory_path() / "bridgepound-bench-history.csv";
  long rows = 0;
  for (auto _ : state) {
    bp::io::HistoryCsv csv(m, file);
    for (std::size_t i = 0; i < h.t_s.size(); ++i)
      csv.row(h.t_s[i], &h.x_m[i * h.dof], &h.v_m_s[i * h.dof], h.deck_energy_J[i], h.energy[i]);
    csv.close();
    rows += static_cast<long>(h.t_s.size());
  }
  std::filesystem::remove(file);
  state.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
  state.SetLabel(fmt::format("{} rows of {} columns", h.t_s.size(), 4 + 2 * (m.dof() - 1) + 8));
}
BENCHMARK(BM_HistoryRows)->Unit(benchmark::kMillisecond);

/// A model-1 analysis of 100 000 steps (10 s at dt 1e-4, Wilson) with its history streamed
/// to history.csv (range(0) = 1) or without history (0): the cost of a row whole (the
/// engine's energies for it, the sink's call, the writer).
void BM_RunHistory(benchmark::State& state) {
  const auto m = bp::model::build_model(example_bridge(), bp::model::ModelKind::kGapSpring);
  bp::integrate::SolverSettings s;
  s.integrator = bp::model::IntegratorKind::kWilsonTheta;
  s.dt_s = 1e-4;
  s.record_history = state.range(0) != 0;
  const auto file = std::filesystem::temp_directory_path() / "bridgepound-bench-run-history.csv";
  long rows = 0;
  for (auto _ : state) {
    std::unique_ptr<bp::io::HistoryCsv> csv;
    if (s.record_history) csv = std::make_unique<bp::io::HistoryCsv>(m, file);
    s.history_sink = csv.get();
    const auto r = bp::integrate::simulate(m, record(), s);
    benchmark::DoNotOptimize(r.deck_peak_abs_x_m);
    if (csv) csv->close();
    rows += r.steps + 1;
  }
  std::filesystem::remove(file);
  if (s.record_history)
    state.counters["rows_per_s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
  state.SetLabel(s.record_history ? "with history.csv" : "without history");
}
BENCHMARK(BM_RunHistory)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
