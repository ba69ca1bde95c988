// The Python module `bridgepound`: bridges from files or keyword arguments, any model, the
// calibration, histories as NumPy arrays and summaries as dicts (the keys of summary.json and
// calibration.json). Every input is checked by the library itself (io::parse_bridge), so the
// messages of bridgepound.InputError are the command line's.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/core/interrupt.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/io/outputs.hpp"
#include "bridgepound/model/bridge_spec.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/run/run.hpp"

namespace py = pybind11;
namespace bp = bridgepound;

namespace {

/// The exception types, created once at import and kept for the life of the interpreter.
PyObject* g_input_error = nullptr;
PyObject* g_numerical_error = nullptr;

constexpr const char* kBridgeName = "bridgepound.bridge()";

// ---------------------------------------------------------------------------------------
// JSON -> Python

py::object to_python(const nlohmann::json& j) {
  using V = nlohmann::json::value_t;
  switch (j.type()) {
    case V::null: return py::none();
    case V::boolean: return py::bool_(j.get<bool>());
    case V::number_integer: return py::int_(j.get<std::int64_t>());
    case V::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case V::number_float: return py::float_(j.get<double>());
    case V::string: return py::str(j.get_ref<const std::string&>());
    case V::array: {
      py::list l;
      for (const auto& e : j) l.append(to_python(e));
      return l;
    }
    case V::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    case V::binary:
    case V::discarded: break;
  }
  return py::none();
}

// ---------------------------------------------------------------------------------------
// Bridges from keyword arguments: each keyword becomes one line of TOML, "KEY = VALUE",
// handed to io::parse_bridge as an override whose origin is "bridge(NAME=VALUE)".

/// Keyword -> bridge-file key. Abutment keys also come as left_NAME and right_NAME.
const std::map<std::string, std::string>& keyword_keys() {
  static const std::map<std::string, std::string> keys = {
      {"title", "title"},
      {"deck_mass", "deck.mass"},
      {"pier_stiffness", "pier.stiffness"},
      {"pier_damping_ratio", "pier.damping_ratio"},
      {"pier_damping", "pier.damping"},
      {"pier_law", "pier.law"},
      {"pier_yield_force", "pier.yield_force"},
      {"pier_yield_displacement", "pier.yield_displacement"},
      {"pier_post_yield_ratio", "pier.post_yield_ratio"},
      {"gap", "abutments.gap"},
      {"abutment_stiffness", "abutments.stiffness"},
      {"abutment_tension_stiffness", "abutments.tension_stiffness"},
      {"abutment_mass", "abutments.mass"},
      {"abutment_damping", "abutments.damping"},
      {"restitution", "abutments.restitution"},
      {"equivalent_damping", "abutments.equivalent_damping"},
      {"equivalent_damping_ratio", "abutments.equivalent_damping_ratio"},
      {"equivalent_damper", "abutments.equivalent_damper"},
      {"equivalent_damping_basis", "abutments.equivalent_damping_basis"},
      {"backfill", "abutments.backfill"},
      {"passive_capacity", "abutments.passive_capacity"},
      {"backwall_width", "abutments.backwall_width"},
      {"backwall_height", "abutments.backwall_height"},
      {"skew", "abutments.skew"},
      {"seat_width", "abutments.seat_width"},
      {"deck_length", "deck.length"},
      {"pier_height", "pier.height"},
      {"motion", "motion.source"},
      {"motion_format", "motion.format"},
      {"motion_units", "motion.units"},
      {"motion_dt", "motion.dt"},
      {"scale", "motion.scale"},
      {"duration", "motion.duration"},
      {"pad", "motion.pad"},
      {"initial_deck_displacement", "initial.deck_displacement"},
      {"initial_deck_velocity", "initial.deck_velocity"},
      {"initial_abutment_displacement", "initial.abutment_displacement"},
      {"initial_abutment_velocity", "initial.abutment_velocity"},
      {"integrator", "analysis.integrator"},
      {"theta", "analysis.theta"},
      {"gamma", "analysis.gamma"},
      {"beta", "analysis.beta"},
      {"alpha", "analysis.alpha"},
      {"dt", "analysis.dt"},
      {"output_stride", "analysis.output_stride"},
  };
  return keys;
}

/// The abutment keywords that also exist per side (left_gap, right_restitution, ...).
const std::map<std::string, std::string>& side_keyword_keys() {
  static const std::map<std::string, std::string> keys = {
      {"gap", "gap"},
      {"abutment_stiffness", "stiffness"},
      {"abutment_tension_stiffness", "tension_stiffness"},
      {"abutment_mass", "mass"},
      {"abutment_damping", "damping"},
      {"restitution", "restitution"},
      {"equivalent_damping", "equivalent_damping"},
      {"equivalent_damping_ratio", "equivalent_damping_ratio"},
      {"backfill", "backfill"},
      {"passive_capacity", "passive_capacity"},
      {"backwall_width", "backwall_width"},
      {"backwall_height", "backwall_height"},
      {"skew", "skew"},
      {"seat_width", "seat_width"},
      {"initial_abutment_displacement", "initial.abutment_displacement"},
      {"initial_abutment_velocity", "initial.abutment_velocity"},
  };
  return keys;
}

std::string accepted_keywords() {
  std::string s;
  for (const auto& [k, v] : keyword_keys()) s += (s.empty() ? "" : ", ") + k;
  return s + "; and left_NAME, right_NAME for the abutment keywords (e.g. left_gap); set=[\"KEY=VALUE\", ...]";
}

/// The bridge-file key of a keyword, or "" if there is none.
std::string key_of(const std::string& keyword) {
  const auto& keys = keyword_keys();
  if (auto it = keys.find(keyword); it != keys.end()) return it->second;
  for (const char* side : {"left", "right"}) {
    const std::string prefix = std::string(side) + "_";
    if (keyword.rfind(prefix, 0) != 0) continue;
    const auto& sk = side_keyword_keys();
    if (auto it = sk.find(keyword.substr(prefix.size())); it != sk.end()) {
      const std::string& k = it->second;
      if (k.rfind("initial.", 0) == 0) return "initial." + std::string(side) + "." + k.substr(8);
      return "abutments." + std::string(side) + "." + k;
    }
  }
  return {};
}

/// A TOML basic string.
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          static const char* hex = "0123456789ABCDEF";
          out += "\\u00";
          out += hex[c >> 4];
          out += hex[c & 0xF];
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

/// A Python value as TOML: bool, int, float (shortest round trip, inf and nan as TOML
/// spells them) or str (quoted). Anything else is an InputError naming the keyword.
std::string toml_value(const std::string& keyword, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    return py::repr(py::float_(d)).cast<std::string>();  // a plain float's repr, also for NumPy's
  }
  if (py::isinstance<py::str>(v)) return toml_string(v.cast<std::string>());
  // NumPy scalars and other numbers: integers through int, the rest through float.
  if (!py::isinstance<py::sequence>(v)) {
    if (py::hasattr(v, "__index__"))
      return toml_value(keyword, py::int_(py::reinterpret_borrow<py::object>(v)));
    if (py::hasattr(v, "__float__"))
      return toml_value(keyword, py::float_(py::reinterpret_borrow<py::object>(v)));
  }
  throw bp::InputError({kBridgeName, 0, keyword, py::repr(v).cast<std::string>(),
                        "expected a number, or a string with a unit"});
}

