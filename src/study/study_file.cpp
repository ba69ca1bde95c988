// The study file (docs/interface: study files): its keys read and checked, the varied
// parameters by dimension, and the cases they make.

#include "bridgepound/study/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <tuple>
#include <sstream>
#include <toml++/toml.h>

#include "bridgepound/calibrate/calibrate.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/interrupt.hpp"
#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/motion/suite.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/run/run.hpp"
#include "bridgepound/units/units.hpp"
#include "../core/parallel.hpp"
#include "../io/toml_input.hpp"
#include "toml_text.hpp"

namespace bridgepound::study {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxCases = limits::kCases;

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

[[noreturn]] void fail(const std::string& file, const toml::node* n, const std::string& key,
                       const std::string& value, const std::string& expected) {
  throw InputError({file, n ? line_of(*n) : 0, key, value, expected});
}

std::string value_text(const toml::node& n) {
  if (auto s = n.as_string()) return s->get();
  std::ostringstream o;
  o << toml::toml_formatter{n};
  return o.str();
}

/// One end of a range: a number (SI), or "NUMBER UNIT" with its number, unit text and value in SI.
struct RangeEnd {
  double number = 0.0, si = 0.0;
  std::string unit;
  bool has_unit = false;
  units::Dimension dimension;
};

std::optional<RangeEnd> range_end(const toml::node& n) {
  RangeEnd e;
  if (auto i = n.as_integer()) e.number = e.si = static_cast<double>(i->get());
  else if (auto f = n.as_floating_point()) e.number = e.si = f->get();
  else if (auto str = n.as_string()) {
    const std::string& text = str->get();
    units::Quantity q;
    try {
      q = units::parse_quantity(text);
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
    std::size_t start = 0;
    while (start < text.size() && text[start] == ' ') ++start;
    const char* first = text.data() + start + (start < text.size() && text[start] == '+');
    const auto [ptr, ec] = std::from_chars(first, text.data() + text.size(), e.number);
    if (ec != std::errc()) return std::nullopt;
    std::string unit(ptr, text.data() + text.size());
    while (!unit.empty() && unit.front() == ' ') unit.erase(0, 1);
    while (!unit.empty() && unit.back() == ' ') unit.pop_back();
    if (unit.empty()) return std::nullopt;  // "5": write it as a number
    e.si = q.value_si, e.unit = unit, e.has_unit = true, e.dimension = q.dimension;
  } else {
    return std::nullopt;
  }
  return e;
}

/// The SI base units of a dimension as the unit parser reads them: "kg s^-2".
std::string si_unit_text(units::Dimension d) {
  std::string out;
  auto add = [&](const char* name, int power) {
    if (power == 0) return;
    if (!out.empty()) out += ' ';
    out += name;
    if (power != 1) out += "^" + std::to_string(power);
  };
  add("kg", d.mass);
  add("m", d.length);
  add("s", d.time);
  return out;
}

void read_range(const std::string& file, const std::string& key, const toml::table& t, Parameter& p) {
  for (const auto& [k, v] : t)
    if (k.str() != "log" && k.str() != "linear" && k.str() != "points")
      fail(file, &v, "vary." + key + "." + std::string(k.str()), value_text(v),
           "unknown key in a range; expected log = [a, b] or linear = [a, b], and points = N");
  const toml::node* lg = t.get("log");
  const toml::node* li = t.get("linear");
  const toml::node* pts = t.get("points");
  if ((lg != nullptr) == (li != nullptr))
    fail(file, &t, "vary." + key, "", "a range needs exactly one of log = [a, b] or linear = [a, b]");
  const toml::node* ends = lg ? lg : li;
  const auto* arr = ends->as_array();
  // Each end a number (SI) or a string with a unit ("0 in"); both ends alike.
  std::optional<RangeEnd> ea, eb;
  if (arr && arr->size() == 2) ea = range_end(*arr->get(0)), eb = range_end(*arr->get(1));
  if (!ea || !eb)
    fail(file, ends, "vary." + key, value_text(*ends),
         "expected two numbers (SI) or two values with a unit, e.g. [1e7, 1e9] or [\"0 in\", \"4 in\"]");
  if (ea->has_unit != eb->has_unit || !(ea->dimension == eb->dimension))
    fail(file, ends, "vary." + key, value_text(*ends),
         "both ends of a range in the same dimension, either both with a unit or both plain numbers (SI)");
  // The values in the ends' own unit where both write the same one (so results.csv reads
  // "1.25 in"), else in SI base units; always with the unit, so the bridge file checks
  // its dimension.
  const bool own_unit = ea->unit == eb->unit;
  const double a = own_unit ? ea->number : ea->si, b = own_unit ? eb->number : eb->si;
  const std::string unit = !ea->has_unit ? std::string() : own_unit ? ea->unit : si_unit_text(ea->dimension);
  if (!pts || !pts->as_integer() || pts->as_integer()->get() < 2 || pts->as_integer()->get() > 100000)
    fail(file, pts ? pts : &t, "vary." + key + ".points", pts ? value_text(*pts) : "",
         "expected a whole number of points, 2 to 100000");
  const long n = static_cast<long>(pts->as_integer()->get());
  if (lg && !(a > 0.0 && b > 0.0))
    fail(file, ends, "vary." + key, value_text(*ends), "a logarithmic range needs both ends > 0");
  if (!std::isfinite(a) || !std::isfinite(b))
    fail(file, ends, "vary." + key, value_text(*ends), "expected finite ends");
  // The values between the ends are computed from b - a (linear) or b / a (log): those must
  // not overflow or underflow, or the range would hold inf, nan or zeros.
  if (li && !std::isfinite(b - a))
    fail(file, ends, "vary." + key, value_text(*ends), "ends whose difference b - a is a finite number");
  if (lg && !std::isnormal(b / a))
    fail(file, ends, "vary." + key, value_text(*ends),
         "ends whose ratio b / a is a finite, non-zero number (at most about 1e308)");
  p.range = Parameter::Range{lg != nullptr, a, b, unit};
  for (long i = 0; i < n; ++i) {
    const double f = static_cast<double>(i) / static_cast<double>(n - 1);
    const double v = i == n - 1 ? b : lg ? a * std::pow(b / a, f) : a + (b - a) * f;
    p.values.push_back(unit.empty() ? number_text(v) : as_toml(toml::value<std::string>(number_text(v) + " " + unit)));
  }
}

/// Flattens [vary] (or [set]) into dotted keys; a table holding log/linear/points is a range.
void flatten_into(const toml::table& t, const std::string& prefix,
                  std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix + std::string(k.str());
    if (const auto* sub = v.as_table(); sub && !sub->contains("log") && !sub->contains("linear") && !sub->contains("points"))
      flatten_into(*sub, key + ".", out);
    else
      out.emplace_back(key, &v);
  }
}

/// The same in the order the keys are written in the file (toml++ keeps tables sorted).
std::vector<std::pair<std::string, const toml::node*>> flatten(const toml::table& t) {
  std::vector<std::pair<std::string, const toml::node*>> out;
  flatten_into(t, "", out);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const auto &pa = a.second->source().begin, &pb = b.second->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  return out;
}

}  // namespace

