#include "bridgepound/core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>

#include "bridgepound/core/error.hpp"

namespace bridgepound::core {

namespace fs = std::filesystem;

namespace {

std::string size_text(std::uintmax_t bytes) {
  if (bytes >= (std::uintmax_t{1} << 30)) return fmt::format("{:g} GiB", static_cast<double>(bytes) / (1 << 30));
  if (bytes >= (std::uintmax_t{1} << 20)) return fmt::format("{:g} MiB", static_cast<double>(bytes) / (1 << 20));
  return fmt::format("{} bytes", bytes);
}

/// Closes a file descriptor on every path out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_input_file(const fs::path& path, std::uintmax_t max_bytes, const std::string& key,
                            const std::string& what) {
  auto fail = [&](const std::string& why) -> std::string {
    throw InputError({path.string(), 0, key, "", what + " " + why});
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    std::error_code ec;
    const fs::path full = fs::absolute(path, ec).lexically_normal();
    if (err == ENOENT || err == ENOTDIR) fail("cannot be read: no such file: " + full.string());
    fail("cannot be read (" + full.string() + "): " + std::strerror(err));
  }
  if (S_ISDIR(st.st_mode)) fail("is a folder, not a file");
  if (!S_ISREG(st.st_mode))
    fail("is not a regular file (a device, pipe or socket); bridgepound reads its inputs from files");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    fail(fmt::format("is {}, larger than the limit of {} for it", size_text(static_cast<std::uintmax_t>(st.st_size)),
                     size_text(max_bytes)));
  // O_NONBLOCK: should it have become a pipe since the stat, the open does not wait for a writer.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) fail(std::string("cannot be opened: ") + std::strerror(errno));
  if (::fstat(f.fd, &st) != 0 || !S_ISREG(st.st_mode))
    fail("is not a regular file (a device, pipe or socket); bridgepound reads its inputs from files");
  std::string text;
  text.resize(static_cast<std::size_t>(std::min<std::uintmax_t>(static_cast<std::uintmax_t>(st.st_size), max_bytes)) + 1);
  std::size_t got = 0;
  while (true) {
    if (got == text.size()) {
      if (got > max_bytes) break;
      text.resize(std::min<std::size_t>(static_cast<std::size_t>(max_bytes) + 1, 2 * text.size() + 1));
    }
    const ssize_t n = ::read(f.fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(std::string("cannot be read: ") + std::strerror(errno));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > max_bytes) fail(fmt::format("grew past the limit of {} for it while being read", size_text(max_bytes)));
  text.resize(got);
  if ((text.size() >= 2 && ((text[0] == '\xFF' && text[1] == '\xFE') || (text[0] == '\xFE' && text[1] == '\xFF'))))
    fail("is UTF-16 text; save it as UTF-8 (or plain ASCII)");
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    fail(fmt::format("is not a text file: a NUL byte at offset {}", nul));
  return text;
}

std::string printable(const std::string& bytes, std::size_t max_chars) {
  std::string out;
  std::size_t shown = 0, i = 0;
  for (; i < bytes.size() && shown < max_chars; ++shown) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    // A valid UTF-8 sequence is kept whole.
    int len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool valid = len > 1 && i + static_cast<std::size_t>(len) <= bytes.size();
    for (int k = 1; valid && k < len; ++k) valid = (static_cast<unsigned char>(bytes[i + k]) >> 6) == 0x2;
    if (len == 1 && c >= 0x20 && c != 0x7f) {
      out += static_cast<char>(c);
      ++i;
    } else if (valid) {
      out.append(bytes, i, static_cast<std::size_t>(len));
      i += static_cast<std::size_t>(len);
    } else {
      out += fmt::format("\\x{:02X}", c);
      ++i;
    }
  }
  if (i < bytes.size()) out += "...";
  return out;
}

std::string one_line(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    // U+2028 and U+2029 (E2 80 A8/A9) break lines in some readers too.
    if (c == 0xE2 && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x80 &&
        (static_cast<unsigned char>(text[i + 2]) == 0xA8 || static_cast<unsigned char>(text[i + 2]) == 0xA9)) {
      out += ' ';
      i += 2;
      continue;
    }
    out += c < 0x20 || c == 0x7f ? ' ' : static_cast<char>(c);
  }
  if (!out.empty() && out.back() == '\\') out += ' ';
  return out;
}

}  // namespace bridgepound::core