std::vector<bp::io::Override> set_list(const std::vector<std::string>& set) {
  return bp::io::set_overrides(set);
}

bp::model::BridgeSpec make_bridge(const py::kwargs& kwargs) {
  std::vector<std::string> set;
  std::vector<bp::io::Override> overrides;
  for (const auto& [k, v] : kwargs) {
    const std::string keyword = py::str(k).cast<std::string>();
    if (keyword == "set") {
      if (!v.is_none()) set = v.cast<std::vector<std::string>>();
      continue;
    }
    if (v.is_none()) continue;
    const std::string key = key_of(keyword);
    if (key.empty())
      throw bp::InputError({kBridgeName, 0, keyword, "", "unknown keyword; expected one of: " + accepted_keywords()});
    overrides.push_back({key + " = " + toml_value(keyword, v),
                         "bridge(" + keyword + "=" + py::repr(v).cast<std::string>() + ")"});
  }
  for (auto& o : set_list(set)) overrides.push_back(std::move(o));
  try {
    return bp::io::parse_bridge("", kBridgeName, overrides, ".");
  } catch (const bp::InputError& e) {
    // A required key not given: say which keyword gives it.
    bp::InputErrorInfo info = e.info();
    if (info.file != kBridgeName || info.expected.rfind("missing:", 0) != 0) throw;
    for (const auto& [keyword, key] : keyword_keys())
      if (key == info.key) {
        info.expected += " (keyword " + keyword + ")";
        throw bp::InputError(info);
      }
    throw;
  }
}

