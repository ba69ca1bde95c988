#include "bridgepound/io/outputs.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <system_error>

#include "bridgepound/core/error.hpp"
#include "bridgepound/core/interrupt.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/run/response.hpp"
#include "outputs_detail.hpp"

namespace bridgepound::io {

namespace fs = std::filesystem;

namespace {

bool contains_input(const fs::path& dir, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(dir, ec);
  for (const auto& in : inputs) {
    const fs::path p = fs::weakly_canonical(in, ec);
    auto rel = p.lexically_relative(d);
    if (!rel.empty() && *rel.begin() != "..") return true;
  }
  return false;
}

class Writer {
 public:
  explicit Writer(const fs::path& file) : file_(file), out_(file, std::ios::binary) {
    if (!out_) throw std::runtime_error("cannot write " + file.string());
  }
  fmt::memory_buffer& buf() { return buf_; }
  void flush_if_large() {
    if (buf_.size() > (1u << 20)) flush();
  }
  void close() {
    flush();
    out_.close();
    if (!out_) throw std::runtime_error("failed writing " + file_.string());
  }

 private:
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }
  fs::path file_;
  std::ofstream out_;
  fmt::memory_buffer buf_;
};

constexpr const char* kEventsHeader =
    "t_s,side,kind,closing_speed_m_s,deck_v_before_m_s,abut_v_before_m_s,"
    "deck_v_after_m_s,abut_v_after_m_s,dissipated_J,deck_loss_J\n";

/// The longest text fmt's "{}" writes for a double (shortest round trip), and a separator.
constexpr std::size_t kValueChars = 25;

/// `value` as fmt's "{}" writes it, compiled, at p, then `after`; returns the end.
char* put_value(char* p, double value, char after) {
  p = fmt::format_to(p, FMT_COMPILE("{}"), value);
  *p++ = after;
  return p;
}

/// events.csv's header for a bridge of frames: each event names its element, and the
/// velocities are of the element's two ends (its end toward the left abutment, then toward
/// the right; the ground's 0; a pier's frame as its left end).
constexpr const char* kFramesEventsHeader =
    "t_s,element,kind,closing_speed_m_s,left_v_before_m_s,right_v_before_m_s,"
    "left_v_after_m_s,right_v_after_m_s,dissipated_J,frames_loss_J\n";

/// One line of events.csv (the abutments' velocities only where impacts move them), straight
/// into the buffer; for a bridge of frames (`labels`), the element's name instead of the side
/// and both ends' velocities.
void event_line(fmt::memory_buffer& b, const integrate::Event& e, bool impacts,
                const std::vector<std::string>* labels = nullptr) {
  const std::string_view side = labels ? std::string_view((*labels)[static_cast<std::size_t>(e.element)])
                                       : std::string_view(model::side_name(e.side));
  const std::string_view kind = integrate::event_kind_name(e.kind);
  impacts = impacts || labels;
  const std::size_t at = b.size();
  b.resize(at + 8 * kValueChars + side.size() + kind.size() + 4);  // (8 values, 9 separators)
  char* p = b.data() + at;
  auto text = [&p](std::string_view t) {
    for (char c : t) *p++ = c;
    *p++ = ',';
  };
  p = put_value(p, e.t_s, ',');
  text(side), text(kind);
  p = put_value(p, e.closing_speed_m_s, ','), p = put_value(p, e.deck_v_before_m_s, ',');
  if (impacts) p = fmt::format_to(p, FMT_COMPILE("{}"), e.abut_v_before_m_s);
  *p++ = ',';
  p = put_value(p, e.deck_v_after_m_s, ',');
  if (impacts) p = fmt::format_to(p, FMT_COMPILE("{}"), e.abut_v_after_m_s);
  *p++ = ',';
  p = put_value(p, e.dissipated_J, ','), p = put_value(p, e.deck_loss_J, '\n');
  b.resize(static_cast<std::size_t>(p - b.data()));
}

}  // namespace

