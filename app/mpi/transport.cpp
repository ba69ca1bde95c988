// The MPI transport of the sweep (app/mpi/transport.hpp).

#include "transport.hpp"

#include <mpi.h>
#include <sched.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "protocol.hpp"

namespace bridgepound::cli::mpi {

double silence_timeout_s() {
  static const double t = [] {
    const char* v = std::getenv("BRIDGEPOUND_MPI_SILENCE_TIMEOUT");
    const double s = v && *v ? std::strtod(v, nullptr) : 0.0;
    return s > 0.0 ? s : kSilenceTimeoutS;
  }();
  return t;
}

[[noreturn]] void abort_silent(int rank, const char* how, double seconds) {
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  std::fprintf(stderr,
               "bridgepound: error: MPI rank %d has %s for %.0f s (its node failed, or it hung): rank %d ends the "
               "job. The journal keeps every row rank 0 received: run the sweep again with --resume to finish it\n",
               rank, how, seconds, me);
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // MPI_Abort does not return
}

int cpus_available() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(fmt::format("MPI: {} failed (error {})", what, rc));
}

void send(const std::string& b, int to, int tag) {
  MPI_Request request;
  check(MPI_Isend(b.data(), static_cast<int>(b.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD, &request), "MPI_Isend");
  const auto t0 = std::chrono::steady_clock::now();
  for (int done = 0;;) {
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return;
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (waited > silence_timeout_s()) abort_silent(to, "taken no message", waited);
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
}

std::optional<std::string> try_receive(int from, int tag, int* source) {
  int flag = 0;
  MPI_Status st;
  check(MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
  if (!flag) return std::nullopt;
  int n = 0;
  check(MPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  std::string b(static_cast<std::size_t>(n), '\0');
  check(MPI_Recv(b.data(), n, MPI_BYTE, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  if (source) *source = st.MPI_SOURCE;
  return b;
}

std::string receive(int from, int tag) {
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    if (auto b = try_receive(from, tag)) return *b;
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (waited > silence_timeout_s()) abort_silent(from, "sent nothing", waited);
    std::this_thread::sleep_for(kPoll);
  }
}

}  // namespace bridgepound::cli::mpi
