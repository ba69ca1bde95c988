#pragma once
/// One contact state's linear system and the state a step moves: the engine between two
/// events is this linear system with a constant offset force (docs/theory.md §2).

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

/// Displacements, velocities and accelerations of every full dof at one instant.
struct Kinematics {
  Vec x, v, a;
  /// x and v of end i of an element, the ground's (kGround) 0.
  double x_at(int i) const { return i != kGround ? x(i) : 0.0; }
  double v_at(int i) const { return i != kGround ? v(i) : 0.0; }
};

}  // namespace bridgepound::integrate::detail
