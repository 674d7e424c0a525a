// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file parallel.hpp
/// Fixed tasks over a few threads, for the stages before the annealing.
/// Internal: not part of the library's interface.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace mrf::detail {

/// Worker threads for a `threads` option (0 = all cores) and `tasks` tasks:
/// at least 1, at most tasks. `long long` takes the engine's `int` options
/// and the mesh adapter's `unsigned` ones alike.
inline std::size_t worker_count(long long threads, std::size_t tasks) {
  const std::size_t want = threads > 0 ? static_cast<std::size_t>(threads)
                                       : std::max(1u, std::thread::hardware_concurrency());
  return std::max<std::size_t>(1, std::min(want, tasks));
}

/// Runs task(i, w) for every i in [0, tasks) on `workers` threads, the caller
/// being one of them; w < workers names the thread running it (for buffers
/// of its own). Tasks are claimed in increasing order from a shared counter,
/// so a task may wait for a lower one without deadlock. If tasks
/// throw, the exception of the lowest such task is rethrown: on one worker at
/// once, on more after all tasks have run; the result of the others is then
/// to be discarded. A task's
/// outcome must not depend on which thread runs it.
template <class Task>
void run_tasks(std::size_t workers, std::size_t tasks, Task&& task) {
  if (workers <= 1 || tasks <= 1) {
    for (std::size_t i = 0; i < tasks; ++i) task(i, std::size_t{0});
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(tasks);
  auto work = [&](std::size_t w) {
    for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < tasks;) {
      try {
        task(i, w);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work, w);
    work(std::size_t{0});
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

/// Chunks of `chunk` elements in [0, n): ⌈n / chunk⌉.
constexpr std::size_t chunk_count(std::size_t n, std::size_t chunk) { return (n + chunk - 1) / chunk; }

/// Runs body(begin, end, task, worker) for each fixed chunk [begin, end) =
/// [task·chunk, min(n, (task + 1)·chunk)) of [0, n), on at most `workers`
/// threads (at least one, at most one per chunk), with run_tasks' order and
/// errors. The chunks do not depend on the number of threads: a body whose
/// writes depend only on its chunk gives the same result on any number.
/// Returns the number of chunks, ⌈n / chunk⌉ (for per-chunk partial results).
template <class Body>
std::size_t for_chunks(std::size_t n, std::size_t chunk, std::size_t workers, Body&& body) {
  const std::size_t chunks = chunk_count(n, chunk);
  run_tasks(std::max<std::size_t>(1, std::min(workers, chunks)), chunks, [&](std::size_t task, std::size_t w) {
    const std::size_t begin = task * chunk;
    body(begin, std::min(n, begin + chunk), task, w);
  });
  return chunks;
}

}  // namespace mrf::detail
