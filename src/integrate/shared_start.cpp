// A first kernel run shared among analyses (SharedStart, docs/theory.md §5b): analyses
// that differ only in their dampers are the same until a damper first acts; the first to
// reach that point keeps its state there, the others start from it.

#include <mutex>

#include "detail/engine.hpp"
#include "detail/shared_start.hpp"

namespace bridgepound::integrate {

namespace detail {

SharedStart* Engine::shared_start(std::uint32_t mask) const {
  if (!s_.shared_start || s_.record_history || track_all_) return nullptr;
  // No damper acting at the start (a closed gap's).
  bool damper = false;
  for_each_link(mask, [&](const Link& l) { damper |= l.ledger == DashpotLedger::kDamper; });
  return damper ? nullptr : s_.shared_start;
}

void Engine::start_key(std::uint32_t mask, const Kinematics& k, StartState& st) const {
  const bool exact = s_.integrator == model::IntegratorKind::kExact;
  st.dt_s = s_.dt_s;
  st.macro = macro_.empty() ? 1 : macro_[mask];
  st.integrator = static_cast<int>(s_.integrator);
  st.series_rate = exact ? stepper_.series_rate() : 0.0;
  for (int i = 0; i < n_; ++i) st.initial[i] = k.x(i), st.initial[n_ + i] = k.v(i);
}

void Engine::capture(const Kinematics& k, double t, long n, const RunResult& out, StartState& st) const {
  st.n = n, st.t_s = t;
  for (int i = 0; i < n_; ++i) st.xva[i] = k.x(i), st.xva[n_ + i] = k.v(i), st.xva[2 * n_ + i] = k.a(i);
  st.energy = energy_;
  st.max_residual_J = max_residual_, st.max_abs_input_J = out.max_abs_input_J;
  st.deck_max_x_m = out.deck_max_x_m, st.deck_min_x_m = out.deck_min_x_m;
  st.deck_peak_abs_x_m = out.deck_peak_abs_x_m, st.deck_peak_time_s = out.deck_peak_time_s;
  st.wide_kernel_steps = out.wide_kernel_steps;
}

void Engine::resume(const StartState& st, Kinematics& k, double& t, long& n, RunResult& out) {
  n = st.n, t = st.t_s;
  for (int i = 0; i < n_; ++i) k.x(i) = st.xva[i], k.v(i) = st.xva[n_ + i], k.a(i) = st.xva[2 * n_ + i];
  energy_ = st.energy;
  max_residual_ = st.max_residual_J, out.max_abs_input_J = st.max_abs_input_J;
  out.deck_max_x_m = st.deck_max_x_m, out.deck_min_x_m = st.deck_min_x_m;
  out.deck_peak_abs_x_m = st.deck_peak_abs_x_m, out.deck_peak_time_s = st.deck_peak_time_s;
  out.wide_kernel_steps = st.wide_kernel_steps;
}

}  // namespace detail

namespace {

bool same_key(const detail::StartState& a, const detail::StartState& b) {
  return a.dt_s == b.dt_s && a.macro == b.macro && a.integrator == b.integrator && a.series_rate == b.series_rate &&
         a.initial == b.initial;
}

}  // namespace

SharedStart::SharedStart() : kept_(std::make_unique<Kept>()) {}
SharedStart::~SharedStart() = default;

bool SharedStart::Kept::find(detail::StartState& key) {
  const std::lock_guard<std::mutex> lock(mutex);
  for (const detail::StartState& s : states)
    if (same_key(s, key)) {
      key = s;
      ++reused;
      return true;
    }
  return false;
}

void SharedStart::Kept::keep(const detail::StartState& s) {
  const std::lock_guard<std::mutex> lock(mutex);
  if (states.size() >= 16) return;
  for (const detail::StartState& k : states)
    if (same_key(k, s)) return;
  states.push_back(s);
}

long SharedStart::reused() const {
  const std::lock_guard<std::mutex> lock(kept_->mutex);
  return kept_->reused;
}

}  // namespace bridgepound::integrate
