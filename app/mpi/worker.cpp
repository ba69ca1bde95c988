// `bridgepound sweep` over MPI ranks, every other rank's side (app/mpi_sweep.hpp): read the
// study, check it is rank 0's, run the chunks it is given on this rank's cores and stream
// the rows back, reporting at least every kHeartbeat. The wire format: app/mpi/protocol.hpp.

#include <mpi.h>

#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../mpi_sweep.hpp"
#include "fault_hook.hpp"
#include "protocol.hpp"
#include "transport.hpp"

namespace bridgepound::cli::mpi {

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

  const FaultHook fault = FaultHook::from_environment(rank_);  // (tests only)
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
    if (fault.due(sent, final))
      fault.strike(
          sent, request,
          [&] {
            std::lock_guard<std::mutex> lock(m);
            return asked;
          },
          [&] { report(false, true, {}, Failure{}); });
    if (final) break;
  }
  compute.join();
}

}  // namespace bridgepound::cli::mpi
