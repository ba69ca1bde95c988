#include "overrides.hpp"

#include <array>
#include <functional>
#include <sstream>
#include <string_view>
#include <utility>

namespace bridgepound::io::detail {

namespace {

/// Keys of one table that say the same thing two ways: an override of one replaces the
/// file's other.
constexpr std::array<std::pair<std::string_view, std::string_view>, 2> kOneOf = {
    std::pair<std::string_view, std::string_view>{"equivalent_damping", "equivalent_damping_ratio"},
    std::pair<std::string_view, std::string_view>{"damping", "damping_ratio"}};

}  // namespace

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

void apply_override(toml::table& root, const Override& o, SourceTexts& texts, UndoLog* undo) {
  ParsedOverride p = parse_override(o);
  merge_override(root, p, texts, undo, false);
}

}  // namespace bridgepound::io::detail