// ---------------------------------------------------------------------------------------
// Results

/// 1, 2, 3 or a model's name; the library's message, naming the argument.
bp::model::ModelKind model_kind(const py::handle& model) {
  const std::string text = py::isinstance<py::bool_>(model) || !(py::isinstance<py::int_>(model) || py::isinstance<py::str>(model))
                               ? py::repr(model).cast<std::string>()
                               : py::str(model).cast<std::string>();
  try {
    return bp::model::parse_model_kind(text);
  } catch (const bp::InputError& e) {
    bp::InputErrorInfo info = e.info();
    info.file = "bridgepound.run()";
    info.key = "model";
    throw bp::InputError(info);
  }
}

py::array_t<double> column(const std::vector<double>& data, std::size_t rows, int stride, int offset) {
  py::array_t<double> a(static_cast<py::ssize_t>(rows));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t r = 0; r < rows; ++r) m(static_cast<py::ssize_t>(r)) = data[r * stride + offset];
  return a;
}

template <class F>
py::array_t<double> energy_column(const std::vector<bp::integrate::Energy>& e, F f) {
  py::array_t<double> a(static_cast<py::ssize_t>(e.size()));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t r = 0; r < e.size(); ++r) m(static_cast<py::ssize_t>(r)) = f(e[r]);
  return a;
}

/// history.csv's columns, one NumPy array each, under the same names.
py::dict history_dict(const bp::run::Analysis& a) {
  const auto& h = a.result.history;
  const auto& m = a.model;
  const std::size_t rows = h.t_s.size();
  const int n = h.dof;
  const int d = m.deck;
  py::dict out;
  out["t_s"] = column(h.t_s, rows, 1, 0);
  out["deck_x_m"] = column(h.x_m, rows, n, d);
  out["deck_v_m_s"] = column(h.v_m_s, rows, n, d);
  out["deck_energy_J"] = column(h.deck_energy_J, rows, 1, 0);
  for (int i = 0; i < n; ++i) {
    if (i == d) continue;
    out[py::str(m.masses[i].name + "_x_m")] = column(h.x_m, rows, n, i);
    out[py::str(m.masses[i].name + "_v_m_s")] = column(h.v_m_s, rows, n, i);
  }
  using E = bp::integrate::Energy;
  out["input_J"] = energy_column(h.energy, [](const E& e) { return e.input_J; });
  out["kinetic_J"] = energy_column(h.energy, [](const E& e) { return e.kinetic_J; });
  out["strain_J"] = energy_column(h.energy, [](const E& e) { return e.strain_J; });
  out["damping_J"] = energy_column(h.energy, [](const E& e) { return e.damping_J; });
  out["impact_dissipated_J"] = energy_column(h.energy, [](const E& e) { return e.impact_dissipated_J; });
  out["deck_impact_loss_J"] = energy_column(h.energy, [](const E& e) { return e.deck_impact_loss_J; });
  out["equivalent_damper_J"] = energy_column(h.energy, [](const E& e) { return e.equivalent_damper_J; });
  out["balance_residual_J"] = energy_column(h.energy, [](const E& e) { return e.residual_J(); });
  return out;
}