struct HistoryCsv::Impl {
  // A bridge of frames: each mass's x and v in order, no deck energy; a model that yields:
  // its plastic work too (the balance's last term).
  Impl(const model::Model& m, const fs::path& file)
      : w(file), n(m.dof()), d(m.frames.empty() ? m.deck : -1), plastic(model::yields(m)) {
    auto& b = w.buf();
    fmt::format_to(std::back_inserter(b), "t_s");
    if (d >= 0) fmt::format_to(std::back_inserter(b), ",deck_x_m,deck_v_m_s,deck_energy_J");
    for (int i = 0; i < n; ++i)
      if (i != d) fmt::format_to(std::back_inserter(b), ",{0}_x_m,{0}_v_m_s", m.masses[i].name);
    fmt::format_to(std::back_inserter(b),
                   ",input_J,kinetic_J,strain_J,damping_J,impact_dissipated_J,{}_impact_loss_J,"
                   "equivalent_damper_J{},balance_residual_J\n",
                   d >= 0 ? "deck" : "frames", plastic ? ",plastic_J" : "");
  }
  Writer w;
  int n, d;
  bool plastic;
};

HistoryCsv::HistoryCsv(const model::Model& model, const fs::path& file)
    : impl_(std::make_unique<Impl>(model, file)) {}
HistoryCsv::~HistoryCsv() = default;

void HistoryCsv::row(double t_s, const double* x, const double* v, double deck_energy_J,
                     const integrate::Energy& e) {
  // Each value as fmt's "{}" writes it (the shortest text that reads back to the same
  // double), straight into the buffer.
  auto& b = impl_->w.buf();
  const int n = impl_->n, d = impl_->d;
  const std::size_t at = b.size();
  b.resize(at + kValueChars * static_cast<std::size_t>(2 * n + 12));
  char* p = b.data() + at;
  auto put = [&p](double value, char after) { p = put_value(p, value, after); };
  put(t_s, ',');
  if (d >= 0) put(x[d], ','), put(v[d], ','), put(deck_energy_J, ',');
  for (int i = 0; i < n; ++i)
    if (i != d) put(x[i], ','), put(v[i], ',');
  put(e.input_J, ','), put(e.kinetic_J, ','), put(e.strain_J, ','), put(e.damping_J, ',');
  put(e.impact_dissipated_J, ','), put(e.deck_impact_loss_J, ','), put(e.equivalent_damper_J, ',');
  if (impl_->plastic) put(e.plastic_J, ',');
  put(e.residual_J(), '\n');
  b.resize(static_cast<std::size_t>(p - b.data()));
  impl_->w.flush_if_large();
}

void HistoryCsv::close() { impl_->w.close(); }

struct EventsCsv::Impl {
  Impl(const model::Model& m, const fs::path& file)
      : w(file), impacts(m.kind == model::ModelKind::kClassicalImpact), frames(!m.frames.empty()), labels(m.labels) {
    fmt::format_to(std::back_inserter(w.buf()), "{}", frames ? kFramesEventsHeader : kEventsHeader);
  }
  Writer w;
  bool impacts, frames;
  std::vector<std::string> labels;  ///< a bridge of frames' element names (a copy: the model may go first)
};

EventsCsv::EventsCsv(const model::Model& model, const fs::path& file) : impl_(std::make_unique<Impl>(model, file)) {}
EventsCsv::~EventsCsv() = default;

void EventsCsv::events(const integrate::Event* events, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    event_line(impl_->w.buf(), events[i], impl_->impacts, impl_->frames ? &impl_->labels : nullptr);
    impl_->w.flush_if_large();
  }
}

void EventsCsv::close() { impl_->w.close(); }

namespace {

void write_history(const run::Analysis& a, const fs::path& file) {
  const auto& h = a.result.history;
  HistoryCsv csv(a.model, file);
  for (std::size_t r = 0; r < h.t_s.size(); ++r)
    csv.row(h.t_s[r], &h.x_m[r * h.dof], &h.v_m_s[r * h.dof], h.deck_energy_J[r], h.energy[r]);
  csv.close();
}

void write_events(const run::Analysis& a, const fs::path& file) {
  Writer w(file);
  auto& b = w.buf();
  const std::vector<std::string>* labels = a.model.frames.empty() ? nullptr : &a.model.labels;
  fmt::format_to(std::back_inserter(b), "{}", labels ? kFramesEventsHeader : kEventsHeader);
  const bool impacts = a.model.kind == model::ModelKind::kClassicalImpact;
  for (const auto& e : a.result.events) {
    event_line(b, e, impacts, labels);
    w.flush_if_large();
  }
  w.close();
}

}  // namespace