namespace {

/// The study's bridge, models, motions, duration and calibrate keys (and no unknown key).
void read_basics(const toml::table& root, const std::string& name, const std::string& base_dir, StudySpec& s) {
  for (const auto& [k, v] : root) {
    static const char* known[] = {"bridge",   "models", "motions", "duration", "calibrate",
                                  "intensity", "vary",  "together", "set"};
    if (std::find(std::begin(known), std::end(known), k.str()) == std::end(known))
      fail(name, &v, std::string(k.str()), "",
           "unknown key in a study file; expected one of: bridge, models, motions, duration, calibrate, intensity, "
           "vary, together, set");
  }
  auto resolve = [&](const std::string& p) {
    if (p.rfind("builtin:", 0) == 0 || fs::path(p).is_absolute()) return p;
    return (fs::path(base_dir) / p).lexically_normal().string();
  };
  const toml::node* br = root.get("bridge");
  if (!br) throw InputError({name, 0, "bridge", "", "missing: the bridge file the study varies"});
  if (!br->as_string()) fail(name, br, "bridge", value_text(*br), "expected a path (string)");
  s.bridge_file = resolve(br->as_string()->get());

  const toml::node* mo = root.get("models");
  if (!mo) throw InputError({name, 0, "models", "", "missing: the models to run, e.g. models = [1, 2]"});
  const auto* marr = mo->as_array();
  if (!marr || marr->empty()) fail(name, mo, "models", value_text(*mo), "expected a list of models, e.g. [1, 2]");
  for (const auto& m : *marr) {
    const std::string t = m.as_integer() ? std::to_string(m.as_integer()->get())
                          : m.as_string() ? m.as_string()->get() : value_text(m);
    try {
      s.models.push_back(model::parse_model_kind(t));
    } catch (const InputError&) {
      fail(name, &m, "models", t, "expected 1, 2, 3, gap-spring, classical-impact or equivalent-damper");
    }
  }
  if (const toml::node* mt = root.get("motions")) {
    const auto* arr = mt->as_array();
    if (!arr || arr->empty()) fail(name, mt, "motions", value_text(*mt), "expected a list of record paths or builtin:NAME");
    for (const auto& m : *arr) {
      if (!m.as_string())
        fail(name, &m, "motions", value_text(m), "expected a path, a folder, a glob, a .suite file or builtin:NAME");
      // A folder, a glob or a suite file is its records, each a motion of the study.
      for (auto& r : motion::expand_suite(resolve(m.as_string()->get()), name, line_of(m), "motions",
                                          limits::kSuiteRecords)) {
        s.motions.push_back(std::move(r.source));
        s.motion_scales.push_back(r.scale);
      }
      if (s.motions.size() > limits::kSuiteRecords)
        fail(name, &m, "motions", value_text(m), fmt::format("at most {} records in all", limits::kSuiteRecords));
    }
  }
  if (const toml::node* d = root.get("duration")) {
    double v = -1;
    if (auto i = d->as_integer()) v = static_cast<double>(i->get());
    else if (auto f = d->as_floating_point()) v = f->get();
    else if (auto str = d->as_string()) {
      try {
        v = units::parse_si(str->get(), units::kTime);
      } catch (const std::invalid_argument& e) {
        fail(name, d, "duration", str->get(), e.what());
      }
    }
    if (!(v > 0.0) || !std::isfinite(v)) fail(name, d, "duration", value_text(*d), "expected a duration > 0 s");
    s.duration_s = v;
  }
  if (const toml::node* c = root.get("calibrate")) {
    if (!c->as_boolean()) fail(name, c, "calibrate", value_text(*c), "expected true or false");
    s.calibrate = c->as_boolean()->get();
    if (s.calibrate && std::find(s.models.begin(), s.models.end(), model::ModelKind::kEquivalentDamper) == s.models.end())
      fail(name, c, "calibrate", "true", "a calibration per case gives model 3's damper: add 3 to models");
  }
}

/// [intensity]: the measure, its targets (a value, a list or a range, each with a unit of
/// acceleration), and for Sa the period and damping.
void read_intensity(const toml::table& root, const std::string& name, StudySpec& s) {
  const toml::node* in = root.get("intensity");
  if (!in) return;
  const auto* t = in->as_table();
  if (!t) fail(name, in, "intensity", value_text(*in), "expected a table [intensity]");
  Intensity& it = s.intensity;
  it.line = line_of(*in);
  for (const auto& [k, v] : *t)
    if (k.str() != "measure" && k.str() != "value" && k.str() != "period" && k.str() != "damping")
      fail(name, &v, "intensity." + std::string(k.str()), value_text(v),
           "unknown key in [intensity]; expected measure, value, period (sa) and damping (sa)");
  const toml::node* me = t->get("measure");
  const std::string measure = me && me->as_string() ? me->as_string()->get() : "";
  if (measure == "pga") it.measure = IntensityMeasure::kPga;
  else if (measure == "sa") it.measure = IntensityMeasure::kSa;
  else fail(name, me ? me : in, "intensity.measure", me ? value_text(*me) : "", "expected \"pga\" or \"sa\"");
  const toml::node* va = t->get("value");
  if (!va) fail(name, in, "intensity.value", "", "missing: the target, e.g. value = \"0.4 g\" (or a list, a range)");
  Parameter p;
  p.key = "intensity.value";
  if (const auto* arr = va->as_array()) {
    if (arr->empty()) fail(name, va, "intensity.value", "[]", "expected at least one value");
    for (const auto& x : *arr) p.values.push_back(x.as_string() ? x.as_string()->get() : value_text(x));
  } else if (const auto* range = va->as_table()) {
    read_range(name, "intensity.value", *range, p);
    for (auto& v : p.values) v = unquoted(v);
  } else {
    p.values.push_back(va->as_string() ? va->as_string()->get() : value_text(*va));
  }
  for (const auto& v : p.values) {
    double a = 0.0;
    // A bare number could be meant in g or in m/s2: the unit is asked for.
    if (v.find_first_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ/") == std::string::npos ||
        v.find_first_not_of("0123456789.+-eE ") == std::string::npos)
      fail(name, va, "intensity.value", v, "an acceleration with its unit, e.g. \"0.4 g\" or \"3.9 m/s2\" (a bare number could be either)");
    try {
      a = units::parse_si(v, units::kAcceleration);
    } catch (const std::invalid_argument& e) {
      fail(name, va, "intensity.value", v, std::string("an acceleration with its unit, e.g. \"0.4 g\": ") + e.what());
    }
    if (!(a > 0.0) || !std::isfinite(a) || a > 1e4)
      fail(name, va, "intensity.value", v, "an acceleration > 0 and at most 1e4 m/s2");
    it.values_m_s2.push_back(a);
  }
  const toml::node* pe = t->get("period");
  const toml::node* da = t->get("damping");
  if (it.measure == IntensityMeasure::kPga && (pe || da))
    fail(name, pe ? pe : da, pe ? "intensity.period" : "intensity.damping", value_text(pe ? *pe : *da),
         "period and damping go with measure = \"sa\" (a PGA has neither)");
  if (pe) {
    const std::string text = pe->as_string() ? pe->as_string()->get() : value_text(*pe);
    if (text != "T1") {
      double v = -1.0;
      if (auto f = pe->as_floating_point()) v = f->get();
      else if (auto i = pe->as_integer()) v = static_cast<double>(i->get());
      else {
        try {
          v = units::parse_si(text, units::kTime);
        } catch (const std::invalid_argument&) {
        }
      }
      if (!(v > 0.0) || !(v <= 100.0))
        fail(name, pe, "intensity.period", text, "\"T1\" (the deck on its pier) or a period > 0 and <= 100 s");
      it.period_s = v;
    }
  }
  if (da) {
    double v = -1.0;
    if (auto f = da->as_floating_point()) v = f->get();
    else if (auto i = da->as_integer()) v = static_cast<double>(i->get());
    if (!(v >= 0.0 && v < 1.0)) fail(name, da, "intensity.damping", value_text(*da), "a damping ratio in [0, 1)");
    it.damping = v;
  }
  for (std::size_t i = 0; i < s.motion_scales.size(); ++i)
    if (s.motion_scales[i] != 1.0)
      fail(name, in, "intensity", "",
           fmt::format("a suite's own scale factors (here {} for {}) or [intensity], not both: [intensity] "
                       "scales every record to its target",
                       s.motion_scales[i], s.motions[i]));
}

/// `contact` in [set] or [vary]: one of the contact laws.
void check_contact(const std::string& name, const toml::node* node, const std::string& key, const std::string& law) {
  try {
    (void)contact::parse_contact_law(law);
  } catch (const InputError& e) {
    fail(name, node, key, law, e.info().expected);
  }
}

/// [vary], [[together]] and [set]: the varied parameters by dimension, in the order they
/// are written, and the keys set for every case.
void read_parameters(const toml::table& root, const std::string& name, StudySpec& s) {
  // A key varied twice ("a.b" and [vary.a] b) or both set and varied: only the last override
  // would count, and results.csv would show values that were not run.
  std::map<std::string, std::string> seen;  // key -> "vary" or "set"
  auto once = [&](const std::string& key, const char* where, const toml::node* node) {
    const auto [it, fresh] = seen.emplace(key, where);
    if (!fresh)
      fail(name, node, std::string(where) + "." + key, value_text(*node),
           "each bridge key once in [vary] and [set]; it is already in [" + it->second + "]");
  };
  // Each [vary] key is a dimension of the product, and so is each [[together]] group, whose
  // keys advance together; the dimensions in the order they are written.
  struct Dim {
    toml::source_position at;
    std::vector<Parameter> keys;
  };
  std::vector<Dim> dims;
  auto parameter = [&](const std::string& key, const toml::node* node, const char* where) {
    once(key, where, node);
    Parameter p;
    p.key = key;
    if (const auto* arr = node->as_array()) {
      if (arr->empty()) fail(name, node, std::string(where) + "." + key, "[]", "expected at least one value");
      for (const auto& x : *arr) p.values.push_back(as_toml(x));
    } else if (const auto* t = node->as_table()) {
      read_range(name, key, *t, p);
    } else {
      fail(name, node, std::string(where) + "." + key, value_text(*node),
           "expected a list of values or a range {log = [a, b], points = N}");
    }
    return p;
  };
  if (const toml::node* v = root.get("vary")) {
    if (!v->as_table()) fail(name, v, "vary", value_text(*v), "expected a table [vary]");
    for (const auto& [key, node] : flatten(*v->as_table()))
      dims.push_back({node->source().begin, {parameter(key, node, "vary")}});
  }
  if (const toml::node* g = root.get("together")) {
    const auto* arr = g->as_array();
    if (!arr || !arr->is_array_of_tables())
      fail(name, g, "together", value_text(*g),
           "expected [[together]] tables, each of bridge keys that advance together");
    for (const auto& t : *arr) {
      Dim d;
      d.at = t.source().begin;
      for (const auto& [key, node] : flatten(*t.as_table())) {
        d.keys.push_back(parameter(key, node, "together"));
        if (d.keys.size() == 1) d.at = node->source().begin;
        if (d.keys.back().values.size() != d.keys.front().values.size())
          fail(name, node, "together." + key, value_text(*node),
               fmt::format("as many values as {} in its [[together]] group ({}); it has {}", d.keys.front().key,
                           d.keys.front().values.size(), d.keys.back().values.size()));
      }
      if (d.keys.size() < 2)
        fail(name, &t, "together", value_text(t), "a [[together]] group of at least two keys (one goes in [vary])");
      dims.push_back(std::move(d));
    }
  }
  std::stable_sort(dims.begin(), dims.end(), [](const Dim& a, const Dim& b) {
    return a.at.line != b.at.line ? a.at.line < b.at.line : a.at.column < b.at.column;
  });
  for (std::size_t d = 0; d < dims.size(); ++d)
    for (auto& p : dims[d].keys) {
      p.dimension = d;
      s.vary.push_back(std::move(p));
    }
  if (const toml::node* st = root.get("set")) {
    if (!st->as_table()) fail(name, st, "set", value_text(*st), "expected a table [set]");
    for (const auto& [key, node] : flatten(*st->as_table())) {
      once(key, "set", node);
      if (key == "contact") {
        s.contact = node->as_string() ? node->as_string()->get() : value_text(*node);
        check_contact(name, node, "set.contact", s.contact);
      } else {
        s.set.emplace_back(key, as_toml(*node));
      }
    }
  }
  for (const auto& p : s.vary)
    if (p.key == "contact") {
      if (p.range) fail(name, root.get("vary"), "vary.contact", "", "a list of contact laws, e.g. [\"classical\", \"hertzdamp\"]");
      for (const auto& v : p.values) check_contact(name, root.get("vary"), "vary.contact", unquoted(v));
    }
}

}  // namespace

