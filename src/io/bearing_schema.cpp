// Elastomeric bearings in the bridge file (an abutment side's bearing_* keys, a hinge's):
// their stiffness given, or n G A / h_rt from the pads; sliding at mu N where a friction is
// given (BearingSpec).

#include <fmt/format.h>

#include "bridge_schema.hpp"
#include "bridgepound/core/limits.hpp"

namespace bridgepound::io::detail {

std::optional<model::BearingSpec> read_bearing(const Reader& r, const BearingKeys& at) {
  constexpr units::Dimension kPressure{1, -1, -2}, kArea{0, 2, 0};
  auto value = [&](const char* k, units::Dimension d, double most, bool positive) -> std::optional<double> {
    const toml::node* n = at.node(k);
    if (!n) return std::nullopt;
    const double v = r.number(*n, at.key(k), d);
    at_most(r, n, at.key(k), v, most, d);
    if (positive ? !(v > 0.0) : !(v >= 0.0)) r.fail(n, at.key(k), positive ? "expected a value > 0" : "expected a value >= 0");
    return v;
  };
  const auto k = value("bearing_stiffness", units::kStiffness, limits::kStiffness_N_per_m, false);
  const auto g = value("bearing_shear_modulus", kPressure, 1e12, true);
  const auto a = value("bearing_area", kArea, 1e4, true);
  const auto h = value("bearing_rubber_thickness", units::kLength, limits::kGap_m, true);
  const auto mu = value("bearing_friction", units::kDimensionless, 10.0, true);
  const auto normal = value("bearing_normal_force", units::kForce, limits::kForce_N, true);
  std::optional<long> count;
  if (const toml::node* n = at.node("bearing_count")) {
    count = r.integer(*n, at.key("bearing_count"));
    if (*count < 1 || *count > 1000) r.fail(n, at.key("bearing_count"), "expected a whole number of bearings, 1 to 1000");
  }
  const bool pads = g || a || h || count;
  if (!k && !pads && !mu && !normal) return std::nullopt;
  if (k && pads) {
    const char* pad = g ? "bearing_shear_modulus" : a ? "bearing_area" : h ? "bearing_rubber_thickness" : "bearing_count";
    r.fail(at.node(pad), at.key(pad),
           "bearing_stiffness or the pads (bearing_shear_modulus, bearing_area, bearing_rubber_thickness, "
           "bearing_count), not both");
  }
  model::BearingSpec b;
  if (k) {
    b.stiffness_N_per_m = *k;
  } else {
    for (const auto& [given, name] : {std::pair{g.has_value(), "bearing_shear_modulus"}, std::pair{a.has_value(), "bearing_area"},
                                      std::pair{h.has_value(), "bearing_rubber_thickness"}})
      if (!given)
        throw InputError({r.file(), 0, at.key(name), "",
                          "missing: the bearings' stiffness n G A / h_rt needs bearing_shear_modulus, bearing_area and "
                          "bearing_rubber_thickness (and bearing_count, default 1), or give bearing_stiffness"});
    b.stiffness_N_per_m = static_cast<double>(count.value_or(1)) * *g * *a / *h;
  }
  if (mu || normal) {
    if (!mu || !normal)
      throw InputError({r.file(), 0, at.key(mu ? "bearing_normal_force" : "bearing_friction"), "",
                        "missing: sliding at mu N needs both bearing_friction (mu) and bearing_normal_force (N, the dead "
                        "load on the bearings)"});
    if (!(b.stiffness_N_per_m > 0.0))
      r.fail(at.node("bearing_friction"), at.key("bearing_friction"), "bearings with a stiffness > 0 to slide");
    b.slip_force_N = *mu * *normal;
  }
  return b;
}

}  // namespace bridgepound::io::detail
