#include "bridgepound/io/bridge_file.hpp"

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <type_traits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/units/units.hpp"
#include "toml_input.hpp"

namespace bridgepound::io {
namespace {

namespace fs = std::filesystem;
using units::Dimension;

using Keys = std::initializer_list<std::string_view>;

/// An abutment side's keys; bit i of a SideKeys set is kSideKeys[i].
constexpr std::array<std::string_view, 10> kSideKeys = {
    "gap", "stiffness", "tension_stiffness", "mass", "damping", "restitution",
    "equivalent_damping", "equivalent_damping_ratio", "impact_stiffness", "hertz_stiffness"};
using SideKeys = std::bitset<kSideKeys.size()>;
constexpr std::size_t side_key(std::string_view k) {
  for (std::size_t i = 0; i < kSideKeys.size(); ++i)
    if (kSideKeys[i] == k) return i;
  throw std::logic_error("not a side key");
}
constexpr std::array<std::string_view, 2> kInitialSideKeys = {"abutment_velocity", "abutment_displacement"};

/// The text of each parsed source by its name (the file, or "--set KEY=VALUE"), so that
/// messages can quote a value as the user wrote it ("0.05", not "0.050000000000000003").
/// A sweep's case adds its own overrides' texts to those of the file and the overrides all
/// its cases share, which it looks up without copying them (`base`).
class SourceTexts {
 public:
  explicit SourceTexts(const SourceTexts* base = nullptr) : base_(base) {}
  void add(const std::string& name, std::string text) { own_[name] = std::move(text); }
  /// The same for a text that outlives this object (a sweep's cached override), uncopied.
  void refer(const std::string& name, const std::string& text) { refs_.emplace_back(&name, &text); }
  const std::string* find(const std::string& name) const {
    if (const auto it = own_.find(name); it != own_.end()) return &it->second;
    for (auto it = refs_.rbegin(); it != refs_.rend(); ++it)
      if (*it->first == name) return it->second;
    return base_ ? base_->find(name) : nullptr;
  }

 private:
  const SourceTexts* base_;
  std::map<std::string, std::string> own_;
  std::vector<std::pair<const std::string*, const std::string*>> refs_;
};

/// The characters of the source that `n` was parsed from, or "" if unknown.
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

/// Reads values out of the parsed document, turning every problem into an InputError that
/// names where the value came from (the file and line, or the --set option).
class Reader {
 public:
  Reader(std::string file, const SourceTexts& texts) : file_(std::move(file)), texts_(texts) {}

  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& expected) const {
    InputErrorInfo info{file_, 0, key, n ? node_text(*n, texts_) : "", expected};
    if (n) {
      const auto& src = n->source();
      if (src.path && *src.path != file_) info.file = *src.path;  // from --set
      else info.line = static_cast<long>(src.begin.line);
    }
    throw InputError(info);
  }

  /// Where a value was written: the file and its line, or the option that set it.
  model::Origin origin(const toml::node& n) const {
    const auto& src = n.source();
    if (src.path && *src.path != file_) return {*src.path, 0};
    return {file_, static_cast<long>(src.begin.line)};
  }

  bool from_override(const toml::node& n) const {
    const auto& src = n.source();
    return src.path && *src.path != file_;
  }

  double number(const toml::node& n, const std::string& key, Dimension dim) const {
    double v = 0.0;
    if (auto i = n.as_integer()) v = static_cast<double>(i->get());
    else if (auto f = n.as_floating_point()) v = f->get();
    else if (auto s = n.as_string()) {
      try {
        v = units::parse_si(s->get(), dim);
      } catch (const std::invalid_argument& e) {
        fail(&n, key, std::string(e.what()));
      }
    } else {
      fail(&n, key, "expected " + units::describe(dim) + ": a number or a string with a unit");
    }
    if (!std::isfinite(v)) fail(&n, key, "expected a finite number");
    return v;
  }

  std::string string(const toml::node& n, const std::string& key) const {
    if (auto s = n.as_string()) return s->get();
    fail(&n, key, "expected a string");
  }

  long integer(const toml::node& n, const std::string& key) const {
    if (auto i = n.as_integer()) return static_cast<long>(i->get());
    fail(&n, key, "expected a whole number");
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  const SourceTexts& texts_;
};

/// Every key of t is one of `allowed` (or of `more`), else an error that lists them in
/// alphabetical order.
template <class Allowed = Keys>
void check_keys(const Reader& r, const toml::table& t, const std::string& prefix, const Allowed& allowed,
                Keys more = {}) {
  for (const auto& [k, v] : t) {
    const std::string_view key = k.str();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end() ||
        std::find(more.begin(), more.end(), key) != more.end())
      continue;
    std::vector<std::string_view> all(allowed.begin(), allowed.end());
    all.insert(all.end(), more.begin(), more.end());
    std::sort(all.begin(), all.end());
    std::string list;
    for (const auto a : all) list += (list.empty() ? "" : ", ") + std::string(a);
    r.fail(&v, prefix + std::string(key),
           (prefix.empty() ? std::string("unknown key at the top level")
                           : "unknown key in [" + prefix.substr(0, prefix.size() - 1) + "]") +
               "; expected one of: " + list);
  }
}

const toml::table* table_at(const Reader& r, const toml::table& root, const std::string& name,
                            const std::string& full) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) r.fail(n, full, "expected a table [" + full + "]");
  return n->as_table();
}

