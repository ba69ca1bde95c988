#include "bridgepound/motion/suite.hpp"

#include <fmt/format.h>
#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"

namespace bridgepound::motion {

namespace fs = std::filesystem;

namespace {

bool builtin(const std::string& s) { return s.rfind("builtin:", 0) == 0; }

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

/// The regular files of `dir` whose name `keep` accepts, in name order.
template <class Keep>
std::vector<std::string> files_in(const fs::path& dir, Keep keep) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir.empty() ? fs::path(".") : dir, ec))
    if (keep(e.path().filename().string()) && e.is_regular_file(ec)) found.push_back(e.path().string());
  std::sort(found.begin(), found.end());
  return found;
}

/// A suite file's records: `PATH [SCALE]` a line.
std::vector<SuiteRecord> read_suite_file(const std::string& path, const std::string& file, long line,
                                         const std::string& key) {
  std::string text;
  try {
    text = core::read_input_file(path, limits::kSuiteFileBytes, key, "the suite file");
  } catch (const InputError& e) {
    throw InputError({file, line, key, path, e.info().expected});
  }
  const fs::path dir = fs::path(path).parent_path();
  std::vector<SuiteRecord> out;
  std::istringstream in(text);
  std::string row;
  for (long n = 1; std::getline(in, row); ++n) {
    if (const auto hash = row.find('#'); hash != std::string::npos) row.erase(hash);
    std::istringstream words(row);
    std::string source, scale_text, extra;
    if (!(words >> source)) continue;
    SuiteRecord r;
    if (words >> scale_text) {
      const char* end = scale_text.data() + scale_text.size();
      const auto [ptr, ec] = std::from_chars(scale_text.data(), end, r.scale);
      if (ec != std::errc() || ptr != end || !std::isfinite(r.scale) || r.scale <= 0.0 ||
          r.scale > limits::kScale)
        throw InputError({path, n, "SCALE", scale_text,
                          fmt::format("a record's scale factor, a number > 0 and <= {:g}", limits::kScale)});
    }
    if (words >> extra) throw InputError({path, n, "", row, "one record a line: PATH [SCALE]"});
    r.source = builtin(source) || fs::path(source).is_absolute() ? source : (dir / source).lexically_normal().string();
    if (lower_extension(r.source) == ".suite")
      throw InputError({path, n, "PATH", source, "a record (a suite file does not list other suite files)"});
    out.push_back(std::move(r));
  }
  if (out.empty()) throw InputError({file, line, key, path, "a suite file listing at least one record"});
  return out;
}

}  // namespace

std::vector<SuiteRecord> expand_suite(const std::string& entry, const std::string& file, long line,
                                      const std::string& key, std::size_t max_records) {
  std::vector<SuiteRecord> out;
  std::error_code ec;
  const fs::path p(entry);
  const std::string last = p.filename().string();
  if (builtin(entry)) {
    out.push_back({entry, 1.0});
  } else if (fs::is_directory(p, ec)) {
    for (auto& f : files_in(p, [](const std::string& name) { return lower_extension(name) == ".at2"; }))
      out.push_back({std::move(f), 1.0});
    if (out.empty()) throw InputError({file, line, key, entry, "a folder with *.at2 records in it"});
  } else if (last.find_first_of("*?[") != std::string::npos) {
    if (p.parent_path().string().find_first_of("*?[") != std::string::npos)
      throw InputError({file, line, key, entry, "a pattern (* or ?) in the file name only, not in its folders"});
    for (auto& f : files_in(p.parent_path(), [&](const std::string& name) {
           return fnmatch(last.c_str(), name.c_str(), FNM_PERIOD) == 0;
         }))
      out.push_back({std::move(f), 1.0});
    if (out.empty()) throw InputError({file, line, key, entry, "a pattern that matches at least one record"});
  } else if (lower_extension(p) == ".suite") {
    out = read_suite_file(entry, file, line, key);
  } else {
    out.push_back({entry, 1.0});
  }
  if (out.size() > max_records)
    throw InputError({file, line, key, entry,
                      fmt::format("a suite of at most {} records; this names {}", max_records, out.size())});
  return out;
}

}  // namespace bridgepound::motion
