// Hostile inputs and events, as classes (docs/robustness.md): devices and pipes as inputs,
// counts past their limits, signals during a run and a sweep, journals edited or tied to
// changed records, two sweeps on one --out.

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/study/journal.hpp"
#include "support.hpp"

namespace {

namespace fs = std::filesystem;
using bptest::lines;
using bptest::slurp;
using bptest::spawn;
using bptest::wait_for;

const std::string kCli = BRIDGEPOUND_CLI;
const std::string kBridge = std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-span-overcrossing.toml";

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BRIDGEPOUND_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define BRIDGEPOUND_ASAN 1
#endif

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("bridgepound-hostile-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "-" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs the command line through /bin/sh in the folder, with a limit on its address space
  /// where no sanitizer reserves one of its own; returns the exit status and stderr.
  std::pair<int, std::string> sh(const std::string& args, double* seconds = nullptr) const {
#ifdef BRIDGEPOUND_ASAN
    const std::string limit;
#else
    const std::string limit = "ulimit -v 400000 && ";  // 400 MB of address space (100 MB more than a run maps)
#endif
    const std::string cmd = "cd '" + dir_.string() + "' && " + limit + "'" + kCli + "' " + args +
                            " >/dev/null 2>err.txt </dev/null";
    const auto t0 = std::chrono::steady_clock::now();
    const int raw = std::system(cmd.c_str());
    if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir_ / "err.txt")};
  }

  std::vector<std::string> staging_left() const {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().find(".partial-") != std::string::npos) found.push_back(e.path().string());
    return found;
  }

  void study(const std::string& name, int points) const {
    std::ofstream s(dir_ / name);
    s << "bridge = \"" << kBridge << "\"\nmodels = [1, 2]\nduration = 10.0\n[vary]\n"
      << "\"abutments.stiffness\" = { log = [1e7, 1e9], points = " << points << " }\n"
      << "\"abutments.restitution\" = { linear = [0.3, 0.9], points = 25 }\n";
  }

  fs::path dir_;
};

TEST_F(Hostile, DevicesAndPipesAsInputsAreRefusedAtOnce) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  std::ofstream(dir_ / "study.toml") << "bridge = \"/dev/zero\"\nmodels = [1]\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run /dev/zero --model 1", "the bridge file is not a regular file"},
      {"run /dev/urandom --model 1", "the bridge file is not a regular file"},
      {"run fifo --model 1", "the bridge file is not a regular file"},
      {"run '" + kBridge + "' --model 1 --motion /dev/zero", "the ground-motion record is not a regular file"},
      {"run '" + kBridge + "' --model 1 --motion fifo", "the ground-motion record is not a regular file"},
      {"sweep /dev/zero", "the study file is not a regular file"},
      {"sweep study.toml", "the study's bridge file is not a regular file"},
      {"export opensees '" + kBridge + "' --model 3 --calibration /dev/zero", "is not a regular file"},
      {"calibrate /dev/urandom", "the bridge file is not a regular file"}};
  for (const auto& [args, needle] : cases) {
    double seconds = 0.0;
    const auto [status, err] = sh(args, &seconds);
    EXPECT_EQ(status, 2) << args << ": " << err;
    EXPECT_NE(err.find(needle), std::string::npos) << args << ": " << err;
    EXPECT_LT(seconds, 2.0) << args;
  }
  EXPECT_TRUE(staging_left().empty());
}

TEST_F(Hostile, BinaryAndUtf16RecordsAreNamedNotPrinted) {
  std::ofstream(dir_ / "binary.at2", std::ios::binary) << std::string("PEER\0\x01\x02 garbage\n", 17);
  std::ofstream(dir_ / "utf16.at2", std::ios::binary) << std::string("\xFF\xFEP\0E\0E\0R\0", 10);
  for (const auto& [file, needle] : {std::pair<std::string, std::string>{"binary.at2", "not a text file: a NUL byte at offset 4"},
                                     {"utf16.at2", "is UTF-16 text"}}) {
    const auto [status, err] = sh("run '" + kBridge + "' --model 1 --motion " + file);
    EXPECT_EQ(status, 2) << err;
    EXPECT_NE(err.find(needle), std::string::npos) << err;
    EXPECT_EQ(err.find('\0'), std::string::npos) << "no raw bytes in the message";
  }
}

