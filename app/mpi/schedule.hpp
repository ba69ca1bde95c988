#pragma once
// How rank 0 hands out cases (docs/cluster.md): guided chunks, a rank's share of half of
// what is left, at least one case per thread, so early chunks are large (few messages) and
// the last ones small (the ranks finish together). A pure function: tested without MPI.

#include <algorithm>
#include <cstddef>

namespace bridgepound::cli::mpi {

/// The cases to hand a rank with `threads` threads that asks for more, with `left` cases not
/// yet handed out and `total_threads` threads over all ranks.
inline std::size_t guided_chunk(std::size_t left, int threads, int total_threads) {
  const double share = 0.5 * static_cast<double>(left) * threads / std::max(1, total_threads);
  return std::min(left, std::max<std::size_t>(static_cast<std::size_t>(threads), static_cast<std::size_t>(share)));
}

}  // namespace bridgepound::cli::mpi
