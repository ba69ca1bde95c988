// A contact state's step as a linear recurrence (docs/theory.md §5b): the general step
// applied to unit vectors gives A, b0, b1 and c once; the links give the stored energy's
// quadratic form, the dashpots' and dampers' powers and the tracked rates; the switching
// functions become affine forms of the reduced state, found on unit states too.

#include <cstring>

#include "detail/engine.hpp"
#include "detail/switching.hpp"

namespace bridgepound::integrate::detail {

void Engine::build_recurrence(std::uint32_t mask, Recurrence& f, double h, bool nominal) {
  StateSystem& sys = systems_[mask];
  const int r = sys.r;
  const bool exact = s_.integrator == model::IntegratorKind::kExact;
  if (exact && !nominal) return;  // the exact integrator is never sub-stepped
  if (r > kFastMaxR || static_cast<int>(low_.switches.size()) > kFastMaxSwitches) return;
  if (exact && 3 * stepper_.exact_panels(h) > kFastMaxNodes) return;
  // Where an offset moves (a plastic offset), the loads are refreshed at the kernel's
  // entry after each move (refresh_recurrence_loads).
  bool moves = false;
  for_each_link(mask, [&](const Link& l) { moves |= l.offset_slot >= 0; });
  for (int i = 0; i < static_cast<int>(low_.switches.size()); ++i) moves |= form(mask, i).g_slot >= 0;
  f.loads_move = moves;
  f.offsets_version = offsets_version_;
  f.h = h, f.nominal = nominal;
  f.r = r;
  recurrence_steps(sys, f, h, nominal);
  recurrence_energy(mask, sys, f);
  recurrence_switches(mask, sys, f);
  f.status = Recurrence::Status::kReady;
  build_lanes(f);
}

void Engine::refresh_recurrence_loads(std::uint32_t mask, Recurrence& f) {
  // The step is linear in the loads: the constant column c is the step of the zero state
  // under the system's fr, the nodes' constants the same; the energy's and the switching
  // functions' forms are formed again from the links as they are now.
  StateSystem& sys = system(mask);
  const int r = sys.r, N = 3 * r;
  const Vec zero = Vec::Zero(r);
  Vec q1, qd1, qdd1;
  stepper_.reduced_step(sys, sys.fr, zero, zero, zero, 0.0, 0.0, f.h, f.nominal, q1, qd1, qdd1);
  for (int i = 0; i < r; ++i) f.c[i] = q1(i), f.c[r + i] = qd1(i), f.c[2 * r + i] = qdd1(i);
  if (s_.integrator == model::IntegratorKind::kExact) {
    for (int nd = 0; nd < f.nodes; ++nd) {
      Stepper::exact_apply(sys, sys.exact_nodes[nd], sys.fr, zero, zero, 0.0, 0.0, f.h, f.node_frac[nd] * f.h, q1,
                           qd1, qdd1);
      for (int i = 0; i < r; ++i) f.node_v[nd][N + 2][i] = qd1(i);
    }
  }
  recurrence_energy(mask, sys, f);
  recurrence_switches(mask, sys, f);
  build_lanes(f);
  f.offsets_version = offsets_version_;
}

void Engine::recurrence_steps(StateSystem& sys, Recurrence& f, double h, bool nominal) {
  // A, b0, b1, c: the step applied to unit vectors; for the exact integrator also the
  // velocities at the Gauss nodes of its ledger.
  const bool exact = s_.integrator == model::IntegratorKind::kExact;
  const int r = sys.r, N = 3 * r;
  const Vec zero = Vec::Zero(r);
  // Unit state j (j < 0: none) as (q, q', q'').
  auto unit = [&](int j, Vec& q, Vec& qd, Vec& qdd) {
    q = zero, qd = zero, qdd = zero;
    if (j >= 0) (j < r ? q(j) : j < 2 * r ? qd(j - r) : qdd(j - 2 * r)) = 1.0;
  };
  Vec q, qd, qdd, q1, qd1, qdd1;
  auto store = [&](double* out) {
    for (int i = 0; i < r; ++i) out[i] = q1(i), out[r + i] = qd1(i), out[2 * r + i] = qdd1(i);
  };
  double col[kFastMaxN];
  for (int j = 0; j < N; ++j) {
    unit(j, q, qd, qdd);
    stepper_.reduced_step(sys, zero, q, qd, qdd, 0.0, 0.0, h, nominal, q1, qd1, qdd1);
    store(col);
    for (int i = 0; i < N; ++i) f.At[j][i] = col[i];
  }
  f.decoupled = true;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i)
      if (i % r != j % r && f.At[j][i] != 0.0) f.decoupled = false;
  unit(-1, q, qd, qdd);
  stepper_.reduced_step(sys, zero, q, qd, qdd, 1.0, 0.0, h, nominal, q1, qd1, qdd1);
  store(f.b0);
  stepper_.reduced_step(sys, zero, q, qd, qdd, 0.0, 1.0, h, nominal, q1, qd1, qdd1);
  store(f.b1);
  stepper_.reduced_step(sys, sys.fr, q, qd, qdd, 0.0, 0.0, h, nominal, q1, qd1, qdd1);
  store(f.c);