TEST_F(Hostile, CountsPastTheirLimitsNameTheOptionAndTheLimit) {
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"calibrate '" + kBridge + "' --scan-points 2000000000", "--scan-points", "3 to 10000"},
      {"run '" + kBridge + "' --model 1 --integrator wilson-theta --dt 1e-12 --duration 10", "analysis.dt",
       "at most 1e+09 steps"},
      {"run '" + kBridge + "' --model 1 --integrator wilson-theta --dt 100", "analysis.dt", "no longer than the analysis"},
      {"run '" + kBridge + "' --model 1 --integrator wilson-theta --dt 1e-7 --duration 10", "analysis.output_stride",
       "at most 2e+07 history rows"},
      {"sweep study.toml --jobs 100000", "--jobs", "1 to 1024"},
      {"run '" + kBridge + "' --model 1 --theta 1e300 --integrator wilson-theta", "analysis.theta", "<= 10"},
      {"run '" + kBridge + "' --model 1 --set deck.mass=1.7e308", "deck.mass", "at most 1e+12 kg"},
      {"contacts '" + kBridge + "' --stiffness-factors 1e300", "--stiffness-factors", "1e-6 to 1e6"}};
  std::ofstream(dir_ / "study.toml") << "bridge = \"" << kBridge << "\"\nmodels = [1]\n";
  for (const auto& [args, key, limit] : cases) {
    double seconds = 0.0;
    const auto [status, err] = sh(args, &seconds);
    EXPECT_EQ(status, 2) << args << ": " << err;
    EXPECT_NE(err.find("key '" + key + "'"), std::string::npos) << args << ": " << err;
    EXPECT_NE(err.find(limit), std::string::npos) << args << ": " << err;
    EXPECT_LT(seconds, 2.0) << args;
  }
}

TEST_F(Hostile, OutFoldersThatMeanNothingOrAnotherThing) {
  fs::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine" / "notes.txt") << "keep me\n";
  const std::string run = "run '" + kBridge + "' --model 1 --no-history ";
  for (const auto& [args, needle] : std::vector<std::pair<std::string, std::string>>{
           {run + "--out ''", "an empty --out names none"},
           {run + "--out . --force", "names an existing folder itself"},
           {run + "--out mine --force", "is not a folder of bridgepound's results"},
           {run + "--out " + std::string(250, 'x'), "at most 200 characters"}}) {
    const auto [status, err] = sh(args);
    EXPECT_EQ(status, 2) << args << ": " << err;
    EXPECT_NE(err.find(needle), std::string::npos) << args << ": " << err;
  }
  EXPECT_EQ(slurp(dir_ / "mine" / "notes.txt"), "keep me\n") << "an unrelated folder is never replaced";
  // A trailing slash is the same folder; a folder of results is replaced with --force.
  EXPECT_EQ(sh(run + "--out res/").first, 0);
  EXPECT_TRUE(fs::exists(dir_ / "res" / "summary.json"));
  EXPECT_EQ(sh(run + "--out res --force").first, 0);
  EXPECT_TRUE(staging_left().empty());
}

TEST_F(Hostile, ASignalDuringARunLeavesNothingBehindAndSaysSo) {
  for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
    const fs::path err = dir_ / "err.txt";
    // A long run with history: 5e6 steps of the exact integrator, history.csv growing.
    const pid_t pid = spawn({kCli, "run", kBridge, "--model", "2", "--motion", "builtin:sine?duration=1000&dt=0.0002",
                             "--duration", "1000", "--dt", "0.0002", "--out", "long"},
                            dir_, err);
    const auto t0 = std::chrono::steady_clock::now();
    while (staging_left().empty() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // (under way, writing history)
    ASSERT_EQ(kill(pid, sig), 0);
    EXPECT_EQ(wait_for(pid), 128 + sig);
    EXPECT_TRUE(staging_left().empty()) << staging_left().front();
    EXPECT_FALSE(fs::exists(dir_ / "long"));
    const std::string msg = slurp(err);
    EXPECT_NE(msg.find("bridgepound: interrupted by SIG"), std::string::npos) << msg;
    EXPECT_NE(msg.find("the unfinished results removed"), std::string::npos) << msg;
  }
}