StudySpec parse_study(const std::string& text, const std::string& name, const std::string& base_dir) {
  toml::table root = io::parse_toml(text, name);
  StudySpec s;
  s.file = name;
  read_basics(root, name, base_dir, s);
  read_intensity(root, name, s);
  read_parameters(root, name, s);
  const bool varies_contact =
      std::any_of(s.vary.begin(), s.vary.end(), [](const Parameter& p) { return p.key == "contact"; });
  if ((varies_contact || (!s.contact.empty() && s.contact != "classical")) &&
      std::find(s.models.begin(), s.models.end(), model::ModelKind::kClassicalImpact) == s.models.end())
    fail(name, root.get("models"), "models", "", "model 2 (classical-impact) among them: contact laws are model 2's");
  if (varies_contact && s.calibrate)
    fail(name, root.get("calibrate"), "calibrate", "true",
         "a calibration against Newton's law only: calibrate = true and a varied contact law cannot go together");
  if (!s.contact.empty() && s.contact != "classical" && s.calibrate)
    fail(name, root.get("calibrate"), "calibrate", "true",
         "a calibration against Newton's law only: calibrate = true and contact = \"" + s.contact + "\" cannot go together");
  if (s.intensity.measure != IntensityMeasure::kNone) {
    for (const auto& p : s.vary)
      if (p.key == "motion.scale") fail(name, root.get("vary"), "vary.motion.scale", "", "motion.scale or [intensity], not both: [intensity] scales each record");
    for (const auto& [k, v] : s.set)
      if (k == "motion.scale") fail(name, root.get("set"), "set.motion.scale", v, "motion.scale or [intensity], not both: [intensity] scales each record");
  }
  // sweep builds every case before it runs one: the product must be of a size it can hold.
  double product = static_cast<double>(s.models.size()) * static_cast<double>(std::max<std::size_t>(1, s.motions.size())) *
                   static_cast<double>(std::max<std::size_t>(1, s.intensity.values_m_s2.size()));
  for (std::size_t i = 0; i < s.vary.size(); ++i)
    if (i == 0 || s.vary[i].dimension != s.vary[i - 1].dimension) product *= static_cast<double>(s.vary[i].values.size());
  if (product > kMaxCases)
    fail(name, root.get("vary"), "vary", "",
         fmt::format("at most {} cases (motions x intensities x the values of each varied key x models); this study has {:.0f}",
                     kMaxCases, product));
  return s;
}