/// events.csv's rows; the abutment velocities are None except for model 2.
py::list events_list(const bp::run::Analysis& a) {
  const bool impacts = a.model.kind == bp::model::ModelKind::kClassicalImpact;
  py::list l;
  for (const auto& e : a.result.events) {
    py::dict d;
    d["t_s"] = e.t_s;
    d["side"] = bp::model::side_name(e.side);
    d["kind"] = bp::integrate::event_kind_name(e.kind);
    d["closing_speed_m_s"] = e.closing_speed_m_s;
    d["deck_v_before_m_s"] = e.deck_v_before_m_s;
    d["abut_v_before_m_s"] = impacts ? py::object(py::float_(e.abut_v_before_m_s)) : py::object(py::none());
    d["deck_v_after_m_s"] = e.deck_v_after_m_s;
    d["abut_v_after_m_s"] = impacts ? py::object(py::float_(e.abut_v_after_m_s)) : py::object(py::none());
    d["dissipated_J"] = e.dissipated_J;
    d["deck_loss_J"] = e.deck_loss_J;
    l.append(std::move(d));
  }
  return l;
}

py::dict analysis_dict(const bp::run::Analysis& a) {
  py::dict d;
  d["model"] = bp::model::model_name(a.model.kind);
  d["summary"] = to_python(bp::io::summary_json(a));
  d["history"] = a.settings.record_history ? py::object(history_dict(a)) : py::object(py::none());
  d["events"] = events_list(a);
  return d;
}

/// The bridge's values that cannot take effect, as Python warnings (UserWarning).
void warn_about(const bp::model::BridgeSpec& bridge) {
  if (bridge.warnings.empty()) return;
  const py::object warn = py::module_::import("warnings").attr("warn");
  for (const auto& w : bridge.warnings) warn(w, py::module_::import("builtins").attr("UserWarning"), 2);
}

/// Runs `work` (no Python in it) on a thread of its own while this one, the interpreter's,
/// waits with the GIL released and looks at Python's signals every 50 ms: Ctrl-C asks the
/// work to stop (core::request_stop; every analysis under way in the process stops) and
/// raises KeyboardInterrupt once it has. Its errors are rethrown here.
template <class Work>
void interruptibly(Work&& work) {
  std::exception_ptr error;
  std::atomic<bool> done{false};
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
    done = true;
  });
  bool interrupted = false;
  while (!done) {
    {
      py::gil_scoped_release release;
      for (int i = 0; i < 50 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;  // (the KeyboardInterrupt stays set: raised once the work has stopped)
      bp::core::request_stop(0);
    }
  }
  worker.join();
  if (interrupted) {
    bp::core::clear_stop();
    throw py::error_already_set();
  }
  if (error) std::rethrow_exception(error);
}

py::dict run(const bp::model::BridgeSpec& bridge, const py::handle& model, bool history, const std::string& contact) {
  const auto kind = model_kind(model);
  bp::model::refuse_frames(bridge, "the Python module");
  const auto law = bp::contact::parse_contact_law(contact);
  if (law != bp::contact::ContactLaw::kClassical && kind != bp::model::ModelKind::kClassicalImpact)
    throw bp::InputError({"bridgepound.run()", 0, "contact", contact,
                          "contact laws belong to model 2 (classical-impact): run model 2, or leave contact out"});
  warn_about(bridge);
  if (law != bp::contact::ContactLaw::kClassical) {
    bp::contact::ContactAnalysis a;
    interruptibly([&] { a = bp::contact::analyze_contact(bridge, law, bp::run::read_record(bridge), history); });
    py::dict d = analysis_dict(a.base);
    d["summary"] = to_python(bp::contact::contact_summary_json(a));
    d["contact"] = bp::contact::contact_law_name(law);
    return d;
  }
  bp::run::Analysis a;
  interruptibly([&] { a = bp::run::analyze(bridge, kind, history); });
  py::dict d = analysis_dict(a);
  d["contact"] = bp::contact::contact_law_name(law);
  return d;
}