  if (exact) {
    stepper_.ensure_exact_nodes(sys, h);
    const int panels = stepper_.exact_panels(h);
    f.nodes = 3 * panels;
    std::memset(f.node_v, 0, sizeof f.node_v);
    for (int nd = 0; nd < f.nodes; ++nd) {
      f.node_frac[nd] = (nd / 3 + Stepper::kNode[nd % 3]) / panels;
      f.node_weight[nd] = Stepper::kWeight[nd % 3] * h / panels;
      const double s = f.node_frac[nd] * h;
      for (int j = -3; j < N; ++j) {  // -3, -2: a_g0, a_g1; -1: the constant
        unit(j, q, qd, qdd);
        const double ag0 = j == -3 ? 1.0 : 0.0, ag1 = j == -2 ? 1.0 : 0.0;
        Stepper::exact_apply(sys, sys.exact_nodes[nd], j == -1 ? sys.fr : zero, q, qd, ag0, ag1, h, s, q1, qd1, qdd1);
        const int c = j >= 0 ? j : N + 3 + j;
        for (int i = 0; i < r; ++i) f.node_v[nd][c][i] = qd1(i);
      }
      for (int c = 0; c < N; ++c)
        for (int i = 0; i < r; ++i)
          if (i != c % r && f.node_v[nd][c][i] != 0.0) f.decoupled = false;
    }
  }

}

