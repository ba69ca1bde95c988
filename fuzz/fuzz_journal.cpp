/// libFuzzer target: the sweep journal's reader (study::Journal with --resume), on whatever
/// a journal file may hold after a crash, a kill, a full disk or an edit.
///
/// The input is the journal file's bytes; its fingerprint is taken as "0123456789abcdef"
/// (the inputs of most runs are another study's, so the header is usually refused).
///
/// bridgepound::InputError is the one accepted failure. Anything else is a finding, and so is
/// a journal accepted with a row that does not come, byte for byte, from a line of the input
/// whose checksum holds (an edited row must be run again, never copied into results.csv).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "bridgepound/core/error.hpp"
#include "bridgepound/study/journal.hpp"

namespace {

[[noreturn]] void contract_broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_journal: contract broken: %s (%s)\n", what, detail.c_str());
  std::abort();
}

const std::filesystem::path& journal_path() {
  static const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("bridgepound-fuzz-journal-" + std::to_string(::getpid()));
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  {
    std::ofstream out(journal_path(), std::ios::binary | std::ios::trunc);
    out << text;
  }
  try {
    bridgepound::study::Journal j(journal_path(), "0123456789abcdef", true);
    for (const auto& [index, row] : j.done()) {
      if (row.empty() || row.back() != '\n') contract_broken("a row without its line end", row);
      const std::string body = row.substr(0, row.size() - 1);
      const std::string line = std::to_string(index) + "\t" + bridgepound::study::row_checksum(index, body) + "\t" + body + "\n";
      if (text.find(line) == std::string::npos) contract_broken("a row not on a sound line of the journal", line);
    }
  } catch (const bridgepound::InputError& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  std::error_code ec;
  std::filesystem::remove(journal_path(), ec);
  return 0;
}