py::dict calibration_dict(const bp::calibrate::Result& c, const bp::calibrate::Settings& s) {
  py::dict d = to_python(bp::io::calibration_json(c, s)).cast<py::dict>();
  d["model2"] = analysis_dict(c.model2);
  d["model3"] = analysis_dict(c.model3);
  return d;
}

py::object calibrate(const bp::model::BridgeSpec& bridge, const py::object& restitution, double zeta_min,
                     double zeta_max, int scan_points) {
  warn_about(bridge);
  const char* where = "bridgepound.calibrate()";
  bp::calibrate::Settings settings;
  settings.zeta_min = zeta_min;
  settings.zeta_max = zeta_max;
  settings.scan_points = scan_points;
  if (!(settings.zeta_min >= 1e-12 && settings.zeta_max > settings.zeta_min && settings.zeta_max <= 1e6))
    throw bp::InputError({where, 0, "zeta_min/zeta_max", py::repr(py::make_tuple(zeta_min, zeta_max)).cast<std::string>(),
                          "expected 1e-12 <= zeta_min < zeta_max <= 1e6"});
  if (settings.scan_points < 3 || settings.scan_points > bp::limits::kScanPoints)
    throw bp::InputError({where, 0, "scan_points", std::to_string(settings.scan_points),
                          "expected 3 to " + std::to_string(bp::limits::kScanPoints) + " points"});

  std::vector<double> es;
  const bool many = !restitution.is_none() && !py::isinstance<py::str>(restitution) &&
                    py::isinstance<py::sequence>(restitution);
  if (many) {
    for (const auto& e : restitution) es.push_back(py::float_(py::reinterpret_borrow<py::object>(e)).cast<double>());
  } else if (!restitution.is_none()) {
    if (!py::isinstance<py::int_>(restitution) && !py::isinstance<py::float_>(restitution) &&
        !py::hasattr(restitution, "__float__"))
      throw bp::InputError({where, 0, "restitution", py::repr(restitution).cast<std::string>(),
                            "expected a coefficient of restitution 0 <= e <= 1, or a list of them"});
    es.push_back(py::float_(restitution).cast<double>());
  }
  for (double e : es)
    if (!(e >= 0.0 && e <= 1.0))
      throw bp::InputError({where, 0, "restitution", py::repr(py::float_(e)).cast<std::string>(),
                            "expected a coefficient of restitution 0 <= e <= 1"});

  std::vector<bp::calibrate::Result> results;
  interruptibly([&] {
    const auto record = bp::run::read_record(bridge);
    if (es.empty()) {
      results.push_back(bp::calibrate::calibrate(bridge, record, settings));
    } else {
      for (double e : es) {
        auto b = bridge;
        b.left.restitution = b.right.restitution = e;
        results.push_back(bp::calibrate::calibrate(b, record, settings));
      }
    }
  });
  if (!many) return calibration_dict(results.front(), settings);
  py::list l;
  for (const auto& c : results) l.append(calibration_dict(c, settings));
  return l;
}

// ---------------------------------------------------------------------------------------
// The Bridge class: a validated bridge (model::BridgeSpec), read-only.

