#include "bridgepound/model/bridge_spec.hpp"

#include <cmath>

namespace bridgepound::model {

const char* integrator_name(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kWilsonTheta: return "wilson-theta";
    case IntegratorKind::kNewmark: return "newmark";
    case IntegratorKind::kHht: return "hht";
    case IntegratorKind::kExact: return "exact";
  }
  return "?";
}

const char* damping_basis_name(DampingBasis basis) {
  switch (basis) {
    case DampingBasis::kDeckOnAbutment: return "deck-on-abutment";
    case DampingBasis::kDeckOnPier: return "deck-on-pier";
    case DampingBasis::kDeckOnPierAndAbutment: return "deck-on-pier-and-abutment";
  }
  return "?";
}

const char* pier_law_name(PierLaw law) {
  switch (law) {
    case PierLaw::kElastic: return "elastic";
    case PierLaw::kElastoplastic: return "elastoplastic";
    case PierLaw::kBilinear: return "bilinear";
  }
  return "?";
}

const char* backfill_law_name(BackfillLaw law) {
  switch (law) {
    case BackfillLaw::kLinear: return "linear";
    case BackfillLaw::kElastoplastic: return "elastoplastic";
    case BackfillLaw::kCaltransSdc20: return "caltrans-sdc-2.0";
    case BackfillLaw::kCaltransSdc17: return "caltrans-sdc-1.7";
    case BackfillLaw::kHyperbolic: return "hyperbolic";
  }
  return "?";
}

double PierSpec::damping(double mass_kg) const {
  if (damping_N_s_per_m) return *damping_N_s_per_m;
  if (damping_ratio) return 2.0 * *damping_ratio * std::sqrt(stiffness_N_per_m * mass_kg);
  return 0.0;
}

PierSpec BridgeSpec::pier() const {
  return {pier_stiffness_N_per_m, pier_damping_N_s_per_m, pier_damping_ratio, pier_law, pier_yield_force_N,
          pier_post_yield_ratio, pier_height_m};
}

void BridgeSpec::set_pier(const PierSpec& p) {
  pier_stiffness_N_per_m = p.stiffness_N_per_m;
  pier_damping_N_s_per_m = p.damping_N_s_per_m, pier_damping_ratio = p.damping_ratio;
  pier_law = p.law, pier_yield_force_N = p.yield_force_N, pier_post_yield_ratio = p.post_yield_ratio;
  pier_height_m = p.height_m;
}

double BridgeSpec::pier_damping() const {
  if (pier_damping_N_s_per_m) return *pier_damping_N_s_per_m;
  if (pier_damping_ratio) return 2.0 * *pier_damping_ratio * std::sqrt(pier_stiffness_N_per_m * deck_mass_kg);
  return 0.0;
}

double BridgeSpec::pier_yield_displacement() const {
  return pier_yield_force_N && pier_stiffness_N_per_m > 0.0 ? *pier_yield_force_N / pier_stiffness_N_per_m : 0.0;
}

}  // namespace bridgepound::model
