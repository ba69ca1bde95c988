#include "bridgepound/core/interrupt.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

namespace bridgepound::core {

namespace {

std::atomic<int> g_stop{-1};  // -1: no request; otherwise the signal
static_assert(std::atomic<int>::is_always_lock_free);

std::mutex& staging_mutex() {
  static std::mutex m;
  return m;
}
std::vector<std::filesystem::path>& staging_list() {
  static std::vector<std::filesystem::path> v;
  return v;
}

}  // namespace

void request_stop(int signal) noexcept { g_stop.store(signal, std::memory_order_relaxed); }
void clear_stop() noexcept { g_stop.store(-1, std::memory_order_relaxed); }
bool stop_requested() noexcept { return g_stop.load(std::memory_order_relaxed) >= 0; }
void check_stop() {
  if (const int s = g_stop.load(std::memory_order_relaxed); s >= 0) throw Interrupted(s);
}

void add_staging(const std::filesystem::path& dir) {
  std::lock_guard<std::mutex> lock(staging_mutex());
  staging_list().push_back(dir);
}

void remove_staging_entry(const std::filesystem::path& dir) {
  std::lock_guard<std::mutex> lock(staging_mutex());
  auto& v = staging_list();
  v.erase(std::remove(v.begin(), v.end(), dir), v.end());
}

std::vector<std::filesystem::path> remove_staging() {
  std::lock_guard<std::mutex> lock(staging_mutex());
  std::vector<std::filesystem::path> removed;
  for (const auto& d : staging_list()) {
    std::error_code ec;
    // Another thread may still be writing into it: try again while entries come back.
    for (int attempt = 0; attempt < 20 && std::filesystem::exists(d, ec); ++attempt) std::filesystem::remove_all(d, ec);
    if (!std::filesystem::exists(d, ec)) removed.push_back(d);
  }
  staging_list().clear();
  return removed;
}

}  // namespace bridgepound::core
