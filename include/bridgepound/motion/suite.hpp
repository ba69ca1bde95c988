#pragma once
/// A suite of records (issue 24): what one entry of a study's `motions` (or a source of
/// `motion --spectrum`) names. An entry is one of
///   - a record (a path, or builtin:NAME, builtin:synthetic?seed=N...);
///   - a folder: its *.at2 records, in name order;
///   - a glob: a path whose last part holds * or ? (records/*.at2), in name order;
///   - a suite file (*.suite): one record a line, `PATH [SCALE]`, PATH relative to the suite
///     file, SCALE a factor (default 1); blank lines and text after # are ignored.

#include <string>
#include <vector>

namespace bridgepound::motion {

struct SuiteRecord {
  std::string source;  ///< a path (resolved) or builtin:NAME
  double scale = 1.0;  ///< the suite file's factor for it
};

/// The records an entry names, at most `max_records` (InputError naming `file`, `line` and
/// `key` with the entry otherwise, and where a folder or glob holds no record, a suite file
/// cannot be read or one of its lines is not `PATH [SCALE]`).
std::vector<SuiteRecord> expand_suite(const std::string& entry, const std::string& file, long line,
                                      const std::string& key, std::size_t max_records);

}  // namespace bridgepound::motion
