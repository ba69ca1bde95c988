#include "bridgepound/contact/contact.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "bridgepound/core/error.hpp"

namespace bridgepound::contact {

const char* contact_law_name(ContactLaw law) {
  switch (law) {
    case ContactLaw::kClassical: return "classical";
    case ContactLaw::kLinear: return "linear";
    case ContactLaw::kKelvinVoigt: return "kelvin-voigt";
    case ContactLaw::kHertz: return "hertz";
    case ContactLaw::kHertzdamp: return "hertzdamp";
    case ContactLaw::kHertzdampMd2006: return "hertzdamp-md2006";
    case ContactLaw::kJankowski: return "jankowski";
  }
  return "?";
}

ContactLaw parse_contact_law(const std::string& text) {
  for (ContactLaw law : kAllContactLaws)
    if (text == contact_law_name(law)) return law;
  throw InputError({"command line", 0, "--contact", text,
                    "expected classical, linear, kelvin-voigt, hertz, hertzdamp, hertzdamp-md2006 or jankowski"});
}

bool is_hertzian(ContactLaw law) {
  return law == ContactLaw::kHertz || law == ContactLaw::kHertzdamp || law == ContactLaw::kHertzdampMd2006 ||
         law == ContactLaw::kJankowski;
}

const char* stiffness_key(ContactLaw law) { return is_hertzian(law) ? "hertz_stiffness" : "impact_stiffness"; }
const char* stiffness_unit(ContactLaw law) { return is_hertzian(law) ? "N/m^1.5" : "N/m"; }

double kelvin_voigt_damping_ratio(double e) {
  if (!(e > 0.0)) return 1.0;  // the limit of the formula: critical damping
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double hertzdamp_ye_coefficient(double e) { return 8.0 * (1.0 - e) / (5.0 * e); }

double hertzdamp_md2006_coefficient(double e) { return 0.75 * (1.0 - e * e); }

double jankowski_damping_ratio(double e) {
  const double pi = std::numbers::pi;
  return 9.0 * std::sqrt(5.0) / 2.0 * (1.0 - e * e) / (e * (e * (9.0 * pi - 16.0) + 16.0));
}

bool ContactElement::can_clip() const {
  if (law == ContactLaw::kKelvinVoigt) return !tension_allowed && damping_N_s_per_m > 0.0;
  if (law == ContactLaw::kHertzdamp || law == ContactLaw::kHertzdampMd2006) return xi_bar > 0.0;
  return false;
}

ContactElement make_element(ContactLaw law, const model::ImpactPair& pair, const model::Model& model,
                            double stiffness) {
  if (law == ContactLaw::kClassical) throw std::logic_error("make_element: the classical law has no element");
  if (!(stiffness > 0.0) || !std::isfinite(stiffness))
    throw InputError({"", 0, std::string("abutments.") + stiffness_key(law), fmt::format("{} {}", stiffness, stiffness_unit(law)),
                      "a contact stiffness that is finite and > 0"});
  ContactElement el;
  el.law = law;
  el.a = pair.a;
  el.b = pair.b;
  el.gap_m = pair.gap_m;
  el.side = pair.side;
  el.restitution = pair.restitution;
  el.stiffness = stiffness;
  el.exponent = is_hertzian(law) ? 1.5 : 1.0;
  const double ma = model.masses.at(static_cast<std::size_t>(pair.a)).mass_kg;
  const double mb = model.masses.at(static_cast<std::size_t>(pair.b)).mass_kg;
  el.effective_mass_kg = ma * mb / (ma + mb);
  const double e = pair.restitution;
  const bool needs_positive_e = law == ContactLaw::kHertzdamp || law == ContactLaw::kJankowski;
  if (needs_positive_e && !(e > 0.0))
    throw InputError({"", 0, std::string("abutments.") + model::side_name(pair.side) + ".restitution",
                      fmt::format("{}", e),
                      std::string("e > 0 for the ") + contact_law_name(law) +
                          " contact law (its damping formula is infinite at e = 0)"});
  switch (law) {
    case ContactLaw::kKelvinVoigt:
      el.damping_ratio = kelvin_voigt_damping_ratio(e);
      el.damping_N_s_per_m = 2.0 * el.damping_ratio * std::sqrt(stiffness * el.effective_mass_kg);
      break;
    case ContactLaw::kHertzdamp: el.xi_bar = hertzdamp_ye_coefficient(e); break;
    case ContactLaw::kHertzdampMd2006: el.xi_bar = hertzdamp_md2006_coefficient(e); break;
    case ContactLaw::kJankowski: el.damping_ratio = jankowski_damping_ratio(e); break;
    default: break;
  }
  return el;
}

namespace {

/// delta |delta|^0.5: delta^1.5 for delta >= 0, its odd extension below.
double pow15(double d) { return d * std::sqrt(std::abs(d)); }

}  // namespace

Force contact_force(const ContactElement& el, Phase phase, double d, double dd, double v0) {
  if (phase == Phase::kOpen) return {};
  const double k = el.stiffness;
  switch (el.law) {
    case ContactLaw::kLinear: return {k * d, k * d};
    case ContactLaw::kHertz: {
      const double f = k * pow15(d);
      return {f, f};
    }
    case ContactLaw::kKelvinVoigt: {
      const double fe = k * d;
      if (phase == Phase::kClipped) return {0.0, fe};
      return {fe + el.damping_N_s_per_m * dd, fe};
    }
    case ContactLaw::kHertzdamp:
    case ContactLaw::kHertzdampMd2006: {
      const double fe = k * pow15(d);
      if (phase == Phase::kClipped) return {0.0, fe};
      return {fe * (1.0 + el.xi_bar * dd / v0), fe};
    }
    case ContactLaw::kJankowski: {
      const double fe = k * pow15(d);
      if (phase == Phase::kRestitution) return {fe, fe};
      const double c = 2.0 * el.damping_ratio * std::sqrt(k * std::sqrt(std::max(d, 0.0)) * el.effective_mass_kg);
      return {fe + c * dd, fe};
    }
    case ContactLaw::kClassical: break;
  }
  return {};
}

double contact_potential_J(const ContactElement& el, double d) {
  if (d <= 0.0) return 0.0;
  if (el.exponent == 1.0) return 0.5 * el.stiffness * d * d;
  return el.stiffness * pow15(d) * d / 2.5;
}

ContactModel contact_model(const model::Model& base, ContactLaw law, double stiffness) {
  if (!base.gaps.empty())
    throw InputError({"", 0, "--model", "gap springs", "model 2 (contact laws replace its impact pairs; models 1 and 3 "
                                                      "have gap springs)"});
  ContactModel c;
  c.model = base;
  c.law = law;
  for (const auto& p : base.impacts) c.elements.push_back(make_element(law, p, base, stiffness));
  return c;
}

ContactModel build_contact_model(const model::BridgeSpec& bridge, ContactLaw law) {
  if (law == ContactLaw::kClassical)
    throw std::logic_error("build_contact_model: the classical law runs the model-2 engine");
  model::refuse_frames(bridge, "--contact");
  if (bridge.pier_yield_force_N) {
    // (the adaptive integrator has no events to locate a yield or an unloading at)
    const char* key = bridge.origins.count("pier.yield_force") ? "pier.yield_force" : "pier.yield_displacement";
    throw InputError({"", 0, key, fmt::format("{} N", *bridge.pier_yield_force_N),
                      fmt::format("a linear pier with --contact {}: a yielding pier runs with the classical law "
                                  "(models 1, 2 and 3) only",
                                  contact_law_name(law))});
  }
  for (const auto* a : {&bridge.left, &bridge.right})
    if (a->backfill != model::BackfillLaw::kLinear)
      throw InputError({"", 0, a == &bridge.left ? "abutments.left.backfill" : "abutments.right.backfill",
                        model::backfill_law_name(a->backfill),
                        fmt::format("a linear backfill with --contact {}: a yielding fill runs with the classical "
                                    "law (models 1, 2 and 3) only",
                                    contact_law_name(law))});
  ContactModel c;
  c.model = model::build_model(bridge, model::ModelKind::kClassicalImpact);
  c.law = law;
  for (const auto& p : c.model.impacts) {
    const model::AbutmentSpec& side = p.side == model::Side::kLeft ? bridge.left : bridge.right;
    const auto& k = is_hertzian(law) ? side.hertz_stiffness_N_per_m1_5 : side.impact_stiffness_N_per_m;
    const std::string s = model::side_name(p.side);
    if (!k)
      throw InputError({bridge.file, 0, "abutments." + s + "." + stiffness_key(law), "",
                        std::string("missing: the ") + contact_law_name(law) + " contact law needs the " +
                            (is_hertzian(law) ? "Hertz stiffness k_h (N/m^1.5)" : "impact stiffness k (N/m)") +
                            ": give abutments." + stiffness_key(law) + " or abutments." + s + "." +
                            stiffness_key(law)});
    try {
      c.elements.push_back(make_element(law, p, c.model, *k));
    } catch (const InputError& e) {
      InputErrorInfo info = e.info();
      info.file = bridge.file;
      const auto it = bridge.origins.find(info.key);
      if (it != bridge.origins.end()) info.file = it->second.file, info.line = it->second.line;
      throw InputError(info);
    }
  }
  return c;
}

}  // namespace bridgepound::contact
