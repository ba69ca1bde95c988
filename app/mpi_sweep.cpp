// `bridgepound sweep` over MPI ranks: the protocol between rank 0 and the others
// (app/mpi_sweep.hpp says what each side does; docs/cluster.md how to run it).
//
// Messages (MPI_BYTE, sizes found with MPI_Probe):
//   kTagStart  0 -> r: u8 go, then the inputs' fingerprint (go = 0: rank 0 failed, stop)
//   kTagReport r -> 0: u8 final, u8 request, u32 threads, u64 rows, then per row u64 index,
//                      u64 length and its text; when final, the rank's error (see Failure).
//                      Sent at least every kHeartbeat (empty if need be): a rank silent for
//                      the silence timeout is taken for dead or hung, and rank 0 ends the job.
//   kTagChunk  0 -> r: u64 case indices to run next; none: every case is handed out
// No call blocks in MPI: waits poll (MPI_Iprobe) with short sleeps, so a waiting thread does
// not take a core from the analyses.

#include "mpi_sweep.hpp"

#include <mpi.h>
#include <sched.h>
#include <signal.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bridgepound/core/error.hpp"

namespace bridgepound::cli::mpi {

namespace {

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

double silence_timeout_s() {
  static const double t = [] {
    const char* v = std::getenv("BRIDGEPOUND_MPI_SILENCE_TIMEOUT");
    const double s = v && *v ? std::strtod(v, nullptr) : 0.0;
    return s > 0.0 ? s : kSilenceTimeoutS;
  }();
  return t;
}

/// Ends the job because `rank` is silent (dead or hung): every rank, at once. Not an
/// exception: the analyses' threads cannot be stopped and the other ranks are waiting. The
/// journal keeps every row rank 0 received.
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

/// The cores this process may run on (its affinity mask: what mpirun's binding or Slurm's
/// --cpus-per-task gives it), at least 1.
int cpus_available() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(fmt::format("MPI: {} failed (error {})", what, rc));
}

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

/// Sends and waits until the message is away. Not MPI_Send: past the eager limit (4 KiB in
/// shared memory) it spins until the receiver takes the message, a core taken from the
/// analyses for as long as the receiver's poll.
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

/// Receives a message if one with `tag` from `from` is waiting (no wait otherwise).
std::optional<std::string> try_receive(int from, int tag, int* source = nullptr) {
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

/// Waits for a message from `from`, which answers at once when it is alive (rank 0's start
/// and its answers to requests).
std::string receive(int from, int tag) {
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    if (auto b = try_receive(from, tag)) return *b;
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (waited > silence_timeout_s()) abort_silent(from, "sent nothing", waited);
    std::this_thread::sleep_for(kPoll);
  }
}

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

/// NumericalError appends " (at t = T s)" to its message; the message without it.
std::string numerical_base(const NumericalError& e) {
  const std::string what = e.what(), tail = " (at t = " + std::to_string(e.time_s()) + " s)";
  return what.size() >= tail.size() && what.compare(what.size() - tail.size(), tail.size(), tail) == 0
             ? what.substr(0, what.size() - tail.size())
             : what;
}

void put_failure(Writer& w, const Failure& f) {
  w.put<std::uint8_t>(static_cast<std::uint8_t>(f.kind));
  if (f.kind == Kind::kNone) return;
  w.put<std::uint8_t>(f.before_cases);
  w.put<std::uint64_t>(f.index);
  try {
    std::rethrow_exception(f.error);
  } catch (const InputError& e) {
    const auto& i = e.info();
    w.put(i.file), w.put<std::int64_t>(i.line), w.put(i.key), w.put(i.value), w.put(i.expected);
  } catch (const NumericalError& e) {
    w.put(numerical_base(e)), w.put<double>(e.time_s());
  } catch (const std::exception& e) {
    w.put(std::string(e.what()));
  } catch (...) {
    w.put(std::string("an unknown exception"));
  }
}

Failure get_failure(Reader& r) {
  Failure f;
  f.kind = static_cast<Kind>(r.get<std::uint8_t>());
  if (f.kind == Kind::kNone) return f;
  f.before_cases = r.get<std::uint8_t>() != 0;
  f.index = r.get<std::uint64_t>();
  if (f.kind == Kind::kInput) {
    InputErrorInfo i;
    i.file = r.str(), i.line = static_cast<long>(r.get<std::int64_t>()), i.key = r.str(), i.value = r.str(),
    i.expected = r.str();
    f.error = std::make_exception_ptr(InputError(std::move(i)));
  } else if (f.kind == Kind::kNumerical) {
    const std::string what = r.str();
    f.error = std::make_exception_ptr(NumericalError(what, r.get<double>()));
  } else {
    f.error = std::make_exception_ptr(std::runtime_error(r.str()));
  }
  return f;
}

Failure failure_of(std::exception_ptr e, bool before_cases, std::uint64_t index) {
  Failure f;
  f.error = e;
  f.before_cases = before_cases;
  f.index = index;
  try {
    std::rethrow_exception(e);
  } catch (const InputError&) {
    f.kind = Kind::kInput;
  } catch (const NumericalError&) {
    f.kind = Kind::kNumerical;
  } catch (...) {
    f.kind = Kind::kOther;
  }
  return f;
}

/// Test-only faults (docs/cluster.md): with BRIDGEPOUND_TEST_MPI_KILL_AFTER=N in the
/// environment, rank 1 kills itself with SIGKILL once rank 0 has journaled N of its rows, as a
/// node that fails would die; with BRIDGEPOUND_TEST_MPI_HANG_AFTER=N its MPI thread stops
/// there instead and never sends again, as a hung node or a dead one under srun would.
long test_fault_after(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : -1;
}

}  // namespace