StudySpec load_study(const std::string& path) {
  const std::string text = core::read_input_file(path, limits::kStudyFileBytes, "", "the study file");
  const fs::path dir = fs::path(path).parent_path();
  return parse_study(text, path, dir.empty() ? "." : dir.string());
}

std::vector<Case> cases(const StudySpec& s) {
  if (!s.explicit_cases.empty()) return s.explicit_cases;
  std::vector<Case> out;
  const std::size_t nm = std::max<std::size_t>(1, s.motions.size());
  // The dimensions: each one's first parameter and its number of values.
  std::vector<std::size_t> first, size;
  for (std::size_t i = 0; i < s.vary.size(); ++i)
    if (i == 0 || s.vary[i].dimension != s.vary[i - 1].dimension) first.push_back(i), size.push_back(s.vary[i].values.size());
  std::vector<std::size_t> idx(first.size(), 0), values(s.vary.size(), 0);
  const std::size_t ni = std::max<std::size_t>(1, s.intensity.values_m_s2.size());
  for (std::size_t m = 0; m < nm; ++m)
  for (std::size_t in = 0; in < ni; ++in) {
    std::fill(idx.begin(), idx.end(), 0);
    while (true) {
      for (std::size_t i = 0; i < s.vary.size(); ++i) values[i] = idx[s.vary[i].dimension];
      for (auto kind : s.models) out.push_back({out.size(), m, in, values, kind});
      // Odometer: the last dimension varies fastest.
      int d = static_cast<int>(idx.size()) - 1;
      while (d >= 0 && ++idx[d] == size[d]) idx[d--] = 0;
      if (d < 0) break;
    }
  }
  return out;
}

}  // namespace bridgepound::study