/// What applying overrides changed in a table, to put it back (BridgeCases): the nodes
/// replaced are moved out and back, so they keep their source regions (a copy of a toml++
/// node drops them, and with them every line number of an error message).
class UndoLog {
 public:
  UndoLog() = default;
  UndoLog(const UndoLog&) = delete;
  UndoLog& operator=(const UndoLog&) = delete;
  ~UndoLog() { restore(); }
  /// Before dst[key] is replaced or inserted; with `from`, the node that replaces it is
  /// moved from from[key] (a cached override), and restore() moves it back there.
  void before_assign(toml::table& dst, const toml::key& key, toml::table* from = nullptr) {
    Entry e{&dst, std::string(key.str()), nullptr, from};
    if (toml::node* n = dst.get(key))
      n->visit([&](auto& x) { e.old = std::make_unique<std::remove_cvref_t<decltype(x)>>(std::move(x)); });
    entries_.push_back(std::move(e));
  }
  void restore() noexcept {
    for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) {
      if (it->from)
        if (toml::node* n = it->dst->get(it->key))
          n->visit([&](auto& x) { it->from->insert_or_assign(it->key, std::move(x)); });
      if (it->old) it->old->visit([&](auto& x) { it->dst->insert_or_assign(it->key, std::move(x)); });
      else it->dst->erase(it->key);
    }
    entries_.clear();
  }

 private:
  struct Entry {
    toml::table* dst;
    std::string key;
    std::unique_ptr<toml::node> old;  ///< null: the key was not there
    toml::table* from;                ///< where the assigned node goes back to, or null
  };
  std::vector<Entry> entries_;
};

/// An override parsed: the one-key table it sets, the text it was parsed from and the name
/// its values' source regions carry.
struct ParsedOverride {
  std::string where, text;
  toml::table snippet;
  bool in_use = false;  ///< (BridgeCases' cache) its values are in the table now
};

ParsedOverride parse_override(const Override& o) {
  const std::string& option = o.assignment;
  const std::string where = o.origin.empty() ? "--set " + option : o.origin;
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError({"command line", 0, where, option, "expected KEY=VALUE, e.g. abutments.gap=0.03"});
  std::string key = option.substr(0, eq);
  std::string value = option.substr(eq + 1);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  while (!value.empty() && value.front() == ' ') value.erase(0, 1);
  toml::table snippet;
  std::string snippet_text = key + " = " + value;
  try {
    snippet = toml::parse(snippet_text, where);
  } catch (const toml::parse_error&) {
    // Not a TOML value: take it as a string (paths, builtin:... sources).
    std::ostringstream quoted;
    quoted << toml::value<std::string>(value);
    snippet_text = key + " = " + quoted.str();
    try {
      snippet = toml::parse(snippet_text, where);
    } catch (const toml::parse_error&) {
      throw InputError({"command line", 0, where, option,
                        "expected KEY=VALUE with KEY a dotted bridge-file key, e.g. abutments.left.gap=0.03"});
    }
  }
  return {where, snippet_text, std::move(snippet)};
}

/// Merges a parsed override into root: walks the dotted path and replaces the leaf, its
/// node moved out of p.snippet. With `cached`, undo moves it back (p is kept for later
/// cases) and texts refers to p's text instead of copying it.
void merge_override(toml::table& root, ParsedOverride& p, SourceTexts& texts, UndoLog* undo, bool cached) {
  const std::string& where = p.where;
  if (cached) texts.refer(p.where, p.text);
  else texts.add(p.where, p.text);
  std::function<void(toml::table&, toml::table&, const std::string&)> merge =
      [&](toml::table& dst, toml::table& src, const std::string& prefix) {
        for (auto& [k, v] : src) {
          const std::string full = prefix + std::string(k.str());
          if (auto* sub = v.as_table()) {
            toml::node* existing = dst.get(k);
            if (existing && !existing->is_table())
              throw InputError({where, 0, full, node_text(*existing, texts),
                                "is a value in the bridge file, not a table"});
            if (!existing) {
              if (undo) undo->before_assign(dst, k);
              dst.insert_or_assign(k, toml::table{});
              existing = dst.get(k);
            }
            merge(*existing->as_table(), *sub, full + ".");
          } else {
            if (undo) undo->before_assign(dst, k, cached ? &src : nullptr);
            dst.insert_or_assign(k, std::move(v));
          }
        }
      };
  merge(root, p.snippet, "");
}

