// `mpirun -np N bridgepound sweep` (docs/cluster.md): 1 and 2 ranks write the results.csv of
// one process byte for byte; a rank killed part-way loses no finished case of the others and
// --resume completes the study; a rank that falls silent ends the job, named, instead of
// hanging it; errors are those of one process, reported once. Compiled only
// in the MPI build (tests/CMakeLists.txt); mpirun is BRIDGEPOUND_MPIEXEC, Open MPI's options
// go in by environment (root in CI, two ranks even on one core).

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "support.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kCli = BRIDGEPOUND_CLI;
const std::string kMpirun = BRIDGEPOUND_MPIEXEC;

struct Exit {
  int status = 0;  ///< exit code, or minus the signal
  std::string out, err;
};

/// Runs args in dir with extra environment, stdout and stderr to files; kills it after 120 s.
Exit run(const std::vector<std::string>& args, const fs::path& dir, const std::vector<std::string>& env = {}) {
  static int serial = 0;
  const fs::path out = dir / ("stdout-" + std::to_string(++serial)), err = dir / ("stderr-" + std::to_string(serial));
  std::fflush(nullptr);  // else the child's freopen writes this process's buffered output again
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
    // When a rank dies or fails, mpirun sends the others SIGTERM (which ends them: neither
    // bridgepound nor the MPI library catches it), then waits odls_base_sigkill_timeout (1 s)
    // before a SIGKILL for any left: no wait here, so the tests are short.
    setenv("OMPI_MCA_odls_base_sigkill_timeout", "0", 1);
    if (!freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(127);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(120)) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << "timed out after 120 s: " << args[0] << " " << (args.size() > 1 ? args[1] : "");
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status), bptest::slurp(out), bptest::slurp(err)};
}

