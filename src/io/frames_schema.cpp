// The bridge file's frames and hinges (docs/bridge-file.md, "A bridge of several frames"):
// [[frames]] (each a deck mass on its bent, [frames.pier] as [pier]) and [[hinges]] (one
// between each two frames, with its restrainer), read into BridgeSpec::frames and hinges.
// A single [[frames]] entry is the source study's bridge written another way: read as
// [deck] and [pier], it means exactly what they mean.

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "bridge_schema.hpp"
#include "bridgepound/core/limits.hpp"

namespace bridgepound::io::detail {

namespace {

[[noreturn]] void missing(const Reader& r, const std::string& key, const std::string& what) {
  throw InputError({r.file(), 0, key, "", "missing: " + what});
}

/// The array of tables `key` of root (its entries in order), or an error where it is
/// something else or holds more than `most`.
std::vector<const toml::table*> tables(const Reader& r, const toml::table& root, const char* key, std::size_t most) {
  std::vector<const toml::table*> out;
  const toml::node* n = root.get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) r.fail(n, key, fmt::format("an array of tables, [[{}]]", key));
  if (a->size() > most) r.fail(n, key, fmt::format("at most {} entries, [[{}]]", most, key));
  for (const toml::node& e : *a) {
    const toml::table* t = e.as_table();
    if (!t) r.fail(&e, key, fmt::format("an array of tables, [[{}]]", key));
    out.push_back(t);
  }
  return out;
}

/// A name that is a column of history.csv and a row of events.csv: letters, digits, '_', '-'.
std::string element_name(const Reader& r, const toml::table& t, const std::string& pre, const std::string& fallback,
                         std::set<std::string>& names) {
  const toml::node* n = t.get("name");
  std::string v = fallback;
  if (n) {
    v = r.string(*n, pre + "name");
    bool ok = !v.empty() && v.size() <= 40;
    for (const char c : v) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
    if (!ok) r.fail(n, pre + "name", "a name of 1 to 40 letters, digits, '_' or '-' (it names history.csv's columns)");
  }
  if (!names.insert(v).second)
    r.fail(n, pre + "name", fmt::format("a name no other frame or hinge has (\"{}\" is taken)", v));
  return v;
}

double length(const Reader& r, const toml::node* n, const std::string& key, bool zero_allowed) {
  const double v = r.number(*n, key, units::kLength);
  at_most(r, n, key, v, limits::kGap_m * 100.0, units::kLength);
  if (zero_allowed ? !(v >= 0.0) : !(v > 0.0)) r.fail(n, key, zero_allowed ? "expected a length >= 0" : "expected a length > 0");
  return v;
}

void read_frame(const Reader& r, const toml::table& t, int i, model::BridgeSpec& b, std::set<std::string>& names) {
  const std::string pre = fmt::format("frames[{}].", i + 1);
  check_keys(r, t, pre, {"name", "mass", "length", "pier"});
  model::FrameSpec f;
  f.name = element_name(r, t, pre, fmt::format("frame_{}", i + 1), names);
  const toml::node* m = t.get("mass");
  if (!m) missing(r, pre + "mass", "the frame's mass (kg): its deck and about half its columns");
  f.mass_kg = r.number(*m, pre + "mass", units::kMass);
  at_most(r, m, pre + "mass", f.mass_kg, limits::kMass_kg, units::kMass);
  if (!(f.mass_kg > 0.0)) r.fail(m, pre + "mass", "expected a mass > 0");
  b.origins[pre + "mass"] = r.origin(*m);
  if (const toml::node* n = t.get("length")) {
    f.length_m = length(r, n, pre + "length", false);
    b.origins[pre + "length"] = r.origin(*n);
  }
  const toml::table* pier = table_at(r, t, "pier", pre + "pier");
  if (!pier) missing(r, pre + "pier.stiffness", "the frame's bent, [frames.pier] (its stiffness, N/m)");
  read_pier_table(r, *pier, pre + "pier.", f.pier, b.origins);
  if (!std::isfinite(f.pier.damping(f.mass_kg)))
    r.fail(pier->get("damping_ratio"), pre + "pier.damping_ratio",
           "a ratio whose coefficient 2 zeta sqrt(k m) is finite (k m overflows)");
  b.frames.push_back(std::move(f));
}

std::optional<double> number_at(const Reader& r, const toml::table& t, const std::string& pre, const char* key,
                                units::Dimension d, double most, double least, bool open, const char* expected) {
  const toml::node* n = t.get(key);
  if (!n) return std::nullopt;
  const double v = r.number(*n, pre + key, d);
  at_most(r, n, pre + key, v, most, d);
  if (open ? !(v > least) : !(v >= least)) r.fail(n, pre + key, expected);
  return v;
}

void read_restrainer(const Reader& r, const toml::table& t, const std::string& pre, model::HingeSpec& h) {
  check_keys(r, t, pre, {"stiffness", "slack", "yield_force"});
  model::RestrainerSpec c;
  const auto k = number_at(r, t, pre, "stiffness", units::kStiffness, limits::kStiffness_N_per_m, 0.0, true,
                           "expected a stiffness > 0 (n E A / L of its cables)");
  if (!k) missing(r, pre + "stiffness", "the restrainer's stiffness, n E A / L (N/m)");
  c.stiffness_N_per_m = *k;
  const auto s = number_at(r, t, pre, "slack", units::kLength, limits::kGap_m, 0.0, false, "expected a slack >= 0");
  if (!s) missing(r, pre + "slack", "the restrainer's slack (m): how far the hinge opens before it takes up");
  c.slack_m = *s;
  c.yield_force_N = number_at(r, t, pre, "yield_force", units::kForce, limits::kForce_N, 0.0, true,
                              "expected a yield force > 0 (n F_y of its cables)");
  h.restrainer = c;
}

void read_hinge(const Reader& r, const toml::table& t, int i, model::BridgeSpec& b, std::set<std::string>& names) {
  const std::string pre = fmt::format("hinges[{}].", i + 1);
  check_keys(r, t, pre, {"name", "gap", "stiffness", "restitution", "equivalent_damping", "equivalent_damping_ratio",
                         "model", "restrainer", "seat_width", "skew"},
             {kBearingKeys[0], kBearingKeys[1], kBearingKeys[2], kBearingKeys[3], kBearingKeys[4], kBearingKeys[5],
              kBearingKeys[6]});
  model::HingeSpec h;
  h.name = element_name(r, t, pre, fmt::format("hinge_{}", i + 1), names);
  for (const auto& [k, v] : t) b.origins[pre + std::string(k.str())] = r.origin(v);
  const auto gap = number_at(r, t, pre, "gap", units::kLength, limits::kGap_m, 0.0, false, "expected a gap >= 0");
  if (!gap) missing(r, pre + "gap", "the hinge's gap (m) between the two frames");
  h.gap_m = *gap;
  h.stiffness_N_per_m = number_at(r, t, pre, "stiffness", units::kStiffness, limits::kStiffness_N_per_m, 0.0, false,
                                  "expected a stiffness >= 0")
                            .value_or(-1.0);  // (-1: not given; models 1 and 3 need it)
  h.restitution = number_at(r, t, pre, "restitution", units::kDimensionless, 1.0, 0.0, false,
                            "expected a coefficient of restitution 0 <= e <= 1");
  h.equivalent_damping_N_s_per_m = number_at(r, t, pre, "equivalent_damping", units::kDampingCoefficient,
                                             limits::kDamping_N_s_per_m, 0.0, false, "expected a value >= 0");
  h.equivalent_damping_ratio = number_at(r, t, pre, "equivalent_damping_ratio", units::kDimensionless,
                                         limits::kDampingRatio, 0.0, false, "expected a value >= 0");
  if (h.equivalent_damping_N_s_per_m && h.equivalent_damping_ratio)
    r.fail(t.get("equivalent_damping"), pre + "equivalent_damping",
           "give equivalent_damping or equivalent_damping_ratio, not both");
  if (const toml::node* n = t.get("model")) {
    std::string v;
    if (const auto k = n->as_integer()) v = std::to_string(k->get());
    else v = r.string(*n, pre + "model");
    try {
      h.model = static_cast<int>(model::parse_model_kind(v));
    } catch (const InputError&) {
      r.fail(n, pre + "model", "expected 1, 2, 3, gap-spring, classical-impact or equivalent-damper");
    }
  }
  if (const toml::table* rt = table_at(r, t, "restrainer", pre + "restrainer")) read_restrainer(r, *rt, pre + "restrainer.", h);
  const toml::node* seat = t.get("seat_width");
  if (seat && seat->is_string() && r.string(*seat, pre + "seat_width") == "aashto-minimum") {
    // A hinge within a span: L the two frames' lengths, H their piers' mean height.
    const model::FrameSpec& f1 = b.frames.at(static_cast<std::size_t>(i));
    const model::FrameSpec& f2 = b.frames.at(static_cast<std::size_t>(i + 1));
    if (!f1.length_m || !f2.length_m || !f1.pier.height_m || !f2.pier.height_m)
      r.fail(seat, pre + "seat_width",
             fmt::format("frames[{0}] and frames[{1}]'s length and pier.height too: a hinge's AASHTO minimum seat width "
                         "is (305 + 2.5 L + 10 H)(1 + 0.000125 S^2) mm with L the two frames' lengths and H their "
                         "piers' mean height",
                         i + 1, i + 2));
    h.skew_deg = number_at(r, t, pre, "skew", units::kDimensionless, 66.0, 0.0, false, "expected a skew of 0 to 66 degrees");
    const double L = *f1.length_m + *f2.length_m, H = 0.5 * (*f1.pier.height_m + *f2.pier.height_m);
    const double sk = h.skew_deg.value_or(0.0);
    h.seat_width_m = (305.0 + 2.5 * L + 10.0 * H) * (1.0 + 0.000125 * sk * sk) * 1e-3;
    h.seat_width_minimum = true;
  } else {
    h.seat_width_m = number_at(r, t, pre, "seat_width", units::kLength, limits::kGap_m, 0.0, true,
                               "expected a seat width > 0, or \"aashto-minimum\"");
    if (t.get("skew"))
      r.fail(t.get("skew"), pre + "skew", "seat_width = \"aashto-minimum\": only the AASHTO minimum reads a hinge's skew");
  }
  h.bearing = read_bearing(r, {[&](std::string_view k) { return t.get(k); }, [&](std::string_view k) { return pre + std::string(k); }});
  b.hinges.push_back(std::move(h));
}

}  // namespace

