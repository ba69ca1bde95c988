#pragma once
/// Vector lanes of the kernels (GCC/Clang vector extensions: each lane's operations are the
/// scalar ones, in the same order; no FMA), and which of the lane kernel's builds the CPU
/// runs.

#include <algorithm>
#include <limits>

#include "bridgepound/integrate/simulate.hpp"

namespace bridgepound::integrate::detail {

using Pair = double __attribute__((vector_size(16)));  ///< two lanes (GCC/Clang vector extension)

/// |x| lane by lane (the sign bits cleared).
inline Pair abs_lanes(Pair x) {
  using Bits = long long __attribute__((vector_size(16)));
  constexpr long long kNoSign = std::numeric_limits<long long>::max();
  return (Pair)((Bits)x & Bits{kNoSign, kNoSign});
}
/// std::max(m, x) lane by lane: a NaN in x leaves m as it is.
inline Pair max_lanes(Pair m, Pair x) { return m < x ? x : m; }

using Lane4 = double __attribute__((vector_size(32)));  ///< four lanes (GCC/Clang vector extension)

#if defined(__x86_64__) || defined(__i386__)
#define BRIDGEPOUND_AVX_LANES 1
/// The newest of the lane kernel's builds the CPU (and its operating system) runs, up to
/// `ceiling`.
inline VectorIsa lane_isa(VectorIsa ceiling) {
  static const VectorIsa best = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")
                                    ? VectorIsa::kAvx512
                                    : __builtin_cpu_supports("avx") ? VectorIsa::kAvx : VectorIsa::kSse2;
  return std::min(best, ceiling);
}
/// In a kernel built for AVX, before it calls code built without: the upper halves of
/// ymm0-15 cleared, as the ABI expects, so the SSE code does not run with a false
/// dependency on each register's upper half (GCC 12 leaves out its own vzeroupper before
/// some calls to this file's functions; such a call's SSE code ran four times slower).
/// The registers are declared clobbered: nothing is kept in them across it (nor across
/// the call that follows).
[[gnu::always_inline]] inline void clean_upper() {
  asm volatile("vzeroupper" ::: "xmm0", "xmm1", "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9",
               "xmm10", "xmm11", "xmm12", "xmm13", "xmm14", "xmm15");
}
#else
#define BRIDGEPOUND_AVX_LANES 0
inline void clean_upper() {}
#endif

}  // namespace bridgepound::integrate::detail
