#pragma once
/// The elements as the engine sees them (docs/theory.md §2a, docs/adding-an-element.md):
/// each element of the model is lowered once, at assembly, into
///   - per state of its switch bits, links (a spring and a dashpot between two ends, with
///     an offset and where their energy goes) and constraints (a stuck pair);
///   - per switch bit, its switching function in each of the bit's two states (>= 0 while
///     the state holds) and what happens when the function crosses zero.
/// Assembly, the ledger, the recurrence's forms and the switching functions loop over
/// these; no part of the engine asks what kind of element it holds. An element type is one
/// file in src/integrate/elements/ (its lowering and its crossing rules) and one line in
/// elements/registry.cpp.

#include <cstdint>
#include <vector>

#include "bridgepound/integrate/simulate.hpp"
#include "linear_algebra.hpp"

namespace bridgepound::integrate::detail {

class Engine;
struct Kinematics;

/// Where a link's dashpot power goes in the energy ledger.
enum class DashpotLedger : std::uint8_t {
  kDamping,  ///< Energy::damping_J: the pier's, the soil's, a bearing's, a cable's
  kDamper,   ///< Energy::equivalent_damper_J: model 3's dampers
};

/// A spring and a dashpot between ends a and b (kGround: the ground) in one state of its
/// element. With u = x_a - x_b (the ground's x is 0) and the offset o, the element's force
/// F = k (u + o) + c u' + force pushes a back (-F on a) and b forward (+F on b).
struct Link {
  int a = kGround, b = kGround;
  double k_N_per_m = 0.0;
  double c_N_s_per_m = 0.0;
  /// o = offset_m + offset_scale * offsets[offset_slot] (the run's moving offsets: a plastic
  /// offset); without has_offset o is 0 and left out of every sum.
  bool has_offset = false;
  double offset_m = 0.0;
  int offset_slot = -1;
  double offset_scale = 0.0;
  /// A constant force (a yielding spring's), N, whose work F du is booked to plastic_J, and
  /// the energy it stores meanwhile (the spring's at yield), J.
  double force_N = 0.0;
  double stored_J = 0.0;
  DashpotLedger ledger = DashpotLedger::kDamping;
  /// The RunResult::gap_rate_max_m_s entry that tracks its |u'| (a model gap), or -1.
  int rate = -1;
};

/// Two dofs moving as one body while the state holds: x_a = x_b + gap (a stuck pair).
struct Constraint {
  int a = 0, b = 0;
  double gap_m = 0.0;
};

/// The shape of a switching function of one bit state, all in metres (or m/s, a rate):
enum class SwitchShape : std::uint8_t {
  kStretch,       ///< s (u - g): a gap's engagement, a soil spring's branch (s = +1 or -1)
  kDamperForce,   ///< s min(u - g, (u - g) + (c/k) u'): a compression-only damper's (or
                  ///< s min(u - g, u') without a spring, s min(u - g, 0) without a damper)
  kSeparation,    ///< g - u: a pair apart, a spring short of yield
  kContactForce,  ///< the force pressing a stuck pair together, N
  kRate,          ///< s u': a yielding spring still loading, m/s
};

/// One switching function: >= 0 (to its tolerance) while its bit's state holds.
struct SwitchForm {
  SwitchShape shape = SwitchShape::kStretch;
  double sign = 1.0;  ///< s of kStretch, kDamperForce, kRate
  int a = kGround, b = kGround;
  /// g = g_m + g_scale * offsets[g_slot] (without has_g: no g, u alone).
  bool has_g = false;
  double g_m = 0.0;
  int g_slot = -1;
  double g_scale = 0.0;
  /// kDamperForce: c/k, s; or (damper_without_spring) u' alone, or neither (no damper).
  double c_over_k_s = 0.0;
  bool damper_without_spring = false;
  bool damped = false;
  int constraint = -1;  ///< kContactForce: the element's constraint (its stuck pair)
  /// The step's cubic interpolant bounds it inside a step (a displacement's function).
  bool displacement() const {
    return shape == SwitchShape::kStretch || shape == SwitchShape::kDamperForce || shape == SwitchShape::kSeparation;
  }
};

/// What happens where switch bit `bit` crosses: its element's rule (a gap closes, a pair
/// collides, a spring yields), free to change the mask, the state, the ledger and the
/// events (Engine's interface for crossing rules).
using CrossingRule = void (*)(Engine& engine, int bit, std::uint32_t& mask, Kinematics& k, double t,
                              RunResult& out);

struct SwitchDef {
  SwitchForm form[2];  ///< by the bit's value: [0] clear, [1] set
  /// Where the bit's function depends on its element's other bits too (a branch whose exits
  /// differ from its neighbour's: a backfill recovering its set): by the element's state
  /// (LoweredElement::state), 2^bits forms, used instead of `form`.
  std::vector<SwitchForm> by_state;
  CrossingRule cross = nullptr;
  int element = -1;    ///< its LoweredElement
  int first_bit = 0, bits = 1;  ///< its element's (Lowering::finish)
};

/// The state an element starts in: its bits (relative to its first), from the initial
/// state; throws InputError where the state violates the element (a closed stuck pair).
using StartRule = std::uint32_t (*)(const Engine& engine, int element, const Kinematics& k);
/// The value of an element's moving offset at k in `mask`: the kept one, or, while it
/// yields, the one that moves with the state (kept only from the event that ends the
/// yielding). Engine::finish reports it.
using OffsetNow = double (*)(const Engine& engine, int element, std::uint32_t mask, const Kinematics& k);

/// An element's part of the run's end (LoweredElement::end): it may add to out's plastic
/// work and move energy between out.energy's strain and plastic parts.
using EndRule = void (*)(const Engine& engine, int element, std::uint32_t mask, const Kinematics& k, RunResult& out);

/// The start rule of an element of one bit that acts (a gap closed, a cable taut) where
/// the switching function of its set bit is > 0 at the start (elements/gap_spring.cpp).
std::uint32_t start_engaged(const Engine& engine, int element, const Kinematics& k);

/// One element, lowered: its switch bits and, for each state of them, its links and
/// stuck pairs.
struct LoweredElement {
  int first_bit = 0;
  int bits = 0;
  std::vector<SwitchDef> own;             ///< its bits' definitions (Lowering::finish orders them)
  int rank = 0;                           ///< its type's place in the order of switch bits
  static constexpr int kMaxStates = 16;   ///< 4 bits (a hyperbolic fill's)
  std::vector<Link> links[kMaxStates];    ///< by (mask >> first_bit) & (2^bits - 1)
  std::vector<Constraint> constraints[kMaxStates];
  StartRule start = nullptr;              ///< (none: starts with every bit clear)
  /// The model element it stands for: its index in the model's vector of that type, and
  /// the side it reports events on.
  int index = 0;
  model::Side side = model::Side::kRight;
  /// The element's own numbers its crossing rules need (a yield force, an offset slot).
  double param[4] = {};
  int slot = -1;
  /// A moving offset's: its value now (none: the kept one), and the force that does plastic
  /// work along it (its work F |d offset|, booked per label: RunResult::plastic_work_J).
  OffsetNow offset_now = nullptr;
  double plastic_force_N = 0.0;
  /// What the element adds to the run's results at its end, after the offsets (a hyperbolic
  /// fill's plastic work, and its ledger's strain energy made the recoverable one), or none.
  EndRule end = nullptr;
  int label = -1;  ///< the model element's (model::Model::labels), or -1
  int state(std::uint32_t mask) const { return static_cast<int>((mask >> first_bit) & ((1u << bits) - 1u)); }
};

/// Every element of a model, lowered, with the switch bits in order and the moving
/// offsets the run starts from. The elements' links are summed in the order the elements
/// are added; the switch bits are numbered by type rank (gaps, soil springs, impact pairs,
/// then the newer types), each type's elements in their order.
struct Lowering {
  std::vector<LoweredElement> elements;
  std::vector<SwitchDef> switches;
  std::vector<double> initial_offsets;
  /// Adds an element with `bits` switch bits (their definitions in its `own`), returning it.
  LoweredElement& add(int rank, int bits, int index, model::Side side) {
    LoweredElement& e = elements.emplace_back();
    e.rank = rank, e.bits = bits, e.index = index, e.side = side;
    e.own.resize(static_cast<std::size_t>(bits));
    return e;
  }
  /// Numbers the switch bits and gathers their definitions into `switches`.
  void finish();
  int new_offset(double initial) {
    initial_offsets.push_back(initial);
    return static_cast<int>(initial_offsets.size()) - 1;
  }
};

/// Every element of the model into `out`, in the model's order of element types and
/// elements (elements/registry.cpp: one line per type).
void lower_elements(const model::Model& model, Lowering& out);

// Each element type's lowering (its file in elements/).
void lower_ground_spring(const model::GroundSpring& e, int index, Lowering& out);
void lower_ground_dashpot(const model::GroundDashpot& e, int index, Lowering& out);
void lower_gap_spring(const model::GapSpring& e, int index, Lowering& out);
void lower_impact_pair(const model::ImpactPair& e, int index, Lowering& out);
void lower_spring_dashpot(const model::SpringDashpot& e, int index, Lowering& out);
void lower_cable(const model::Cable& e, int index, Lowering& out);
void lower_elastoplastic_spring(const model::ElastoPlasticSpring& e, int index, Lowering& out);
void lower_yielding_gap(const model::GapSpring& e, int index, Lowering& out);
void lower_hyperbolic_gap(const model::GapSpring& e, int index, Lowering& out);

}  // namespace bridgepound::integrate::detail
