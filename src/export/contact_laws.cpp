// Model 2 with a contact law exported (Options::contact): Kelvin-Voigt as ViscoelasticGap
// (the same spring and dashpot, from abutments.impact_stiffness), Hertzdamp as OpenSees'
// ImpactMaterial, the bilinear approximation of Muthukumar 2003 (literature.md 1.7) at the
// penetration bridgepound's own Hertzdamp analysis of the bridge reaches (or --penetration).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bridgepound/contact/analysis.hpp"
#include "bridgepound/contact/contact.hpp"
#include "bridgepound/core/error.hpp"
#include "plan.hpp"

namespace bridgepound::opensees::detail {

ContactExport contact_export(const model::BridgeSpec& b, const motion::GroundMotion& record, const Options& o) {
  ContactExport out;
  if (o.contact_stiffness_N_per_m > 0.0)
    throw InputError({"command line", 0, "--contact-stiffness", num(o.contact_stiffness_N_per_m),
                      "no --contact-stiffness with --contact: the law takes its stiffness from the bridge "
                      "(abutments.impact_stiffness, abutments.hertz_stiffness)"});
  const auto cm = contact::build_contact_model(b, o.contact);
  const contact::ContactElement* side[2] = {nullptr, nullptr};  // left, right
  for (const auto& e : cm.elements) side[e.side == model::Side::kLeft ? 0 : 1] = &e;
  if (!side[0] || !side[1]) throw std::logic_error("contact_export: model 2 without two contact elements");
  const char* name[2] = {"left", "right"};
  auto& h = out.notes;
  if (o.contact == contact::ContactLaw::kKelvinVoigt) {
    if (side[0]->stiffness != side[1]->stiffness)
      throw InputError({b.file, 0, "abutments.impact_stiffness", fmt::format("{} and {}", side[0]->stiffness, side[1]->stiffness),
                        "one impact stiffness for both sides to export Kelvin-Voigt (this export's contact takes one)"});
    out.kc = side[0]->stiffness;
    out.cl = side[0]->damping_N_s_per_m, out.cr = side[1]->damping_N_s_per_m;
    add(h, "- The contact is bridgepound's `--contact kelvin-voigt` (Anagnostopoulos 1988): ViscoelasticGap with its");
    add(h, "  stiffness k = abutments.impact_stiffness = {} N/m and dashpot c = 2 xi sqrt(k m1 m2 / (m1 + m2)),", num(out.kc));
    add(h, "  xi = -ln e / sqrt(pi^2 + ln^2 e): the same element. bridgepound clips its force at 0 at the end of a");
    add(h, "  contact (the dashpot does not pull); ViscoelasticGap pulls there until the gap opens.");
    return out;
  }
  if (o.contact != contact::ContactLaw::kHertzdamp)
    throw InputError({"command line", 0, "--contact", contact::contact_law_name(o.contact),
                      "a law OpenSees has a material for: classical (its stiff contact), kelvin-voigt (ViscoelasticGap) "
                      "or hertzdamp (ImpactMaterial)"});
  // The largest penetration each side reaches in bridgepound's own Hertzdamp analysis.
  double delta_m[2] = {o.penetration_m, o.penetration_m};
  if (!(o.penetration_m > 0.0)) {
    const auto a = contact::analyze_contact(b, contact::ContactLaw::kHertzdamp, record, false);
    delta_m[0] = delta_m[1] = 0.0;
    for (const auto& ep : a.episodes) {
      double& d = delta_m[ep.side == model::Side::kLeft ? 0 : 1];
      d = std::max(d, ep.max_penetration_m);
    }
    for (int i = 0; i < 2; ++i)
      if (!(delta_m[i] > 0.0)) delta_m[i] = std::max(delta_m[0], delta_m[1]);
    if (!(delta_m[0] > 0.0))
      throw InputError({"command line", 0, "--penetration", "",
                        "the largest penetration the ImpactMaterial is fitted at: the deck reaches no abutment "
                        "under this record, so give it (e.g. --penetration \"0.1 in\")"});
  }
  constexpr double kA = 0.1;  // delta_y = a delta_m (literature.md 1.7)
  add(h, "- The contact is bridgepound's `--contact hertzdamp` (k_h delta^1.5 (1 + xi_bar delta' / delta'_0)), here");
  add(h, "  as OpenSees' ImpactMaterial: the bilinear law of Muthukumar 2003 with the same k_h and e, fitted at");
  add(h, "  the largest penetration delta_m (literature.md 1.7): dE = k_h delta_m^2.5 (1 - e^2) / 2.5,");
  add(h, "  K_eff = k_h sqrt(delta_m), K1 = K_eff + dE / (a delta_m^2), K2 = K_eff - dE / ((1 - a) delta_m^2),");
  add(h, "  delta_y = a delta_m, a = {}. It loses dE per collision that reaches delta_m; a lighter collision", num(kA));
  add(h, "  loses less than the Hertzdamp one, a heavier one more: an approximation, not the same law.");
  for (int i = 0; i < 2; ++i) {
    const double kh = side[i]->stiffness, e = side[i]->restitution, d = delta_m[i];
    const double de = kh * std::pow(d, 2.5) * (1.0 - e * e) / 2.5, keff = kh * std::sqrt(d);
    const double k1 = keff + de / (kA * d * d), k2 = keff - de / ((1.0 - kA) * d * d);
    if (!(k2 > 0.0))
      throw InputError({b.file, 0, fmt::format("abutments.{}.restitution", name[i]), num(e),
                        "an e for which ImpactMaterial's K2 is > 0 (it is not at this e and penetration)"});
    Material mat{0, "ImpactMaterial", {k1, k2, -kA * d, -(i == 0 ? b.left.gap_m : b.right.gap_m)}, {}};
    add(mat.note, "{} contact: ImpactMaterial K1 = {} N/m, K2 = {} N/m, delta_y = -{} m, gap = -{} m", name[i],
        num(k1), num(k2), num(kA * d), num(i == 0 ? b.left.gap_m : b.right.gap_m));
    add(mat.note, "(k_h = {} N/m^1.5, e = {}, delta_m = {} m{})", num(kh), num(e), num(d),
        o.penetration_m > 0.0 ? ", --penetration" : ": bridgepound's Hertzdamp run of this bridge and record");
    out.materials.push_back(std::move(mat));
    out.kc = std::max(out.kc, k1);
  }
  return out;
}

}  // namespace bridgepound::opensees::detail