/// Keys of one table that say the same thing two ways: an override of one replaces the
/// file's other.
constexpr std::array<std::pair<std::string_view, std::string_view>, 2> kOneOf = {
    std::pair<std::string_view, std::string_view>{"equivalent_damping", "equivalent_damping_ratio"},
    std::pair<std::string_view, std::string_view>{"damping", "damping_ratio"}};

/// What an override means where the file says it more specifically: it sets every side it
/// stands for. An override of abutments.K (or initial.K) removes the file's
/// abutments.left.K and abutments.right.K (and, for the two ways of giving a damper, the
/// other way too), and an override of one of kOneOf's keys removes the file's other in its
/// table. Keys set by overrides are never removed: a more specific override still wins.
void clear_shadowed(toml::table& root, const std::string& file, UndoLog* undo) {
  auto from_file = [&](const toml::node* n) {
    const auto& src = n->source();
    return !src.path || *src.path == file;
  };
  auto erase_from_file = [&](toml::table& t, std::string_view key) {
    const toml::node* n = t.get(key);
    if (!n || !from_file(n)) return;
    const toml::key k(key);
    if (undo) undo->before_assign(t, k);
    t.erase(key);
  };
  auto other_way = [](std::string_view key) -> std::string_view {
    for (const auto& [a, b] : kOneOf) {
      if (key == a) return b;
      if (key == b) return a;
    }
    return {};
  };
  // Within one table: an override of one way removes the file's other way.
  auto one_table = [&](toml::table& t) {
    for (const auto& [a, b] : kOneOf) {
      const toml::node* na = t.get(a);
      const toml::node* nb = t.get(b);
      if (na && nb && !from_file(na)) erase_from_file(t, b);
      else if (na && nb && !from_file(nb)) erase_from_file(t, a);
    }
  };
  for (const char* table : {"abutments", "initial", "pier"}) {
    toml::table* t = root.get(table) ? root.get(table)->as_table() : nullptr;
    if (!t) continue;
    one_table(*t);
    for (const char* side : {"left", "right"}) {
      toml::table* st = t->get(side) ? t->get(side)->as_table() : nullptr;
      if (!st) continue;
      one_table(*st);
      std::vector<std::string> common;  // the common keys an override set
      for (const auto& [k, v] : *t)
        if (!v.is_table() && !from_file(&v)) common.emplace_back(k.str());
      for (const auto& k : common) {
        erase_from_file(*st, k);
        if (const std::string_view o = other_way(k); !o.empty()) erase_from_file(*st, o);
      }
    }
  }
}

void apply_override(toml::table& root, const Override& o, SourceTexts& texts, UndoLog* undo = nullptr) {
  ParsedOverride p = parse_override(o);
  merge_override(root, p, texts, undo, false);
}

