#pragma once
/// Reading an input file whole, bounded: every file the user names (bridge, study, record,
/// calibration) goes through here, so a device, a pipe or a file too large is an input
/// error before anything is read, never a hang or an allocation without end.

#include <cstdint>
#include <filesystem>
#include <string>

namespace bridgepound::core {

/// The bytes of `path`, which must be a regular file of at most `max_bytes` holding text
/// (no NUL byte, not UTF-16). Throws InputError{path, 0, key, "", ...} saying which of those
/// failed: no such file (with the path it resolved to), a folder, a device, pipe or socket,
/// a file larger than the limit, binary or UTF-16 content. `what` names the file's role in
/// messages ("the bridge file").
std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes, const std::string& key,
                            const std::string& what);

/// A byte string as a message may quote it: printable ASCII and valid UTF-8 kept, any other
/// byte as \xNN, and at most `max_chars` of it (then "...").
std::string printable(const std::string& bytes, std::size_t max_chars = 120);

/// A user's text (a bridge title, a record's name) as one line that a generated script's
/// comment, a gnuplot title or a report can hold: every control character (a line break
/// among them) a space, and a backslash at the end (which would continue a Tcl comment onto
/// the next line) followed by one. Every generator puts user text through this.
std::string one_line(const std::string& text);

}  // namespace bridgepound::core
