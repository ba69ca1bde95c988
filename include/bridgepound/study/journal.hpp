#pragma once
/// The journal that lets a sweep survive a crash or a kill: every finished case's row is
/// appended (one write per line) as it finishes; `sweep --resume` reads the complete lines
/// back, runs only the cases missing and writes the same results.csv as an uninterrupted run.
/// A line cut short by the kill, or one whose checksum does not match (an edited row), is
/// dropped and its case run again. A killed process loses nothing written (the rows are in
/// the kernel's page cache); a machine that fails loses at most the last second's rows:
/// append calls fdatasync(2) when a second has passed since the last one, which on NFS or
/// Lustre is what puts the rows on the server.
///
/// The journal is also the sweep's lock on its --out: it is held with flock(2) while the
/// sweep runs, so a second sweep on the same --out is refused, naming the process, and
/// --resume never touches a running sweep's files.
///
/// Format: "# bridgepound sweep journal 2 FINGERPRINT", then lines "#pid N" (each process
/// that opened it) and "INDEX<tab>CRC<tab>ROW", CRC the CRC-32 (Boost.CRC) of "INDEX<tab>ROW"
/// in 8 hex digits.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>

namespace bridgepound::study {

class Journal {
 public:
  /// Opens `path` for a study with `fingerprint` (a digest of the contents of every input).
  /// resume = false: the journal must not exist; resume = true: it must, with the same
  /// fingerprint. InputError otherwise, saying what to do, and InputError "in use by process
  /// N" where another sweep holds it.
  Journal(std::filesystem::path path, const std::string& fingerprint, bool resume);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// Rows finished before, by case index (each ends with '\n').
  const std::map<std::size_t, std::string>& done() const { return done_; }
  /// Rows of the journal dropped because their checksum did not match (run again).
  std::size_t rejected() const { return rejected_; }
  /// Appends a finished row (thread-safe; one write(2) per line, an fdatasync at most once
  /// a second).
  void append(std::size_t index, const std::string& row);
  /// Deletes the journal file (after the results are in place).
  void remove();
  const std::filesystem::path& path() const { return path_; }

 private:
  void open_locked(const std::string& fingerprint, bool resume, bool fresh);
  std::filesystem::path path_;
  int fd_ = -1;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point synced_;
  std::map<std::size_t, std::string> done_;
  std::size_t rejected_ = 0;
};

/// FNV-1a 64 of some bytes, as 16 hex digits.
std::string fingerprint(const std::string& bytes);

/// The CRC-32 of a journal line's "INDEX<tab>ROW" (ROW without its '\n'), 8 hex digits.
std::string row_checksum(std::size_t index, const std::string& row);

}  // namespace bridgepound::study
