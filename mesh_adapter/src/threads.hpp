#pragma once
// Internal: the adapter's thread count. Its loops run on the engine's
// mrf::detail::for_chunks.

#include <algorithm>
#include <cstddef>
#include <thread>

#include <mrf/detail/parallel.hpp>

namespace mrf::mesh::detail {

/// Number of worker threads for an option value (0 = all cores), at most n.
inline unsigned resolve_threads(unsigned requested, std::size_t n) {
  unsigned t = requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
  if (n < t) t = static_cast<unsigned>(std::max<std::size_t>(1, n));
  return t;
}

/// Chunk of vertices per task of the attribute loops: small, as a vertex's
/// neighbourhood search costs microseconds and vertices differ a lot.
inline constexpr std::size_t vertex_chunk = 256;

}  // namespace mrf::mesh::detail
