#pragma once
// The MPI transport of the sweep (app/mpi/protocol.hpp): sends that never spin a core, receives
// that poll, and the silence timeout after which a rank is taken for dead or hung. Only the
// MPI build compiles this (it includes mpi.h).

#include <optional>
#include <string>

namespace bridgepound::cli::mpi {

void check(int rc, const char* what);
/// The seconds of silence after which rank 0 ends the job (BRIDGEPOUND_MPI_SILENCE_TIMEOUT, or 60).
double silence_timeout_s();
/// Ends the job because `rank` is silent (dead or hung): every rank, at once. Not an
/// exception: the analyses' threads cannot be stopped and the other ranks are waiting. The
/// journal keeps every row rank 0 received.
[[noreturn]] void abort_silent(int rank, const char* how, double seconds);
/// The cores this process may run on (its affinity mask: what mpirun's binding or Slurm's
/// --cpus-per-task gives it), at least 1.
int cpus_available();
/// Sends and waits until the message is away. Not MPI_Send: past the eager limit (4 KiB in
/// shared memory) it spins until the receiver takes the message, a core taken from the
/// analyses for as long as the receiver's poll.
void send(const std::string& b, int to, int tag);
/// Receives a message if one with `tag` from `from` is waiting (no wait otherwise).
std::optional<std::string> try_receive(int from, int tag, int* source = nullptr);
/// Waits for a message from `from`, which answers at once when it is alive (rank 0's start
/// and its answers to requests).
std::string receive(int from, int tag);

}  // namespace bridgepound::cli::mpi
