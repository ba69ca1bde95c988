// bridgepound export opensees (opensees.hpp): the script of a plan (plan.hpp) in Tcl or
// Python, the calibration file it may read, and the contact stiffness of model 2's export.

#include "bridgepound/export/opensees.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/limits.hpp"
#include "plan.hpp"

namespace bridgepound::opensees {

double kelvin_damping_ratio(double e) { return contact::kelvin_voigt_damping_ratio(e); }

double contact_stiffness(const model::BridgeSpec& b, const Options& options) {
  if (options.contact_stiffness_N_per_m > 0.0) return options.contact_stiffness_N_per_m;
  const double k = std::max({b.pier_stiffness_N_per_m, b.left.stiffness_N_per_m, b.right.stiffness_N_per_m,
                             b.left.tension_stiffness_N_per_m, b.right.tension_stiffness_N_per_m});
  if (!(k > 0.0))
    throw InputError({"command line", 0, "--contact-stiffness", "",
                      "expected --contact-stiffness N/m > 0 (every spring of the bridge is 0: nothing to scale the "
                      "contact stiffness by)"});
  return kContactStiffnessFactor * k;
}

Calibration read_calibration(const std::string& path) {
  const std::string text =
      core::read_input_file(path, limits::kCalibrationFileBytes, "--calibration",
                            "the calibration (a calibration.json that bridgepound calibrate writes)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError({path, 0, "", "", std::string("expected a JSON file (") + e.what() + ")"});
  }
  Calibration c;
  c.file = path;
  const char* key = "equivalent_damping_N_s_m";
  if (!j.is_object() || !j.contains(key))
    throw InputError({path, 0, key, "", "expected the equivalent damping in N s/m (bridgepound calibrate's calibration.json)"});
  const auto& v = j[key];
  if (!v.is_number() || !(v.get<double>() >= 0.0) || !std::isfinite(v.get<double>()))
    throw InputError({path, 0, key, v.dump(), "expected a number >= 0 (N s/m)"});
  c.equivalent_damping_N_s_per_m = v.get<double>();
  if (j.contains("damper")) {
    const auto& d = j["damper"];
    if (d == "plain") c.damper = model::DamperVariant::kPlain;
    else if (d == "compression-only") c.damper = model::DamperVariant::kCompressionOnly;
    else throw InputError({path, 0, "damper", d.dump(), "expected \"plain\" or \"compression-only\""});
  }
  if (j.contains("reached")) {
    if (!j["reached"].is_boolean()) throw InputError({path, 0, "reached", j["reached"].dump(), "expected true or false"});
    c.reached = j["reached"].get<bool>();
  }
  return c;
}

std::string script(const model::BridgeSpec& bridge, model::ModelKind kind, const motion::GroundMotion& record,
                   const Options& options) {
  const detail::Plan p = detail::make_plan(bridge, kind, record, options);
  return options.language == Language::kTcl ? detail::tcl(p) : detail::python(p);
}

}  // namespace bridgepound::opensees
