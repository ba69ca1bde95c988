// A sweep killed with SIGKILL part-way and resumed writes the same results.csv, byte for
// byte, as an uninterrupted run.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "support.hpp"

namespace {

namespace fs = std::filesystem;


using bptest::lines;
using bptest::spawn;
using bptest::wait_for;

TEST(SweepResume, KilledAndResumedEqualsUninterrupted) {
  const fs::path d = fs::temp_directory_path() / ("bridgepound-resume-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string bridge = std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-span-overcrossing.toml";
  {
    std::ofstream s(d / "study.toml");
    s << "bridge = \"" << bridge << "\"\nmodels = [1, 2]\nduration = 10.0\n[vary]\n"
      << "\"abutments.stiffness\" = { log = [1e7, 1e9], points = 40 }\n"
      << "\"abutments.restitution\" = { linear = [0.3, 0.9], points = 25 }\n";
  }
  const std::string cli = BRIDGEPOUND_CLI;
  ASSERT_EQ(wait_for(spawn({cli, "sweep", "study.toml", "--out", "whole", "--jobs", "2"}, d)), 0);

  const pid_t pid = spawn({cli, "sweep", "study.toml", "--out", "killed", "--jobs", "2"}, d);
  const fs::path journal = d / ".killed.sweep-journal";
  const auto t0 = std::chrono::steady_clock::now();
  while (!(fs::exists(journal) && lines(journal) > 200) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_for(pid), -SIGKILL);
  ASSERT_TRUE(fs::exists(journal));
  const int finished = lines(journal) - 2;  // (its header and one #pid line)
  EXPECT_LT(finished, 2000) << "the sweep finished before it was killed: make it longer";
  EXPECT_FALSE(fs::exists(d / "killed"));  // nothing half-written in place

  // Without --resume the journal is not silently ignored.
  EXPECT_EQ(wait_for(spawn({cli, "sweep", "study.toml", "--out", "killed", "--jobs", "2"}, d)), 2);
  ASSERT_EQ(wait_for(spawn({cli, "sweep", "study.toml", "--out", "killed", "--jobs", "1", "--resume"}, d)), 0);
  EXPECT_EQ(bptest::slurp(d / "killed" / "results.csv"), bptest::slurp(d / "whole" / "results.csv"));
  EXPECT_FALSE(fs::exists(journal));
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  std::printf("[ MEASURED ] sweep of 2000 cases killed after %d, resumed: results.csv identical\n", finished);
  fs::remove_all(d);
}

TEST(SweepResume, ARefusedResultsFolderLeavesNoJournal) {
  const fs::path d = fs::temp_directory_path() / ("bridgepound-refused-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "taken");
  {
    std::ofstream s(d / "study.toml");
    s << "bridge = \"" << BRIDGEPOUND_SOURCE_DIR << "/examples/two-span-overcrossing.toml\"\nmodels = [1]\n"
      << "duration = 1.0\n[vary]\n\"abutments.restitution\" = [0.4, 0.6]\n";
  }
  const std::string cli = BRIDGEPOUND_CLI;
  EXPECT_EQ(wait_for(spawn({cli, "sweep", "study.toml", "--out", "taken"}, d)), 2);  // the folder exists
  EXPECT_FALSE(fs::exists(d / ".taken.sweep-journal"));
  fs::remove(d / "taken");
  EXPECT_EQ(wait_for(spawn({cli, "sweep", "study.toml", "--out", "taken"}, d)), 0);  // not "use --resume"
  fs::remove_all(d);
}

}  // namespace
