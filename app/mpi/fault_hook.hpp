#pragma once
// Test-only faults of the sweep over MPI ranks (docs/cluster.md), behind one hook: with
// BRIDGEPOUND_TEST_MPI_KILL_AFTER=N in the environment, rank 1 kills itself with SIGKILL once
// rank 0 has journaled N of its rows, as a node that fails would die; with
// BRIDGEPOUND_TEST_MPI_HANG_AFTER=N its MPI thread stops there instead and never sends
// again, as a hung node or a dead one under srun would. Unset, the hook does nothing.

#include <cstddef>
#include <functional>

namespace bridgepound::cli::mpi {

class FaultHook {
 public:
  /// The faults the environment asks of this rank (only rank 1 takes any).
  static FaultHook from_environment(int rank);
  /// After a report that brought the rows sent to `sent`: whether the fault is due now.
  bool due(std::size_t sent, bool final) const;
  /// Dies or hangs, once rank 0 has journaled the rows sent: `request` says whether the
  /// report just sent asked for more cases, `asked` whether an earlier request is still
  /// unanswered, and `ask` sends a request (rank 0 journals a report's rows before it
  /// answers it, and answers in order, so once the answer to a request sent after these rows
  /// is here they are in the journal).
  [[noreturn]] void strike(std::size_t sent, bool request, const std::function<bool()>& asked,
                           const std::function<void()>& ask) const;

 private:
  long kill_after_ = -1;
  long hang_after_ = -1;
};

}  // namespace bridgepound::cli::mpi
