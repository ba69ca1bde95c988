// How the command line tells that a launcher started it beside other tasks (app/mpi_sweep.hpp):
// the build without MPI refuses to run one whole sweep per task, so every launcher's way of
// saying so must be seen, srun --mpi=pmix's included (it sets PMIX_RANK but no size).
// Header-only, no MPI: compiled in both builds.

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <optional>
#include <string>

#include "../app/mpi_sweep.hpp"

namespace {

namespace mpi = bridgepound::cli::mpi;

const char* const kVars[] = {"OMPI_COMM_WORLD_SIZE", "OMPI_COMM_WORLD_RANK", "PMI_SIZE", "PMI_RANK",
                             "PMIX_RANK",            "SLURM_STEP_NUM_TASKS", "SLURM_PROCID"};

/// Clears the launchers' variables for the test and puts them back after.
struct CleanEnvironment {
  std::map<std::string, std::optional<std::string>> saved;
  CleanEnvironment() {
    for (const char* v : kVars) {
      const char* now = std::getenv(v);
      saved[v] = now ? std::optional<std::string>(now) : std::nullopt;
      unsetenv(v);
    }
  }
  ~CleanEnvironment() {
    for (const auto& [k, v] : saved)
      if (v) setenv(k.c_str(), v->c_str(), 1);
      else unsetenv(k.c_str());
  }
};

TEST(MpiLaunch, EveryLauncherThatStartsSeveralTasksIsSeen) {
  CleanEnvironment clean;
  EXPECT_FALSE(mpi::launched_by_mpi());
  EXPECT_FALSE(mpi::launched_with_others());
  EXPECT_EQ(mpi::launcher_rank(), 0);

  // A Slurm batch script itself: one task in its step.
  setenv("SLURM_STEP_NUM_TASKS", "1", 1);
  setenv("SLURM_PROCID", "0", 1);
  EXPECT_FALSE(mpi::launched_with_others());

  // srun -n 4 --mpi=pmix, task 0: only PMIX_RANK = 0 from PMIx, the task count from Slurm.
  setenv("SLURM_STEP_NUM_TASKS", "4", 1);
  setenv("PMIX_RANK", "0", 1);
  EXPECT_TRUE(mpi::launched_by_mpi());
  EXPECT_TRUE(mpi::launched_with_others());
  EXPECT_EQ(mpi::launcher_rank(), 0);

  // srun -n 4 without --mpi, task 2: no MPI variables at all, still one of several; it is
  // not rank 0, so it stays silent and rank 0 says why.
  unsetenv("PMIX_RANK");
  setenv("SLURM_PROCID", "2", 1);
  EXPECT_FALSE(mpi::launched_by_mpi());
  EXPECT_TRUE(mpi::launched_with_others());
  EXPECT_EQ(mpi::launcher_rank(), 2);
  unsetenv("SLURM_STEP_NUM_TASKS");
  unsetenv("SLURM_PROCID");

  // mpirun -np 2 of Open MPI, and mpiexec of MPICH (Hydra: PMI_SIZE, PMI_RANK).
  setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  EXPECT_TRUE(mpi::launched_with_others());
  unsetenv("OMPI_COMM_WORLD_SIZE");
  setenv("PMI_SIZE", "2", 1);
  setenv("PMI_RANK", "1", 1);
  EXPECT_TRUE(mpi::launched_with_others());
  EXPECT_EQ(mpi::launcher_rank(), 1);
  // ... and under mpirun -np 1 it is alone.
  setenv("PMI_SIZE", "1", 1);
  setenv("PMI_RANK", "0", 1);
  EXPECT_TRUE(mpi::launched_by_mpi());
  EXPECT_FALSE(mpi::launched_with_others());
}

}  // namespace