py::object optional(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

py::dict side_dict(const bp::model::AbutmentSpec& a) {
  py::dict d;
  d["gap_m"] = a.gap_m;
  d["stiffness_N_m"] = a.stiffness_N_per_m;
  d["tension_stiffness_N_m"] = a.tension_stiffness_N_per_m;
  d["mass_kg"] = optional(a.mass_kg);
  d["damping_N_s_m"] = a.damping_N_s_per_m;
  d["restitution"] = optional(a.restitution);
  d["equivalent_damping_N_s_m"] = optional(a.equivalent_damping_N_s_per_m);
  d["equivalent_damping_ratio"] = optional(a.equivalent_damping_ratio);
  d["initial_displacement_m"] = a.initial_displacement_m;
  d["initial_velocity_m_s"] = a.initial_velocity_m_s;
  return d;
}

py::dict bridge_dict(const bp::model::BridgeSpec& b) {
  py::dict d;
  d["file"] = b.file;
  d["title"] = b.title;
  d["deck_mass_kg"] = b.deck_mass_kg;
  d["pier_stiffness_N_m"] = b.pier_stiffness_N_per_m;
  d["pier_damping_N_s_m"] = b.pier_damping();
  d["pier_damping_ratio"] = optional(b.pier_damping_ratio);
  d["pier_law"] = bp::model::pier_law_name(b.pier_law);
  d["pier_yield_force_N"] = optional(b.pier_yield_force_N);
  d["pier_post_yield_ratio"] = b.pier_post_yield_ratio;
  d["left"] = side_dict(b.left);
  d["right"] = side_dict(b.right);
  d["equivalent_damper"] = b.damper == bp::model::DamperVariant::kPlain ? "plain" : "compression-only";
  d["motion"] = b.motion.source;
  d["scale"] = b.motion_scale;
  d["duration_s"] = b.motion_duration_s > 0.0 ? py::object(py::float_(b.motion_duration_s)) : py::object(py::none());
  d["initial_deck_displacement_m"] = b.initial_deck_displacement_m;
  d["initial_deck_velocity_m_s"] = b.initial_deck_velocity_m_s;
  d["integrator"] = bp::model::integrator_name(b.analysis.integrator);
  d["theta"] = b.analysis.theta;
  d["gamma"] = b.analysis.gamma;
  d["beta"] = b.analysis.beta;
  d["alpha"] = b.analysis.alpha;
  d["dt_s"] = b.analysis.dt_s > 0.0 ? py::object(py::float_(b.analysis.dt_s)) : py::object(py::none());
  d["output_stride"] = b.analysis.output_stride;
  return d;
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const bp::InputError& e) {
    const auto& i = e.info();
    py::object type = py::reinterpret_borrow<py::object>(g_input_error);
    py::object exc = type(e.what());
    exc.attr("file") = i.file;
    exc.attr("line") = i.line;
    exc.attr("key") = i.key;
    exc.attr("value") = i.value;
    exc.attr("expected") = i.expected;
    PyErr_SetObject(g_input_error, exc.ptr());
  } catch (const bp::NumericalError& e) {
    py::object type = py::reinterpret_borrow<py::object>(g_numerical_error);
    py::object exc = type(e.what());
    exc.attr("time_s") = e.time_s();
    PyErr_SetObject(g_numerical_error, exc.ptr());
  }
}

}  // namespace

