#include "signals.hpp"

#include <pthread.h>
#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <mutex>

#include "bridgepound/core/interrupt.hpp"

namespace bridgepound::cli {

namespace {

std::mutex g_note_mutex;
std::string g_note;

sigset_t watched() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  sigaddset(&set, SIGUSR1);  // (the watcher's own: main is done)
  return set;
}

/// How long the work has to unwind before the watcher ends the process itself.
constexpr auto kGrace = std::chrono::seconds(5);

}  // namespace

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return fmt::format("signal {}", signal);
  }
}

SignalWatch::SignalWatch() {
  const sigset_t set = watched();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  watcher_ = std::thread([] {
    const sigset_t set = watched();
    int sig = 0;
    while (sigwait(&set, &sig) != 0) {
    }
    if (sig == SIGUSR1) return;  // main is done
    core::request_stop(sig);
    // The work unwinds and main() reports; if it has not within the grace period, end here.
    const auto until = std::chrono::steady_clock::now() + kGrace;
    timespec wait{0, 100'000'000};
    while (std::chrono::steady_clock::now() < until) {
      siginfo_t info;
      if (sigtimedwait(&set, &info, &wait) == SIGUSR1) return;
    }
    const auto removed = core::remove_staging();
    std::string what;
    for (const auto& d : removed) what += (what.empty() ? "" : ", ") + d.string();
    std::fprintf(stderr, "bridgepound: interrupted by %s, and the work did not stop within %lld s: ended%s%s. %s\n",
                 signal_name(sig).c_str(), static_cast<long long>(kGrace.count()),
                 what.empty() ? "" : "; removed the unfinished ", what.c_str(), interruption_note().c_str());
    std::fflush(stderr);
    _exit(128 + sig);
  });
}

SignalWatch::~SignalWatch() {
  pthread_kill(watcher_.native_handle(), SIGUSR1);
  watcher_.join();
}

void note_sweep(const std::string& study_file, const std::filesystem::path& out, const std::filesystem::path& journal) {
  std::lock_guard<std::mutex> lock(g_note_mutex);
  g_note = fmt::format("The sweep's journal {} keeps its finished cases: `bridgepound sweep {} --out {} --resume` "
                       "continues it.",
                       journal.string(), study_file, out.string());
}

std::string interruption_note() {
  std::lock_guard<std::mutex> lock(g_note_mutex);
  return g_note;
}

}  // namespace bridgepound::cli
