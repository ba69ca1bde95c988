#pragma once
// `bridgepound sweep` over MPI ranks (docs/cluster.md): `mpirun -np N bridgepound sweep
// STUDY.toml` splits the cases over the ranks and writes the same results.csv, byte for byte
// and in the same row order, as one process.
//
// Rank 0 coordinates and computes: it hands out chunks of case indices on request (guided:
// a share of what is left, shrinking towards one case per thread), journals every row as it
// arrives (the sweep journal, so --resume works as for one process) and writes results.csv.
// Every other rank runs its chunks on its cores with run_study and streams the rows back as
// they finish. A rank that dies loses only the cases it had not sent; --resume runs them.
// Every rank reports at least once a second; a rank silent for 60 s (dead under a launcher
// that does not end the job, or hung) makes rank 0 end the job with MPI_Abort, naming it.
//
// Only app/mpi/ includes mpi.h (coordinator.cpp, worker.cpp, transport.cpp: the wire format
// in protocol.hpp and the schedule in schedule.hpp need no MPI), and only the MPI build
// (BRIDGEPOUND_MPI, see CMakeLists.txt) compiles it; launched_by_mpi() and launched_with_others() need no MPI, so
// the plain build can refuse to run one whole sweep per rank.

#include <cstddef>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "bridgepound/study/study.hpp"

namespace bridgepound::cli::mpi {

namespace detail {
inline long env_long(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : -1;
}
}  // namespace detail

/// True when an MPI launcher started this process (mpirun or mpiexec of Open MPI or MPICH,
/// srun --mpi=pmi2|pmix): the environment variables they set.
inline bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMI_RANK", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

/// This process's rank by the launcher's environment (0 when none says).
inline long launcher_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK", "SLURM_PROCID"})
    if (const long r = detail::env_long(v); r >= 0) return r;
  return 0;
}

/// True when a launcher started this process together with others. Under `srun --mpi=pmix`
/// only PMIX_RANK is set (not the size), so Slurm's own count of the step's tasks is asked
/// too: SLURM_STEP_NUM_TASKS, 1 in a batch script itself (its step is one task), N in every
/// task of `srun -n N` with or without --mpi.
inline bool launched_with_others() {
  return detail::env_long("OMPI_COMM_WORLD_SIZE") > 1 || detail::env_long("PMI_SIZE") > 1 ||
         detail::env_long("SLURM_STEP_NUM_TASKS") > 1 || launcher_rank() > 0;
}

/// What the coordinator measured, for the sweep's summary and docs/cluster.md's cost model.
struct Stats {
  int ranks = 1;
  int threads_rank0 = 1;         ///< compute threads of rank 0 (each rank uses its own cores)
  std::size_t cases_run = 0;     ///< cases run in this sweep (not those a resume found done)
  std::size_t rows_from_workers = 0;
  std::size_t chunks = 0;        ///< chunks handed to the other ranks
  double gather_s = 0.0;         ///< rank 0's time receiving, journaling and answering them
};

/// The MPI library for the length of a sweep: MPI_Init_thread (MPI_THREAD_FUNNELED: only
/// the main thread calls MPI) in the constructor, MPI_Finalize in the destructor. Throws
/// std::runtime_error when MPI cannot give that thread level.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Rank 0: runs the study over every rank and returns results.csv's text, identical to
  /// run_study(s, local) in one process. `local` as for run_study: jobs (0: the cores this
  /// process may use), done (a resumed journal's rows, not run again), on_row (the journal:
  /// called for every new row, from any rank, on this process), progress (over all ranks).
  /// `fingerprint` identifies the inputs; a rank that reads other inputs is an error. Throws
  /// what run_study throws for the failing case of lowest index on whatever rank it ran.
  std::string coordinate(study::PreparedStudy& s, const study::Options& local, const std::string& fingerprint,
                         Stats& stats);

  /// Every other rank: waits for rank 0, then `load` (the study and its fingerprint) and
  /// runs the chunks it is given on `jobs` threads (0: the cores this process may use).
  /// Errors go to rank 0, which reports them; nothing is printed here.
  void work(const std::function<std::pair<std::unique_ptr<study::PreparedStudy>, std::string>()>& load, int jobs);

 private:
  int rank_ = 0;
  int size_ = 1;
  bool started_ = false;  ///< rank 0: the other ranks were told to start (else: to stop)
};

}  // namespace bridgepound::cli::mpi
