#pragma once
/// Stopping work that is under way: a signal caught by the command line, Ctrl-C in the
/// Python module. Every analysis checks the request about every 65,536 steps (and at every
/// step of the general path), a study before each case, and throws Interrupted, so the
/// stack unwinds and every unfinished results folder is removed by its owner. The folders
/// are also listed here, for a process that must end before the unwinding is done.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace bridgepound::core {

/// Thrown where a stop was requested. Not an input error and not a numerical one.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal) : std::runtime_error("interrupted"), signal_(signal) {}
  int signal() const noexcept { return signal_; }  ///< the signal that asked (0: none, e.g. Ctrl-C in Python)

 private:
  int signal_;
};

/// Asks every analysis under way to stop (async-signal-safe: a lock-free atomic store).
void request_stop(int signal = 0) noexcept;
/// Withdraws the request (the Python module, after a KeyboardInterrupt).
void clear_stop() noexcept;
bool stop_requested() noexcept;
/// Throws Interrupted where a stop was requested.
void check_stop();

/// Unfinished results folders (io::OutputDir's staging folders), removed by remove_staging()
/// where the process must end at once. Thread-safe.
void add_staging(const std::filesystem::path& dir);
void remove_staging_entry(const std::filesystem::path& dir);
/// Removes every listed folder; returns those it removed.
std::vector<std::filesystem::path> remove_staging();

}  // namespace bridgepound::core
