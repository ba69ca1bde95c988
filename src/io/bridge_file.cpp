// bridgepound's bridge file (bridge_file.hpp): read, its overrides applied
// (overrides.hpp), its schema read (bridge_schema.hpp); and a sweep's cases of one file.

#include "bridgepound/io/bridge_file.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>
#include <toml++/toml.h>

#include "bridge_schema.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"
#include "overrides.hpp"
#include "toml_input.hpp"

namespace bridgepound::io {

namespace fs = std::filesystem;
using detail::apply_override;
using detail::clear_shadowed;
using detail::merge_override;
using detail::parse_override;
using detail::ParsedOverride;
using detail::read_bridge;
using detail::SourceTexts;
using detail::UndoLog;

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