void Engine::recurrence_energy(std::uint32_t mask, const StateSystem& sys, Recurrence& f) const {
  // The deck, the masses, the stored energy's quadratic form, the dashpots' and dampers'
  // powers and the tracked rates, from the state's links.
  const int r = sys.r;
  // (Sums from zero: a refresh forms them again on a recurrence already built.)
  f.ngap = 0, f.e0 = 0.0, f.has_forces = false, f.has_dampers = false, f.has_coupled_dashpots = false;
  std::memset(f.Q, 0, sizeof f.Q), std::memset(f.l, 0, sizeof f.l), std::memset(f.pf, 0, sizeof f.pf);
  std::memset(f.dash, 0, sizeof f.dash), std::memset(f.Dd, 0, sizeof f.Dd), std::memset(f.D, 0, sizeof f.D);
  f.deck = sys.group[m_.deck];
  f.deck_off = sys.s0(m_.deck);
  for (int j = 0; j < r; ++j) f.mr[j] = sys.mr(j);
  for (int j = 0; j < r; ++j) f.Q[r + j][r + j] = 0.5 * sys.mr(j);
  auto add_strain = [&](double k, int a, int b, double off) {
    double w[kFastMaxR] = {};
    if (a != kGround) w[sys.group[a]] += 1.0, off += sys.s0(a);
    if (b != kGround) w[sys.group[b]] -= 1.0, off -= sys.s0(b);
    for (int i = 0; i < r; ++i) {
      for (int j = 0; j < r; ++j) f.Q[i][j] += 0.5 * k * w[i] * w[j];
      f.l[i] += k * off * w[i];
    }
    f.e0 += 0.5 * k * off * off;
  };
  // Every link: its tracked rate, its spring's stored energy, its dashpot's power.
  for_each_link(mask, [&](const Link& l) {
    double w[kFastMaxR] = {};
    if (l.a != kGround) w[sys.group[l.a]] += 1.0;
    if (l.b != kGround) w[sys.group[l.b]] -= 1.0;
    if (l.rate >= 0) {
      f.gap_index[f.ngap] = l.rate;
      for (int i = 0; i < r; ++i) f.gap_w[f.ngap][i] = w[i];
      ++f.ngap;
    }
    if (l.k_N_per_m != 0.0) add_strain(l.k_N_per_m, l.a, l.b, l.has_offset ? link_offset(l) : 0.0);
    if (l.force_N != 0.0 || l.stored_J != 0.0) {  // a constant force: its work as a potential
      for (int i = 0; i < r; ++i) f.pf[i] += l.force_N * w[i], f.l[i] += l.force_N * w[i];
      f.e0 += l.stored_J;
      f.has_forces = true;
    }
    if (l.c_N_s_per_m == 0.0) return;
    if (l.ledger == DashpotLedger::kDamping && (l.a == kGround || l.b == kGround)) {
      f.dash[sys.group[l.a != kGround ? l.a : l.b]] += l.c_N_s_per_m;  // to the ground: diagonal
      return;
    }
    bool moves = false;
    for (int i = 0; i < r; ++i) moves |= w[i] != 0.0;
    if (!moves) return;  // (both ends in one group: no relative motion)
    auto& D = l.ledger == DashpotLedger::kDamping ? f.Dd : f.D;
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < r; ++j) D[i][j] += l.c_N_s_per_m * w[i] * w[j];
    (l.ledger == DashpotLedger::kDamping ? f.has_coupled_dashpots : f.has_dampers) = true;
  });

  f.strain_diagonal = true;
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j)
      if (i != j && f.Q[i][j] != 0.0) f.strain_diagonal = false;

}

