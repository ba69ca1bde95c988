// Reading values out of a parsed TOML document (bridge files, and the overrides merged
// into them) so that every problem is an InputError naming where the value came from: the
// file and line, or the --set option, with the value as the user wrote it.

#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include <toml++/toml.h>

#include "bridgepound/core/error.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/units/units.hpp"

namespace bridgepound::io::detail {

using Keys = std::initializer_list<std::string_view>;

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
std::string written_text(const toml::node& n, const SourceTexts& texts);
/// The value of `n` as the user wrote it (a string's contents; "(a table)" for a table).
std::string node_text(const toml::node& n, const SourceTexts& texts);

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

  double number(const toml::node& n, const std::string& key, units::Dimension dim) const {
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

/// The table `name` of `root` (null if absent); `full`, its dotted key, for the error where
/// it is a value.
const toml::table* table_at(const Reader& r, const toml::table& root, const std::string& name,
                            const std::string& full);

/// A value above the largest its key takes (core/limits.hpp) is an error: surely a typing
/// error, and its products (sqrt(k m), k g) could overflow and be blamed on another key.
void at_most(const Reader& r, const toml::node* n, const std::string& key, double v, double most,
             units::Dimension d);

/// A Hertz stiffness k_h in N/m^1.5: a number (SI), or "VALUE FORCE/LENGTH^1.5" such as
/// "25000 kip/in^1.5" or "2.7e10 N/m^1.5".
double hertz_stiffness(const Reader& r, const toml::node& n, const std::string& key);

}  // namespace bridgepound::io::detail
