// The OpenSees script as a plan: its nodes, materials, elements, record, initial state,
// recorders and analysis, each with the comments that explain it, independent of the
// language it is written in (plan.cpp builds it; tcl_writer.cpp and python_writer.cpp
// write it).

#pragma once

#include <fmt/format.h>

#include <string>
#include <utility>
#include <vector>

#include "bridgepound/integrate/simulate.hpp"
#include "bridgepound/model/model.hpp"

#include "bridgepound/export/opensees.hpp"

namespace bridgepound::opensees::detail {

// Node tags, the same in every model: the ground and, in models 1 and 3, the abutments are
// fixed nodes; every node sits at x = 0 (a zeroLength element joins coincident nodes).
constexpr int kDeckNode = 1;
constexpr int kLeftNode = 2;
constexpr int kRightNode = 3;
constexpr int kGroundNode = 4;

/// A number as both Tcl and Python read it back to the same double: the shortest
/// representation that round-trips, with a decimal point where it would look like an integer.
inline std::string num(double v) {
  if (v == 0.0) return "0.0";  // also -0
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

struct Material {
  int tag = 0;
  std::string type;
  std::vector<double> args;
  std::vector<std::string> note;  ///< comment lines before the command
  std::vector<std::string> flags{};  ///< words after the numbers (ElasticPPGap's "damage")
};

struct Element {
  int tag = 0;
  int i = 0, j = 0;
  std::vector<int> mats;
  std::vector<std::string> note;
};

struct Node {
  int tag = 0;
  double mass_kg = 0.0;  ///< 0: fixed
  std::string name;
};

struct Initial {
  int node = 0;
  double x = 0.0, v = 0.0, a = 0.0;
};

struct Recorder {
  std::string file;
  std::vector<int> nodes;
  std::string response;  ///< disp, vel
  std::string what;
};

/// Everything the script says, independent of the language it is written in.
struct Plan {
  std::vector<std::string> header;
  std::vector<Node> nodes;
  std::vector<Material> materials;
  std::vector<Element> elements;
  std::vector<std::string> element_note;
  std::vector<double> values;  ///< the record, m/s2, unscaled
  double record_dt = 0.0;
  double factor = 1.0;
  std::vector<std::string> record_note;
  std::vector<Initial> initial;
  std::vector<std::string> initial_note;
  std::vector<Recorder> recorders;
  std::string integrator;
  std::vector<double> integrator_args;
  std::vector<std::string> integrator_note;
  double dt = 0.0, h = 0.0, end_s = 0.0;
  int nsub = 1;
  long nsteps = 0;  ///< steps of length h
};

constexpr double kPi = 3.14159265358979323846;

template <typename... Args>
void add(std::vector<std::string>& lines, fmt::format_string<Args...> f, Args&&... args) {
  lines.push_back(fmt::format(f, std::forward<Args>(args)...));
}

/// Accelerations from equilibrium at t = 0 of the model OpenSees runs (plain gap springs,
/// soil branches, dashpots; see docs/theory.md 2 for the signs).
std::vector<double> equilibrium_accel(const model::Model& m, double ag0);
/// The zeroLength elements' sign convention, said once in every script.
void sign_note(std::vector<std::string>& h);
/// The integrator's command and its note.
void integrator_plan(const integrate::SolverSettings& s, Plan& p);
/// The plan's steps (dt, the sub-steps `ops`, the model OpenSees runs, needs, their count),
/// record and integrator.
void steps_plan(const model::BridgeSpec& b, const model::Model& ops, const integrate::SolverSettings& s,
                const motion::GroundMotion& mo, Plan& p);
/// A pier's material: Elastic, or yielding ElasticPP (E, epsyP = u_y) or Steel01 (F_y, E0,
/// b; no isotropic hardening), each bridgepound's law exactly (a zeroLength's strain is its
/// deformation).
Material pier_material(const model::PierSpec& pier, int tag);

/// A hyperbolic fill's material: HyperbolicGapMaterial K_max K_ur R_f -F_ult -gap (compression
/// only: strain -d closes it), the smooth hyperbola bridgepound's envelope is a fit of; and
/// the header's line on that difference, where the model has such a fill.
Material hyperbolic_material(const model::GapSpring& g, int tag, const std::string& what);
void hyperbolic_note(const model::Model& m, std::vector<std::string>& header);

/// Model 2 with a contact law (Options::contact, contact_laws.cpp): the contact's stiffness
/// for the step plan and Kelvin-Voigt's ViscoelasticGap (kc, cl, cr), or Hertzdamp's two
/// ImpactMaterials (left, right; tags set by the plan), and the header's notes.
struct ContactExport {
  double kc = 0.0, cl = 0.0, cr = 0.0;
  std::vector<Material> materials;
  std::vector<std::string> notes;
};
ContactExport contact_export(const model::BridgeSpec& bridge, const motion::GroundMotion& record, const Options& options);

/// Bearings' material (frames_plan.cpp): Elastic k, or sliding ElasticPP (E = k, epsyP =
/// mu N / k), their law exactly.
Material bearing_material(const model::BearingSpec& b, int tag, const std::string& what);
/// The bearings on the abutments' seats as zeroLength elements from the ground to the deck's
/// (or end frames') nodes, tags after `tag` and `etag`.
void abutment_bearings(const model::BridgeSpec& b, int left_node, int right_node, int ground, Plan& p, int& tag,
                       int& etag);

/// The plan of a bridge of several frames (frames_plan.cpp).
Plan frames_plan(const model::BridgeSpec& bridge, model::ModelKind kind, const motion::GroundMotion& record,
                 const Options& options);

/// The plan of the script of `kind` for `bridge` under `record` (opensees::script's).
Plan make_plan(const model::BridgeSpec& bridge, model::ModelKind kind, const motion::GroundMotion& record,
               const Options& options);

/// The plan as a Tcl script (OpenSees), and as an OpenSeesPy one.
std::string tcl(const Plan& p);
std::string python(const Plan& p);

}  // namespace bridgepound::opensees::detail
