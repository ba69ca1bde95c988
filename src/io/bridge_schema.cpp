// The bridge file's schema (docs/bridge-file.md): each table's keys, their units, ranges and
// defaults, read into a BridgeSpec with where each value was written.

#include "bridge_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "bridgepound/core/limits.hpp"
#include "bridgepound/model/model.hpp"

namespace bridgepound::io::detail {

namespace {

namespace fs = std::filesystem;

/// An abutment side's keys; bit i of a SideKeys set is kSideKeys[i].
constexpr std::array<std::string_view, 26> kSideKeys = {
    "gap", "stiffness", "tension_stiffness", "mass", "damping", "restitution",
    "equivalent_damping", "equivalent_damping_ratio", "impact_stiffness", "hertz_stiffness",
    "backfill", "passive_capacity", "backwall_width", "backwall_height", "skew", "seat_width",
    "bearing_stiffness", "bearing_shear_modulus", "bearing_area", "bearing_rubber_thickness", "bearing_count",
    "bearing_friction", "bearing_normal_force", "backfill_set", "failure_ratio", "unload_stiffness"};
using SideKeys = std::bitset<kSideKeys.size()>;
constexpr std::size_t side_key(std::string_view k) {
  for (std::size_t i = 0; i < kSideKeys.size(); ++i)
    if (kSideKeys[i] == k) return i;
  throw std::logic_error("not a side key");
}
constexpr std::array<std::string_view, 2> kInitialSideKeys = {"abutment_velocity", "abutment_displacement"};

motion::Format parse_format(const Reader& r, const toml::node& n) {
  const std::string s = r.string(n, "motion.format");
  if (s == "auto") return motion::Format::kAuto;
  if (s == "at2") return motion::Format::kAt2;
  if (s == "two-column") return motion::Format::kTwoColumn;
  if (s == "single-column") return motion::Format::kSingleColumn;
  r.fail(&n, "motion.format", "expected one of: auto, at2, two-column, single-column");
}

void read_side(const Reader& r, const toml::table& t, const std::string& prefix,
               model::AbutmentSpec& a, SideKeys& given) {
  auto num = [&](const char* k, units::Dimension d, auto&& check, double most) -> std::optional<double> {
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
  if (const toml::node* n = t.get("backfill")) {
    const std::string v = r.string(*n, prefix + "backfill");
    if (v == "linear") a.backfill = model::BackfillLaw::kLinear;
    else if (v == "elastoplastic") a.backfill = model::BackfillLaw::kElastoplastic;
    else if (v == "caltrans-sdc-2.0") a.backfill = model::BackfillLaw::kCaltransSdc20;
    else if (v == "caltrans-sdc-1.7") a.backfill = model::BackfillLaw::kCaltransSdc17;
    else if (v == "hyperbolic") a.backfill = model::BackfillLaw::kHyperbolic;
    else
      r.fail(n, prefix + "backfill",
             "expected \"linear\" (the default), \"elastoplastic\" (passive_capacity), \"caltrans-sdc-2.0\" or "
             "\"caltrans-sdc-1.7\" (backwall_width, backwall_height), or \"hyperbolic\" (passive_capacity as F_ult, "
             "failure_ratio, unload_stiffness)");
    given.set(side_key("backfill"));
  }
  if (const toml::node* n = t.get("backfill_set")) {
    const std::string v = r.string(*n, prefix + "backfill_set");
    if (v == "kept") a.backfill_recovers = false;
    else if (v == "recovered") a.backfill_recovers = true;
    else
      r.fail(n, prefix + "backfill_set",
             "expected \"kept\" (the default: the gap stays as the fill's set grew it, OpenSees' ElasticPPGap with "
             "damage) or \"recovered\" (the fill follows the deck back towards the original gap, without damage)");
    given.set(side_key("backfill_set"));
  }
  auto skew_range = [&](const toml::node* n, const std::string& key, double v) {
    if (!(v >= 0.0 && v <= 66.0)) r.fail(n, key, "expected a skew angle of 0 to 66 degrees (SDC 2.0's range)");
  };
  if (auto v = num("passive_capacity", units::kForce, positive, kForce_N)) a.passive_capacity_N = *v;
  auto ratio_range = [&](const toml::node* n, const std::string& key, double v) {
    if (!(v > 0.0 && v < 1.0)) r.fail(n, key, "expected a failure ratio R_f in (0, 1): F_ult / R_f is the asymptote");
  };
  if (auto v = num("failure_ratio", units::kDimensionless, ratio_range, 1.0)) a.failure_ratio = *v;
  if (auto v = num("unload_stiffness", units::kStiffness, positive, kStiffness_N_per_m)) a.unload_stiffness_N_per_m = *v;
  if (auto v = num("backwall_width", units::kLength, positive, kGap_m)) a.backwall_width_m = *v;
  if (auto v = num("backwall_height", units::kLength, positive, kGap_m)) a.backwall_height_m = *v;
  if (auto v = num("skew", units::kDimensionless, skew_range, 66.0)) a.skew_deg = *v;
  if (const toml::node* n = t.get("seat_width")) {
    if (n->is_string() && r.string(*n, prefix + "seat_width") == "aashto-minimum") {
      a.seat_width_minimum = true;
      a.seat_width_m.reset();
    } else {
      const double v = r.number(*n, prefix + "seat_width", units::kLength);
      positive(n, prefix + "seat_width", v);
      at_most(r, n, prefix + "seat_width", v, kGap_m, units::kLength);
      a.seat_width_m = v;
      a.seat_width_minimum = false;
    }
    given.set(side_key("seat_width"));
  }
  if (const toml::node* n = t.get("equivalent_damping"); n && t.get("equivalent_damping_ratio"))
    r.fail(n, prefix + "equivalent_damping", "give equivalent_damping or equivalent_damping_ratio, not both");
}

[[noreturn]] void missing(const Reader& r, const std::string& key, const std::string& what) {
  throw InputError({r.file(), 0, key, "", "missing: " + what});
}

/// [deck]: its mass.
void read_deck(const Reader& r, const toml::table& root, model::BridgeSpec& b) {
  const toml::table* deck = table_at(r, root, "deck", "deck");
  if (!deck) missing(r, "deck.mass", "the deck mass (kg) in [deck]");
  check_keys(r, *deck, "deck.", {"mass", "length"});
  if (const toml::node* n = deck->get("length")) {
    b.origins["deck.length"] = r.origin(*n);
    b.deck_length_m = r.number(*n, "deck.length", units::kLength);
    at_most(r, n, "deck.length", *b.deck_length_m, 1e4, units::kLength);
    if (!(*b.deck_length_m > 0.0)) r.fail(n, "deck.length", "expected a length > 0");
  }
  const toml::node* dm = deck->get("mass");
  if (!dm) missing(r, "deck.mass", "the deck mass (kg)");
  b.deck_mass_kg = r.number(*dm, "deck.mass", units::kMass);
  at_most(r, dm, "deck.mass", b.deck_mass_kg, limits::kMass_kg, units::kMass);
  b.origins["deck.mass"] = r.origin(*dm);
  if (b.deck_mass_kg <= 0.0) r.fail(dm, "deck.mass", "expected a mass > 0");
}

/// A pier's law and yield (prefix "pier." or a frame's "frames[2].pier."): a force or a
/// displacement (F_y = k u_y), and, bilinear, the post-yield ratio. A yield value for the
/// elastic law (or a ratio for the elastoplastic) could not take effect: an error.
void read_pier_yield(const Reader& r, const toml::table& pier, const std::string& pre, model::PierSpec& p) {
  const toml::node* law = pier.get("law");
  const toml::node* fy = pier.get("yield_force");
  const toml::node* uy = pier.get("yield_displacement");
  const toml::node* hr = pier.get("post_yield_ratio");
  if (law) {
    const std::string v = r.string(*law, pre + "law");
    if (v == "elastic") p.law = model::PierLaw::kElastic;
    else if (v == "elastoplastic") p.law = model::PierLaw::kElastoplastic;
    else if (v == "bilinear") p.law = model::PierLaw::kBilinear;
    else r.fail(law, pre + "law", "expected \"elastic\" (the default), \"elastoplastic\" or \"bilinear\"");
  }
  const bool yields = p.law != model::PierLaw::kElastic;
  const std::string law_text = pre + (law ? "law = \"elastic\"" : "law = \"elastic\" (the default)");
  for (const auto& [n, key] : {std::pair{fy, "yield_force"}, std::pair{uy, "yield_displacement"}})
    if (n && !yields)
      r.fail(n, pre + key, fmt::format("{}law = \"elastoplastic\" or \"bilinear\": a yield value has no effect on a "
                                       "pier with {}",
                                       pre, law_text));
  if (fy && uy) r.fail(uy, pre + "yield_displacement", "give yield_force or yield_displacement, not both");
  if (yields && !fy && !uy)
    missing(r, pre + "yield_force", fmt::format("the yield force of the {} pier (N): give {}yield_force or "
                                                "{}yield_displacement",
                                                model::pier_law_name(p.law), pre, pre));
  if (yields && !(p.stiffness_N_per_m > 0.0))
    r.fail(law, pre + "law", "a pier with stiffness > 0 (a yielding pier of stiffness 0 has no elastic range)");
  if (fy) {
    const double v = r.number(*fy, pre + "yield_force", units::kForce);
    at_most(r, fy, pre + "yield_force", v, limits::kForce_N, units::kForce);
    if (!(v > 0.0)) r.fail(fy, pre + "yield_force", "expected a yield force > 0");
    p.yield_force_N = v;
  }
  if (uy) {
    const double v = r.number(*uy, pre + "yield_displacement", units::kLength);
    at_most(r, uy, pre + "yield_displacement", v, limits::kGap_m, units::kLength);
    if (!(v > 0.0)) r.fail(uy, pre + "yield_displacement", "expected a yield displacement > 0");
    p.yield_force_N = p.stiffness_N_per_m * v;
  }
  if (hr && p.law != model::PierLaw::kBilinear)
    r.fail(hr, pre + "post_yield_ratio",
           fmt::format("{}law = \"bilinear\": the {} pier has no post-yield stiffness", pre,
                       model::pier_law_name(p.law)));
  if (p.law == model::PierLaw::kBilinear) {
    if (!hr)
      missing(r, pre + "post_yield_ratio",
              fmt::format("the bilinear pier's post-yield stiffness as a fraction of its stiffness ({}post_yield_ratio, "
                          "0 <= b < 1; a few per cent for RC columns)",
                          pre));
    const double v = r.number(*hr, pre + "post_yield_ratio", units::kDimensionless);
    if (!(v >= 0.0 && v < 1.0))
      r.fail(hr, pre + "post_yield_ratio", "expected 0 <= b < 1 (the post-yield stiffness as a fraction of k_p)");
    p.post_yield_ratio = v;
  }
}

}  // namespace

/// A pier's table (prefix "pier." or "frames[2].pier."): its stiffness, damping (a ratio or
/// a coefficient), height and yield, with where each key was written.
void read_pier_table(const Reader& r, const toml::table& pier, const std::string& pre, model::PierSpec& p,
                     std::map<std::string, model::Origin>& origins) {
  check_keys(r, pier, pre, {"stiffness", "damping_ratio", "damping", "law", "yield_force",
                            "yield_displacement", "post_yield_ratio", "height"});
  if (const toml::node* n = pier.get("height")) {
    p.height_m = r.number(*n, pre + "height", units::kLength);
    at_most(r, n, pre + "height", *p.height_m, 1e3, units::kLength);
    if (!(*p.height_m >= 0.0)) r.fail(n, pre + "height", "expected a height >= 0");
  }
  for (const auto& [k, v] : pier) origins[pre + std::string(k.str())] = r.origin(v);
  const toml::node* ps = pier.get("stiffness");
  if (!ps) missing(r, pre + "stiffness", "the pier stiffness (N/m)");
  p.stiffness_N_per_m = r.number(*ps, pre + "stiffness", units::kStiffness);
  at_most(r, ps, pre + "stiffness", p.stiffness_N_per_m, limits::kStiffness_N_per_m, units::kStiffness);
  if (p.stiffness_N_per_m < 0.0) r.fail(ps, pre + "stiffness", "expected a stiffness >= 0");
  const toml::node* pz = pier.get("damping_ratio");
  const toml::node* pc = pier.get("damping");
  if (pz && pc) r.fail(pc, pre + "damping", "give damping or damping_ratio, not both");
  if (pz) {
    const double z = r.number(*pz, pre + "damping_ratio", units::kDimensionless);
    if (z < 0.0 || z >= 1.0) r.fail(pz, pre + "damping_ratio", "expected 0 <= ratio < 1");
    p.damping_ratio = z;
  }
  if (pc) {
    const double c = r.number(*pc, pre + "damping", units::kDampingCoefficient);
    at_most(r, pc, pre + "damping", c, limits::kDamping_N_s_per_m, units::kDampingCoefficient);
    if (c < 0.0) r.fail(pc, pre + "damping", "expected a damping coefficient >= 0");
    p.damping_N_s_per_m = c;
  }
  read_pier_yield(r, pier, pre, p);
}

namespace {

/// [pier].
void read_pier(const Reader& r, const toml::table& root, model::BridgeSpec& b) {
  const toml::table* pier = table_at(r, root, "pier", "pier");
  if (!pier) missing(r, "pier.stiffness", "the pier stiffness (N/m) in [pier]");
  model::PierSpec p;
  read_pier_table(r, *pier, "pier.", p, b.origins);
  b.set_pier(p);
}

constexpr double kFoot_m = 0.3048, kInch_m = 0.0254, kKip_N = 4448.2216152605;

/// A side key's name as written: the side's own (prefix, "abutments.left.") where its table
/// gives it, else the common "abutments." one.
std::string written_key(const toml::table* side, const std::string& prefix, std::string_view k) {
  return (side && side->get(k) ? prefix : std::string("abutments.")) + std::string(k);
}

/// A side's backfill: its keys checked against its law (a value the law does not read is
/// an error), and a Caltrans law's stiffness and capacity derived from the backwall.
void derive_backfill(const Reader& r, const toml::table& ab, const toml::table* st, const std::string& prefix,
                     SideKeys& given, model::AbutmentSpec& a, std::vector<std::string>& warnings) {
  auto node = [&](std::string_view k) -> const toml::node* {
    const toml::node* n = st ? st->get(k) : nullptr;
    return n ? n : ab.get(k);
  };
  const char* law = model::backfill_law_name(a.backfill);
  const bool caltrans = model::is_caltrans(a.backfill);
  auto idle = [&](std::string_view k, const std::string& why) {
    if (given[side_key(k)]) r.fail(node(k), written_key(st, prefix, k), why);
  };
  if (a.backfill != model::BackfillLaw::kHyperbolic) {
    for (const char* k : {"failure_ratio", "unload_stiffness"})
      if (given[side_key(k)])
        idle(k, fmt::format("backfill = \"hyperbolic\": the \"{}\" backfill has no {}", law,
                            std::string_view(k) == "failure_ratio" ? "failure ratio" : "unloading stiffness"));
  } else {
    if (given[side_key("backfill_set")] && a.backfill_recovers)
      idle("backfill_set", "\"kept\": the hyperbolic backfill (HyperbolicGapMaterial) keeps its set");
    if (!a.failure_ratio) a.failure_ratio = 0.7;  // (OpenSees' recommended value)
    if (!(a.stiffness_N_per_m > 0.0))
      missing(r, prefix + "stiffness", "the hyperbolic backfill's initial stiffness K_max > 0 (N/m)");
  }
  if (!caltrans) {
    // (each message made only when it is needed: a sweep reads a bridge per case)
    for (const char* k : {"backwall_width", "backwall_height", "skew"})
      if (given[side_key(k)] && !(a.seat_width_minimum && std::string_view(k) == "skew"))
        idle(k, fmt::format("a Caltrans backfill (\"caltrans-sdc-2.0\", \"caltrans-sdc-1.7\"): the backwall's "
                          "dimensions have no effect on the \"{}\" one",
                          law));
    if (a.backfill == model::BackfillLaw::kLinear) {
      idle("backfill_set", "a yielding backfill (\"elastoplastic\" or a Caltrans one): the linear backfill takes no set");
      if (given[side_key("passive_capacity")])
        idle("passive_capacity", "backfill = \"elastoplastic\" with a passive capacity: the linear backfill (the "
                                 "default) has none");
    } else if (!given[side_key("passive_capacity")]) {
      missing(r, prefix + "passive_capacity", fmt::format("the {} backfill's passive capacity (N){}", law,
                                                          a.backfill == model::BackfillLaw::kHyperbolic
                                                              ? ", its F_ult (HyperbolicGapMaterial's)"
                                                              : ""));
    }
    return;
  }
  idle("stiffness", fmt::format("the stiffness or backfill = \"{}\" (which derives it from the backwall), not both", law));
  idle("passive_capacity",
       fmt::format("the passive capacity or backfill = \"{}\" (which derives it from the backwall), not both", law));
  for (const char* k : {"backwall_width", "backwall_height"})
    if (!given[side_key(k)])
      missing(r, prefix + k, fmt::format("the backwall's width and height for backfill = \"{}\"", law));
  const double w = *a.backwall_width_m / kFoot_m;
  double h = *a.backwall_height_m / kFoot_m;
  if (a.backfill == model::BackfillLaw::kCaltransSdc17) {
    if (!a.seat_width_minimum)
      idle("skew", "no skew with \"caltrans-sdc-1.7\": its form has no skew factor (give the projected width), SDC "
                   "2.0's has");
    a.stiffness_N_per_m = 50.0 * w * (h / 5.5) * kKip_N / kInch_m;        // K_i = 50 kip/in/ft
    a.passive_capacity_N = w * h * 5.0 * (h / 5.5) * kKip_N;               // 5.0 ksf on A_e = w h
  } else {
    if (h < 2.0 || h > 10.0) {
      const model::Origin o = r.origin(*node("backwall_height"));
      const double used = std::clamp(h, 2.0, 10.0);
      warnings.push_back(fmt::format("{}{}: {}backwall_height = {:g} ft is outside SDC 2.0's 2 to 10 ft: {:g} ft is "
                                     "used",
                                     o.file, o.line > 0 ? fmt::format(":{}", o.line) : std::string(), prefix, h, used));
      h = used;
    }
    const double rsk = std::exp(-a.skew_deg.value_or(0.0) / 45.0);
    a.stiffness_N_per_m = w * (5.5 * h + 20.0) * rsk * kKip_N / kInch_m;
    a.passive_capacity_N = w * 5.5 * std::pow(h, 2.5) / (1.0 + 2.37 * h) * rsk * kKip_N;
  }
  given.set(side_key("stiffness"));
  given.set(side_key("passive_capacity"));
}

/// [abutments], [abutments.left], [abutments.right]: the common values, then each side's.
void read_abutments(const Reader& r, const toml::table& root, model::BridgeSpec& b) {
  const toml::table* ab = table_at(r, root, "abutments", "abutments");
  if (!ab) missing(r, "abutments.gap", "the [abutments] table (gap and stiffness)");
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
    derive_backfill(r, *ab, st, prefix, given, a, b.warnings);
    a.bearing = read_bearing(r,
                             {[&](std::string_view k) {
                                const toml::node* n = st ? st->get(k) : nullptr;
                                return n ? n : ab->get(k);
                              },
                              [&](std::string_view k) { return written_key(st, prefix, k); }});
    if (a.seat_width_minimum) {
      // L and H: the deck's and the pier's, or those of the frame on this seat.
      const toml::node* n = st && st->get("seat_width") ? st->get("seat_width") : ab->get("seat_width");
      const bool left = std::string(side) == "left";
      const model::FrameSpec* f = b.frames.empty() ? nullptr : left ? &b.frames.front() : &b.frames.back();
      const std::optional<double> L = f ? f->length_m : b.deck_length_m, H = f ? f->pier.height_m : b.pier_height_m;
      if (!L || !H)
        r.fail(n, written_key(st, prefix, "seat_width"),
               fmt::format("{} too: the AASHTO minimum seat width is (305 + 2.5 L + 10 H)(1 + 0.000125 S^2) mm",
                           f ? fmt::format("frames[{0}].length and frames[{0}].pier.height", left ? 1 : b.frames.size())
                             : std::string("deck.length and pier.height")));
      const double sk = a.skew_deg.value_or(0.0);
      a.seat_width_m = (305.0 + 2.5 * *L + 10.0 * *H) * (1.0 + 0.000125 * sk * sk) * 1e-3;
    }
    if (!given[side_key("gap")]) missing(r, prefix + "gap", "the gap (m): give abutments.gap or " + prefix + "gap");
    if (!given[side_key("stiffness")])
      missing(r, prefix + "stiffness", "the abutment stiffness (N/m): give abutments.stiffness or " + prefix + "stiffness");
    if (!given[side_key("tension_stiffness")]) a.tension_stiffness_N_per_m = a.stiffness_N_per_m;
  }
}

/// Damping derived from a ratio, 2 zeta sqrt(k m), must be finite too: k m overflows past
/// 1.8e308 although k and m are finite.
void check_derived_damping(const Reader& r, const toml::table& root, const model::BridgeSpec& b) {
  const toml::table* pier = root.get("pier") ? root.get("pier")->as_table() : nullptr;  // ([[frames]]: checked there)
  const toml::node* pz = pier ? pier->get("damping_ratio") : nullptr;
  const toml::table* ab = root.get("abutments")->as_table();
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
}

/// [motion]: the record and what is done to it; a relative source is the bridge file's
/// folder's (an override's: the working folder's).
void read_motion(const Reader& r, const toml::table& root, const std::string& base_dir, model::BridgeSpec& b) {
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
}

/// [initial]: the deck's and the abutments' initial state.
void read_initial(const Reader& r, const toml::table& root, model::BridgeSpec& b) {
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
}

/// [analysis]: the integrator and its parameters (one for another integrator: a warning).
void read_analysis(const Reader& r, const toml::table& root, const SourceTexts& texts, model::BridgeSpec& b) {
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
}

/// The lengths and heights only an AASHTO minimum seat width reads, given where no seat
/// reads them: a warning each (`frames`: how many [[frames]] entries, 0 for [deck] and [pier]).
void warn_unread_lengths(model::BridgeSpec& b, std::size_t frames) {
  std::vector<std::pair<std::string, bool>> keys;  // (key, read)
  if (frames == 0) {
    const bool read = b.left.seat_width_minimum || b.right.seat_width_minimum;
    keys = {{"deck.length", read}, {"pier.height", read}};
  }
  for (std::size_t i = 1; i <= frames; ++i) {
    const bool read = (i == 1 && b.left.seat_width_minimum) || (i == frames && b.right.seat_width_minimum);
    keys.emplace_back(fmt::format("frames[{}].length", i), read);
    keys.emplace_back(fmt::format("frames[{}].pier.height", i), read);
  }
  for (const auto& [key, read] : keys) {
    const auto it = b.origins.find(key);
    if (read || it == b.origins.end()) continue;
    b.warnings.push_back(fmt::format("{}{}: {} has no effect: only abutments.seat_width = \"aashto-minimum\" reads it{}",
                                     it->second.file,
                                     it->second.line > 0 ? fmt::format(":{}", it->second.line) : std::string(), key,
                                     frames > 0 ? " (at the abutment its frame stands on)" : ""));
  }
}

}  // namespace

model::BridgeSpec read_bridge(const toml::table& root, const SourceTexts& texts, const std::string& name,
                              const std::string& base_dir) {
  const Reader r(name, texts);
  model::BridgeSpec b;
  b.file = name;
  check_keys(r, root, "", {"title", "deck", "pier", "frames", "hinges", "abutments", "motion", "initial", "analysis"});
  if (const toml::node* n = root.get("title")) b.title = r.string(*n, "title");
  const bool frames = root.get("frames") || root.get("hinges");
  if (frames) {
    read_frames(r, root, b);
  } else {
    read_deck(r, root, b);
    read_pier(r, root, b);
  }
  read_abutments(r, root, b);
  warn_unread_lengths(b, frames ? std::max<std::size_t>(b.frames.size(), 1) : 0);
  check_derived_damping(r, root, b);
  read_motion(r, root, base_dir, b);
  if (const toml::node* n = root.get("initial"); n && !b.frames.empty())
    r.fail(n, "initial", "no [initial] with [[frames]]: a bridge of several frames starts at rest");
  read_initial(r, root, b);
  read_analysis(r, root, texts, b);
  return b;
}

}  // namespace bridgepound::io::detail
