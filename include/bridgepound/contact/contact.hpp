#pragma once
/// Contact elements for model 2: the deck-abutment collision as a force law over a finite
/// contact instead of Newton's instantaneous law. Formulas, their sources and the choices
/// made are in docs/theory.md, section 14.
///
/// Notation: for a pair (a, b) with gap g, penetration delta = (x_a - x_b) - g (> 0 in
/// contact), approach speed delta' = x_a' - x_b'; the force F >= 0 pushes a back and b
/// forward. m_eff = m_a m_b / (m_a + m_b); e is the pair's coefficient of restitution.
///
///   linear        F = k delta
///   kelvin-voigt  F = max(0, k delta + c delta'),  c = 2 xi sqrt(k m_eff),
///                 xi = -ln e / sqrt(pi^2 + ln^2 e)                (Anagnostopoulos 1988)
///   hertz         F = k_h delta^1.5
///   hertzdamp     F = max(0, k_h delta^1.5 (1 + xi_bar delta'/v0)), v0 = delta' at the
///                 start of the contact; xi_bar = 8 (1 - e) / (5 e)  (Ye, Li and Zhu 2009,
///                 correcting Muthukumar and DesRoches 2006)
///   hertzdamp-md2006  the same with Muthukumar and DesRoches' own xi_bar = 3 (1 - e^2) / 4
///                 (Lankarani and Nikravesh 1990)
///   jankowski     F = k_h delta^1.5 + c(delta) delta' while delta' > 0 (approach),
///                 F = k_h delta^1.5 while delta' <= 0 (restitution),
///                 c = 2 xi sqrt(k_h sqrt(delta) m_eff),
///                 xi = (9 sqrt5 / 2) (1 - e^2) / (e (e (9 pi - 16) + 16))  (Jankowski 2005, 2006)
/// k in N/m (linear, kelvin-voigt), k_h in N/m^1.5 (the Hertz laws).

#include <string>
#include <vector>

#include "bridgepound/model/bridge_spec.hpp"
#include "bridgepound/model/model.hpp"

namespace bridgepound::contact {

enum class ContactLaw {
  kClassical,        ///< Newton's law, the existing model-2 engine (integrate::simulate)
  kLinear,           ///< linear spring, elastic
  kKelvinVoigt,      ///< linear spring and dashpot, Anagnostopoulos 1988
  kHertz,            ///< Hertz, elastic, exponent 3/2
  kHertzdamp,        ///< Hunt-Crossley type, Muthukumar-DesRoches 2006 with Ye-Li-Zhu 2009's xi_bar
  kHertzdampMd2006,  ///< the same with the original (Lankarani-Nikravesh) xi_bar, for comparison
  kJankowski,        ///< nonlinear viscoelastic, Jankowski 2005
};

/// Every law, in the order tables and figures use.
inline constexpr ContactLaw kAllContactLaws[] = {
    ContactLaw::kClassical, ContactLaw::kLinear,          ContactLaw::kKelvinVoigt, ContactLaw::kHertz,
    ContactLaw::kHertzdamp, ContactLaw::kHertzdampMd2006, ContactLaw::kJankowski};

/// "classical", "linear", "kelvin-voigt", "hertz", "hertzdamp", "hertzdamp-md2006", "jankowski".
const char* contact_law_name(ContactLaw law);
/// The inverse of contact_law_name; throws InputError (key "--contact") otherwise.
ContactLaw parse_contact_law(const std::string& text);
/// True for the laws with exponent 3/2, whose stiffness is abutments.hertz_stiffness (N/m^1.5).
bool is_hertzian(ContactLaw law);
/// The bridge-file key that holds the law's stiffness: "impact_stiffness" or "hertz_stiffness".
const char* stiffness_key(ContactLaw law);
/// The unit of that stiffness: "N/m" or "N/m^1.5".
const char* stiffness_unit(ContactLaw law);

/// Anagnostopoulos (1988): xi = -ln e / sqrt(pi^2 + ln^2 e); 1 at e <= 0, 0 at e >= 1.
double kelvin_voigt_damping_ratio(double e);
/// Ye, Li and Zhu (2009): xi_bar = 8 (1 - e) / (5 e). e > 0.
double hertzdamp_ye_coefficient(double e);
/// Muthukumar and DesRoches (2006), after Lankarani and Nikravesh (1990): 3 (1 - e^2) / 4.
double hertzdamp_md2006_coefficient(double e);
/// Jankowski (2006): xi = (9 sqrt5 / 2) (1 - e^2) / (e (e (9 pi - 16) + 16)). e > 0.
double jankowski_damping_ratio(double e);

/// Which smooth branch of its law a contact element is on. Each branch is smooth in the
/// state; the integrator locates every switch between them.
enum class Phase {
  kOpen,         ///< delta <= 0: no force
  kLoaded,       ///< in contact, the law's force formula (for jankowski: the approach, delta' > 0)
  kClipped,      ///< kelvin-voigt / hertzdamp in contact with the formula tensile: F = 0
  kRestitution,  ///< jankowski in contact with delta' <= 0: the elastic part only
};

/// One impact pair as a contact element: everything the force needs, derived once.
struct ContactElement {
  ContactLaw law = ContactLaw::kLinear;
  int a = 0;                          ///< dof pushed back
  int b = 1;                          ///< dof pushed forward
  double gap_m = 0.0;
  model::Side side = model::Side::kRight;
  double restitution = 1.0;           ///< the e the law was given
  double stiffness = 0.0;             ///< k in N/m, or k_h in N/m^1.5 for the Hertz laws
  double exponent = 1.0;              ///< 1 or 1.5
  double effective_mass_kg = 0.0;     ///< m_a m_b / (m_a + m_b)
  double damping_ratio = 0.0;         ///< xi of kelvin-voigt and jankowski
  double damping_N_s_per_m = 0.0;     ///< c of kelvin-voigt
  double xi_bar = 0.0;                ///< hertzdamp's xi_bar
  /// kelvin-voigt only, for tests and the reference row of the restitution table: the force
  /// k delta + c delta' is not clipped (it pulls at the end of the contact).
  bool tension_allowed = false;