Session::Session() {
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("MPI: this MPI library cannot run threads beside MPI (MPI_THREAD_FUNNELED)");
  }
  check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

Session::~Session() {
  if (rank_ == 0 && !started_) {  // rank 0 failed before the sweep began: the others stop
    Writer w;
    w.put<std::uint8_t>(0);
    w.put(std::string());
    for (int r = 1; r < size_; ++r) MPI_Send(w.bytes.data(), static_cast<int>(w.bytes.size()), MPI_BYTE, r, kTagStart, MPI_COMM_WORLD);
  }
  MPI_Finalize();
}

std::string Session::coordinate(study::PreparedStudy& s, const study::Options& local,
                                const std::string& fingerprint, Stats& stats) {
  started_ = true;
  {
    Writer w;
    w.put<std::uint8_t>(1);
    w.put(fingerprint);
    for (int r = 1; r < size_; ++r) send(w.bytes, r, kTagStart);
  }
  const std::size_t total = s.size();
  const int threads = local.jobs > 0 ? local.jobs : cpus_available();

  // What is left to hand out, and every row (those of a resumed journal first).
  std::mutex m;
  std::map<std::size_t, std::string> rows;
  if (local.done) rows = *local.done;
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < total; ++i)
    if (!rows.count(i)) pending.push_back(i);
  std::size_t next = 0, finished = rows.size();
  std::vector<int> rank_threads(static_cast<std::size_t>(size_), threads);  // until a rank says
  int total_threads = threads * size_;
  if (local.progress) local.progress(finished, total);

  auto add_row = [&](std::size_t i, const std::string& row) {  // under m
    rows[i] = row;
    ++finished;
    if (local.progress) local.progress(finished, total);
  };

  // Rank 0 computes too, one case at a time from the same list.
  std::set<std::size_t> taken_here;  // cases rank 0 took and has no row for (yet)
  study::Options mine;
  mine.jobs = threads;
  mine.next_case = [&](std::size_t& i) {
    std::lock_guard<std::mutex> lock(m);
    if (next == pending.size()) return false;
    i = pending[next++];
    taken_here.insert(i);
    return true;
  };
  mine.on_row = [&](std::size_t i, const std::string& row) {
    if (local.on_row) local.on_row(i, row);  // the journal first: a row not journaled is not done
    std::lock_guard<std::mutex> lock(m);
    taken_here.erase(i);
    add_row(i, row);
  };
  std::string header;
  std::optional<Failure> failure;
  auto note = [&](Failure f) {  // under m
    if (!failure || f.before(*failure)) failure = std::move(f);
  };
  std::thread compute([&] {
    std::exception_ptr e;
    std::string csv;
    try {
      csv = study::run_study(s, mine);
    } catch (...) {
      e = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m);
    if (e) note(failure_of(e, taken_here.empty(), taken_here.empty() ? 0 : *taken_here.begin()));
    else header = csv.substr(0, csv.find('\n') + 1);
  });

  // Serve the other ranks until each has sent its final report.
  int active = size_ - 1;
  std::exception_ptr journal_error;
  const double silence_s = silence_timeout_s();
  std::vector<std::chrono::steady_clock::time_point> heard(static_cast<std::size_t>(size_),
                                                           std::chrono::steady_clock::now());
  std::vector<char> finished_rank(static_cast<std::size_t>(size_), 0);
  auto last_look = std::chrono::steady_clock::now();
  try {
    while (active > 0) {
      int from = 0;
      auto msg = try_receive(MPI_ANY_SOURCE, kTagReport, &from);
      const auto t0 = std::chrono::steady_clock::now();
      if (t0 - last_look >= std::chrono::milliseconds(100)) {  // a rank silent for too long?
        last_look = t0;
        for (int q = 1; q < size_; ++q) {
          const double silent = std::chrono::duration<double>(t0 - heard[static_cast<std::size_t>(q)]).count();
          if (finished_rank[static_cast<std::size_t>(q)] || (msg && q == from) || silent < silence_s) continue;
          abort_silent(q, "sent nothing", silent);
        }
      }
      if (!msg) {
        std::this_thread::sleep_for(kServePoll);
        continue;
      }
      heard[static_cast<std::size_t>(from)] = t0;
      Reader r{*msg};
      const bool final = r.get<std::uint8_t>() != 0, request = r.get<std::uint8_t>() != 0;
      const int their_threads = static_cast<int>(r.get<std::uint32_t>());
      const auto n = r.get<std::uint64_t>();
      for (std::uint64_t k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(r.get<std::uint64_t>());
        std::string row = r.str();
        if (i >= total) throw std::runtime_error(fmt::format("MPI: rank {} sent a row for case {} of {}", from, i, total));
        if (!journal_error) {
          try {
            if (local.on_row) local.on_row(i, row);
          } catch (...) {
            journal_error = std::current_exception();
          }
        }
        std::lock_guard<std::mutex> lock(m);
        add_row(i, row);
        ++stats.rows_from_workers;
      }
      std::vector<std::uint64_t> chunk;
      {
        std::lock_guard<std::mutex> lock(m);
        auto& known = rank_threads[static_cast<std::size_t>(from)];
        total_threads += their_threads - known;
        known = their_threads;
        if (request) {
          // Guided: the rank's share of half of what is left, at least one case per thread.
          const std::size_t left = pending.size() - next;
          const double share = 0.5 * static_cast<double>(left) * their_threads / std::max(1, total_threads);
          const std::size_t want = std::min(left, std::max<std::size_t>(static_cast<std::size_t>(their_threads),
                                                                        static_cast<std::size_t>(share)));
          for (std::size_t k = 0; k < want; ++k) chunk.push_back(pending[next++]);
          if (!chunk.empty()) ++stats.chunks;
        }
        if (final) {
          --active;
          finished_rank[static_cast<std::size_t>(from)] = 1;
          Failure f = get_failure(r);
          if (f.kind != Kind::kNone) note(std::move(f));
        }
      }
      if (request) {
        Writer w;
        for (auto i : chunk) w.put<std::uint64_t>(i);
        send(w.bytes, from, kTagChunk);
      }
      stats.gather_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  } catch (...) {
    // A broken message: nothing sensible can continue; end every rank.
    compute.join();
    MPI_Abort(MPI_COMM_WORLD, 1);
    throw;
  }
  compute.join();

  stats.ranks = size_;
  stats.threads_rank0 = threads;
  stats.cases_run = pending.size();
  if (failure) std::rethrow_exception(failure->error);
  if (journal_error) std::rethrow_exception(journal_error);
  if (rows.size() != total)
    throw std::runtime_error(fmt::format("MPI: {} of the {} cases came back from no rank", total - rows.size(), total));
  std::string csv = header;
  for (const auto& [i, row] : rows) csv += row;
  return csv;
}

