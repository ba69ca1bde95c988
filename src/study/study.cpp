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
#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/error.hpp"
#include "bridgepound/core/input_file.hpp"
#include "bridgepound/core/interrupt.hpp"
#include "bridgepound/core/limits.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/motion/spectrum.hpp"
#include "bridgepound/run/response.hpp"
#include "bridgepound/run/run.hpp"
#include "bridgepound/units/units.hpp"
#include "../core/parallel.hpp"
#include "../io/toml_input.hpp"
#include "csv_text.hpp"
#include "toml_text.hpp"

namespace bridgepound::study {

namespace fs = std::filesystem;

namespace {

struct Prepared {
  model::BridgeSpec bridge;
  contact::ContactLaw contact = contact::ContactLaw::kClassical;  ///< model 2's law (classical otherwise)
  const motion::GroundMotion* record = nullptr;  ///< as read
  const motion::GroundMotion* motion = nullptr;  ///< scaled and cut as the case asks
  integrate::SolverSettings settings;            ///< with the motion sampled on its step grid
  double intensity_m_s2 = 0.0;                   ///< [intensity]: the record's own, as cut, before scaling
};

/// 64-bit FNV-1a, continued over more bytes.
std::uint64_t fnv(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

}  // namespace

struct PreparedStudy::Impl {
  StudySpec spec;
  std::string bridge_text;
  std::vector<Case> all;
  std::vector<Prepared> prepared;
  std::map<std::string, motion::GroundMotion> records;
  std::map<std::tuple<const motion::GroundMotion*, double, double, double>, motion::GroundMotion> motions;
  std::map<std::pair<const motion::GroundMotion*, double>, std::vector<double>> grids;
  /// [intensity]: each record's own measure, by (record, duration, pad, period).
  std::map<std::tuple<const motion::GroundMotion*, double, double, double>, double> measures;
  /// [intensity]: each record's smallest and largest factor, for the warning on factors far from 1.
  struct Factors {
    double low = 0.0, high = 0.0;
    std::string cut;  ///< where the study cuts the record before its peak
  };
  std::map<std::string, Factors> factors;
  std::vector<std::string> warnings;
  std::uint64_t digest = 1469598103934665603ull;
  int jobs = 1;
  /// The steps of the constructor, in order: every case's bridge (built and so checked,
  /// in parallel), its record and motion, its step grid, its limits and the digest.
  void build_bridges(int jobs_asked);
  void read_motions();
  /// The case's motion scale: its suite file's factor times the bridge's motion.scale, or
  /// with [intensity] the target over the record's own measure.
  void scale_to_intensity(const Case& c, Prepared& pc);
  void sample_grids();
  void check_runs_and_digest();
};

PreparedStudy::PreparedStudy(const StudySpec& s, int jobs_asked) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.spec = s;
  try {
    m.bridge_text = core::read_input_file(s.bridge_file, limits::kBridgeFileBytes, "bridge", "the study's bridge file");
  } catch (const InputError& e) {  // named by the study file's key
    throw InputError({s.file, 0, "bridge", s.bridge_file, e.info().expected});
  }
  m.build_bridges(jobs_asked);
  m.read_motions();
  m.sample_grids();
  m.check_runs_and_digest();
}

void PreparedStudy::Impl::build_bridges(int jobs_asked) {
  Impl& m = *this;
  const StudySpec& s = spec;
  const std::string& bridge_text = m.bridge_text;
  const fs::path bdir = fs::path(s.bridge_file).parent_path();
  const std::string base_dir = bdir.empty() ? "." : bdir.string();

  // Every case's bridge is built (and so checked) before anything runs: in parallel, each
  // case its own bridge, the first failing case (in case order) reported. Each thread
  // applies the case's overrides to its own copy of the parsed bridge file, on which the
  // overrides every case shares ([set], the duration, a single motion) are applied once.
  m.all = cases(s);
  const std::vector<Case>& all = m.all;
  std::vector<Prepared>& prepared = m.prepared;
  prepared.resize(all.size());
  const int jobs = core::thread_count(jobs_asked, all.size());
  m.jobs = jobs;
  auto motion_override = [&](std::size_t mi) {
    return io::Override{"motion.source=" + as_toml(toml::value<std::string>(s.motions[mi])),
                        s.file + ": motions = " + s.motions[mi]};
  };
  std::vector<io::Override> shared;
  for (const auto& [k, v] : s.set) shared.push_back({k + "=" + v, s.file + ": [set] " + k + " = " + v});
  if (s.motions.size() == 1) shared.push_back(motion_override(0));
  if (s.duration_s > 0.0) shared.push_back({"motion.duration=" + number_text(s.duration_s), s.file + ": duration"});
  std::vector<std::unique_ptr<io::BridgeCases>> parsed;  // one per thread
  for (int t = 0; t < jobs; ++t)
    parsed.push_back(std::make_unique<io::BridgeCases>(bridge_text, s.bridge_file, base_dir, shared));
  core::for_each_index(all.size(), jobs, [&](std::size_t i, int t) {
    const Case& c = all[i];
    std::vector<io::Override> o;
    if (s.motions.size() > 1) o.push_back(motion_override(c.motion));
    std::string law = s.contact;
    for (std::size_t p = 0; p < s.vary.size(); ++p) {
      const std::string& v = s.vary[p].values[c.values[p]];
      if (s.vary[p].key == "contact") law = unquoted(v);  // not a bridge key
      else o.push_back({s.vary[p].key + "=" + v, s.file + ": [vary] " + s.vary[p].key + " = " + v});
    }
    Prepared& pc = prepared[c.index];
    pc.bridge = parsed[t]->instantiate(o);
    model::refuse_frames(pc.bridge, "a study (sweep, paper)");
    if (c.model == model::ModelKind::kClassicalImpact && !law.empty()) {
      pc.contact = contact::parse_contact_law(law);
      // The law's elements need their stiffness: checked here, before anything runs.
      if (pc.contact != contact::ContactLaw::kClassical) (void)contact::build_contact_model(pc.bridge, pc.contact);
    }
    // Checks what the model needs; a calibrated model 3 gets its damper from the calibration.
    const bool calibrated = s.calibrate && c.model == model::ModelKind::kEquivalentDamper;
    if (!calibrated) (void)model::build_model(pc.bridge, c.model);
  });
  // A contact law is model 2's: the study's other models run without it.
  const bool contact = (!s.contact.empty() && s.contact != "classical") ||
                       std::any_of(s.vary.begin(), s.vary.end(), [](const Parameter& p) { return p.key == "contact"; });
  if (contact && std::any_of(s.models.begin(), s.models.end(), [](model::ModelKind k) {
        return k != model::ModelKind::kClassicalImpact;
      }))
    m.warnings.push_back(s.file + ": contact is model 2's contact law: the study's other models run without it (their "
                         "rows show the value all the same)");
  // What the cases' bridges say has no effect, each once (most cases repeat their neighbours').
  {
    std::set<std::string> said;
    for (const auto& pc : prepared)
      for (const auto& w : pc.bridge.warnings)
        if (said.insert(w).second) m.warnings.push_back(w);
  }
}

void PreparedStudy::Impl::read_motions() {
  Impl& m = *this;
  // Each record is read once, and scaled and cut once for each (scale, duration) of it.
  auto& records = m.records;
  auto& motions = m.motions;
  const Prepared* previous = nullptr;  // most cases ask for the motion the case before them did
  for (const Case& c : all) {
    Prepared& pc = prepared[c.index];
    scale_to_intensity(c, pc);
    const auto& mr = pc.bridge.motion;
    if (previous) {
      const auto& pm = previous->bridge.motion;
      if (mr.source == pm.source && mr.format == pm.format && mr.units == pm.units && mr.dt_s == pm.dt_s &&
          pc.bridge.motion_scale == previous->bridge.motion_scale &&
          pc.bridge.motion_duration_s == previous->bridge.motion_duration_s &&
          pc.bridge.motion_pad_s == previous->bridge.motion_pad_s) {
        pc.record = previous->record, pc.motion = previous->motion;
        continue;
      }
    }
    previous = &pc;
    const std::string key = fmt::format("{}\n{}\n{}\n{}", mr.source, static_cast<int>(mr.format),
                                        static_cast<int>(mr.units), mr.dt_s);
    auto it = records.find(key);
    if (it == records.end()) it = records.emplace(key, run::read_record(pc.bridge)).first;
    pc.record = &it->second;
    const auto mkey =
        std::make_tuple(pc.record, pc.bridge.motion_scale, pc.bridge.motion_duration_s, pc.bridge.motion_pad_s);
    auto mt = motions.find(mkey);
    if (mt == motions.end()) {
      try {
        mt = motions.emplace(mkey, motion::prepare(*pc.record, pc.bridge.motion_scale, pc.bridge.motion_duration_s,
                                                 pc.bridge.motion_pad_s))
                 .first;
      } catch (const InputError& e) {
        throw run::with_origin(pc.bridge, e);
      }
    }
    pc.motion = &mt->second;
  }
  // A factor far from 1 makes a record stand for an intensity its shape and duration were
  // not recorded at (and a record cut short may hold little of its motion): said, not refused.
  for (const auto& [source, f] : factors)
    if (f.high > 10.0 || f.low < 0.1)
      warnings.push_back(fmt::format(
          "[intensity] scales {} by {:.3g}{}, beyond 0.1 to 10: the scaled record may not be like one recorded at "
          "that intensity{}",
          source, f.low, f.high > f.low ? fmt::format(" to {:.3g}", f.high) : std::string(), f.cut));
}

void PreparedStudy::Impl::scale_to_intensity(const Case& c, Prepared& pc) {
  const Intensity& in = spec.intensity;
  if (in.measure == IntensityMeasure::kNone) {
    pc.bridge.motion_scale *= spec.motion_scales.empty() ? 1.0 : spec.motion_scales[c.motion];
    return;
  }
  if (pc.bridge.motion_scale != 1.0) {
    const std::string w = fmt::format(
        "motion.scale = {} in {} has no effect in this study: [intensity] scales each record to its target",
        pc.bridge.motion_scale, spec.bridge_file);
    if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
  }
  const auto& mr = pc.bridge.motion;
  const std::string key = fmt::format("{}\n{}\n{}\n{}", mr.source, static_cast<int>(mr.format),
                                      static_cast<int>(mr.units), mr.dt_s);
  auto it = records.find(key);
  if (it == records.end()) it = records.emplace(key, run::read_record(pc.bridge)).first;
  double period = 0.0;
  if (in.measure == IntensityMeasure::kSa) {
    period = in.period_s > 0.0 ? in.period_s : run::periods(pc.bridge, c.model).deck_on_pier_s;
    if (!(period > 0.0))
      throw InputError({spec.file, in.line, "intensity.period", "T1",
                        "a period given in seconds: this case's deck has no pier stiffness, so no T1"});
  }
  const auto mkey = std::make_tuple(&it->second, pc.bridge.motion_duration_s, pc.bridge.motion_pad_s, period);
  auto mt = measures.find(mkey);
  if (mt == measures.end()) {
    double own = 0.0;
    try {
      const auto cut = motion::prepare(it->second, 1.0, pc.bridge.motion_duration_s, pc.bridge.motion_pad_s);
      own = in.measure == IntensityMeasure::kPga ? cut.pga_m_s2()
                                                 : motion::response_spectrum(cut, in.damping, {period})[0].psa_m_s2;
    } catch (const InputError& e) {
      throw run::with_origin(pc.bridge, e);
    }
    if (!(own > 0.0))
      throw InputError({spec.file, in.line, "intensity", it->second.source,
                        "a record with some motion: this one's measure is 0, so no factor scales it to the target"});
    mt = measures.emplace(mkey, own).first;
  }
  pc.intensity_m_s2 = mt->second;
  pc.bridge.motion_scale = in.values_m_s2[c.intensity] / mt->second;
  auto [ft, fresh] = factors.try_emplace(it->second.source, Factors{pc.bridge.motion_scale, pc.bridge.motion_scale, ""});
  ft->second.low = std::min(ft->second.low, pc.bridge.motion_scale);
  ft->second.high = std::max(ft->second.high, pc.bridge.motion_scale);
  const double d = pc.bridge.motion_duration_s;
  if (d > 0.0 && it->second.pga_time_s() > d)
    ft->second.cut = fmt::format(" (its PGA is at t = {:.3g} s, after the first {:.3g} s the study runs)",
                                 it->second.pga_time_s(), d);
  if (!(pc.bridge.motion_scale <= limits::kScale))
    throw InputError({spec.file, in.line, "intensity", it->second.source,
                      fmt::format("a target the record reaches with a factor of at most {:g}; it needs {:g}",
                                  limits::kScale, pc.bridge.motion_scale)});
}

void PreparedStudy::Impl::sample_grids() {
  Impl& m = *this;
  // ... and sampled once on each step grid its cases use, up to kSampledBudget values in
  // all (beyond it a case's engine samples the record itself as it goes).
  constexpr std::size_t kSampledBudget = std::size_t{8} << 20;  // 64 MB of doubles
  std::size_t sampled = 0;
  auto& grids = m.grids;
  for (const Case& c : all) {
    Prepared& pc = prepared[c.index];
    pc.settings = run::solver_settings(pc.bridge, *pc.motion);
    pc.settings.record_history = false;
    const auto gkey = std::make_pair(pc.motion, pc.settings.dt_s);
    auto gt = grids.find(gkey);
    if (gt == grids.end()) {
      const long steps = integrate::step_count(pc.motion->analysis_end_s(), pc.settings.dt_s);
      const auto values = static_cast<std::size_t>(steps) + 1;
      if (values > kSampledBudget - sampled) continue;
      gt = grids.emplace(gkey, integrate::sample_record(*pc.motion, pc.settings.dt_s)).first;
      sampled += gt->second.size();
    }
    pc.settings.sampled_ag = gt->second;
    pc.settings.sampled_dt_s = pc.settings.dt_s;
  }

}

void PreparedStudy::Impl::check_runs_and_digest() {
  Impl& m = *this;
  // Each case's run is within the limits (steps, history rows) before any runs; and what
  // the records hold goes into the digest (a --resume must run on the same values).
  for (const Case& c : all) {
    const Prepared& pc = prepared[c.index];
    try {
      integrate::check_run(*pc.motion, pc.settings);
    } catch (const InputError& e) {
      throw run::with_origin(pc.bridge, e);
    }
  }
  // (a suite file's factors too: they are the study's, not the records')
  m.digest = fnv(m.digest, spec.motion_scales.data(), spec.motion_scales.size() * sizeof(double));
  for (const auto& [key, r] : records) {
    m.digest = fnv(m.digest, key.data(), key.size());
    m.digest = fnv(m.digest, &r.dt_s, sizeof r.dt_s);
    m.digest = fnv(m.digest, r.accel_m_s2.data(), r.accel_m_s2.size() * sizeof(double));
  }
}

PreparedStudy::~PreparedStudy() = default;
PreparedStudy::PreparedStudy(PreparedStudy&&) noexcept = default;
const StudySpec& PreparedStudy::spec() const { return impl_->spec; }
std::size_t PreparedStudy::size() const { return impl_->all.size(); }
const std::vector<std::string>& PreparedStudy::warnings() const { return impl_->warnings; }
const std::string& PreparedStudy::bridge_text() const { return impl_->bridge_text; }
std::string PreparedStudy::records_digest() const { return fmt::format("{:016x}", impl_->digest); }

std::vector<std::string> output_columns(bool calibrate) {
  std::vector<std::string> out = {"peak_abs_displacement_m", "max_displacement_m", "min_displacement_m",
                                  "peak_time_s", "closures_left", "closures_right", "impacts_left",
                                  "impacts_right", "input_J", "impact_dissipated_J", "deck_impact_loss_J",
                                  "equivalent_damper_J", "damping_J", "balance_error_rel"};
  if (calibrate)
    for (const char* c : {"c_eq_N_s_m", "zeta_deck_on_abutment", "zeta_deck_on_pier", "zeta_deck_on_pier_and_abutment",
                          "calibration_reached", "target_deck_loss_J", "agreement_peak_ratio",
                          "agreement_rms_error_rel", "agreement_correlation"})
      out.push_back(c);
  return out;
}

std::string run_study(const StudySpec& s, const Options& options) {
  PreparedStudy p(s, options.jobs);
  return run_study(p, options);
}

std::string run_study(PreparedStudy& p, const Options& options) {
  const StudySpec& s = p.impl_->spec;
  const std::vector<Case>& all = p.impl_->all;
  std::vector<Prepared>& prepared = p.impl_->prepared;
  const int jobs = p.impl_->jobs;
  const bool intensity = s.intensity.measure != IntensityMeasure::kNone;
  const bool suite_scales =
      std::any_of(s.motion_scales.begin(), s.motion_scales.end(), [](double f) { return f != 1.0; });
  // Run in parallel; each case writes only its own row.
  std::vector<std::string> rows(all.size());
  std::vector<std::exception_ptr> errors(all.size());
  std::atomic<std::size_t> next{0}, done{0};
  auto take = [&](std::size_t& i) {
    if (core::stop_requested()) return false;  // (a stop: no new case; run_study throws below)
    if (options.next_case) return options.next_case(i) && i < all.size();
    i = next++;
    return i < all.size();
  };
  auto worker = [&] {
    for (std::size_t i = 0; take(i);) {
      if (options.done) {
        const auto it = options.done->find(i);
        if (it != options.done->end()) {
          rows[i] = it->second;
          const std::size_t d = ++done;
          if (options.progress) options.progress(d, all.size());
          continue;
        }
      }
      try {
        const Case& c = all[i];
        const Prepared& pc = prepared[i];
        integrate::RunResult r;
        std::string calib;
        if (s.calibrate && c.model == model::ModelKind::kEquivalentDamper) {
          auto cal = calibrate::calibrate(pc.bridge, *pc.record);
          calib = fmt::format(",{},{},{},{},{},{},{},{},{}", cal.c_eq_N_s_per_m, cal.zeta_deck_on_abutment,
                              cal.zeta_deck_on_pier, cal.zeta_deck_on_pier_and_abutment, cal.reached,
                              cal.target_deck_loss_J, cal.agreement.peak_ratio, cal.agreement.rms_error_rel,
                              cal.agreement.correlation);
          r = std::move(cal.model3.result);
        } else {
          // run::analyze's analysis without its copies of the bridge and the record.
          try {
            if (pc.contact != contact::ContactLaw::kClassical)
              r = contact::analyze_contact(pc.bridge, pc.contact, *pc.record, false).base.result;
            else
              r = integrate::simulate(model::build_model(pc.bridge, c.model), *pc.motion, pc.settings);
          } catch (const InputError& e) {
            throw run::with_origin(pc.bridge, e);
          }
          if (s.calibrate) calib = ",,,,,,,,,";
        }
        const auto& e = r.energy;
        std::string row = fmt::format("{},{},{}", i, csv_field(pc.record->source), model::model_name(c.model));
        if (intensity)
          row += fmt::format(",{},{}", s.intensity.values_m_s2[c.intensity] / units::kStandardGravity_m_s2,
                             pc.bridge.motion_scale);
        else if (suite_scales)
          row += fmt::format(",{}", pc.bridge.motion_scale);
        for (std::size_t p = 0; p < s.vary.size(); ++p)
          row += "," + csv_field(unquoted(s.vary[p].values[c.values[p]]));  // a string value: its text
        row += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.deck_peak_abs_x_m, r.deck_max_x_m,
                           r.deck_min_x_m, r.deck_peak_time_s, r.closures_left, r.closures_right, r.impacts_left,
                           r.impacts_right, e.input_J, e.impact_dissipated_J, e.deck_impact_loss_J,
                           e.equivalent_damper_J, e.damping_J, r.balance_error_rel);
        rows[i] = row + calib + "\n";
        prepared[i].bridge = {};  // done with: freed here, in parallel, not all at the end
        if (options.on_row) options.on_row(i, rows[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
      const std::size_t d = ++done;
      if (options.progress) options.progress(d, all.size());
    }
  };
  core::on_threads(jobs, [&](int) { worker(); });
  core::check_stop();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);  // the first failing case, whatever the number of jobs

  std::string csv = "case,motion,model";
  if (intensity) csv += s.intensity.measure == IntensityMeasure::kPga ? ",pga_g,scale" : ",sa_g,scale";
  else if (suite_scales) csv += ",scale";
  for (const auto& p : s.vary) csv += "," + csv_field(p.key);
  for (const auto& c : output_columns(s.calibrate)) csv += "," + c;
  csv += "\n";
  for (const auto& r : rows) csv += r;
  return csv;
}

}  // namespace bridgepound::study
