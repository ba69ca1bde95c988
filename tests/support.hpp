#pragma once
// Shared helpers for the test suite: the example bridge in code, records, runs, fits, child
// processes.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <utility>
#include <string>
#include <vector>

#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/model/bridge_spec.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/motion/ground_motion.hpp"

namespace bptest {

namespace bp = bridgepound;

/// The bridge of examples/two-span-overcrossing.toml, built in code.
inline bp::model::BridgeSpec example_bridge() {
  bp::model::BridgeSpec b;
  b.file = "example";
  b.deck_mass_kg = 8.0e5;
  b.pier_stiffness_N_per_m = 4.93e7;
  b.pier_damping_ratio = 0.05;
  bp::model::AbutmentSpec a;
  a.gap_m = 0.025;
  a.stiffness_N_per_m = 1.5e8;
  a.tension_stiffness_N_per_m = 1.5e8;
  a.mass_kg = 2.0e5;
  a.restitution = 0.6;
  b.left = a;
  b.right = a;
  return b;
}

/// The example deck with gaps that never close (1 m): a linear oscillator on its pier.
inline bp::model::Model linear_oscillator(double zeta, double x0 = 0.0, double v0 = 0.0) {
  auto b = example_bridge();
  b.pier_damping_ratio = zeta;
  b.left.gap_m = b.right.gap_m = 1.0;
  b.initial_deck_displacement_m = x0;
  b.initial_deck_velocity_m_s = v0;
  return bp::model::build_model(b, bp::model::ModelKind::kGapSpring);
}

inline std::string shared_motion(const std::string& name) {
  return std::string(BRIDGEPOUND_SHARED_MOTIONS) + "/" + name;
}

/// The first 10 s of El Centro 1940 (I-ELC180) from ../shared, or nothing where that
/// folder is absent (tests that need it skip, saying so).
inline std::optional<bp::motion::GroundMotion> el_centro_10s() {
  const std::string path = shared_motion("elcentro-1940-ns-peer-i-elc180.at2");
  if (!std::filesystem::exists(path)) return std::nullopt;
  bp::motion::MotionRequest r;
  r.source = path;
  return bp::motion::prepare(bp::motion::read_motion(r), 1.0, 10.0);
}

/// The first 10 s of the built-in synthetic record.
inline bp::motion::GroundMotion synthetic_10s() {
  bp::motion::MotionRequest r;
  r.source = "builtin:synthetic";
  return bp::motion::prepare(bp::motion::read_motion(r), 1.0, 10.0);
}

/// El Centro where it is there, else the synthetic record: for checks that hold for any
/// earthquake record.
inline bp::motion::GroundMotion record_10s() {
  auto g = el_centro_10s();
  return g ? *g : synthetic_10s();
}

/// Declares `var`, the El Centro record, or skips the test with a visible message.
#define BP_EL_CENTRO_OR_SKIP(var)                                                              \
  const auto var##_opt = ::bptest::el_centro_10s();                                             \
  if (!var##_opt)                                                                               \
    GTEST_SKIP() << "El Centro record absent (" << ::bptest::shared_motion("") << "): skipped"; \
  const auto& var = *var##_opt

inline bp::integrate::RunResult run(const bp::model::Model& m, const bp::motion::GroundMotion& g,
                                    double dt, bool history = false, bool locate = true) {
  bp::integrate::SolverSettings s;
  s.dt_s = dt;
  s.record_history = history;
  s.locate_events = locate;
  return bp::integrate::simulate(m, g, s);
}

/// A built-in record, e.g. builtin("sine", {{"amplitude", 3}, {"frequency", 1.5}}).
inline bp::motion::GroundMotion builtin(const char* name,
                                        std::initializer_list<std::pair<const char*, double>> params) {
  std::ostringstream s;
  s.precision(17);
  s << name;
  char sep = '?';
  for (const auto& [k, v] : params) s << sep << k << '=' << v, sep = '&';
  return bp::motion::builtin_motion(s.str());
}

/// A record of constant ground acceleration (a step force -m a on each mass).
inline bp::motion::GroundMotion constant_record(double a_m_s2, double duration, double dt) {
  bp::motion::GroundMotion g;
  g.source = "constant";
  g.dt_s = dt;
  g.accel_m_s2.assign(static_cast<std::size_t>(std::llround(duration / dt)) + 1, a_m_s2);
  return g;
}

inline bp::motion::GroundMotion quiet(double duration, double dt) {
  return builtin("quiet", {{"duration", duration}, {"dt", dt}});
}

inline bp::motion::GroundMotion sine(double amplitude, double frequency, double duration, double dt) {
  return builtin("sine", {{"amplitude", amplitude}, {"frequency", frequency}, {"duration", duration}, {"dt", dt}});
}

/// Prints a measured figure beside the test's output, for docs/validation.md.
#define BP_MEASURED(...)                \
  do {                                  \
    std::printf("[ MEASURED ] ");       \
    std::printf(__VA_ARGS__);           \
    std::printf("\n");                  \
  } while (0)

/// `text` with the first occurrence of `from` replaced by `to` (which must be there).
inline std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "'" << from << "' is not in the document";
    return text;
  }
  return text.replace(pos, from.size(), to);
}

/// A file's bytes.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The command line as a child process in `dir`, its stdout to /dev/null and its stderr to
/// `err` (or /dev/null); returns its pid.
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& dir,
                   const std::filesystem::path& err = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!freopen("/dev/null", "w", stdout)) _exit(127);
    if (!freopen(err.empty() ? "/dev/null" : err.c_str(), "w", stderr)) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// A child's exit status, or minus the signal that ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

/// Lines of a file.
inline int lines(const std::filesystem::path& p) {
  const std::string s = slurp(p);
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

/// Least-squares slope of log(err) against log(dt).
inline double loglog_slope(const std::vector<double>& dt, const std::vector<double>& err) {
  const std::size_t n = dt.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = std::log(dt[i]), y = std::log(err[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace bptest