void read_frames(const Reader& r, const toml::table& root, model::BridgeSpec& b) {
  for (const char* key : {"deck", "pier"})
    if (const toml::node* n = root.get(key)) {
      // (At its first key: a table made by --set has that option's origin only there.)
      const toml::table* t = n->as_table();
      const toml::node* at = t && !t->empty() ? &t->cbegin()->second : n;
      r.fail(at, t && !t->empty() ? std::string(key) + "." + std::string(t->cbegin()->first.str()) : std::string(key),
             "[[frames]] or [deck] and [pier], not both: with [[frames]] each frame gives its mass and its "
             "[frames.pier]");
    }
  const auto frames = tables(r, root, "frames", model::kMaxFrames);
  if (frames.empty()) missing(r, "frames", "[[frames]]: at least one frame (its mass and [frames.pier])");
  const auto hinges = tables(r, root, "hinges", model::kMaxFrames);
  std::set<std::string> names;
  for (std::size_t i = 0; i < frames.size(); ++i) read_frame(r, *frames[i], static_cast<int>(i), b, names);
  if (hinges.size() + 1 != frames.size())
    r.fail(root.get("hinges") ? root.get("hinges") : root.get("frames"), "hinges",
           fmt::format("one [[hinges]] entry between each two frames: {} for {} frames, {} given", frames.size() - 1,
                       frames.size(), hinges.size()));
  for (std::size_t i = 0; i < hinges.size(); ++i) read_hinge(r, *hinges[i], static_cast<int>(i), b, names);
  // The names of the elements the frames and hinges make (events.csv's element column, the
  // masses' history.csv columns, `hysteresis --element`) are each one element's.
  std::set<std::string> taken = {"abutment_left", "abutment_right", "bearing_left", "bearing_right", "abut_left",
                                 "abut_right", "pier"};
  auto claim = [&](const std::string& name, const toml::table& t, const std::string& key) {
    if (!taken.insert(name).second)
      r.fail(t.get("name") ? t.get("name") : &t, key,
             fmt::format("a name that makes no other element's name: \"{}\" is taken (abutment_left, abutment_right, "
                         "bearing_left, bearing_right, abut_left, abut_right, pier, each frame's NAME and NAME_pier, "
                         "each hinge's NAME, NAME_restrainer and NAME_bearing)",
                         name));
  };
  for (std::size_t i = 0; i < b.frames.size() && frames.size() > 1; ++i) {
    const std::string key = fmt::format("frames[{}].name", i + 1);
    claim(b.frames[i].name, *frames[i], key);
    claim(b.frames[i].name + "_pier", *frames[i], key);
  }
  for (std::size_t i = 0; i < b.hinges.size(); ++i) {
    const std::string key = fmt::format("hinges[{}].name", i + 1);
    claim(b.hinges[i].name, *hinges[i], key);
    if (b.hinges[i].restrainer) claim(b.hinges[i].name + "_restrainer", *hinges[i], key);
    if (b.hinges[i].bearing) claim(b.hinges[i].name + "_bearing", *hinges[i], key);
  }
  if (b.frames.size() == 1) {  // the source study's bridge: [deck] and [pier]
    const model::FrameSpec f = b.frames.front();
    b.frames.clear();
    b.deck_mass_kg = f.mass_kg;
    b.deck_length_m = f.length_m;
    b.set_pier(f.pier);
    // (Later errors name [deck] and [pier]'s keys: where they were written.)
    std::map<std::string, model::Origin> alias;
    for (const auto& [key, at] : b.origins)
      if (key == "frames[1].mass") alias["deck.mass"] = at;
      else if (key.starts_with("frames[1].pier.") && key != "frames[1].pier.height") alias[key.substr(10)] = at;
    b.origins.merge(alias);
  }
}

}  // namespace bridgepound::io::detail