TEST_F(Hostile, ASignalDuringASweepKeepsItsJournalAndResumeCompletesIt) {
  study("study.toml", 40);
  ASSERT_EQ(wait_for(spawn({kCli, "sweep", "study.toml", "--out", "whole", "--jobs", "2"}, dir_)), 0);
  const fs::path err = dir_ / "err.txt";
  const pid_t pid = spawn({kCli, "sweep", "study.toml", "--out", "cut", "--jobs", "2"}, dir_, err);
  const fs::path journal = dir_ / ".cut.sweep-journal";
  const auto t0 = std::chrono::steady_clock::now();
  while (!(fs::exists(journal) && lines(journal) > 200) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  EXPECT_EQ(wait_for(pid), 128 + SIGTERM);
  EXPECT_TRUE(staging_left().empty());
  ASSERT_TRUE(fs::exists(journal)) << "kept for --resume";
  EXPECT_NE(slurp(err).find("--resume` continues it"), std::string::npos) << slurp(err);
  ASSERT_EQ(wait_for(spawn({kCli, "sweep", "study.toml", "--out", "cut", "--resume"}, dir_)), 0);
  EXPECT_EQ(slurp(dir_ / "cut" / "results.csv"), slurp(dir_ / "whole" / "results.csv"));
}

TEST_F(Hostile, AJournalTiedToOtherRecordsOrEditedIsNotTrusted) {
  // A record of the sweep's own, changed between the kill and --resume: refused.
  {
    std::ofstream r(dir_ / "rec.txt");
    for (int i = 0; i < 1001; ++i) r << 0.01 * i << " " << 0.2 * std::sin(0.03 * i) << "\n";
  }
  std::ofstream(dir_ / "study.toml") << "bridge = \"" << kBridge << "\"\nmodels = [1, 2]\nmotions = [\"rec.txt\"]\n"
                                     << "duration = 10.0\n[vary]\n\"abutments.restitution\" = { linear = [0.3, 0.9], points = 400 }\n";
  ASSERT_EQ(wait_for(spawn({kCli, "sweep", "study.toml", "--out", "whole"}, dir_)), 0);
  const pid_t pid = spawn({kCli, "sweep", "study.toml", "--out", "cut", "--jobs", "1"}, dir_);
  const fs::path journal = dir_ / ".cut.sweep-journal";
  const auto t0 = std::chrono::steady_clock::now();
  while (!(fs::exists(journal) && lines(journal) > 50) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  wait_for(pid);
  const std::string saved = slurp(dir_ / "rec.txt");
  std::ofstream(dir_ / "rec.txt", std::ios::app) << "10.01 0.5\n";  // one more sample: another record
  const fs::path err = dir_ / "err.txt";
  EXPECT_EQ(wait_for(spawn({kCli, "sweep", "study.toml", "--out", "cut", "--resume"}, dir_, err)), 2);
  EXPECT_NE(slurp(err).find("was written for other inputs"), std::string::npos) << slurp(err);
  std::ofstream(dir_ / "rec.txt", std::ios::trunc) << saved;
  // An edited row (its value changed, its checksum not): run again, not copied.
  std::string text = slurp(journal);
  const auto at = text.find(",classical-impact,");
  ASSERT_NE(at, std::string::npos);
  text.replace(text.find(',', at + 18), 2, ",9");
  std::ofstream(journal, std::ios::trunc) << text;
  ASSERT_EQ(wait_for(spawn({kCli, "sweep", "study.toml", "--out", "cut", "--resume"}, dir_, err)), 0) << slurp(err);
  EXPECT_EQ(slurp(dir_ / "cut" / "results.csv"), slurp(dir_ / "whole" / "results.csv"));
}

TEST_F(Hostile, ASecondSweepOnTheSameOutIsRefusedAndTheFirstUnharmed) {
  study("study.toml", 40);
  ASSERT_EQ(wait_for(spawn({kCli, "sweep", "study.toml", "--out", "whole", "--jobs", "1"}, dir_)), 0);
  const pid_t first = spawn({kCli, "sweep", "study.toml", "--out", "shared", "--jobs", "1"}, dir_);
  const fs::path journal = dir_ / ".shared.sweep-journal";
  const auto t0 = std::chrono::steady_clock::now();
  while (!(fs::exists(journal) && lines(journal) > 20) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const fs::path err = dir_ / "err.txt";
  for (const bool resume : {false, true}) {
    std::vector<std::string> args = {kCli, "sweep", "study.toml", "--out", "shared"};
    if (resume) args.push_back("--resume");
    EXPECT_EQ(wait_for(spawn(args, dir_, err)), 2);
    EXPECT_NE(slurp(err).find("in use by another sweep (process " + std::to_string(first) + ")"), std::string::npos)
        << slurp(err);
  }
  ASSERT_EQ(wait_for(first), 0) << "the first sweep finishes";
  EXPECT_EQ(slurp(dir_ / "shared" / "results.csv"), slurp(dir_ / "whole" / "results.csv"));
  EXPECT_FALSE(fs::exists(journal));
}

}  // namespace

namespace {

int open_descriptors() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

}  // namespace

// Fuzzing finding J1: a journal refused while it was read (a NUL byte, another study's
// fingerprint) kept its descriptor open; 1024 resumes later nothing could be opened.
TEST(FuzzRegression, ARefusedJournalLeavesNoDescriptorOpen) {
  const fs::path p = fs::temp_directory_path() / ("bridgepound-journal-fd-" + std::to_string(::getpid()));
  const int before = open_descriptors();
  static constexpr char kNul[] = "# bridgepound sweep journal 2 0123456789abcdef\n0\t0\tx\0y\n";
  for (const std::string& text : {std::string(kNul, sizeof kNul - 1),
                                 std::string("# bridgepound sweep journal 2 another\n"), std::string("not a journal\n")}) {
    for (int i = 0; i < 50; ++i) {
      std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
      EXPECT_THROW(bridgepound::study::Journal(p, "0123456789abcdef", true), bridgepound::InputError);
    }
  }
  EXPECT_EQ(open_descriptors(), before);
  EXPECT_TRUE(fs::exists(p)) << "another's journal is never removed";
  fs::remove(p);
  // A journal made by a call that fails (nothing to resume) is not left behind.
  EXPECT_THROW(bridgepound::study::Journal(p, "0123456789abcdef", true), bridgepound::InputError);
  EXPECT_FALSE(fs::exists(p));
}
