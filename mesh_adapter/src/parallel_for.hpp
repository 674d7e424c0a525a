#pragma once
// Internal: deterministic chunked parallel loop over [0, n) on std::threads.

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

/// Calls body(begin, end, worker) over chunks of [0, n); chunks are handed out
/// dynamically, worker ∈ [0, threads) identifies per-thread scratch. The body
/// must write results for index i only from index i, so that the output does
/// not depend on the schedule. If chunks throw, the exception of the first
/// such chunk is rethrown (mrf::detail::run_tasks).
template <class Body>
void parallel_for(std::size_t n, unsigned threads, Body&& body, std::size_t chunk = 256) {
  if (threads <= 1 || n <= chunk) {
    if (n > 0) body(std::size_t{0}, n, 0u);
    return;
  }
  const std::size_t tasks = (n + chunk - 1) / chunk;
  mrf::detail::run_tasks(std::min<std::size_t>(threads, tasks), tasks, [&](std::size_t task, std::size_t worker) {
    body(task * chunk, std::min(n, (task + 1) * chunk), static_cast<unsigned>(worker));
  });
}

}  // namespace mrf::mesh::detail
