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
          const std::size_t want = guided_chunk(pending.size() - next, their_threads, total_threads);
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

}  // namespace bridgepound::cli::mpi