motion::Format parse_format(const Reader& r, const toml::node& n) {
  const std::string s = r.string(n, "motion.format");
  if (s == "auto") return motion::Format::kAuto;
  if (s == "at2") return motion::Format::kAt2;
  if (s == "two-column") return motion::Format::kTwoColumn;
  if (s == "single-column") return motion::Format::kSingleColumn;
  r.fail(&n, "motion.format", "expected one of: auto, at2, two-column, single-column");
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

/// A value above the largest its key takes (core/limits.hpp) is an error: surely a typing
/// error, and its products (sqrt(k m), k g) could overflow and be blamed on another key.
void at_most(const Reader& r, const toml::node* n, const std::string& key, double v, double most, Dimension d) {
  if (std::abs(v) <= most) return;
  const std::string unit = d == units::kDimensionless ? "" : " " + units::si_unit(d);
  r.fail(n, key, fmt::format("expected at most {:g}{} in magnitude (a larger value is surely a typing error)", most, unit));
}

void read_side(const Reader& r, const toml::table& t, const std::string& prefix,
               model::AbutmentSpec& a, SideKeys& given) {
  auto num = [&](const char* k, Dimension d, auto&& check, double most) -> std::optional<double> {
    const toml::node* n = t.get(k);
    if (!n) return std::nullopt;
    const double v = r.number(*n, prefix + k, d);
    check(n, prefix + k, v);
    at_most(r, n, prefix + k, v, most, d);
    given.set(side_key(k));
    return v;
  };
  auto non_negative = [&](const toml::node* n, const std::string& key, double v) {
    if (v < 0.0) r.fail(n, key, "expected a value >= 0");
  };
  auto positive = [&](const toml::node* n, const std::string& key, double v) {
    if (v <= 0.0) r.fail(n, key, "expected a value > 0");
  };
  auto unit_interval = [&](const toml::node* n, const std::string& key, double v) {
    if (v < 0.0 || v > 1.0) r.fail(n, key, "expected a coefficient of restitution 0 <= e <= 1");
  };
  using namespace limits;
  if (auto v = num("gap", units::kLength, non_negative, kGap_m)) a.gap_m = *v;
  if (auto v = num("stiffness", units::kStiffness, non_negative, kStiffness_N_per_m)) a.stiffness_N_per_m = *v;
  if (auto v = num("tension_stiffness", units::kStiffness, non_negative, kStiffness_N_per_m))
    a.tension_stiffness_N_per_m = *v;
  if (auto v = num("mass", units::kMass, positive, kMass_kg)) a.mass_kg = *v;
  if (auto v = num("damping", units::kDampingCoefficient, non_negative, kDamping_N_s_per_m)) a.damping_N_s_per_m = *v;
  if (auto v = num("restitution", units::kDimensionless, unit_interval, 1.0)) a.restitution = *v;
  if (auto v = num("equivalent_damping", units::kDampingCoefficient, non_negative, kDamping_N_s_per_m))
    a.equivalent_damping_N_s_per_m = *v;
  if (auto v = num("equivalent_damping_ratio", units::kDimensionless, non_negative, kDampingRatio))
    a.equivalent_damping_ratio = *v;
  if (auto v = num("impact_stiffness", units::kStiffness, positive, kStiffness_N_per_m)) a.impact_stiffness_N_per_m = *v;
  if (const toml::node* n = t.get("hertz_stiffness")) {
    const double v = hertz_stiffness(r, *n, prefix + "hertz_stiffness");
    positive(n, prefix + "hertz_stiffness", v);
    if (v > kHertzStiffness_N_per_m1_5)
      r.fail(n, prefix + "hertz_stiffness", fmt::format("expected at most {:g} N/m^1.5 (a larger one is surely a "
                                                        "typing error)", kHertzStiffness_N_per_m1_5));
    a.hertz_stiffness_N_per_m1_5 = v;
    given.set(side_key("hertz_stiffness"));
  }
  if (const toml::node* n = t.get("equivalent_damping"); n && t.get("equivalent_damping_ratio"))
    r.fail(n, prefix + "equivalent_damping", "give equivalent_damping or equivalent_damping_ratio, not both");
}

model::BridgeSpec read_bridge(const toml::table& root, const SourceTexts& texts, const std::string& name,
                              const std::string& base_dir);

}  // namespace

model::BridgeSpec parse_bridge(const std::string& text, const std::string& name,
                               const std::vector<Override>& overrides,
                               const std::string& base_dir) {
  toml::table root = parse_toml(text, name);
  SourceTexts texts;
  texts.add(name, text);
  for (const auto& o : overrides) apply_override(root, o, texts);
  clear_shadowed(root, name, nullptr);
  return read_bridge(root, texts, name, base_dir);
}

struct BridgeCases::Impl {
  std::string name, base_dir;
  toml::table root;  ///< as parsed, with the shared overrides applied
  SourceTexts texts;  ///< the file's and the shared overrides'
  /// Each case's overrides as parsed, by assignment and origin: a sweep's values recur
  /// from case to case (a grid's), and parsing is most of applying one.
  std::map<std::pair<std::string, std::string>, ParsedOverride> parsed;
  static constexpr std::size_t kMaxParsed = 4096;
};

BridgeCases::BridgeCases(const std::string& text, const std::string& name, const std::string& base_dir,
                         const std::vector<Override>& shared)
    : impl_(std::make_unique<Impl>(Impl{name, base_dir, parse_toml(text, name), SourceTexts(), {}})) {
  impl_->texts.add(name, text);
  for (const auto& o : shared) apply_override(impl_->root, o, impl_->texts);
  clear_shadowed(impl_->root, name, nullptr);
}
BridgeCases::~BridgeCases() = default;

model::BridgeSpec BridgeCases::instantiate(const std::vector<Override>& overrides) {
  SourceTexts texts(&impl_->texts);
  std::vector<ParsedOverride*> in_use;
  struct Release {  // after the undo log has moved the cached values back
    std::vector<ParsedOverride*>& p;
    ~Release() {
      for (auto* q : p) q->in_use = false;
    }
  } release{in_use};
  std::vector<ParsedOverride> fresh;
  fresh.reserve(overrides.size());
  UndoLog undo;  // the table is back as it was when this returns or throws
  for (const auto& o : overrides) {
    auto it = impl_->parsed.find({o.assignment, o.origin});
    if (it == impl_->parsed.end() && impl_->parsed.size() < Impl::kMaxParsed)
      it = impl_->parsed.emplace(std::pair{o.assignment, o.origin}, parse_override(o)).first;
    if (it != impl_->parsed.end() && !it->second.in_use) {
      it->second.in_use = true;
      in_use.push_back(&it->second);
      merge_override(impl_->root, it->second, texts, &undo, true);
    } else {
      // Past the cache's size, or the same override twice in one case.
      fresh.push_back(parse_override(o));
      merge_override(impl_->root, fresh.back(), texts, &undo, false);
    }
  }
  clear_shadowed(impl_->root, impl_->name, &undo);
  return read_bridge(impl_->root, texts, impl_->name, impl_->base_dir);
}