fs::path OutputDir::check(const fs::path& given, bool replace, const std::vector<fs::path>& inputs) {
  auto fail = [&](const std::string& why) { throw InputError({"command line", 0, "--out", given.string(), why}); };
  if (given.empty()) fail("expected a folder name (an empty --out names none)");
  fs::path target = given;
  while (!target.empty() && target.filename().empty() && target != target.root_path()) target = target.parent_path();
  const std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..")
    fail("names an existing folder itself (\".\", \"..\" or \"/\"); give a new folder for the results, e.g. --out results");
  if (name.size() > limits::kOutNameChars)
    fail(fmt::format("a folder name of at most {} characters (this one has {})", limits::kOutNameChars, name.size()));
  std::error_code ec;
  if (fs::exists(fs::symlink_status(target, ec))) {
    if (!replace)
      fail("already exists; bridgepound never writes over existing files: choose a new folder, or add --force to "
           "replace a folder of results");
    if (!fs::is_directory(fs::symlink_status(target, ec))) fail("exists and is not a folder; it is never replaced");
    if (contains_input(target, inputs)) fail("holds an input of this run; it is never replaced");
    const bool marked = fs::exists(target / kMarker, ec);
    if (!marked && !fs::is_empty(target, ec))
      fail(std::string("is not a folder of bridgepound's results (it has no ") + kMarker +
           "); --force replaces only those: remove it yourself, or choose another --out");
  }
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(parent, ec)) fail("its parent folder, " + parent.string() + ", does not exist");
  return target;
}