PYBIND11_MODULE(bridgepound, m) {
  m.doc() =
      "Deck-abutment pounding of seat-type bridges (bridgepound): load or build a bridge, run "
      "model 1 (gap-spring), 2 (classical-impact) or 3 (equivalent-damper), calibrate model 3's "
      "damper against model 2. Summaries are dicts with the keys of summary.json and "
      "calibration.json; histories are NumPy arrays named like the columns of history.csv.";
  m.attr("__version__") = BRIDGEPOUND_VERSION;

  // Created with PyErr_NewException and kept for the interpreter's life (never released).
  g_input_error = PyErr_NewExceptionWithDoc(
      "bridgepound.InputError",
      "Bad input (a bridge file, key, value or argument). The message names the file (or the "
      "--set option or bridge() keyword), the line, the key, the value and what was expected, "
      "as the command line prints it. Attributes: file, line, key, value, expected.",
      PyExc_ValueError, nullptr);
  g_numerical_error = PyErr_NewExceptionWithDoc(
      "bridgepound.NumericalError",
      "A failure while computing (a non-finite state, an event that cannot be located). "
      "Attribute: time_s, the simulated time at which it happened.",
      PyExc_RuntimeError, nullptr);
  if (!g_input_error || !g_numerical_error) throw py::error_already_set();
  m.attr("InputError") = py::handle(g_input_error);
  m.attr("NumericalError") = py::handle(g_numerical_error);
  py::register_exception_translator(&translate);

  py::class_<bp::model::BridgeSpec>(m, "Bridge",
                                    "A validated bridge: bridgepound.load_bridge(path) or bridgepound.bridge(**kwargs).")
      .def_property_readonly("file", [](const bp::model::BridgeSpec& b) { return b.file; })
      .def_property_readonly("title", [](const bp::model::BridgeSpec& b) { return b.title; })
      .def("to_dict", &bridge_dict, "The bridge's values in SI units (after units and defaults are applied).")
      .def("__repr__", [](const bp::model::BridgeSpec& b) {
        return "<bridgepound.Bridge " + py::repr(py::str(b.title.empty() ? b.file : b.title)).cast<std::string>() +
               ">";
      });

  m.def(
      "load_bridge",
      [](const std::string& path, const std::vector<std::string>& set) {
        return bp::io::load_bridge_file(path, set_list(set));
      },
      py::arg("path"), py::arg("set") = std::vector<std::string>{},
      "Reads a bridge file (TOML). set: overrides \"KEY=VALUE\" as the command line's --set "
      "(e.g. [\"abutments.gap=0.03\", \"motion.duration=5\"]). Raises InputError.");

  m.def(
      "bridge", [](const py::kwargs& kwargs) { return make_bridge(kwargs); },
      "A bridge from keyword arguments, checked exactly as a bridge file is. Keywords (values are "
      "SI numbers or strings with a unit, e.g. gap=\"1 in\"): title, deck_mass, pier_stiffness, "
      "pier_damping_ratio, pier_damping, pier_law, pier_yield_force, pier_yield_displacement, "
      "pier_post_yield_ratio, gap, abutment_stiffness, abutment_tension_stiffness, "
      "abutment_mass, abutment_damping, restitution, equivalent_damping, equivalent_damping_ratio, "
      "equivalent_damping_basis, equivalent_damper, backfill, passive_capacity, backwall_width, backwall_height, "
      "skew, seat_width, deck_length, pier_height, motion (file or builtin:NAME), motion_format, motion_units, motion_dt, "
      "scale, duration, pad, initial_deck_displacement, initial_deck_velocity, "
      "initial_abutment_displacement, initial_abutment_velocity, integrator, theta, gamma, beta, "
      "alpha, dt, output_stride; left_NAME / right_NAME for one side of an abutment keyword "
      "(left_gap=0.03); set=[\"KEY=VALUE\", ...] for any bridge-file key. A keyword given None is "
      "left out. Raises InputError.");

  m.def("run", &run, py::arg("bridge"), py::arg("model"), py::arg("history") = true, py::kw_only(),
        py::arg("contact") = std::string("classical"),
        "Runs model 1|2|3 (or its name) on the bridge; model 2 with contact = classical (Newton's law, the "
        "default), linear, kelvin-voigt, hertz, hertzdamp, hertzdamp-md2006 or jankowski (as run --contact). "
        "Returns a dict: model, contact, summary (the keys of "
        "summary.json), history (dict of NumPy arrays named like history.csv's columns: t_s, "
        "deck_x_m, deck_v_m_s, deck_energy_J, abut_left_x_m, ... for model 2, the energies; None "
        "with history=False) and events (list of dicts, events.csv's columns). Raises InputError, "
        "NumericalError.");

  m.def("calibrate", &calibrate, py::arg("bridge"), py::arg("restitution") = py::none(), py::kw_only(),
        py::arg("zeta_min") = bp::calibrate::Settings{}.zeta_min,
        py::arg("zeta_max") = bp::calibrate::Settings{}.zeta_max,
        py::arg("scan_points") = bp::calibrate::Settings{}.scan_points,
        "Model 3's equivalent damper calibrated to model 2 (as `bridgepound calibrate`). Returns "
        "calibration.json's dict plus model2 and model3, the two runs (as run() returns them). "
        "restitution: None (the bridge's), e (both sides), or a list of e (then a list of dicts).");
}
