/// Readers of ground-motion text: PEER AT2, two-column (time, acceleration) and
/// single-column (acceleration only, dt given). Every error names the file and the line.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/motion/ground_motion.hpp"
#include "bridgepound/units/units.hpp"
#include "readers.hpp"

namespace bridgepound::motion {

namespace {

constexpr const char* kAt2Layout =
    "a PEER AT2 file: 4 header lines (title, event/station, units, 'NPTS= N, DT= dt SEC' or "
    "'N dt NPTS, DT'), then N accelerations separated by whitespace";

/// A line of the text (without its end-of-line characters) and its 1-based number.
struct Line {
  std::string_view text;
  long number = 0;
};

/// Splits on '\n', strips a trailing '\r' (CRLF files) and a leading UTF-8 byte-order mark.
/// A final newline does not start an extra (empty) line.
std::vector<Line> split_lines(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<Line> lines;
  long number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({line, ++number});
    start = end + 1;
  }
  return lines;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v' || c == '\r'; }

bool is_alpha(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

char to_upper(char c) { return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c; }

std::string upper(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), to_upper);
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits a line into tokens separated by whitespace (and by commas when `commas`).
std::vector<std::string_view> tokens_of(std::string_view line, bool commas) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  const auto is_sep = [commas](char c) { return is_space(c) || (commas && c == ','); };
  while (i < line.size()) {
    while (i < line.size() && is_sep(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_sep(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

enum class NumberStatus { kOk, kNotNumber, kNotFinite };

/// Parses a whole token as a double with std::from_chars (locale-independent). Accepts a
/// leading '+' (which from_chars does not) and a leading dot (".2556093E-02").
NumberStatus parse_number(std::string_view token, double& value) {
  if (token.size() > 1 && token.front() == '+' && token[1] != '+' && token[1] != '-') {
    token.remove_prefix(1);
  }
  if (token.empty()) return NumberStatus::kNotNumber;
  const char* first = token.data();
  const char* last = first + token.size();
  const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
  if (ptr != last) return NumberStatus::kNotNumber;
  if (ec == std::errc::result_out_of_range) return NumberStatus::kNotFinite;
  if (ec != std::errc()) return NumberStatus::kNotNumber;
  return std::isfinite(value) ? NumberStatus::kOk : NumberStatus::kNotFinite;
}

bool is_number(std::string_view token) {
  double v = 0.0;
  return parse_number(token, v) != NumberStatus::kNotNumber;
}

std::string format_double(double v) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

[[noreturn]] void fail(const std::string& file, long line, std::string_view value,
                       std::string expected) {
  throw InputError(InputErrorInfo{file, line, "", std::string(value), std::move(expected)});
}

/// Parses a data token, throwing for non-numeric or non-finite ones.
double data_value(std::string_view token, const std::string& name, long line,
                  const char* what) {
  double v = 0.0;
  switch (parse_number(token, v)) {
    case NumberStatus::kOk:
      return v;
    case NumberStatus::kNotFinite:
      fail(name, line, token, std::string("a finite number (") + what + "), not NaN, inf or out of range");
    case NumberStatus::kNotNumber:
      break;
  }
  fail(name, line, token, std::string("a number (") + what + ")");
}

/// An acceleration token converted to m/s2: a value finite in the file's units can
/// overflow in SI (1.7e308 g), which is refused like a non-finite one.
double accel_value(std::string_view token, const std::string& name, long line, const char* what,
                   AccelUnits units) {
  const double v = accel_to_si(data_value(token, name, line, what), units);
  if (!std::isfinite(v)) {
    fail(name, line, token, std::string("a finite number (") + what +
                                "), not one that overflows when converted to m/s2");
  }
  return v;
}

/// A time step must be positive and finite, and so must its reciprocal (the excitation
/// divides by it): subnormal steps such as 1e-320 s are refused.
bool usable_dt(double dt) { return dt >= limits::kRecordDtMin_s && dt <= limits::kRecordDtMax_s; }

/// "of 1e-06 to 10 s", the sample intervals a record may have.
std::string dt_range() {
  return "of " + format_double(limits::kRecordDtMin_s) + " to " + format_double(limits::kRecordDtMax_s) + " s";
}

/// The record's duration, (points - 1) dt, must be finite too (dt = 1e308 s, 5 points).
void check_duration(const GroundMotion& m, const std::string& name, long line) {
  if (!std::isfinite(m.duration_s())) {
    fail(name, line, format_double(m.dt_s),
         "a time step for which the record's duration, (" + std::to_string(m.points()) +
             " points - 1) x dt, is finite");
  }
}

bool is_comment_or_blank(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#' || t.front() == '%';
}

// ---- AT2 ----------------------------------------------------------------------------

struct NptsDt {
  long long npts = 0;
  double dt_s = 0.0;
};

/// Skips blanks from `i` in `s`.
std::size_t skip_blanks(const std::string& s, std::size_t i) {
  while (i < s.size() && is_space(s[i])) ++i;
  return i;
}

/// Reads the token of number characters starting at `i` (digits, '.', signs, exponent).
std::string_view number_token(const std::string& s, std::size_t i) {
  std::size_t j = i;
  while (j < s.size() && ((s[j] >= '0' && s[j] <= '9') || s[j] == '.' || s[j] == '+' ||
                          s[j] == '-' || s[j] == 'E')) {
    ++j;
  }
  return std::string_view(s).substr(i, j - i);
}

long long parse_npts(std::string_view token, const std::string& name, long line) {
  long long n = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), n);
  if (ec != std::errc() || ptr != token.data() + token.size() || n <= 0) {
    fail(name, line, token, "NPTS as a positive whole number of samples");
  }
  return n;
}

double parse_dt(std::string_view token, const std::string& name, long line) {
  double dt = 0.0;
  if (parse_number(token, dt) != NumberStatus::kOk || !usable_dt(dt)) {
    fail(name, line, token, "DT as the record's sample interval, in seconds, " + dt_range());
  }
  return dt;
}

/// Line 4 of an AT2 file: "NPTS=  4000, DT= .01000 SEC", "NPTS =   7500 , DT =   .020 SEC ,",
/// "NPTS=   5372, DT=   .0100 SEC,   0 POLE @ ..." or "4000    0.0100    NPTS, DT".
NptsDt parse_npts_dt(const Line& line, const std::string& name) {
  const std::string u = upper(line.text);
  const std::size_t npts_pos = u.find("NPTS");
  const std::string expected = std::string("line 4 to give NPTS and DT (") + kAt2Layout + ")";
  if (npts_pos == std::string::npos || u.find("DT") == std::string::npos) {
    fail(name, line.number, trim(line.text), expected);
  }
  NptsDt out;
  std::size_t i = skip_blanks(u, npts_pos + 4);
  if (i < u.size() && u[i] == '=') {
    // Keyword form: NPTS = n ... DT = dt.
    out.npts = parse_npts(number_token(u, skip_blanks(u, i + 1)), name, line.number);
    std::size_t dt_pos = 0;
    std::size_t search = 0;
    std::size_t eq = std::string::npos;
    while ((dt_pos = u.find("DT", search)) != std::string::npos) {
      const std::size_t k = skip_blanks(u, dt_pos + 2);
      const bool word_start = dt_pos == 0 || !is_alpha(u[dt_pos - 1]);
      if (word_start && k < u.size() && u[k] == '=') {
        eq = k;
        break;
      }
      search = dt_pos + 2;
    }
    if (eq == std::string::npos) fail(name, line.number, trim(line.text), expected);
    const std::size_t at = skip_blanks(u, eq + 1);
    const std::string_view token = number_token(u, at);
    out.dt_s = parse_dt(token, name, line.number);
    // The unit written after it, if any: seconds, or milliseconds; any other is refused.
    std::size_t w = skip_blanks(u, at + token.size());
    const std::size_t w0 = w;
    while (w < u.size() && is_alpha(u[w])) ++w;
    const std::string unit = u.substr(w0, w - w0);
    if (unit == "MSEC" || unit == "MS" || unit == "MILLISEC" || unit == "MILLISECONDS") {
      out.dt_s = parse_dt(format_double(out.dt_s / 1000.0), name, line.number);
    } else if (!unit.empty() && unit != "SEC" && unit != "SECS" && unit != "S" && unit != "SECOND" &&
               unit != "SECONDS") {
      fail(name, line.number, std::string_view(line.text).substr(w0, w - w0),
           "DT's unit as SEC (seconds) or MSEC (milliseconds), or none (seconds)");
    }
    return out;
  }
  // Numbers-first form: "4000    0.0100    NPTS, DT".
  const std::vector<std::string_view> before =
      tokens_of(std::string_view(u).substr(0, npts_pos), true);
  if (before.size() != 2) fail(name, line.number, trim(line.text), expected);
  out.npts = parse_npts(before[0], name, line.number);
  out.dt_s = parse_dt(before[1], name, line.number);
  return out;
}

/// An acceleration unit as header lines spell it ("G", "GAL", "CM/S/S", "(CM/S2)", "IN/S/S").
std::optional<AccelUnits> header_unit(const std::string& word) {
  static const char* const kG[] = {"G", "GS"};
  static const char* const kGal[] = {"GAL", "GALS"};
  static const char* const kPer2[] = {"/S/S", "/S^2", "/S2", "/S**2", "/SEC/SEC", "/SEC^2", "/SEC2", "/SEC**2"};
  const auto in = [&word](const auto& list) {
    return std::any_of(std::begin(list), std::end(list), [&word](const char* s) { return word == s; });
  };
  if (in(kG)) return AccelUnits::kG;
  if (in(kGal)) return AccelUnits::kCentimetersPerSecond2;
  const std::size_t slash = word.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const std::string length = word.substr(0, slash), per = word.substr(slash);
  if (!std::any_of(std::begin(kPer2), std::end(kPer2), [&per](const char* s) { return per == s; })) return std::nullopt;
  if (length == "M") return AccelUnits::kMetersPerSecond2;
  if (length == "CM") return AccelUnits::kCentimetersPerSecond2;
  if (length == "IN") return AccelUnits::kInchesPerSecond2;
  if (length == "FT") return AccelUnits::kFeetPerSecond2;
  return std::nullopt;
}

/// Units named on an AT2 header line: the word after UNIT(S) [OF|ARE|IN|IS] ("ACCELERATION
/// TIME SERIES IN UNITS OF G", "The units are (g)"), which must be one; or else any word of
/// the line that is one ("ACCELERATION IN GAL", "(CM/S/S)"), where one unit is named.
/// Nothing where the line names none: motion.units then.
std::optional<AccelUnits> parse_units(const Line& line, const std::string& name) {
  const std::string u = upper(line.text);
  const auto is_unit_char = [](char c) {
    return is_alpha(c) || (c >= '0' && c <= '9') || c == '/' || c == '^' || c == '*';
  };
  std::vector<std::string> words;
  for (std::size_t i = 0; i < u.size();) {
    while (i < u.size() && !is_unit_char(u[i])) ++i;
    const std::size_t start = i;
    while (i < u.size() && is_unit_char(u[i])) ++i;
    if (i > start) words.push_back(u.substr(start, i - start));
  }
  const char* expected =
      "acceleration units on header line 3: G, CM/S/S (CM/S^2, CM/S2, CM/SEC/SEC, GAL), M/S/S (M/S^2, M/S2), "
      "IN/S/S (IN/S^2, IN/S2) or FT/S/S (FT/S^2, FT/S2)";
  for (std::size_t w = 0; w < words.size(); ++w) {
    if (words[w] != "UNIT" && words[w] != "UNITS") continue;
    std::size_t k = w + 1;
    while (k < words.size() && (words[k] == "OF" || words[k] == "ARE" || words[k] == "IN" || words[k] == "IS")) ++k;
    if (k < words.size())
      if (const auto found = header_unit(words[k])) return found;
    fail(name, line.number, k < words.size() ? std::string_view(words[k]) : trim(line.text), expected);
  }
  std::optional<AccelUnits> found;
  for (const auto& w : words) {
    const auto unit = header_unit(w);
    if (!unit) continue;
    if (found && *found != *unit)
      fail(name, line.number, trim(line.text), std::string("one unit of acceleration on header line 3; it names ") +
                                                  accel_units_name(*found) + " and " + accel_units_name(*unit));
    found = unit;
  }
  return found;
}

/// First line of the header that names the event: line 2 of PEER files (line 1 is the
/// agency's "... STRONG MOTION DATABASE RECORD"), line 1 of hand-written headers.
std::string at2_description(const std::vector<Line>& lines) {
  const std::string first = upper(lines[0].text);
  const std::string_view l1 = trim(lines[0].text);
  const std::string_view l2 = trim(lines[1].text);
  if (l1.empty() || first.find("STRONG MOTION") != std::string::npos ||
      first.find("STRONG-MOTION") != std::string::npos || first.find("PEER") == 0) {
    return std::string(l2.empty() ? l1 : l2);
  }
  return std::string(l1);
}

}  // namespace

namespace detail {

GroundMotion parse_at2_with_default_units(const std::string& text, const std::string& name,
                                          AccelUnits default_units) {
  const std::vector<Line> lines = split_lines(text);
  if (lines.size() < 4) {
    fail(name, static_cast<long>(lines.size()), "",
         std::string(kAt2Layout) + "; the file has only " + std::to_string(lines.size()) +
             " line(s)");
  }
  const NptsDt header = parse_npts_dt(lines[3], name);
  const AccelUnits units = parse_units(lines[2], name).value_or(default_units);

  GroundMotion m;
  m.description = at2_description(lines);
  m.dt_s = header.dt_s;
  // Reserve no more than the text could hold, whatever NPTS claims.
  m.accel_m_s2.reserve(static_cast<std::size_t>(
      std::min<long long>(header.npts, static_cast<long long>(text.size() / 2 + 1))));
  long long count = 0;
  for (std::size_t li = 4; li < lines.size(); ++li) {
    for (const std::string_view token : tokens_of(lines[li].text, false)) {
      if (count == header.npts) {
        fail(name, lines[li].number, token,
             "no more than NPTS = " + std::to_string(header.npts) +
                 " values (line 4); this is value " + std::to_string(count + 1));
      }
      m.accel_m_s2.push_back(accel_value(token, name, lines[li].number, "an acceleration", units));
      ++count;
    }
  }
  if (count < header.npts) {
    fail(name, lines.back().number, "",
         "NPTS = " + std::to_string(header.npts) + " values (line 4), found only " +
             std::to_string(count) + " before the end of the file");
  }
  check_duration(m, name, lines[3].number);
  return m;
}

Format detect_format(const std::string& text) {
  const std::vector<Line> lines = split_lines(text);
  const std::size_t header_lines = std::min<std::size_t>(4, lines.size());
  for (std::size_t i = 0; i < header_lines; ++i) {
    const std::string u = upper(lines[i].text);
    if (u.find("NPTS") != std::string::npos && u.find("DT") != std::string::npos) {
      return Format::kAt2;
    }
  }
  if (lines.size() >= 4) {
    const std::string first = upper(lines[0].text);
    if (first.find("PEER") != std::string::npos ||
        first.find("STRONG MOTION") != std::string::npos) {
      return Format::kAt2;
    }
  }
  for (const Line& line : lines) {
    if (is_comment_or_blank(line.text)) continue;
    const std::vector<std::string_view> tokens = tokens_of(line.text, true);
    const bool numeric = std::all_of(tokens.begin(), tokens.end(), is_number);
    if (!numeric && line.number == 1) continue;  // a header row such as "time,accel"
    return (numeric && tokens.size() == 2) ? Format::kTwoColumn : Format::kSingleColumn;
  }
  return Format::kSingleColumn;
}

}  // namespace detail

GroundMotion parse_at2(const std::string& text, const std::string& name) {
  return detail::parse_at2_with_default_units(text, name, AccelUnits::kG);
}

GroundMotion parse_two_column(const std::string& text, const std::string& name,
                              AccelUnits units) {
  std::vector<double> times;
  std::vector<double> values;
  std::vector<long> line_numbers;
  for (const Line& line : split_lines(text)) {
    if (is_comment_or_blank(line.text)) continue;
    const std::vector<std::string_view> tokens = tokens_of(line.text, true);
    if (line.number == 1 && !std::all_of(tokens.begin(), tokens.end(), is_number)) {
      continue;  // header row, e.g. "time_s, accel_g"
    }
    for (const std::string_view token : tokens) {
      data_value(token, name, line.number, "time or acceleration");
    }
    if (tokens.size() != 2) {
      fail(name, line.number, trim(line.text),
           "two numbers per line, time (s) and acceleration; found " +
               std::to_string(tokens.size()));
    }
    times.push_back(data_value(tokens[0], name, line.number, "time"));
    values.push_back(accel_value(tokens[1], name, line.number, "acceleration", units));
    line_numbers.push_back(line.number);
  }
  if (times.size() < 2) {
    fail(name, line_numbers.empty() ? 0 : line_numbers.back(), "",
         "at least two lines 'time acceleration' (found " + std::to_string(times.size()) + ")");
  }
  const double t0 = times[0];
  const double dt = times[1] - t0;
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] < times[i - 1]) {
      fail(name, line_numbers[i], format_double(times[i]),
           "increasing times: decreasing time after " + format_double(times[i - 1]) + " s");
    }
    if (!(times[i] > times[i - 1])) {
      fail(name, line_numbers[i], format_double(times[i]),
           "increasing times: time repeated (" + format_double(times[i - 1]) + " s)");
    }
    const double expected_t = t0 + static_cast<double>(i) * dt;
    if (std::fabs(times[i] - expected_t) > 1e-6 * dt) {
      fail(name, line_numbers[i], format_double(times[i]),
           "a uniform time step of " + format_double(dt) + " s (lines " +
               std::to_string(line_numbers[0]) + "-" + std::to_string(line_numbers[1]) +
               "), i.e. t = " + format_double(expected_t) + " s: non-uniform time step");
    }
  }
  if (!usable_dt(dt)) {
    fail(name, line_numbers[1], format_double(times[1]),
         "a time step (second time minus first) " + dt_range() + "; got " + format_double(dt) + " s");
  }
  GroundMotion m;
  m.dt_s = dt;
  m.accel_m_s2 = std::move(values);
  check_duration(m, name, line_numbers.back());
  m.description = "two-column record (time, acceleration), dt " + format_double(dt) + " s";
  if (t0 != 0.0) {
    m.description += "; times re-based: the first time, " + format_double(t0) + " s, is t = 0";
  }
  return m;
}

GroundMotion parse_single_column(const std::string& text, const std::string& name,
                                 AccelUnits units, double dt_s) {
  if (!usable_dt(dt_s)) {
    throw InputError(InputErrorInfo{
        name, 0, "motion.dt", dt_s == 0.0 ? std::string() : format_double(dt_s),
        "the record's sample interval in seconds, " + dt_range() + ", which a single-column record does not give "
        "(motion.dt; not analysis.dt or --dt, the analysis step)"});
  }
  GroundMotion m;
  m.dt_s = dt_s;
  for (const Line& line : split_lines(text)) {
    if (is_comment_or_blank(line.text)) continue;
    for (const std::string_view token : tokens_of(line.text, true)) {
      m.accel_m_s2.push_back(accel_value(token, name, line.number, "an acceleration", units));
    }
  }
  if (m.accel_m_s2.empty()) fail(name, 0, "", "at least one acceleration value (the file has none)");
  check_duration(m, name, 0);
  m.description = "single-column record, dt " + format_double(dt_s) + " s";
  return m;
}

}  // namespace bridgepound::motion
