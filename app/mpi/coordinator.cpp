// `bridgepound sweep` over MPI ranks, rank 0's side (app/mpi_sweep.hpp): the session, and the
// coordinator that hands out chunks of cases, journals the rows as they come and ends the
// job when a rank falls silent. The wire format: app/mpi/protocol.hpp.

#include <mpi.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../mpi_sweep.hpp"
#include "protocol.hpp"
#include "schedule.hpp"
#include "transport.hpp"

namespace bridgepound::cli::mpi {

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

namespace {

/// Rank 0's account of the sweep: the cases left to hand out (pending[next..]), every row
/// (those of a resumed journal first), the threads each rank says it runs, the cases rank
/// 0 took and has no row for yet, and the first failure in case order. Under m.
struct Board {
  std::mutex m;
  const study::Options* local = nullptr;
  std::size_t total = 0;
  std::map<std::size_t, std::string> rows;
  std::vector<std::size_t> pending;
  std::size_t next = 0, finished = 0;
  std::vector<int> rank_threads;  // until a rank says, rank 0's count
  int total_threads = 0;
  std::set<std::size_t> taken_here;
  std::optional<Failure> failure;
  std::string header;

  void add_row(std::size_t i, const std::string& row) {
    rows[i] = row;
    ++finished;
    if (local->progress) local->progress(finished, total);
  }
  void note(Failure f) {
    if (!failure || f.before(*failure)) failure = std::move(f);
  }
};

/// One report of rank `from`: its rows journaled (a journal error kept for the end) and
/// kept, its thread count, and the chunk it asks for sent back. Returns whether it was
/// the rank's final report.
bool take_report(Board& b, const std::string& msg, int from, Stats& stats, std::exception_ptr& journal_error) {
  Reader r{msg};
  const bool final = r.get<std::uint8_t>() != 0, request = r.get<std::uint8_t>() != 0;
  const int their_threads = static_cast<int>(r.get<std::uint32_t>());
  const auto n = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(r.get<std::uint64_t>());
    std::string row = r.str();
    if (i >= b.total) throw std::runtime_error(fmt::format("MPI: rank {} sent a row for case {} of {}", from, i, b.total));
    if (!journal_error) {
      try {
        if (b.local->on_row) b.local->on_row(i, row);
      } catch (...) {
        journal_error = std::current_exception();
      }
    }
    std::lock_guard<std::mutex> lock(b.m);
    b.add_row(i, row);
    ++stats.rows_from_workers;
  }
  std::vector<std::uint64_t> chunk;
  {
    std::lock_guard<std::mutex> lock(b.m);
    auto& known = b.rank_threads[static_cast<std::size_t>(from)];
    b.total_threads += their_threads - known;
    known = their_threads;
    if (request) {
      const std::size_t want = guided_chunk(b.pending.size() - b.next, their_threads, b.total_threads);
      for (std::size_t k = 0; k < want; ++k) chunk.push_back(b.pending[b.next++]);
      if (!chunk.empty()) ++stats.chunks;
    }
    if (final) {
      Failure f = get_failure(r);
      if (f.kind != Kind::kNone) b.note(std::move(f));
    }
  }
  if (request) {
    Writer w;
    for (auto i : chunk) w.put<std::uint64_t>(i);
    send(w.bytes, from, kTagChunk);
  }
  return final;
}

/// Serves ranks 1..size-1 until each has sent its final report; a rank silent for longer
/// than the silence timeout ends the job (abort_silent). Returns the journal's error, if any.
std::exception_ptr serve(Board& b, int size, Stats& stats) {
  int active = size - 1;
  std::exception_ptr journal_error;
  const double silence_s = silence_timeout_s();
  std::vector<std::chrono::steady_clock::time_point> heard(static_cast<std::size_t>(size),
                                                           std::chrono::steady_clock::now());
  std::vector<char> finished_rank(static_cast<std::size_t>(size), 0);
  auto last_look = std::chrono::steady_clock::now();
  while (active > 0) {
    int from = 0;
    auto msg = try_receive(MPI_ANY_SOURCE, kTagReport, &from);
    const auto t0 = std::chrono::steady_clock::now();
    if (t0 - last_look >= std::chrono::milliseconds(100)) {  // a rank silent for too long?
      last_look = t0;
      for (int q = 1; q < size; ++q) {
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
    if (take_report(b, *msg, from, stats, journal_error)) {
      --active;
      finished_rank[static_cast<std::size_t>(from)] = 1;
    }
    stats.gather_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return journal_error;
}

}  // namespace

std::string Session::coordinate(study::PreparedStudy& s, const study::Options& local,
                                const std::string& fingerprint, Stats& stats) {
  started_ = true;
  {
    Writer w;
    w.put<std::uint8_t>(1);
    w.put(fingerprint);
    for (int r = 1; r < size_; ++r) send(w.bytes, r, kTagStart);
  }
  const int threads = local.jobs > 0 ? local.jobs : cpus_available();
  Board b;
  b.local = &local;
  b.total = s.size();
  if (local.done) b.rows = *local.done;
  for (std::size_t i = 0; i < b.total; ++i)
    if (!b.rows.count(i)) b.pending.push_back(i);
  b.finished = b.rows.size();
  b.rank_threads.assign(static_cast<std::size_t>(size_), threads);
  b.total_threads = threads * size_;
  if (local.progress) local.progress(b.finished, b.total);

  // Rank 0 computes too, one case at a time from the same list.
  study::Options mine;
  mine.jobs = threads;
  mine.next_case = [&b](std::size_t& i) {
    std::lock_guard<std::mutex> lock(b.m);
    if (b.next == b.pending.size()) return false;
    i = b.pending[b.next++];
    b.taken_here.insert(i);
    return true;
  };
  mine.on_row = [&b, &local](std::size_t i, const std::string& row) {
    if (local.on_row) local.on_row(i, row);  // the journal first: a row not journaled is not done
    std::lock_guard<std::mutex> lock(b.m);
    b.taken_here.erase(i);
    b.add_row(i, row);
  };
  std::thread compute([&] {
    std::exception_ptr e;
    std::string csv;
    try {
      csv = study::run_study(s, mine);
    } catch (...) {
      e = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(b.m);
    if (e) b.note(failure_of(e, b.taken_here.empty(), b.taken_here.empty() ? 0 : *b.taken_here.begin()));
    else b.header = csv.substr(0, csv.find('\n') + 1);
  });

  std::exception_ptr journal_error;
  try {
    journal_error = serve(b, size_, stats);
  } catch (...) {
    // A broken message: nothing sensible can continue; end every rank.
    compute.join();
    MPI_Abort(MPI_COMM_WORLD, 1);
    throw;
  }
  compute.join();

  stats.ranks = size_;
  stats.threads_rank0 = threads;
  stats.cases_run = b.pending.size();
  if (b.failure) std::rethrow_exception(b.failure->error);
  if (journal_error) std::rethrow_exception(journal_error);
  if (b.rows.size() != b.total)
    throw std::runtime_error(fmt::format("MPI: {} of the {} cases came back from no rank", b.total - b.rows.size(), b.total));
  std::string csv = b.header;
  for (const auto& [i, row] : b.rows) csv += row;
  return csv;
}

}  // namespace bridgepound::cli::mpi
