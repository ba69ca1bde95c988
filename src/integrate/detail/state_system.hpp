#pragma once
/// One contact state's linear system and the state a step moves: the engine between two
/// events is this linear system with a constant offset force (docs/theory.md §2).

#include <cstddef>
#include <memory>
#include <unordered_map>
#include <vector>

#include "elements.hpp"
#include "linear_algebra.hpp"

namespace bridgepound::integrate::detail {

/// The linear system of one contact state, in reduced coordinates q (x = T q + s0):
///   Mr q'' + Cr q' + Kr q = fr - mr1 a_g(t)
/// Mr is diagonal because every column of T selects a group of dofs moving together.
struct StateSystem {
  bool built = false;    ///< (assembled on first visit: Engine::system)
  int n = 0;             ///< full dofs
  int r = 0;             ///< reduced dofs
  int group[kMaxDof];    ///< reduced index of each full dof
  Vec s0;                ///< offsets, x = T q + s0
  Vec mr;                ///< diagonal of Mr (= Tᵀ M 1, also the load vector)
  Mat Kr, Cr;
  Vec fr;
  Mat K, C;              ///< full matrices of this state, for contact forces
  Vec f;
  int master[kMaxDof];   ///< a full dof standing for each reduced one
  bool has_full_step = false;
  Ldlt full_step;        ///< factorization of the effective stiffness for the nominal dt
  /// Kr and Cr diagonal (no spring or dashpot between reduced dofs: model 2, and every
  /// one-dof state): the steps solve dof by dof, without a factorization.
  bool diagonal = false;
  Eigen::MatrixXd exact_step;  ///< exact integrator: exp of the augmented matrix for dt
  std::vector<Eigen::MatrixXd> exact_nodes;  ///< the same for the Gauss nodes of the energy sums
  /// The state's links by what the ledger does with them, each in element order: springs
  /// (k != 0), dashpots into damping_J and into equivalent_damper_J, constant forces, and the
  /// links whose rate is tracked.
  std::vector<Link> springs, dashpots, dampers, forces, rates;
  /// The moving offsets (plastic offsets) its f and fr were formed with
  /// (Engine::offsets_version_); 0 before any moved.
  long offsets_version = 0;
};

/// The contact states' systems by mask: all 2^S of them in one vector (up to kDenseStates,
/// every model of the source study's bridge), or, past that (a bridge of several frames with
/// many yielding elements: 2^S states of which a run visits few), each made on first access.
class StateTable {
 public:
  static constexpr std::size_t kDenseStates = std::size_t{1} << 12;
  void resize(std::size_t n) {
    size_ = n;
    if (n <= kDenseStates) dense_.resize(n);
  }
  std::size_t size() const { return size_; }
  StateSystem& operator[](std::size_t mask) { return size_ > kDenseStates ? at(mask) : dense_[mask]; }
  const StateSystem& operator[](std::size_t mask) const { return size_ > kDenseStates ? at(mask) : dense_[mask]; }
  /// (The dense table's states: what the loops over every state read, which run on tables
  /// of at most kEagerStates.)
  std::vector<StateSystem>::const_iterator begin() const { return dense_.begin(); }
  std::vector<StateSystem>::const_iterator end() const { return dense_.end(); }

 private:
  StateSystem& at(std::size_t mask) const {
    std::unique_ptr<StateSystem>& p = sparse_[mask];
    if (!p) p = std::make_unique<StateSystem>();
    return *p;
  }
  std::size_t size_ = 0;
  std::vector<StateSystem> dense_;
  mutable std::unordered_map<std::size_t, std::unique_ptr<StateSystem>> sparse_;
};

/// Displacements, velocities and accelerations of every full dof at one instant.
struct Kinematics {
  Vec x, v, a;
  /// x and v of end i of an element, the ground's (kGround) 0.
  double x_at(int i) const { return i != kGround ? x(i) : 0.0; }
  double v_at(int i) const { return i != kGround ? v(i) : 0.0; }
};

}  // namespace bridgepound::integrate::detail
