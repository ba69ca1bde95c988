#pragma once
/// OpenSees export: a self-contained OpenSees script (Tcl, or Python for OpenSeesPy) of one
/// of the source study's models, with the record inline, the integrator, an analysis loop
/// that halves a step Newton cannot converge, and recorders for the deck (docs/opensees.md).
///
/// Every command's argument order and sign convention is taken from the OpenSees source:
/// - `element zeroLength`: the deformation of a material is u(jNode) - u(iNode) along the
///   element's x axis (SRC/element/zeroLength/ZeroLength.cpp, setTran1d and
///   computeCurrentStrain1d); each abutment element runs from its left end (iNode) to its
///   right end (jNode), so closing a gap shortens it: a negative deformation.
/// - `uniaxialMaterial ElasticPPGap tag E Fy gap`: with Fy < 0 and gap < 0 it acts in
///   compression only, with stress E (strain - gap) once strain < gap (EPPGapMaterial.cpp).
/// - `uniaxialMaterial ViscoelasticGap tag K C gap`: gap < 0; stress K (strain - gap) +
///   C strainRate while strain < gap, 0 otherwise (ViscoelasticGap.cpp; OpenSees 3.5.0+).
/// - `uniaxialMaterial Viscous tag C alpha`: stress C |rate|^alpha sign(rate).
/// - `uniaxialMaterial Elastic tag E eta Eneg`: E for strain >= 0, Eneg below.
/// - `integrator WilsonTheta theta`, `Newmark gamma beta`, `HHT alpha` (alpha in OpenSees'
///   shifted convention, 1 + bridgepound's alpha).

#include <optional>
#include <string>

#include "bridgepound/contact/contact.hpp"
#include "bridgepound/model/bridge_spec.hpp"
#include "bridgepound/model/model.hpp"
#include "bridgepound/motion/ground_motion.hpp"

namespace bridgepound::opensees {

enum class Language { kTcl, kPython };

/// Model 2's contact stiffness, unless given: this factor times the stiffest spring of the
/// bridge (pier, soil in compression or tension). Stiffer is closer to the classical impact
/// (in tests/test_export.cpp's emulation the deck history differs from bridgepound's by
/// 14 %, 4.4 % and 1.1 % rms at 10, 100 and 1000 times) and needs shorter steps; a 3-dof
/// model stays well conditioned (the mass term 6 m / (theta h)^2 dominates the tangent).
inline constexpr double kContactStiffnessFactor = 1000.0;
/// The yield force of the abutments' ElasticPPGap materials, N: never reached, so they stay
/// elastic (OpenSees has no elastic gap material without a yield force).
inline constexpr double kNeverYield_N = 1.0e20;

/// What calibration.json (`bridgepound calibrate`) says about model 3's damper.
struct Calibration {
  std::string file;
  double equivalent_damping_N_s_per_m = 0.0;  ///< "equivalent_damping_N_s_m", both sides
  std::optional<model::DamperVariant> damper;  ///< "damper", if present
  bool reached = true;                          ///< "reached", if present
};

/// Reads calibration.json. Throws InputError naming the file and the key when the file
/// cannot be read, is not JSON, or equivalent_damping_N_s_m is missing, not a number or < 0.
Calibration read_calibration(const std::string& path);

struct Options {
  Language language = Language::kTcl;
  /// Model 3 only: c_eq on both sides (and its damper variant), instead of the bridge's
  /// abutments.equivalent_damping. Another model with a calibration is an InputError.
  std::optional<Calibration> calibration;
  /// Model 2: contact stiffness, N/m; 0 = kContactStiffnessFactor x the stiffest spring.
  double contact_stiffness_N_per_m = 0.0;
  /// Model 2's contact law: kClassical (Newton's law as a stiff ViscoelasticGap),
  /// kKelvinVoigt (ViscoelasticGap with abutments.impact_stiffness: the same element) or
  /// kHertzdamp (ImpactMaterial, its bilinear approximation); another law is an InputError.
  contact::ContactLaw contact = contact::ContactLaw::kClassical;
  /// Hertzdamp: the penetration ImpactMaterial is fitted at, m; 0: the largest that
  /// bridgepound's Hertzdamp analysis of the bridge and record reaches on each side.
  double penetration_m = 0.0;
  /// Who wrote the script, for its header, e.g. "bridgepound 0.1.0".
  std::string generator = "bridgepound";
};

/// The script of `kind` for `bridge` under `record` (as read: unscaled, untruncated). The
/// record is cut at motion.duration and written inline as a Path time series in m/s2, with
/// motion.scale as its -factor. The analysis step, the integrator and its parameters come from
/// the bridge's [analysis] (run::solver_settings). Throws InputError for what the model
/// needs and lacks (build_model's checks, a calibration for a model other than 3).
std::string script(const model::BridgeSpec& bridge, model::ModelKind kind,
                   const motion::GroundMotion& record, const Options& options = {});

/// Damping ratio of a linear spring-dashpot contact that gives the restitution e for two
/// free masses with tension allowed (Anagnostopoulos 1988; literature.md 1.3):
/// xi = -ln e / sqrt(pi^2 + ln^2 e); xi(0) = 1, xi(1) = 0 (contact::kelvin_voigt_damping_ratio).
double kelvin_damping_ratio(double restitution);

/// The contact stiffness model 2's script uses for `bridge` (see Options).
double contact_stiffness(const model::BridgeSpec& bridge, const Options& options);

}  // namespace bridgepound::opensees
