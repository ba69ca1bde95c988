/// libFuzzer target: the OpenSees export of a bridge file (Tcl and Python), with whatever a
/// user may write in it: a title, units, sides.
///
/// The first byte picks the model (its value mod 3) and the rest is the bridge file; its
/// motion is always builtin:quiet?duration=0.1&dt=0.01 (the record's values are numbers the
/// exporter writes itself).
///
/// bridgepound::InputError is the one accepted failure. Anything else is a finding, and so is
/// a script with a line that is neither a comment nor one of the commands the exporter
/// writes: a user's text reaches a script only inside its comments.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>

#include "bridgepound/core/error.hpp"
#include "bridgepound/export/opensees.hpp"
#include "bridgepound/io/bridge_file.hpp"

namespace {

namespace bm = bridgepound::model;
namespace os = bridgepound::opensees;

[[noreturn]] void contract_broken(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_export: contract broken: %s (%s)\n", what, detail.c_str());
  std::abort();
}

/// The first word of each line of a script that is not a comment: each must be one the
/// exporter writes (its Tcl commands and control words, its Python statements and calls),
/// or a line inside a timeSeries' values (numbers) or a closing brace.
void check_lines(const std::string& script, const std::set<std::string>& words, char comment) {
  std::istringstream in(script);
  bool docstring = false;  // (Python: inside the exporter's own triple-quoted text)
  for (std::string line; std::getline(in, line);) {
    std::size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || line[i] == comment) continue;
    if (line.find("\"\"\"") != std::string::npos) {
      // A docstring's first or last line: it opens (or closes) unless both are on it.
      const std::size_t first = line.find("\"\"\""), second = line.find("\"\"\"", first + 3);
      if (second == std::string::npos) docstring = !docstring;
      continue;
    }
    if (docstring) continue;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '(' && line[j] != '\t') ++j;
    std::string word = line.substr(i, j - i);
    if (!word.empty() && word.back() == ',') word.pop_back();
    const bool number = !word.empty() && word.find_first_not_of("0123456789.eE+-") == std::string::npos;
    if (!number && !words.count(word)) contract_broken("a script line the exporter does not write", line);
  }
}

/// (Taken from the golden scripts of tests/golden/ and the initial-state variants.)
const std::set<std::string> kTcl = {"algorithm", "analysis", "constraints", "element", "exit", "fix", "for", "if",
                                    "integrator", "mass", "model", "node", "numberer", "pattern", "proc", "puts",
                                    "record", "recorder", "return", "set", "setNodeAccel", "setNodeDisp",
                                    "setNodeVel", "system", "test", "timeSeries", "uniaxialMaterial", "wipe", "}"};
const std::set<std::string> kPython = {"DT", "H", "MAX_HALVINGS", "NSTEPS", "NSUB", "T_END", "]", "accel", "def",
                                       "for", "if", "import", "ops.algorithm", "ops.analysis", "ops.constraints",
                                       "ops.element", "ops.fix", "ops.integrator", "ops.mass", "ops.model", "ops.node",
                                       "ops.numberer", "ops.pattern", "ops.record", "ops.recorder", "ops.setNodeAccel",
                                       "ops.setNodeDisp", "ops.setNodeVel", "ops.system", "ops.test", "ops.timeSeries",
                                       "ops.uniaxialMaterial", "ops.wipe", "print", "return", "sys.exit", "t_next"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto kind = static_cast<bm::ModelKind>(1 + data[0] % 3);
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const auto bridge = bridgepound::io::parse_bridge(
        text, "fuzz.toml", {{"motion.source=\"builtin:quiet?duration=0.1&dt=0.01\"", "fuzz"}, {"motion.duration=0.1", "fuzz"}});
    const auto record = bridgepound::motion::builtin_motion("quiet?duration=0.1&dt=0.01");
    os::Options o;
    o.language = os::Language::kTcl;
    check_lines(os::script(bridge, kind, record, o), kTcl, '#');
    o.language = os::Language::kPython;
    check_lines(os::script(bridge, kind, record, o), kPython, '#');
  } catch (const bridgepound::InputError& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}
