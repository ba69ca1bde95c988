#include "bridgepound/study/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bridgepound/core/error.hpp"

namespace bridgepound::study {

namespace fs = std::filesystem;

namespace {

const char* kHeader = "# bridgepound sweep journal 1 ";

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

}  // namespace

std::string fingerprint(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

Journal::Journal(fs::path path, const std::string& fp, bool resume) : path_(std::move(path)) {
  std::error_code ec;
  const bool exists = fs::exists(path_, ec);
  if (exists && !resume)
    throw InputError({"command line", 0, "--resume", "",
                      "an interrupted sweep of this study left its journal " + path_.string() +
                          ": continue it with --resume, or delete the journal to start again"});
  std::string keep;  // the journal's complete lines
  if (exists) {
    std::ifstream in(path_, std::ios::binary);
    std::ostringstream all;
    all << in.rdbuf();
    const std::string text = all.str();
    const std::size_t eol = text.find('\n');
    if (eol == std::string::npos || text.compare(0, std::strlen(kHeader), kHeader) != 0)
      throw InputError({path_.string(), 1, "", "", "is not a bridgepound sweep journal"});
    if (text.substr(std::strlen(kHeader), eol - std::strlen(kHeader)) != fp)
      throw InputError({path_.string(), 1, "", "",
                        "was written for other inputs (the study, bridge file or program changed since); "
                        "delete it to start again"});
    std::size_t pos = eol + 1;
    keep = text.substr(0, pos);
    while (true) {
      const std::size_t end = text.find('\n', pos);
      if (end == std::string::npos) break;  // a line cut short by the kill: dropped
      const std::string line = text.substr(pos, end - pos);
      const std::size_t tab = line.find('\t');
      std::size_t index = 0;
      bool ok = tab != std::string::npos && tab > 0;
      for (std::size_t i = 0; ok && i < tab; ++i) ok = line[i] >= '0' && line[i] <= '9';
      if (!ok) throw InputError({path_.string(), 0, "", line.substr(0, 40), "a journal line: INDEX<tab>ROW"});
      index = std::stoull(line.substr(0, tab));
      done_[index] = line.substr(tab + 1) + "\n";
      pos = end + 1;
      keep = text.substr(0, pos);
    }
    // Drop a torn last line so new rows start on a line of their own.
    fs::resize_file(path_, keep.size(), ec);
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open the sweep journal " + path_.string() + ": " + std::strerror(errno));
  if (!exists) write_all(fd_, kHeader + fp + "\n", path_);
  synced_ = std::chrono::steady_clock::now();
}

Journal::~Journal() {
  if (fd_ >= 0) {
    ::fdatasync(fd_);  // a sweep that failed keeps its rows for --resume; best effort here
    ::close(fd_);
  }
}

void Journal::append(std::size_t index, const std::string& row) {
  std::string line = std::to_string(index) + "\t" + row;
  if (line.empty() || line.back() != '\n') line += '\n';
  std::lock_guard<std::mutex> lock(mutex_);
  write_all(fd_, line, path_);
  const auto now = std::chrono::steady_clock::now();
  if (now - synced_ >= std::chrono::seconds(1)) {
    sync_data(fd_, path_);
    synced_ = now;
  }
}

void Journal::remove() {
  if (fd_ >= 0) ::close(fd_), fd_ = -1;
  std::error_code ec;
  fs::remove(path_, ec);
}

}  // namespace bridgepound::study