  /// True where the law has a clipped branch (kelvin-voigt and hertzdamp with damping).
  bool can_clip() const;
};

/// Builds the element of `pair` of `model` for `law` (not kClassical) with stiffness k
/// (N/m) or k_h (N/m^1.5). Throws InputError (key "abutments.SIDE.restitution") where the
/// law's damping formula has no value for the pair's e (hertzdamp and jankowski at e = 0),
/// InputError (key abutments.impact_stiffness or hertz_stiffness) for a stiffness that is not
/// finite and > 0, and std::logic_error for the classical law (which has no element).
ContactElement make_element(ContactLaw law, const model::ImpactPair& pair, const model::Model& model,
                            double stiffness);

/// The force on a pair in a phase: `total` acts on the masses, `elastic` is the part with a
/// potential; (total - elastic) delta' is the power the element dissipates.
struct Force {
  double total_N = 0.0;
  double elastic_N = 0.0;
};

/// The force of `el` at penetration `delta_m` and approach speed `delta_dot_m_s` in `phase`;
/// `v0_m_s` is hertzdamp's speed at the start of the contact (> 0). Defined for delta_m
/// slightly below 0 too (odd extension: delta |delta|^0.5), so that a Runge-Kutta stage just
/// past the end of a contact sees a smooth force; the integrator ends the contact at delta = 0.
Force contact_force(const ContactElement& el, Phase phase, double delta_m, double delta_dot_m_s, double v0_m_s);

/// The elastic potential k delta^(n+1) / (n + 1) of the element at delta_m >= 0 (0 below).
double contact_potential_J(const ContactElement& el, double delta_m);

/// Model 2 with a contact element on each of its impact pairs.
struct ContactModel {
  model::Model model;                    ///< the classical model 2 (masses, springs, pairs)
  ContactLaw law = ContactLaw::kLinear;
  std::vector<ContactElement> elements;  ///< one per model.impacts, same order
};

/// Model 2 of `bridge` with `law` (not kClassical) on both pairs, the stiffness taken from
/// each side's abutments.impact_stiffness or abutments.hertz_stiffness. Throws InputError
/// naming the key when the stiffness is missing or e has no damping value for the law.
ContactModel build_contact_model(const model::BridgeSpec& bridge, ContactLaw law);

/// Any model with impact pairs and no gap springs, `law` on every pair with `stiffness`.
ContactModel contact_model(const model::Model& model, ContactLaw law, double stiffness);

}  // namespace bridgepound::contact