void Engine::recurrence_switches(std::uint32_t mask, const StateSystem& sys, Recurrence& f) const {
  const int r = sys.r, N = 3 * r;
  const Vec zero = Vec::Zero(r);
  // Unit state j (j < 0: none) as (q, q', q'').
  auto unit = [&](int j, Vec& q, Vec& qd, Vec& qdd) {
    q = zero, qd = zero, qdd = zero;
    if (j >= 0) (j < r ? q(j) : j < 2 * r ? qd(j - r) : qdd(j - 2 * r)) = 1.0;
  };
  // Switching functions as forms, found by evaluating them on unit states.
  Vec q, qd, qdd;
  Kinematics kin;
  auto form = [&](const auto& value, Form& out) {
    unit(-1, q, qd, qdd);
    expand(sys, q, qd, qdd, kin);
    out.g0 = value(kin, 0.0);
    out.w_ag = value(kin, 1.0) - out.g0;
    for (int j = 0; j < N; ++j) {
      unit(j, q, qd, qdd);
      expand(sys, q, qd, qdd, kin);
      out.w[j] = value(kin, 0.0) - out.g0;
    }
  };
  f.nsw = static_cast<int>(low_.switches.size());
  f.has_rates = false;
  for (int i = 0; i < f.nsw; ++i) {
    const SwitchForm& sf = Engine::form(mask, i);  // (`form` alone is the lambda above)
    FastSwitch& fs = f.sw[i];
    fs = FastSwitch{};  // (formed anew where the loads move)
    fs.clear = kPositionTol;
    double sign = 1.0;
    auto stretch = [&](const Kinematics& k, double) {
      double e = pair_u(sf.a, sf.b, k.x);
      if (sf.has_g) e -= form_g(sf);
      return e;
    };
    switch (sf.shape) {
      case SwitchShape::kStretch:
        sign = sf.sign;
        form(stretch, fs.a);
        fs.dip = true;
        break;
      case SwitchShape::kDamperForce:
        sign = sf.sign;
        form(stretch, fs.a);
        form([&](const Kinematics& k, double ag) {
               const double u = stretch(k, ag), ud = pair_u(sf.a, sf.b, k.v);
               return sf.damper_without_spring ? (sf.damped ? ud : 0.0) : u + sf.c_over_k_s * ud;
             },
             fs.b);
        fs.combine = FastSwitch::Combine::kMin;
        fs.dip = true;  // on the stretch (the first form), for the damper too
        break;
      case SwitchShape::kSeparation:
        form([&](const Kinematics& k, double) { return form_g(sf) - pair_u(sf.a, sf.b, k.x); }, fs.a);
        fs.dip = true;
        break;
      case SwitchShape::kContactForce: {
        fs.clear = force_tol_;
        const int e = low_.switches[i].element;
        form([&](const Kinematics& k, double ag) { return contact_force_with(mask, k, ag, e); }, fs.a);
        break;
      }
      case SwitchShape::kRate:
        sign = sf.sign;
        form([&](const Kinematics& k, double) { return pair_u(sf.a, sf.b, k.v); }, fs.a);
        fs.rate = f.has_rates = true;
        break;
    }
    if (sign < 0.0) {  // -a, or -min(a, b) = max(-a, -b)
      for (Form* form_ : {&fs.a, &fs.b}) {
        for (double& w : form_->w) w = -w;
        form_->w_ag = -form_->w_ag, form_->g0 = -form_->g0;
      }
      if (fs.combine == FastSwitch::Combine::kMin) fs.combine = FastSwitch::Combine::kMax;
    }
  }
}


void Engine::build_lanes(Recurrence& f) {
  const int r = f.r, N = 3 * r;
  LaneForm& L = f.lanes;
  L.ready = (r == 2 || r == 3) && f.decoupled && f.strain_diagonal && !f.has_dampers && !f.has_coupled_dashpots &&
            !f.has_forces && f.nsw == 2;
  for (int i = 0; i < f.nsw; ++i)
    L.ready = L.ready && f.sw[i].dip && f.sw[i].combine == FastSwitch::Combine::kNone;
  if (!L.ready) return;
  for (int j = 0; j < r; ++j) {
    for (int b = 0; b < 3; ++b) {
      L.C[b][j] = f.c[b * r + j], L.B0[b][j] = f.b0[b * r + j], L.B1[b][j] = f.b1[b * r + j];
      for (int c = 0; c < 3; ++c) L.K[b][c][j] = f.At[c * r + j][b * r + j];
    }
    L.QL[j] = f.l[j], L.QX[j] = f.Q[j][j], L.QV[j] = f.Q[r + j][r + j];
    for (int nd = 0; nd < f.nodes; ++nd) {
      const auto& mv = f.node_v[nd];
      L.NM[nd][0][j] = mv[N][j], L.NM[nd][1][j] = mv[N + 1][j], L.NM[nd][2][j] = mv[N + 2][j];
      L.NM[nd][3][j] = mv[j][j], L.NM[nd][4][j] = mv[r + j][j];
      if (f.nodes == 3)
        for (int c = 0; c < 5; ++c) L.ND[j][c][nd] = L.NM[nd][c][j];
    }
    L.sw_w[j][0] = f.sw[0].a.w[j], L.sw_w[j][1] = f.sw[1].a.w[j];
    L.pw[j][0] = f.mr[j], L.pw[j][1] = f.dash[j];
  }
  if (f.nodes == 3)
    for (int nd = 0; nd < 3; ++nd) L.node_frac[nd] = f.node_frac[nd], L.node_weight[nd] = f.node_weight[nd];
}

}  // namespace bridgepound::integrate::detail
