// Overrides of bridge-file keys (--set KEY=VALUE, a study's [set] and its cases): parsed
// into one-key tables, merged into the document with their own source names, the file's
// keys they shadow removed, and, for a sweep's cases, all of it undone again.

#pragma once

#include <memory>
#include <string>
#include <type_traits>
#include <vector>
#include <toml++/toml.h>

#include "bridgepound/io/bridge_file.hpp"
#include "toml_reader.hpp"

namespace bridgepound::io::detail {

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

/// Parses "KEY=VALUE" (a value that is not TOML is taken as a string).
ParsedOverride parse_override(const Override& o);

/// Merges a parsed override into root: walks the dotted path and replaces the leaf, its
/// node moved out of p.snippet. With `cached`, undo moves it back (p is kept for later
/// cases) and texts refers to p's text instead of copying it.
void merge_override(toml::table& root, ParsedOverride& p, SourceTexts& texts, UndoLog* undo, bool cached);

/// What an override means where the file says it more specifically: it sets every side it
/// stands for. An override of abutments.K (or initial.K) removes the file's
/// abutments.left.K and abutments.right.K (and, for the two ways of giving a damper, the
/// other way too), and an override of one of two keys that say the same thing two ways
/// (damping, damping_ratio; equivalent_damping, equivalent_damping_ratio) removes the file's
/// other in its table. Keys set by overrides are never removed: a more specific override
/// still wins.
void clear_shadowed(toml::table& root, const std::string& file, UndoLog* undo);

/// parse_override, then merge_override.
void apply_override(toml::table& root, const Override& o, SourceTexts& texts, UndoLog* undo = nullptr);

}  // namespace bridgepound::io::detail