namespace {

model::BridgeSpec read_bridge(const toml::table& root, const SourceTexts& texts, const std::string& name,
                              const std::string& base_dir) {
  const Reader r(name, texts);
  model::BridgeSpec b;
  b.file = name;
  check_keys(r, root, "", {"title", "deck", "pier", "abutments", "motion", "initial", "analysis"});

  auto missing = [&](const std::string& key, const std::string& what) {
    throw InputError({name, 0, key, "", "missing: " + what});
  };

  if (const toml::node* n = root.get("title")) b.title = r.string(*n, "title");

  // [deck]
  const toml::table* deck = table_at(r, root, "deck", "deck");
  if (!deck) missing("deck.mass", "the deck mass (kg) in [deck]");
  check_keys(r, *deck, "deck.", {"mass"});
  const toml::node* dm = deck->get("mass");
  if (!dm) missing("deck.mass", "the deck mass (kg)");
  b.deck_mass_kg = r.number(*dm, "deck.mass", units::kMass);
  at_most(r, dm, "deck.mass", b.deck_mass_kg, limits::kMass_kg, units::kMass);
  b.origins["deck.mass"] = r.origin(*dm);
  if (b.deck_mass_kg <= 0.0) r.fail(dm, "deck.mass", "expected a mass > 0");

  // [pier]
  const toml::table* pier = table_at(r, root, "pier", "pier");
  if (!pier) missing("pier.stiffness", "the pier stiffness (N/m) in [pier]");
  check_keys(r, *pier, "pier.", {"stiffness", "damping_ratio", "damping"});
  for (const auto& [k, v] : *pier) b.origins["pier." + std::string(k.str())] = r.origin(v);
  const toml::node* ps = pier->get("stiffness");
  if (!ps) missing("pier.stiffness", "the pier stiffness (N/m)");
  b.pier_stiffness_N_per_m = r.number(*ps, "pier.stiffness", units::kStiffness);
  at_most(r, ps, "pier.stiffness", b.pier_stiffness_N_per_m, limits::kStiffness_N_per_m, units::kStiffness);
  if (b.pier_stiffness_N_per_m < 0.0) r.fail(ps, "pier.stiffness", "expected a stiffness >= 0");
  const toml::node* pz = pier->get("damping_ratio");
  const toml::node* pc = pier->get("damping");
  if (pz && pc) r.fail(pc, "pier.damping", "give damping or damping_ratio, not both");
  if (pz) {
    const double z = r.number(*pz, "pier.damping_ratio", units::kDimensionless);
    if (z < 0.0 || z >= 1.0) r.fail(pz, "pier.damping_ratio", "expected 0 <= ratio < 1");
    b.pier_damping_ratio = z;
  }
  if (pc) {
    const double c = r.number(*pc, "pier.damping", units::kDampingCoefficient);
    at_most(r, pc, "pier.damping", c, limits::kDamping_N_s_per_m, units::kDampingCoefficient);
    if (c < 0.0) r.fail(pc, "pier.damping", "expected a damping coefficient >= 0");
    b.pier_damping_N_s_per_m = c;
  }

  // [abutments], [abutments.left], [abutments.right]
  const toml::table* ab = table_at(r, root, "abutments", "abutments");
  if (!ab) missing("abutments.gap", "the [abutments] table (gap and stiffness)");
  check_keys(r, *ab, "abutments.", kSideKeys, {"left", "right", "equivalent_damper", "equivalent_damping_basis"});
  if (const toml::node* n = ab->get("equivalent_damping_basis")) {
    b.origins["abutments.equivalent_damping_basis"] = r.origin(*n);
    const std::string v = r.string(*n, "abutments.equivalent_damping_basis");
    if (v == "deck-on-abutment") b.damping_basis = model::DampingBasis::kDeckOnAbutment;
    else if (v == "deck-on-pier") b.damping_basis = model::DampingBasis::kDeckOnPier;
    else if (v == "deck-on-pier-and-abutment") b.damping_basis = model::DampingBasis::kDeckOnPierAndAbutment;
    else
      r.fail(n, "abutments.equivalent_damping_basis",
             "expected \"deck-on-abutment\" (2 sqrt(k m_d), k the abutment's), \"deck-on-pier\" (k_p: the "
             "source study's) or \"deck-on-pier-and-abutment\"");
  }
  SideKeys common;
  model::AbutmentSpec both;
  read_side(r, *ab, "abutments.", both, common);
  if (const toml::node* n = ab->get("equivalent_damper")) {
    b.origins["abutments.equivalent_damper"] = r.origin(*n);
    const std::string v = r.string(*n, "abutments.equivalent_damper");
    if (v == "plain") b.damper = model::DamperVariant::kPlain;
    else if (v == "compression-only") b.damper = model::DamperVariant::kCompressionOnly;
    else r.fail(n, "abutments.equivalent_damper", "expected \"plain\" or \"compression-only\"");
  }
  for (const char* side : {"left", "right"}) {
    model::AbutmentSpec& a = std::string(side) == "left" ? b.left : b.right;
    a = both;
    SideKeys given = common;
    const std::string prefix = std::string("abutments.") + side + ".";
    const toml::table* st = table_at(r, *ab, side, "abutments." + std::string(side));
    if (st) {
      check_keys(r, *st, prefix, kSideKeys);
      SideKeys own;
      read_side(r, *st, prefix, a, own);
      // A side's damping given one way replaces the common value given the other way.
      if (own[side_key("equivalent_damping")]) a.equivalent_damping_ratio.reset();
      if (own[side_key("equivalent_damping_ratio")]) a.equivalent_damping_N_s_per_m.reset();
      given |= own;
    }
    // Where each of the side's values was written, for errors found when a model is built.
    for (const std::string_view k : kSideKeys) {
      const toml::node* n = st ? st->get(k) : nullptr;
      if (!n) n = ab->get(k);
      if (n) b.origins[prefix + std::string(k)] = r.origin(*n);
    }
    if (!given[side_key("gap")]) missing(prefix + "gap", "the gap (m): give abutments.gap or " + prefix + "gap");
    if (!given[side_key("stiffness")])
      missing(prefix + "stiffness", "the abutment stiffness (N/m): give abutments.stiffness or " + prefix + "stiffness");
    if (!given[side_key("tension_stiffness")]) a.tension_stiffness_N_per_m = a.stiffness_N_per_m;
  }

  // Damping derived from a ratio, 2 zeta sqrt(k m), must be finite too: k m overflows past
  // 1.8e308 although k and m are finite.
  if (pz && !std::isfinite(b.pier_damping()))
    r.fail(pz, "pier.damping_ratio",
           "a damping ratio for which 2 zeta sqrt(pier.stiffness x deck.mass) is finite "
           "(the stiffness and mass are too large)");
  for (const char* side : {"left", "right"}) {
    const model::AbutmentSpec& a = std::string(side) == "left" ? b.left : b.right;
    if (!a.equivalent_damping_ratio) continue;
    const double c = model::equivalent_damping(b, a);
    if (std::isfinite(c)) continue;
    const toml::table* st = table_at(r, *ab, side, "abutments." + std::string(side));
    const bool own = st && st->get("equivalent_damping_ratio");
    r.fail(own ? st->get("equivalent_damping_ratio") : ab->get("equivalent_damping_ratio"),
           own ? "abutments." + std::string(side) + ".equivalent_damping_ratio" : "abutments.equivalent_damping_ratio",
           "a damping ratio for which 2 zeta sqrt(k x deck.mass) is finite (k on its basis, "
           "abutments.equivalent_damping_basis) "
           "(the stiffness and mass are too large)");
  }

  // [motion]
  std::string source_dir = base_dir;
  if (const toml::table* mo = table_at(r, root, "motion", "motion")) {
    check_keys(r, *mo, "motion.", {"source", "format", "units", "dt", "scale", "duration", "pad"});
    for (const auto& [k, v] : *mo) b.origins["motion." + std::string(k.str())] = r.origin(v);
    if (const toml::node* n = mo->get("source")) {
      b.motion.source = r.string(*n, "motion.source");
      if (b.motion.source.empty()) r.fail(n, "motion.source", "expected a file path or builtin:NAME");
      if (r.from_override(*n)) source_dir = ".";
    }
    if (const toml::node* n = mo->get("format")) b.motion.format = parse_format(r, *n);
    if (const toml::node* n = mo->get("units")) {
      const auto u = motion::parse_accel_units(r.string(*n, "motion.units"));
      if (!u) r.fail(n, "motion.units", "expected \"g\", \"m/s2\", \"cm/s2\" (or \"gal\"), \"in/s2\" or \"ft/s2\"");
      b.motion.units = *u;
    }
    if (const toml::node* n = mo->get("dt")) {
      b.motion.dt_s = r.number(*n, "motion.dt", units::kTime);
      if (b.motion.dt_s > 0.0 && !(b.motion.dt_s >= limits::kRecordDtMin_s && b.motion.dt_s <= limits::kRecordDtMax_s))
        r.fail(n, "motion.dt", fmt::format("expected a record's sample interval of {:g} to {:g} s", limits::kRecordDtMin_s,
                                           limits::kRecordDtMax_s));
      if (b.motion.dt_s <= 0.0) r.fail(n, "motion.dt", "expected a time step > 0");
    }
    if (const toml::node* n = mo->get("scale")) {
      b.motion_scale = r.number(*n, "motion.scale", units::kDimensionless);
      at_most(r, n, "motion.scale", b.motion_scale, limits::kScale, units::kDimensionless);
    }
    if (const toml::node* n = mo->get("pad")) {
      b.motion_pad_s = r.number(*n, "motion.pad", units::kTime);
      if (!(b.motion_pad_s >= 0.0 && b.motion_pad_s <= motion::kMaxPad_s))
        r.fail(n, "motion.pad", fmt::format("expected seconds of zero ground acceleration after the record, 0 to {:g}",
                                            motion::kMaxPad_s));
    }
    if (const toml::node* n = mo->get("duration")) {
      b.motion_duration_s = r.number(*n, "motion.duration", units::kTime);
      at_most(r, n, "motion.duration", b.motion_duration_s, limits::kDuration_s, units::kTime);
      if (b.motion_duration_s <= 0.0) r.fail(n, "motion.duration", "expected a duration > 0");
    }
  }
  if (b.motion.source.empty()) b.motion.source = "builtin:synthetic";
  if (b.motion.source.rfind("builtin:", 0) != 0 && fs::path(b.motion.source).is_relative())
    b.motion.source = (fs::path(source_dir) / b.motion.source).lexically_normal().string();

  // [initial]
  if (const toml::table* in = table_at(r, root, "initial", "initial")) {
    check_keys(r, *in, "initial.", {"deck_displacement", "deck_velocity", "abutment_velocity",
                                    "abutment_displacement", "left", "right"});
    for (const char* k : {"deck_displacement", "deck_velocity"})
      if (const toml::node* n = in->get(k)) b.origins["initial." + std::string(k)] = r.origin(*n);
    for (const char* side : {"left", "right"})
      for (const std::string_view k : kInitialSideKeys) {
        const toml::table* st = in->get(side) ? in->get(side)->as_table() : nullptr;
        const toml::node* n = st && st->get(k) ? st->get(k) : in->get(k);
        if (n) b.origins["initial." + std::string(side) + "." + std::string(k)] = r.origin(*n);
      }
    if (const toml::node* n = in->get("deck_displacement")) {
      b.initial_deck_displacement_m = r.number(*n, "initial.deck_displacement", units::kLength);
      at_most(r, n, "initial.deck_displacement", b.initial_deck_displacement_m, limits::kInitialDisplacement_m, units::kLength);
    }
    if (const toml::node* n = in->get("deck_velocity")) {
      b.initial_deck_velocity_m_s = r.number(*n, "initial.deck_velocity", units::kVelocity);
      at_most(r, n, "initial.deck_velocity", b.initial_deck_velocity_m_s, limits::kInitialVelocity_m_s, units::kVelocity);
    }
    auto side_initial = [&](const toml::table& t, const std::string& prefix, model::AbutmentSpec& a) {
      if (const toml::node* n = t.get("abutment_velocity")) {
        a.initial_velocity_m_s = r.number(*n, prefix + "abutment_velocity", units::kVelocity);
        at_most(r, n, prefix + "abutment_velocity", a.initial_velocity_m_s, limits::kInitialVelocity_m_s, units::kVelocity);
      }
      if (const toml::node* n = t.get("abutment_displacement")) {
        a.initial_displacement_m = r.number(*n, prefix + "abutment_displacement", units::kLength);
        at_most(r, n, prefix + "abutment_displacement", a.initial_displacement_m, limits::kInitialDisplacement_m,
                units::kLength);
      }
    };
    side_initial(*in, "initial.", b.left);
    side_initial(*in, "initial.", b.right);
    for (const char* side : {"left", "right"}) {
      const std::string prefix = std::string("initial.") + side + ".";
      if (const toml::table* st = table_at(r, *in, side, "initial." + std::string(side))) {
        check_keys(r, *st, prefix, kInitialSideKeys);
        side_initial(*st, prefix, std::string(side) == "left" ? b.left : b.right);
      }
    }
  }

  // [analysis]
  if (const toml::table* an = table_at(r, root, "analysis", "analysis")) {
    check_keys(r, *an, "analysis.", {"integrator", "theta", "gamma", "beta", "alpha", "dt", "output_stride"});
    for (const auto& [k, v] : *an) b.origins["analysis." + std::string(k.str())] = r.origin(v);
    if (const toml::node* n = an->get("integrator")) {
      const std::string s = r.string(*n, "analysis.integrator");
      if (s == "wilson-theta") b.analysis.integrator = model::IntegratorKind::kWilsonTheta;
      else if (s == "newmark") b.analysis.integrator = model::IntegratorKind::kNewmark;
      else if (s == "hht") b.analysis.integrator = model::IntegratorKind::kHht;
      else if (s == "exact") b.analysis.integrator = model::IntegratorKind::kExact;
      else r.fail(n, "analysis.integrator", "expected \"wilson-theta\", \"newmark\", \"hht\" or \"exact\"");
    }
    if (const toml::node* n = an->get("theta")) {
      b.analysis.theta = r.number(*n, "analysis.theta", units::kDimensionless);
      if (b.analysis.theta < 1.37 && b.analysis.integrator == model::IntegratorKind::kWilsonTheta)
        r.fail(n, "analysis.theta", "expected theta >= 1.37 (Wilson's method is unconditionally stable only there)");
      if (!std::isfinite(b.analysis.theta) || b.analysis.theta > 10.0)
        r.fail(n, "analysis.theta", "expected 1.37 <= theta <= 10 (a larger theta only adds numerical damping)");
    }
    if (const toml::node* n = an->get("gamma")) {
      b.analysis.gamma = r.number(*n, "analysis.gamma", units::kDimensionless);
      if (!(b.analysis.gamma >= 0.5 && b.analysis.gamma <= 1.0))
        r.fail(n, "analysis.gamma", "expected 0.5 <= gamma <= 1 (Newmark; 0.5 is second order)");
    }
    if (const toml::node* n = an->get("beta")) {
      b.analysis.beta = r.number(*n, "analysis.beta", units::kDimensionless);
      if (!(b.analysis.beta > 0.0 && b.analysis.beta <= 0.5))
        r.fail(n, "analysis.beta", "expected 0 < beta <= 0.5 (1/4 average, 1/6 linear acceleration)");
    }
    if (const toml::node* n = an->get("alpha")) {
      b.analysis.alpha = r.number(*n, "analysis.alpha", units::kDimensionless);
      if (!(b.analysis.alpha >= -1.0 / 3.0 && b.analysis.alpha <= 0.0))
        r.fail(n, "analysis.alpha", "expected -1/3 <= alpha <= 0 (HHT)");
    }
    if (const toml::node* n = an->get("dt")) {
      b.analysis.dt_s = r.number(*n, "analysis.dt", units::kTime);
      if (b.analysis.dt_s <= 0.0) r.fail(n, "analysis.dt", "expected a time step > 0");
    }
    // A parameter of another integrator than the one that runs has no effect: said, not
    // silently dropped (a study may vary the integrator with [set] theta for its Wilson cases).
    const model::IntegratorKind used = b.analysis.integrator;
    const std::string used_text = std::string("\"") + model::integrator_name(used) + "\"" +
                                  (an->get("integrator") ? "" : " (the default)");
    auto unused = [&](const char* key, bool applies, const char* whose) {
      const toml::node* n = an->get(key);
      if (!n || applies) return;
      const model::Origin o = r.origin(*n);
      b.warnings.push_back(fmt::format("{}{}: analysis.{} = {} has no effect: it is {} and this analysis's "
                                       "integrator is {}",
                                       o.file, o.line > 0 ? fmt::format(":{}", o.line) : std::string(), key,
                                       node_text(*n, texts), whose, used_text));
    };
    unused("theta", used == model::IntegratorKind::kWilsonTheta, "Wilson's theta");
    unused("gamma", used == model::IntegratorKind::kNewmark, "Newmark's gamma");
    unused("beta", used == model::IntegratorKind::kNewmark, "Newmark's beta");
    unused("alpha", used == model::IntegratorKind::kHht, "HHT's alpha");
    if (const toml::node* n = an->get("output_stride")) {
      const long s = r.integer(*n, "analysis.output_stride");
      if (s < 1 || s > std::numeric_limits<int>::max())
        r.fail(n, "analysis.output_stride",
               "expected a whole number >= 1 and <= " + std::to_string(std::numeric_limits<int>::max()));
      b.analysis.output_stride = static_cast<int>(s);
    }
  }
  return b;
}

}  // namespace

std::vector<Override> set_overrides(const std::vector<std::string>& assignments) {
  std::vector<Override> v;
  for (const auto& a : assignments) v.push_back({a, "--set " + a});
  return v;
}

model::BridgeSpec load_bridge_file(const std::string& path, const std::vector<Override>& overrides) {
  const std::string text = core::read_input_file(path, limits::kBridgeFileBytes, "", "the bridge file");
  const fs::path dir = fs::path(path).parent_path();
  return parse_bridge(text, path, overrides, dir.empty() ? "." : dir.string());
}

}  // namespace bridgepound::io
