#pragma once
// SIGINT, SIGTERM and SIGHUP while bridgepound works: a watcher thread (the signals are
// blocked in every other thread) asks the work to stop (core::request_stop); the analyses
// throw core::Interrupted, the stack unwinds, every unfinished results folder is removed by
// its owner and main() says what happened and exits with 128 + the signal. Should the
// unwinding not end within a few seconds (a thread blocked elsewhere), the watcher removes
// the unfinished folders itself, says so, and ends the process with the same status.

#include <csignal>
#include <filesystem>
#include <string>
#include <thread>

namespace bridgepound::cli {

class SignalWatch {
 public:
  /// Before any other thread starts: the mask is inherited.
  SignalWatch();
  ~SignalWatch();
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;

 private:
  std::thread watcher_;
};

/// "SIGTERM" and the like.
std::string signal_name(int signal);

/// For the message after an interrupted sweep: its journal is kept, and how to go on.
void note_sweep(const std::string& study_file, const std::filesystem::path& out, const std::filesystem::path& journal);
/// The sentence main() prints after an interruption ("" where there is nothing to add).
std::string interruption_note();

}  // namespace bridgepound::cli
