#pragma once
// The wire format of `bridgepound sweep` over MPI ranks (docs/cluster.md): the messages
// between rank 0 and the others, their byte buffers, and a failure carried to rank 0 with
// its type and its exact message. No MPI here (the tests read and write it without).
//
// Messages (MPI_BYTE, sizes found with MPI_Probe):
//   kTagStart  0 -> r: u8 go, then the inputs' fingerprint (go = 0: rank 0 failed, stop)
//   kTagReport r -> 0: u8 final, u8 request, u32 threads, u64 rows, then per row u64 index,
//                      u64 length and its text; when final, the rank's error (see Failure).
//                      Sent at least every kHeartbeat (empty if need be): a rank silent for
//                      the silence timeout is taken for dead or hung, and rank 0 ends the job.
//   kTagChunk  0 -> r: u64 case indices to run next; none: every case is handed out

#include <chrono>
#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

namespace bridgepound::cli::mpi {

constexpr int kTagStart = 1, kTagReport = 2, kTagChunk = 3;
/// How often a waiting thread looks for a message: rank 0 for the others' reports (each asks
/// for more before it runs out, so this is seldom on the critical path), a rank for its reply.
constexpr auto kServePoll = std::chrono::microseconds(1000);
constexpr auto kPoll = std::chrono::microseconds(250);
/// A rank sends its finished rows at least this often (and at once with a request for more
/// or when it has kBatchRows): what a rank that dies can lose besides its cases in progress.
constexpr auto kRowsEvery = std::chrono::milliseconds(10);
constexpr std::size_t kBatchRows = 256;
/// A rank reports at least this often, with no rows if it has none, from the time it has
/// read the study until its final report (its MPI thread does; its analyses may take longer).
constexpr auto kHeartbeat = std::chrono::seconds(1);
/// Rank 0 ends the job (MPI_Abort) when a rank that has not sent its final report has sent
/// nothing for this long: a rank that died, under a launcher that does not end the job when a
/// rank dies (srun without --kill-on-bad-exit), or hung. BRIDGEPOUND_MPI_SILENCE_TIMEOUT
/// (seconds) sets it; it must exceed the time a rank takes to read the study.
constexpr double kSilenceTimeoutS = 60.0;

// ---- Byte buffers --------------------------------------------------------------------------

struct Writer {
  std::string bytes;
  template <class T>
  void put(T v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes += s;
  }
};

struct Reader {
  const std::string& bytes;
  std::size_t pos = 0;
  template <class T>
  T get() {
    if (pos + sizeof(T) > bytes.size()) throw std::runtime_error("MPI: a message from another rank is cut short");
    T v;
    std::memcpy(&v, bytes.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  std::string str() {
    const auto n = get<std::uint64_t>();
    if (pos + n > bytes.size()) throw std::runtime_error("MPI: a message from another rank is cut short");
    std::string s(bytes.data() + pos, n);
    pos += n;
    return s;
  }
};

// ---- A failure on some rank, carried to rank 0 with its type and its exact message --------

enum class Kind : std::uint8_t { kNone, kInput, kNumerical, kOther };

struct Failure {
  Kind kind = Kind::kNone;
  bool before_cases = false;  ///< while loading or preparing the study: before any case ran
  std::uint64_t index = 0;    ///< else the failing case of lowest index on that rank
  std::exception_ptr error;

  /// Which failure a one-process sweep would have reported: preparation first, then the case
  /// of lowest index (run_study rethrows that one whatever the number of jobs).
  bool before(const Failure& o) const {
    if (before_cases != o.before_cases) return before_cases;
    return index < o.index;
  }
};

void put_failure(Writer& w, const Failure& f);
Failure get_failure(Reader& r);
/// The failure of exception e, which arose before any case ran or in case `index`.
Failure failure_of(std::exception_ptr e, bool before_cases, std::uint64_t index);

}  // namespace bridgepound::cli::mpi
