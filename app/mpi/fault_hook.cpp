// Test-only faults of the sweep over MPI ranks (app/mpi/fault_hook.hpp).

#include "fault_hook.hpp"

#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "protocol.hpp"
#include "transport.hpp"

namespace bridgepound::cli::mpi {

namespace {

long env_count(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : -1;
}

}  // namespace

FaultHook FaultHook::from_environment(int rank) {
  FaultHook h;
  if (rank != 1) return h;
  h.kill_after_ = env_count("BRIDGEPOUND_TEST_MPI_KILL_AFTER");
  h.hang_after_ = env_count("BRIDGEPOUND_TEST_MPI_HANG_AFTER");
  return h;
}

bool FaultHook::due(std::size_t sent, bool final) const {
  if (final) return false;
  return (kill_after_ >= 0 && sent >= static_cast<std::size_t>(kill_after_)) ||
         (hang_after_ >= 0 && sent >= static_cast<std::size_t>(hang_after_));
}

void FaultHook::strike(std::size_t sent, bool request, const std::function<bool()>& asked,
                       const std::function<void()>& ask) const {
  // (Not at once: MPI_Isend of a short message completes before rank 0 has it.)
  if (!request) {
    if (asked()) (void)receive(0, kTagChunk);  // the answer to a request sent before these rows
    ask();
  }
  (void)receive(0, kTagChunk);
  if (kill_after_ >= 0 && sent >= static_cast<std::size_t>(kill_after_)) raise(SIGKILL);
  while (true) std::this_thread::sleep_for(std::chrono::seconds(1));  // hung: mpirun's abort ends it
}

}  // namespace bridgepound::cli::mpi
