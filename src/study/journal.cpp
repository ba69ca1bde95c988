#include "bridgepound/study/journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/crc.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"

namespace bridgepound::study {

namespace fs = std::filesystem;

namespace {

const char* kHeader = "# bridgepound sweep journal 2 ";
const char* kOldHeader = "# bridgepound sweep journal ";

void write_all(int fd, const std::string& s, const fs::path& path) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("cannot write the sweep journal " + path.string() + ": " + std::strerror(errno));
    off += static_cast<std::size_t>(n);
  }
}

/// Puts what was written on the disk or the file server. EINVAL: a file that cannot be
/// synchronised (a pipe, some special file systems), nothing to do.
void sync_data(int fd, const fs::path& path) {
  while (::fdatasync(fd) != 0) {
    if (errno == EINTR) continue;
    if (errno == EINVAL || errno == EROFS) return;
    throw std::runtime_error("cannot write the sweep journal " + path.string() + ": " + std::strerror(errno));
  }
}

/// The last "#pid N" of a journal's text, or 0.
long last_pid(const std::string& text) {
  long pid = 0;
  for (std::size_t at = text.find("\n#pid "); at != std::string::npos; at = text.find("\n#pid ", at + 1))
    pid = std::strtol(text.c_str() + at + 6, nullptr, 10);
  return pid;
}

}  // namespace

std::string fingerprint(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

std::string row_checksum(std::size_t index, const std::string& row) {
  boost::crc_32_type crc;
  const std::string head = std::to_string(index) + "\t";
  crc.process_bytes(head.data(), head.size());
  crc.process_bytes(row.data(), row.size());
  return fmt::format("{:08x}", crc.checksum());
}

Journal::Journal(fs::path path, const std::string& fp, bool resume) : path_(std::move(path)) {
  // Open (or create) and lock first: nothing of another sweep's is read or touched.
  // Made here (O_EXCL), or another's: only one made here is ever removed on an error.
  bool created = true;
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0 && errno == EEXIST) created = false, fd_ = ::open(path_.c_str(), O_RDWR | O_APPEND | O_CLOEXEC | O_NOFOLLOW);
  if (fd_ < 0) throw std::runtime_error("cannot open the sweep journal " + path_.string() + ": " + std::strerror(errno));
  try {
    open_locked(fp, resume, created);
  } catch (...) {  // every error: the descriptor closed, and a journal made by this call not left behind
    if (created) ::unlink(path_.c_str());
    ::close(fd_), fd_ = -1;
    throw;
  }
}

void Journal::open_locked(const std::string& fp, bool resume, bool fresh) {
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string text = core::read_input_file(path_, limits::kJournalBytes, "", "the sweep journal");
    const long pid = last_pid(text);
    throw InputError({"command line", 0, "--out", "",
                      fmt::format("in use by another sweep ({}), whose journal is {}: wait for it to finish, or give "
                                  "another --out",
                                  pid > 0 ? fmt::format("process {}", pid) : std::string("a running process"),
                                  path_.string())});
  }
  auto fail = [&](InputErrorInfo info) { throw InputError(std::move(info)); };
  if (fresh && resume) fail({"command line", 0, "--resume", "", "nothing to resume: no journal at " + path_.string()});
  std::string keep;  // the journal's complete, sound lines
  if (!fresh) {
    const std::string text = core::read_input_file(path_, limits::kJournalBytes, "", "the sweep journal");
    const std::size_t eol = text.find('\n');
    const std::size_t h = std::strlen(kHeader);
    const bool ours = eol != std::string::npos && text.compare(0, h, kHeader) == 0;
    const bool same = ours && text.substr(h, eol - h) == fp;
    if (!resume) {
      const std::size_t rows = ours ? static_cast<std::size_t>(std::count(text.begin(), text.end(), '\t') / 2) : 0;
      fail({"command line", 0, "--resume", "",
            same ? fmt::format("an interrupted sweep of these inputs left its journal {} ({} case(s) finished): "
                               "continue it with --resume, or delete the journal to start again",
                               path_.string(), rows)
                 : fmt::format("a sweep of other inputs left its journal {} for this --out: delete it to start again, "
                               "or give another --out",
                               path_.string())});
    }
    if (!ours) {
      const bool old = text.compare(0, std::strlen(kOldHeader), kOldHeader) == 0;
      fail({path_.string(), 1, "", "",
            old ? "is a journal of an older bridgepound, which this one cannot resume: delete it to start again"
                : "is not a bridgepound sweep journal: delete it to start again"});
    }
    if (!same)
      fail({path_.string(), 1, "", "",
            "was written for other inputs (the study, the bridge file, a record or the program changed since its "
            "sweep ran): delete it to start again"});
    std::size_t pos = eol + 1;
    keep = text.substr(0, pos);
    while (true) {
      const std::size_t end = text.find('\n', pos);
      if (end == std::string::npos) break;  // a line cut short by the kill: dropped
      const std::string line = text.substr(pos, end - pos);
      pos = end + 1;
      if (line.rfind("#pid ", 0) == 0) {
        keep += line + "\n";
        continue;
      }
      const std::size_t t1 = line.find('\t'), t2 = t1 == std::string::npos ? t1 : line.find('\t', t1 + 1);
      bool ok = t1 != std::string::npos && t1 > 0 && t2 != std::string::npos && t2 == t1 + 9;
      for (std::size_t i = 0; ok && i < t1; ++i) ok = line[i] >= '0' && line[i] <= '9';
      ok = ok && t1 <= 18;  // (an index of at most 18 digits: no overflow)
      const std::size_t index = ok ? std::stoull(line.substr(0, t1)) : 0;
      const std::string row = ok ? line.substr(t2 + 1) : std::string();
      if (!ok || line.compare(t1 + 1, 8, row_checksum(index, row)) != 0) {
        ++rejected_;  // edited or damaged: the case runs again
        continue;
      }
      done_[index] = row + "\n";
      keep += line + "\n";
    }
    // What stays: the sound lines (a torn or rejected one would confuse the next resume).
    if (::ftruncate(fd_, 0) != 0)
      throw std::runtime_error("cannot rewrite the sweep journal " + path_.string() + ": " + std::strerror(errno));
    write_all(fd_, keep, path_);
  } else {
    write_all(fd_, kHeader + fp + "\n", path_);
  }
  write_all(fd_, fmt::format("#pid {}\n", ::getpid()), path_);
  sync_data(fd_, path_);
  synced_ = std::chrono::steady_clock::now();
}

Journal::~Journal() {
  if (fd_ >= 0) {
    ::fdatasync(fd_);  // a sweep that failed keeps its rows for --resume; best effort here
    ::close(fd_);      // (and with it the lock)
  }
}

void Journal::append(std::size_t index, const std::string& row) {
  std::string body = row;
  if (!body.empty() && body.back() == '\n') body.pop_back();
  const std::string line = fmt::format("{}\t{}\t{}\n", index, row_checksum(index, body), body);
  std::lock_guard<std::mutex> lock(mutex_);
  write_all(fd_, line, path_);
  const auto now = std::chrono::steady_clock::now();
  if (now - synced_ >= std::chrono::seconds(1)) {
    sync_data(fd_, path_);
    synced_ = now;
  }
}

void Journal::remove() {
  std::error_code ec;
  fs::remove(path_, ec);  // (while still held: no other sweep can have opened it meanwhile)
  if (fd_ >= 0) ::close(fd_), fd_ = -1;
}

}  // namespace bridgepound::study
