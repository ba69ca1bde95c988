#include "toml_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <string>

namespace bridgepound::io::detail {

std::string written_text(const toml::node& n, const SourceTexts& texts) {
  const auto& src = n.source();
  if (!src.path || src.begin.line == 0 || src.begin.line != src.end.line || src.end.column <= src.begin.column)
    return {};
  const std::string* found = texts.find(*src.path);
  if (!found) return {};
  const std::string& text = *found;
  std::size_t pos = 0;
  for (toml::source_index l = 1; l < src.begin.line; ++l) {
    pos = text.find('\n', pos);
    if (pos == std::string::npos) return {};
    ++pos;
  }
  // Columns count code points from 1; step over UTF-8 continuation bytes.
  auto advance = [&](std::size_t p, toml::source_index points) {
    for (; points > 0 && p < text.size() && text[p] != '\n'; --points) {
      ++p;
      while (p < text.size() && (static_cast<unsigned char>(text[p]) & 0xC0) == 0x80) ++p;
    }
    return p;
  };
  const std::size_t first = advance(pos, src.begin.column - 1);
  const std::size_t last = advance(first, src.end.column - src.begin.column);
  return text.substr(first, last - first);
}

std::string node_text(const toml::node& n, const SourceTexts& texts) {
  if (auto s = n.as_string()) return s->get();
  if (n.is_table()) return "(a table)";
  if (n.is_array()) return "(an array)";
  if (std::string w = written_text(n, texts); !w.empty()) return w;
  std::ostringstream o;
  o << toml::toml_formatter{n};
  return o.str();
}

const toml::table* table_at(const Reader& r, const toml::table& root, const std::string& name,
                            const std::string& full) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) r.fail(n, full, "expected a table [" + full + "]");
  return n->as_table();
}

void at_most(const Reader& r, const toml::node* n, const std::string& key, double v, double most, units::Dimension d) {
  if (std::abs(v) <= most) return;
  const std::string unit = d == units::kDimensionless ? "" : " " + units::si_unit(d);
  r.fail(n, key, fmt::format("expected at most {:g}{} in magnitude (a larger value is surely a typing error)", most, unit));
}

/// A Hertz stiffness k_h in N/m^1.5: a number (SI), or "VALUE FORCE/LENGTH^1.5" such as
/// "25000 kip/in^1.5" or "2.7e10 N/m^1.5" (the unit parser has integer powers only, so the
/// "^1.5" is taken off, "VALUE FORCE/LENGTH" read as N/m and divided by sqrt(LENGTH in m)).
double hertz_stiffness(const Reader& r, const toml::node& n, const std::string& key) {
  const char* expected = "expected a Hertz stiffness in N/m^1.5: a number, or a force over a length^1.5 such as "
                         "\"25000 kip/in^1.5\" or \"2.7e10 N/m^1.5\"";
  const auto* s = n.as_string();
  if (!s) {
    if (!n.is_number()) r.fail(&n, key, expected);
    return r.number(n, key, units::kDimensionless);
  }
  std::string text = s->get();
  while (!text.empty() && text.back() == ' ') text.pop_back();
  const std::string pow = "^1.5";
  const auto slash = text.rfind('/');
  if (text.size() <= pow.size() || text.compare(text.size() - pow.size(), pow.size(), pow) != 0 ||
      slash == std::string::npos)
    r.fail(&n, key, expected);
  const std::string base = text.substr(0, text.size() - pow.size());
  const std::string length_unit = base.substr(slash + 1);
  double v = 0.0;
  try {
    const double per_length = units::parse_si(base, units::kStiffness);
    const double length_m = units::parse_si("1 " + length_unit, units::kLength);
    v = per_length / std::sqrt(length_m);
  } catch (const std::invalid_argument&) {
    r.fail(&n, key, expected);
  }
  if (!std::isfinite(v)) r.fail(&n, key, "expected a finite number");
  return v;
}

}  // namespace bridgepound::io::detail