std::vector<std::string> mpirun(int ranks, std::vector<std::string> args) {
  std::vector<std::string> a = {kMpirun, "-np", std::to_string(ranks), kCli};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

struct Folder {
  fs::path path;
  explicit Folder(const std::string& name)
      : path(fs::temp_directory_path() / ("bridgepound-mpi-" + name + "-" + std::to_string(getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() { fs::remove_all(path); }
};

void write_study(const fs::path& file, int stiffness_points, int restitution_points, const std::string& extra = "",
                 double duration_s = 5.0) {
  std::ofstream s(file);
  s << "bridge = \"" << BRIDGEPOUND_SOURCE_DIR << "/examples/two-span-overcrossing.toml\"\nmodels = [1, 2]\n"
    << "duration = " << duration_s << "\n[vary]\n"
    << "\"abutments.stiffness\" = { log = [1e7, 1e9], points = " << stiffness_points << " }\n"
    << "\"abutments.restitution\" = { linear = [0.3, 0.9], points = " << restitution_points << " }\n"
    << extra;
}

TEST(MpiSweep, OneAndTwoRanksWriteTheResultsOfOneProcessByteForByte) {
  Folder d("ranks");
  // 400 cases of about 2 ms each: long enough that rank 1 has started and takes cases
  // before rank 0 alone has finished them (cases of 50 us did not always leave it any).
  write_study(d.path / "study.toml", 20, 10, "[set]\n\"analysis.dt\" = 0.002\n", 20.0);
  ASSERT_EQ(run({kCli, "sweep", "study.toml", "--out", "one-process", "--jobs", "2"}, d.path).status, 0);
  const Exit one = run(mpirun(1, {"sweep", "study.toml", "--out", "rank1"}), d.path);
  ASSERT_EQ(one.status, 0) << one.err;
  const Exit two = run(mpirun(2, {"sweep", "study.toml", "--out", "ranks2"}), d.path);
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_NE(one.out.find("1 MPI rank(s)"), std::string::npos) << one.out;
  EXPECT_NE(two.out.find("2 MPI rank(s)"), std::string::npos) << two.out;
  EXPECT_EQ(two.out.find(" 0 rows from the other ranks"), std::string::npos) << "rank 1 ran nothing:\n" << two.out;
  const std::string expected = bptest::slurp(d.path / "one-process" / "results.csv");
  EXPECT_EQ(count(expected, "\n"), 401);
  EXPECT_EQ(bptest::slurp(d.path / "rank1" / "results.csv"), expected);
  EXPECT_EQ(bptest::slurp(d.path / "ranks2" / "results.csv"), expected);
  for (const auto& e : fs::directory_iterator(d.path)) {
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
    EXPECT_EQ(e.path().filename().string().find(".sweep-journal"), std::string::npos) << e.path();
  }
}

TEST(MpiSweep, SuiteAndSensitivityStudiesOverTwoRanksAreThoseOfOneProcess) {
  // An IDA over a suite (three records, four stripes) and a sensitivity study (its design's
  // 4,096 analyses), each over two ranks: every file of results the same bytes as from one
  // process.
  Folder d("suite");
  {
    std::ofstream s(d.path / "ida.toml");
    s << "bridge = \"" << BRIDGEPOUND_SOURCE_DIR << "/examples/two-span-overcrossing.toml\"\nmodels = [1, 2]\n"
      << "motions = [\"builtin:synthetic\", \"builtin:synthetic?seed=5\", \"builtin:synthetic?seed=9\"]\n"
      << "duration = 20.0\n[intensity]\nmeasure = \"sa\"\nvalue = { linear = [\"0.1 g\", \"1 g\"], points = 4 }\n"
      << "[vary]\n\"abutments.restitution\" = { linear = [0.3, 0.9], points = 10 }\n"
      << "[set]\n\"analysis.dt\" = 0.002\n";
  }
  write_study(d.path / "sens.toml", 2, 2, "", 10.0);
  ASSERT_EQ(run({kCli, "sweep", "ida.toml", "--out", "ida1", "--jobs", "2"}, d.path).status, 0);
  const Exit ida = run(mpirun(2, {"sweep", "ida.toml", "--out", "ida2"}), d.path);
  ASSERT_EQ(ida.status, 0) << ida.err;
  EXPECT_EQ(ida.out.find(" 0 rows from the other ranks"), std::string::npos) << ida.out;
  for (const char* f : {"results.csv", "statistics.csv"})
    EXPECT_EQ(bptest::slurp(d.path / "ida2" / f), bptest::slurp(d.path / "ida1" / f)) << f;
  const std::vector<std::string> sens = {"sensitivity", "sens.toml", "--samples", "512", "--model", "2"};
  auto with = [&](std::vector<std::string> a, const std::string& out) {
    a.push_back("--out"), a.push_back(out);
    return a;
  };
  auto one = with(sens, "sens1");
  one.insert(one.begin(), kCli);
  ASSERT_EQ(run(one, d.path).status, 0);
  const Exit two = run(mpirun(2, with(sens, "sens2")), d.path);
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_NE(two.out.find("2 MPI rank(s)"), std::string::npos) << two.out;
  for (const char* f : {"sensitivity.csv", "samples.csv"})
    EXPECT_EQ(bptest::slurp(d.path / "sens2" / f), bptest::slurp(d.path / "sens1" / f)) << f;
  EXPECT_EQ(count(bptest::slurp(d.path / "sens1" / "samples.csv"), "\n"), 1 + 512 * 4);
}

TEST(MpiSweep, ARankKilledPartWayLosesNoFinishedCaseAndResumeCompletes) {
  Folder d("killed");
  // 400 cases of about 2 ms each, so that rank 0 is still at work when mpirun ends it.
  write_study(d.path / "study.toml", 20, 10, "[set]\n\"analysis.dt\" = 0.002\n", 20.0);
  ASSERT_EQ(run({kCli, "sweep", "study.toml", "--out", "whole", "--jobs", "2"}, d.path).status, 0);
  // Rank 1 dies (SIGKILL, as a failed node) once rank 0 has answered a request sent after its
  // first 10 rows, so they are journaled (rank 0 journals before it answers); mpirun then
  // ends rank 0.
  const Exit killed = run(mpirun(2, {"sweep", "study.toml", "--out", "killed"}), d.path,
                          {"BRIDGEPOUND_TEST_MPI_KILL_AFTER=10"});
  EXPECT_NE(killed.status, 0);
  const fs::path journal = d.path / ".killed.sweep-journal";
  ASSERT_TRUE(fs::exists(journal));
  EXPECT_FALSE(fs::exists(d.path / "killed"));  // nothing half-written in place
  const int finished = count(bptest::slurp(journal), "\n") - 1;
  EXPECT_GE(finished, 10) << "the rows rank 1 sent before it died are in rank 0's journal";
  EXPECT_LT(finished, 400) << "the sweep finished before rank 0 was ended: make it longer";

  const Exit resumed = run(mpirun(2, {"sweep", "study.toml", "--out", "killed", "--resume"}), d.path);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("resuming study.toml: "), std::string::npos) << resumed.out;
  EXPECT_EQ(bptest::slurp(d.path / "killed" / "results.csv"), bptest::slurp(d.path / "whole" / "results.csv"));
  EXPECT_FALSE(fs::exists(journal));
  for (const auto& e : fs::directory_iterator(d.path))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  std::printf("[ MEASURED ] 2 ranks, rank 1 killed: %d of 400 cases journaled; resumed: results.csv identical\n",
              finished);
}

TEST(MpiSweep, ASilentRankEndsTheJobNamingItAndResumeCompletes) {
  Folder d("silent");
  // 400 cases of about 2 ms each, so that rank 1 has its 10 rows before the study is done.
  write_study(d.path / "study.toml", 20, 10, "[set]\n\"analysis.dt\" = 0.002\n", 20.0);
  // Rank 1's MPI thread stops after its first 10 rows are journaled, as a hung node would, or
  // a dead one under a launcher that does not end the job (srun without --kill-on-bad-exit):
  // rank 0 hears nothing from it for 3 s (60 s by default) and ends the job, saying which.
  const auto t0 = std::chrono::steady_clock::now();
  const Exit hung = run(mpirun(2, {"sweep", "study.toml", "--out", "hung"}), d.path,
                        {"BRIDGEPOUND_TEST_MPI_HANG_AFTER=10", "BRIDGEPOUND_MPI_SILENCE_TIMEOUT=3"});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(hung.status, 0);
  EXPECT_EQ(count(hung.err, "bridgepound: error: MPI rank 1 has sent nothing for 3 s"), 1) << hung.err;
  EXPECT_NE(hung.err.find("--resume"), std::string::npos) << hung.err;
  EXPECT_FALSE(fs::exists(d.path / "hung"));
  const fs::path journal = d.path / ".hung.sweep-journal";
  ASSERT_TRUE(fs::exists(journal));
  const int finished = count(bptest::slurp(journal), "\n") - 1;
  EXPECT_GE(finished, 10);
  // The journal is that of any sweep: one process finishes it.
  const Exit resumed = run({kCli, "sweep", "study.toml", "--out", "hung", "--resume", "--jobs", "2"}, d.path);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(count(bptest::slurp(d.path / "hung" / "results.csv"), "\n"), 401);
  EXPECT_FALSE(fs::exists(journal));
  std::printf("[ MEASURED ] 2 ranks, rank 1 silent: job ended after %.1f s, %d of 400 cases journaled\n", seconds,
              finished);
}

TEST(MpiSweep, ErrorsAreThoseOfOneProcessReportedOnce) {
  Folder d("errors");
  // Cases that fail while they run (durations longer than the record's 20 s), on whichever
  // rank: the one reported is the first in case order, as in one process.
  {
    std::ofstream s(d.path / "late.toml");
    s << "bridge = \"" << BRIDGEPOUND_SOURCE_DIR << "/examples/two-span-overcrossing.toml\"\nmodels = [1, 2]\n"
      << "[vary]\n\"motion.duration\" = [5.0, 500.0, 600.0]\n\"abutments.stiffness\" = { log = [1e7, 1e9], points = 100 }\n";
  }
  // A case that fails while the study is prepared, on every rank.
  write_study(d.path / "early.toml", 20, 2, "\"pier.stiffness\" = [4.93e7, -1.0]\n");
  for (const std::string study : {"late", "early"}) {
    const Exit one = run({kCli, "sweep", study + ".toml", "--out", "one-" + study}, d.path);
    const Exit two = run(mpirun(2, {"sweep", study + ".toml", "--out", "two-" + study}), d.path);
    EXPECT_EQ(one.status, 2) << one.err;
    EXPECT_EQ(two.status, 2) << two.err;
    const std::string message = one.err.substr(0, one.err.find('\n') + 1);
    if (study == "late") {
      EXPECT_NE(message.find("motion.duration = 500:"), std::string::npos) << message;
    }
    EXPECT_NE(message.find("bridgepound: error: " + study + ".toml: [vary] "), std::string::npos) << one.err;
    EXPECT_EQ(count(two.err, message), 1) << two.err;
    EXPECT_EQ(count(two.err, "bridgepound: "), 1) << two.err;
    EXPECT_TRUE(two.out.empty()) << two.out;
  }
  // Rank 0 refuses before the sweep begins (the journal of an interrupted sweep is there):
  // the other rank is released, nothing hangs.
  write_study(d.path / "study.toml", 5, 2);
  { std::ofstream(d.path / ".again.sweep-journal") << "# bridgepound sweep journal 1 0\n"; }
  const Exit refused = run(mpirun(2, {"sweep", "study.toml", "--out", "again"}), d.path);
  EXPECT_EQ(refused.status, 2);
  EXPECT_EQ(count(refused.err, "delete it to start again"), 1) << refused.err;
}

}  // namespace