void Session::work(const std::function<std::pair<std::unique_ptr<study::PreparedStudy>, std::string>()>& load,
                   int jobs) {
  const std::string start = receive(0, kTagStart);
  Reader sr{start};
  if (sr.get<std::uint8_t>() == 0) return;  // rank 0 failed before the sweep; it says why
  const std::string fingerprint = sr.str();
  const int threads = jobs > 0 ? jobs : cpus_available();

  auto report = [&](bool final, bool request, const std::vector<std::pair<std::size_t, std::string>>& out,
                    const Failure& f) {
    Writer w;
    w.put<std::uint8_t>(final), w.put<std::uint8_t>(request), w.put<std::uint32_t>(static_cast<std::uint32_t>(threads));
    w.put<std::uint64_t>(out.size());
    for (const auto& [i, row] : out) w.put<std::uint64_t>(i), w.put(row);
    if (final) put_failure(w, f);
    send(w.bytes, 0, kTagReport);
  };

  std::unique_ptr<study::PreparedStudy> spec;
  try {
    auto loaded = load();
    if (loaded.second != fingerprint)
      throw std::runtime_error(fmt::format(
          "rank {} reads other inputs than rank 0 (the study file, its bridge file, a record or the program differ): every "
          "rank must see the same files, e.g. on a shared file system",
          rank_));
    spec = std::move(loaded.first);
  } catch (...) {
    report(true, false, {}, failure_of(std::current_exception(), true, 0));
    return;
  }

  // Shared between the compute threads (run_study) and this, the MPI thread.
  std::mutex m;
  std::condition_variable wake_mpi, wake_work;
  std::deque<std::size_t> queue;
  std::set<std::size_t> taken;  // cases taken whose row has not been made
  std::vector<std::pair<std::size_t, std::string>> outbox;
  bool started = false, exhausted = false, asked = false, computed = false;
  std::exception_ptr error;

  study::Options o;
  o.jobs = threads;
  o.next_case = [&](std::size_t& i) {
    std::unique_lock<std::mutex> lock(m);
    started = true;
    if (queue.empty()) wake_mpi.notify_one();  // ask rank 0 for cases
    wake_work.wait(lock, [&] { return !queue.empty() || exhausted; });
    if (queue.empty()) return false;
    i = queue.front();
    queue.pop_front();
    taken.insert(i);
    if (queue.size() < static_cast<std::size_t>(threads)) wake_mpi.notify_one();  // ask ahead
    return true;
  };
  o.on_row = [&](std::size_t i, const std::string& row) {
    std::lock_guard<std::mutex> lock(m);
    outbox.emplace_back(i, row);
    taken.erase(i);
    if (outbox.size() >= kBatchRows) wake_mpi.notify_one();
  };
  std::thread compute([&] {
    std::exception_ptr e;
    try {
      (void)study::run_study(*spec, o);
    } catch (...) {
      e = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m);
    error = e;
    computed = true;
    wake_mpi.notify_one();
  });

  const long die_after = rank_ == 1 ? test_fault_after("BRIDGEPOUND_TEST_MPI_KILL_AFTER") : -1;
  const long hang_after = rank_ == 1 ? test_fault_after("BRIDGEPOUND_TEST_MPI_HANG_AFTER") : -1;
  std::size_t sent = 0;
  auto last_sent = std::chrono::steady_clock::now();
  auto last_report = last_sent - kHeartbeat;  // the first report at once: rank 0 hears this rank is up
  while (true) {
    if (asked) {
      if (auto b = try_receive(0, kTagChunk)) {
        Reader r{*b};
        std::lock_guard<std::mutex> lock(m);
        if (b->empty()) exhausted = true;
        while (r.pos < b->size()) queue.push_back(static_cast<std::size_t>(r.get<std::uint64_t>()));
        asked = false;
        wake_work.notify_all();
      }
    }
    std::vector<std::pair<std::size_t, std::string>> out;
    bool request = false, final = false;
    Failure f;
    {
      std::unique_lock<std::mutex> lock(m);
      auto wants = [&] { return started && !exhausted && !asked && queue.size() < static_cast<std::size_t>(threads); };
      const auto now = std::chrono::steady_clock::now();
      const auto due = last_sent + kRowsEvery;
      if (outbox.empty() || now < due) {  // rows are waiting to be sent, or nothing is: sleep
        const auto until = outbox.empty() ? now + kRowsEvery : due;
        wake_mpi.wait_until(lock, asked ? std::min(until, now + kPoll) : until,
                            [&] { return outbox.size() >= kBatchRows || wants() || computed; });
      }
      request = wants();
      final = computed;
      if (request || final || outbox.size() >= kBatchRows || std::chrono::steady_clock::now() >= due)
        out.swap(outbox);
      if (request) asked = true;
      if (final && error) f = failure_of(error, taken.empty() && !started, taken.empty() ? 0 : *taken.begin());
    }
    if (out.empty() && !request && !final && std::chrono::steady_clock::now() - last_report < kHeartbeat) continue;
    report(final, request, out, f);
    last_report = std::chrono::steady_clock::now();
    if (!out.empty()) last_sent = last_report;
    sent += out.size();
    const bool die = die_after >= 0 && sent >= static_cast<std::size_t>(die_after);
    const bool hang = hang_after >= 0 && sent >= static_cast<std::size_t>(hang_after);
    if ((die || hang) && !final) {
      // Rank 0 journals a report's rows before it answers its request, and its answers come
      // in order: once the answer to a request sent after these rows is here, they are in the
      // journal. (Not at once: MPI_Isend of a short message completes before rank 0 has it.)
      if (!request) {
        std::unique_lock<std::mutex> lock(m);
        const bool pending = asked;
        lock.unlock();
        if (pending) (void)receive(0, kTagChunk);  // the answer to a request sent before these rows
        report(false, true, {}, Failure{});
      }
      (void)receive(0, kTagChunk);
      if (die) raise(SIGKILL);
      while (true) std::this_thread::sleep_for(std::chrono::seconds(1));  // hung: mpirun's abort ends it
    }
    if (final) break;
  }
  compute.join();
}

}  // namespace bridgepound::cli::mpi