OutputDir::OutputDir(fs::path target, bool replace, const std::vector<fs::path>& inputs)
    : target_(check(target, replace, inputs)), replace_(replace) {
  const fs::path parent = target_.parent_path().empty() ? fs::path(".") : target_.parent_path();
  std::error_code ec;
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    staging_ = parent / fmt::format(".{}.partial-{:08x}", target_.filename().string(), rd());
    if (fs::create_directory(staging_, ec)) {
      core::add_staging(staging_);
      write_text(staging_ / kMarker, "a folder of bridgepound's results: bridgepound --force may replace it\n");
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder beside " + target_.string() + ": " + ec.message());
}

OutputDir::~OutputDir() {
  core::remove_staging_entry(staging_);
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputDir::commit() {
  core::check_stop();  // a stop asked for before the results are in place: none appear
  std::error_code ec;
  if (replace_ && fs::exists(target_, ec)) {
    const fs::path old = staging_.string() + ".old";
    fs::rename(target_, old);
    fs::rename(staging_, target_);
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, target_);
  }
  committed_ = true;
}

fs::path default_output_dir(const std::string& input, const std::string& suffix) {
  const std::string stem = fs::path(input).stem().string();
  const std::string base = (stem.empty() ? std::string("bridgepound") : stem) + "-" + suffix;
  fs::path p = base;
  for (int i = 2; fs::exists(p); ++i) p = base + "-" + std::to_string(i);
  return p;
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("failed writing " + file.string());
}

namespace {

const char* format_name(motion::Format f) {
  switch (f) {
    case motion::Format::kAuto: return "auto";
    case motion::Format::kAt2: return "at2";
    case motion::Format::kTwoColumn: return "two-column";
    case motion::Format::kSingleColumn: return "single-column";
  }
  return "?";
}

}  // namespace

std::string detail::origin_text(const model::BridgeSpec& b, const std::string& key, const char* otherwise) {
  const auto it = b.origins.find(key);
  if (it == b.origins.end()) return otherwise;
  return it->second.line > 0 ? fmt::format("{}:{}", it->second.file, it->second.line) : it->second.file;
}

void detail::put_echo(nlohmann::json& j, const std::string& key, nlohmann::json value, const char* unit,
                      std::string origin) {
  j[key] = {{"value", std::move(value)}, {"unit", unit}, {"from", std::move(origin)}};
}

nlohmann::json bridge_json(const model::BridgeSpec& b, const integrate::SolverSettings* settings) {
  using nlohmann::json;
  using detail::origin_text, detail::put_echo;
  json j = json::object();
  auto from = [&](const std::string& key, const char* otherwise = "default") { return origin_text(b, key, otherwise); };
  auto put = [&](const std::string& key, json value, const char* unit, std::string origin) {
    put_echo(j, key, std::move(value), unit, std::move(origin));
  };
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  put("title", b.title, "", from("title", b.title.empty() ? "not given" : "the file"));
  if (!b.frames.empty()) {
    j.update(detail::frames_bridge_json(b));
  } else {
    put("deck.mass", b.deck_mass_kg, "kg", from("deck.mass"));
    put("pier.stiffness", b.pier_stiffness_N_per_m, "N/m", from("pier.stiffness"));
    if (b.pier_damping_ratio) put("pier.damping_ratio", *b.pier_damping_ratio, "", from("pier.damping_ratio"));
    put("pier.damping", b.pier_damping(), "N s/m",
        b.pier_damping_N_s_per_m ? from("pier.damping")
        : b.pier_damping_ratio   ? "2 zeta sqrt(k_p m_d) from pier.damping_ratio"
                                 : "default (no pier damping)");
    put("pier.law", model::pier_law_name(b.pier_law), "", from("pier.law"));
  }
  if (b.pier_yield_force_N) {
    put("pier.yield_force", *b.pier_yield_force_N, "N",
        b.origins.count("pier.yield_force") ? from("pier.yield_force") : "k_p u_y from pier.yield_displacement");
    put("pier.yield_displacement", b.pier_yield_displacement(), "m",
        b.origins.count("pier.yield_displacement") ? from("pier.yield_displacement") : "F_y / k_p from pier.yield_force");
    if (b.pier_law == model::PierLaw::kBilinear)
      put("pier.post_yield_ratio", b.pier_post_yield_ratio, "", from("pier.post_yield_ratio"));
  }
  for (const char* side : {"left", "right"}) {
    const model::AbutmentSpec& a = std::string(side) == "left" ? b.left : b.right;
    const std::string p = std::string("abutments.") + side + ".";
    put(p + "gap", a.gap_m, "m", from(p + "gap"));
    const bool caltrans = model::is_caltrans(a.backfill);
    const std::string derived =
        caltrans ? std::string("derived by ") + model::backfill_law_name(a.backfill) + " from the backwall's width, "
                                                                                        "height and skew"
                 : std::string();
    put(p + "stiffness", a.stiffness_N_per_m, "N/m", caltrans ? derived : from(p + "stiffness"));
    put(p + "backfill", model::backfill_law_name(a.backfill), "", from(p + "backfill"));
    if (a.backfill != model::BackfillLaw::kLinear) {
      put(p + "passive_capacity", opt(a.passive_capacity_N), "N", caltrans ? derived : from(p + "passive_capacity"));
      put(p + "backfill_set", a.backfill_recovers ? "recovered" : "kept", "", from(p + "backfill_set"));
    }
    if (a.backfill == model::BackfillLaw::kHyperbolic) {
      put(p + "failure_ratio", *a.failure_ratio, "", from(p + "failure_ratio", "default (OpenSees' recommended)"));
      put(p + "unload_stiffness", a.unload_stiffness_N_per_m.value_or(a.stiffness_N_per_m), "N/m",
          from(p + "unload_stiffness", "default: the stiffness, K_max"));
      const auto fit = model::hyperbolic_fit(a.stiffness_N_per_m, *a.failure_ratio, *a.passive_capacity_N);
      put(p + "hyperbolic_fit_error", fit.max_error_N, "N",
          fmt::format("the {}-segment fit's largest distance from the hyperbola up to {} m (95 % of F_ult / R_f)",
                      model::kHyperbolicSegments, fit.end_m));
    }
    if (caltrans) {
      put(p + "backwall_width", opt(a.backwall_width_m), "m", from(p + "backwall_width"));
      put(p + "backwall_height", opt(a.backwall_height_m), "m", from(p + "backwall_height"));
      put(p + "skew", a.skew_deg.value_or(0.0), "degrees", from(p + "skew"));
    }
    put(p + "tension_stiffness", a.tension_stiffness_N_per_m, "N/m",
        from(p + "tension_stiffness", "default (= stiffness)"));
    put(p + "mass", opt(a.mass_kg), "kg", from(p + "mass", "not given"));
    put(p + "damping", a.damping_N_s_per_m, "N s/m", from(p + "damping", "default (no soil dashpot)"));
    put(p + "restitution", opt(a.restitution), "", from(p + "restitution", "not given"));
    if (a.equivalent_damping_ratio)
      put(p + "equivalent_damping_ratio", *a.equivalent_damping_ratio, "", from(p + "equivalent_damping_ratio"));
    put(p + "equivalent_damping",
        a.equivalent_damping_ratio || a.equivalent_damping_N_s_per_m ? json(model::equivalent_damping(b, a)) : json(nullptr),
        "N s/m",
        a.equivalent_damping_ratio
            ? std::string("ratio x 2 sqrt(k m_d) on the ") + model::damping_basis_name(b.damping_basis) +
                  " basis, from equivalent_damping_ratio" + (b.frames.empty() ? "" : " (m_d: the frame on it)")
            : from(p + "equivalent_damping", "not given"));
    if (a.seat_width_m)
      put(p + "seat_width", *a.seat_width_m, "m",
          a.seat_width_minimum ? "the AASHTO minimum from deck.length, pier.height and skew" : from(p + "seat_width"));
    if (a.bearing) {
      const bool given = b.origins.count(p + "bearing_stiffness") > 0;
      put(p + "bearing_stiffness", a.bearing->stiffness_N_per_m, "N/m",
          given ? from(p + "bearing_stiffness") : "n G A / h_rt from the bearing_* keys");
      if (a.bearing->slip_force_N)
        put(p + "bearing_slip_force", *a.bearing->slip_force_N, "N", "mu N from bearing_friction and bearing_normal_force");
    }
    if (a.impact_stiffness_N_per_m) put(p + "impact_stiffness", *a.impact_stiffness_N_per_m, "N/m", from(p + "impact_stiffness"));
    if (a.hertz_stiffness_N_per_m1_5)
      put(p + "hertz_stiffness", *a.hertz_stiffness_N_per_m1_5, "N/m^1.5", from(p + "hertz_stiffness"));
    const std::string ip = std::string("initial.") + side + ".";
    put(ip + "abutment_displacement", a.initial_displacement_m, "m", from(ip + "abutment_displacement"));
    put(ip + "abutment_velocity", a.initial_velocity_m_s, "m/s", from(ip + "abutment_velocity"));
  }
  put("abutments.equivalent_damper", b.damper == model::DamperVariant::kPlain ? "plain" : "compression-only", "",
      from("abutments.equivalent_damper"));
  put("abutments.equivalent_damping_basis", model::damping_basis_name(b.damping_basis), "",
      from("abutments.equivalent_damping_basis"));
  put("motion.source", b.motion.source, "", from("motion.source", "default (builtin:synthetic)"));
  put("motion.format", format_name(b.motion.format), "", from("motion.format"));
  put("motion.units", motion::accel_units_name(b.motion.units), "", from("motion.units", "default (g, where the file does not say)"));
  if (b.motion.dt_s > 0.0) put("motion.dt", b.motion.dt_s, "s", from("motion.dt"));
  put("motion.scale", b.motion_scale, "", from("motion.scale"));
  put("motion.duration", b.motion_duration_s > 0.0 ? json(b.motion_duration_s) : json("the whole record"), "s",
      from("motion.duration"));
  put("motion.pad", b.motion_pad_s, "s", from("motion.pad"));
  put("initial.deck_displacement", b.initial_deck_displacement_m, "m", from("initial.deck_displacement"));
  put("initial.deck_velocity", b.initial_deck_velocity_m_s, "m/s", from("initial.deck_velocity"));
  put("analysis.integrator", model::integrator_name(b.analysis.integrator), "", from("analysis.integrator"));
  if (b.analysis.integrator == model::IntegratorKind::kWilsonTheta)
    put("analysis.theta", b.analysis.theta, "", from("analysis.theta"));
  if (b.analysis.integrator == model::IntegratorKind::kNewmark) {
    put("analysis.gamma", b.analysis.gamma, "", from("analysis.gamma"));
    put("analysis.beta", b.analysis.beta, "", from("analysis.beta"));
  }
  if (b.analysis.integrator == model::IntegratorKind::kHht) put("analysis.alpha", b.analysis.alpha, "", from("analysis.alpha"));
  put("analysis.dt", settings ? settings->dt_s : b.analysis.dt_s, "s",
      from("analysis.dt", "default (the record's dt)"));
  put("analysis.output_stride", b.analysis.output_stride, "", from("analysis.output_stride"));
  return j;
}

nlohmann::json detail::bearing_json(const run::BearingResponse& g) {
  nlohmann::json o = {{"stiffness_N_per_m", g.stiffness_N_per_m}, {"force_N", g.force_N}};
  if (g.slip_force_N)
    o.update({{"slip_force_N", *g.slip_force_N}, {"slid", g.slid}, {"slip_m", g.slip_m}, {"plastic_work_J", g.plastic_work_J}});
  return o;
}

nlohmann::json detail::abutment_json(const run::AbutmentResponse& s, model::ModelKind kind) {
  using nlohmann::json;
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json o = {{"spring_N", s.spring_N}};
  if (s.backfill_set_m) o["backfill_set_m"] = *s.backfill_set_m;
  if (s.backfill_plastic_work_J) o["backfill_plastic_work_J"] = *s.backfill_plastic_work_J;
  if (s.seat)
    o["seat"] = {{"width_m", s.seat->width_m},
                 {"width_from", s.seat->minimum ? "the AASHTO minimum (305 + 2.5 L + 10 H)(1 + 0.000125 S^2) mm"
                                                : "given"},
                 {"deck_displacement_away_m", s.seat->displacement_m},
                 {"margin_m", s.seat->margin_m},
                 {"unseated", s.seat->unseated}};
  if (s.bearing) o["bearing"] = bearing_json(*s.bearing);
  if (kind == model::ModelKind::kClassicalImpact) {
    o["spring_tension_N"] = s.spring_tension_N;
    o["displacement_into_fill_m"] = opt(s.displacement_into_fill_m);
    o["displacement_away_from_fill_m"] = opt(s.displacement_away_m);
  } else {
    o["closure_beyond_gap_m"] = s.penetration_m;
    if (kind == model::ModelKind::kEquivalentDamper) o["damper_N"] = s.damper_N;
  }
  return o;
}

nlohmann::json summary_json(const run::Analysis& a) {
  using nlohmann::json;
  const auto& r = a.result;
  const auto& e = r.energy;
  const bool impacts = a.model.kind == model::ModelKind::kClassicalImpact;
  json j;
  j["model"] = model::model_name(a.model.kind);
  j["title"] = a.bridge.title;
  j["bridge_file"] = a.bridge.file;
  j["warnings"] = a.bridge.warnings;
  j["bridge"] = bridge_json(a.bridge, &a.settings);
  json integ = {{"name", model::integrator_name(a.settings.integrator)},
                {"dt_s", a.settings.dt_s},
                {"event_location", a.settings.locate_events}};
  switch (a.settings.integrator) {
    case model::IntegratorKind::kWilsonTheta: integ["theta"] = a.settings.theta; break;
    case model::IntegratorKind::kNewmark: integ["gamma"] = a.settings.gamma, integ["beta"] = a.settings.beta; break;
    case model::IntegratorKind::kHht: integ["alpha"] = a.settings.alpha; break;
    case model::IntegratorKind::kExact: break;
  }
  j["integrator"] = integ;
  j["motion"] = {{"source", a.record.source},
                 {"description", a.record.description},
                 {"dt_s", a.record.dt_s},
                 {"points", a.record.points},
                 {"pga_m_s2", a.record.pga_m_s2},
                 {"scale", a.bridge.motion_scale},
                 {"applied_pga_m_s2", a.motion.pga_m_s2()},
                 {"applied_points", a.motion.points()}};
  j["duration_s"] = r.duration_s;
  const bool frames = !a.bridge.frames.empty();
  if (!frames) j["deck"] = {{"max_displacement_m", r.deck_max_x_m},
               {"min_displacement_m", r.deck_min_x_m},
               {"peak_abs_displacement_m", r.deck_peak_abs_x_m},
               {"peak_time_s", r.deck_peak_time_s},
               {"final_energy_J", r.final_deck_energy_J}};
  if (impacts && !frames) {
    j["impacts"] = {{"count", r.impacts_left + r.impacts_right}, {"left", r.impacts_left}, {"right", r.impacts_right}};
    j["persistent_contacts"] = integrate::tally_events(r).contact_begins;
  } else if (!frames) {
    j["closures"] = {{"left", r.closures_left}, {"right", r.closures_right}};
  } else {
    j["persistent_contacts"] = integrate::tally_events(r).contact_begins;
  }
  j["energy"] = {{"initial_J", e.initial_J},
                 {"input_J", e.input_J},
                 {"kinetic_J", e.kinetic_J},
                 {"strain_J", e.strain_J},
                 {"damping_J", e.damping_J},
                 {"impact_dissipated_J", e.impact_dissipated_J},
                 {"deck_impact_loss_J", e.deck_impact_loss_J},
                 {"equivalent_damper_J", e.equivalent_damper_J},
                 {"balance_residual_J", e.residual_J()},
                 {"balance_error_rel", r.balance_error_rel}};
  if (model::yields(a.model)) j["energy"]["plastic_J"] = e.plastic_J;  // (yielding elements only)
  if (a.model.kind == model::ModelKind::kEquivalentDamper && !frames) {
    j["equivalent_damper"] = {
        {"variant", a.model.damper == model::DamperVariant::kPlain ? "plain" : "compression-only"},
        {"left_N_s_m", a.model.gaps[1].damping_N_s_per_m},
        {"right_N_s_m", a.model.gaps[0].damping_N_s_per_m}};
  }
  const double h = a.settings.dt_s / r.substeps_per_step;
  j["steps"] = {{"count", r.steps},
                {"substeps_per_step", r.substeps_per_step},
                {"internal_dt_s", h},
                {"split_at_events", r.substeps}};
  j["shortest_period_s"] = r.shortest_period_s;
  j["shortest_damping_time_s"] = r.shortest_damping_time_s;
  j["dt_over_shortest_period"] = a.settings.dt_s / r.shortest_period_s;
  j["substepping"] = r.substeps_per_step > 1
                         ? fmt::format("each step split into {} in the states that need it, to keep h <= T/20 and "
                                       "h <= m/c / 10 in every state",
                                       r.substeps_per_step)
                         : std::string("none needed");
  j["coarse"] = h > integrate::kMaxStepOverPeriod * r.shortest_period_s * (1 + 1e-9) ||
                h > integrate::kMaxStepOverDampingTime * r.shortest_damping_time_s * (1 + 1e-9);
  if (!r.x_max_m.empty() && frames) {
    detail::frames_summary(a, j);
  } else if (!r.x_max_m.empty()) {
    const auto p = run::response(a);
    const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
    json periods = {{"deck_on_pier", p.periods.deck_on_pier_s},
                    {"deck_on_pier_and_right_abutment", p.periods.deck_on_pier_and_right_abutment_s},
                    {"deck_on_pier_and_left_abutment", p.periods.deck_on_pier_and_left_abutment_s}};
    if (impacts) {
      periods["right_abutment_on_soil"] = opt(p.periods.right_abutment_on_soil_s);
      periods["right_abutment_on_soil_tension"] = opt(p.periods.right_abutment_on_soil_tension_s);
      periods["left_abutment_on_soil"] = opt(p.periods.left_abutment_on_soil_s);
      periods["left_abutment_on_soil_tension"] = opt(p.periods.left_abutment_on_soil_tension_s);
      periods["deck_with_right_abutment"] = opt(p.periods.deck_with_right_abutment_s);
      periods["deck_with_left_abutment"] = opt(p.periods.deck_with_left_abutment_s);
    }
    j["periods_s"] = periods;
    auto side = [&](const run::AbutmentResponse& s) { return detail::abutment_json(s, a.model.kind); };
    json peaks = {{"pier_spring_N", p.pier_spring_N}, {"pier_damper_N", p.pier_damper_N},
                  {"left_abutment", side(p.left)}, {"right_abutment", side(p.right)},
                  {"deck_max_velocity_m_s", std::max(std::abs(r.v_max_m_s[a.model.deck]), std::abs(r.v_min_m_s[a.model.deck]))}};
    if (p.pier_yield) {
      const run::PierYield& y = *p.pier_yield;
      j["pier"] = {{"yield_displacement_m", y.yield_displacement_m},
                   {"yielded", y.yielded},
                   {"ductility", y.ductility},
                   {"residual_displacement_m", y.residual_displacement_m},
                   {"plastic_work_J", y.plastic_work_J},
                   {"note", "ductility = peak |x_deck| / u_y; residual = where the pier's force is 0 at the end, "
                            "(1 - b) x_p; pier_spring_N is the backbone's force at the peak (F_y + b k_p (peak - u_y))"}};
    }
    if (impacts) {
      peaks["max_impact_impulse_N_s"] = opt(p.max_impact_impulse_N_s);
      peaks["max_closing_speed_m_s"] = opt(p.max_closing_speed_m_s);
    }
    peaks["note"] = "magnitudes over the run, inside steps too; a spring's and its damper's peaks come at "
                    "different times, so their sum bounds the total force from above";
    j["peaks"] = peaks;
  }
  return j;
}

void write_run_outputs(const run::Analysis& a, const fs::path& dir) {
  write_text(dir / "summary.json", summary_json(a).dump(2) + "\n");
  if (a.settings.record_history && !a.history_streamed) write_history(a, dir / "history.csv");
  if (!a.events_streamed) write_events(a, dir / "events.csv");
}

nlohmann::json calibration_json(const calibrate::Result& c, const calibrate::Settings& s) {
  using nlohmann::json;
  const auto& g = c.agreement;
  json scan = json::array();
  for (const auto& p : c.scan) scan.push_back({{"c_N_s_m", p.c_N_s_per_m}, {"deck_loss_J", p.deck_loss_J}});
  const bool frames = !c.model2.bridge.frames.empty();
  json out = json{
      {"equivalent_damping_N_s_m", c.c_eq_N_s_per_m},
      {"equivalent_damping_ratio",
       {{"deck_on_abutment", c.zeta_deck_on_abutment},
        {"deck_on_pier", c.zeta_deck_on_pier},
        {"deck_on_pier_and_abutment", c.zeta_deck_on_pier_and_abutment}}},
      {"damper", c.model3.model.damper == model::DamperVariant::kPlain ? "plain" : "compression-only"},
      {"restitution", {{"left", c.model2.bridge.left.restitution.value_or(0.0)},
                       {"right", c.model2.bridge.right.restitution.value_or(0.0)}}},
      {"target_deck_loss_J", c.target_deck_loss_J},
      {"achieved_deck_loss_J", c.achieved_deck_loss_J},
      {"deck_loss_error_rel", c.target_deck_loss_J > 0
                                  ? std::abs(c.achieved_deck_loss_J - c.target_deck_loss_J) / c.target_deck_loss_J
                                  : 0.0},
      {"roots", c.roots},
      {"reached", c.reached},
      {"iterations", c.model3_runs},
      {"certainty", c.reached ? json{{"slope_dL3_dc_J_per_N_s_m", c.certainty.slope_J_per_N_s_m},
                                     {"smooth_at_root", c.certainty.smooth},
                                     {"c_eq_change_rel_per_percent_target", c.certainty.c_change_per_percent_target}}
                              : json{{"why", "not reached: no root to be sure of"}}},
      {"step_check", c.step_check.done
                         ? json{{"dt_s", c.step_check.dt_s},
                                {"equivalent_damping_N_s_m", c.step_check.c_eq_N_s_per_m},
                                {"reached", c.step_check.reached},
                                {"change_rel", c.step_check.change_rel},
                                {"converged", c.step_check.converged},
                                {"tolerance_rel", calibrate::kStepCheckTolerance}}
                         : json{{"done", false},
                                {"why", c.model2.bridge.analysis.integrator == model::IntegratorKind::kExact
                                            ? "the exact integrator: c_eq does not depend on dt"
                                            : "not asked for"}}},
      {"search", {{"basis", frames ? "zeta = c / (2 sqrt(k_R m)), m the frame on the right abutment: one ratio shared by "
                                     "every gap, each gap's c = zeta 2 sqrt(k m) of its own (an abutment: its k and the "
                                     "frame on it; a hinge: its pounding stiffness and m1 m2 / (m1 + m2))"
                                   : "zeta = c / (2 sqrt(k_R m_d))"},
                  {"zeta_min", s.zeta_min},
                  {"zeta_max", s.zeta_max},
                  {"c_min_N_s_m", c.c_min_N_s_per_m},
                  {"c_max_N_s_m", c.c_max_N_s_per_m},
                  {"scan_points", s.scan_points},
                  {"scan", scan}}},
      {"agreement", {{"peak_ratio", g.peak_ratio},
                     {"rms_error_rel", g.rms_error_rel},
                     {"correlation", g.correlation},
                     {"energy_rms_error_rel", g.energy_rms_error_rel},
                     {"energy_correlation", g.energy_correlation}}},
  };
  if (frames) {
    // One ratio for every gap (the basis above): each gap's own damper.
    json gaps = json::array();
    const auto& m = c.model3.model;
    for (const auto& gap : m.gaps)
      if (!gap.cable && gap.label >= 0)
        gaps.push_back({{"element", m.labels[static_cast<std::size_t>(gap.label)]}, {"c_N_s_m", gap.damping_N_s_per_m}});
    out["shared_ratio"] = c.zeta_deck_on_abutment;
    out["gaps"] = gaps;
    out["equivalent_damping_N_s_m_is"] = "the right abutment's";
    out["agreement_of"] = "the first frame (the model's deck)";
    out["target_is"] = "every frame's kinetic energy lost in the impacts (abutments and hinges), against every damper's";
  }
  return out;
}

void write_calibration_outputs(const calibrate::Result& c, const calibrate::Settings& s, const fs::path& dir) {
  write_text(dir / "calibration.json", calibration_json(c, s).dump(2) + "\n");
  fs::create_directory(dir / "model2");
  write_run_outputs(c.model2, dir / "model2");
  fs::create_directory(dir / "model3");
  write_run_outputs(c.model3, dir / "model3");
}

}  // namespace bridgepound::io
