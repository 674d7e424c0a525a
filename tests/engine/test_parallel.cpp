// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/detail/parallel.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

using namespace mrf;

TEST(Parallel, ChunksCoverTheRangeOnceWhateverTheThreads) {
  for (std::size_t n : {0u, 1u, 99u, 100u, 101u, 1000u})
    for (std::size_t workers : {0u, 1u, 2u, 3u, 64u}) {
      std::vector<std::atomic<int>> hits(n);
      std::vector<std::pair<std::size_t, std::size_t>> bounds(detail::chunk_count(n, 100), {1, 0});
      std::atomic<std::size_t> max_worker{0};
      const std::size_t chunks = detail::for_chunks(
          n, 100, workers, [&](std::size_t begin, std::size_t end, std::size_t task, std::size_t w) {
            bounds[task] = {begin, end};
            for (std::size_t i = begin; i < end; ++i) ++hits[i];
            for (std::size_t m = max_worker; w > m && !max_worker.compare_exchange_weak(m, w);) {
            }
          });
      EXPECT_EQ(chunks, (n + 99) / 100) << n;
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i], 1) << "n " << n << " index " << i;
      for (std::size_t t = 0; t < chunks; ++t) {
        EXPECT_EQ(bounds[t].first, 100 * t) << n;
        EXPECT_EQ(bounds[t].second, std::min(n, 100 * (t + 1))) << n;
      }
      // A worker index names a thread of at most one per chunk.
      if (chunks > 0) EXPECT_LT(max_worker.load(), std::max<std::size_t>(1, std::min(workers, chunks)));
    }
}

TEST(Parallel, TheLowestFailingChunksErrorIsRethrown) {
  for (std::size_t workers : {1u, 2u, 4u}) {
    std::atomic<int> ran{0};
    try {
      detail::for_chunks(1000, 10, workers, [&](std::size_t begin, std::size_t, std::size_t task, std::size_t) {
        ++ran;
        if (task == 97 || task == 31 || task == 64) throw std::runtime_error("chunk at " + std::to_string(begin));
      });
      ADD_FAILURE() << "no exception on " << workers << " workers";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "chunk at 310") << workers;
    }
    // One worker stops at the first error; more finish the other chunks.
    EXPECT_EQ(ran, workers == 1 ? 32 : 100) << workers;
  }
}

TEST(Parallel, WorkerCountIsBetweenOneAndTheTasks) {
  EXPECT_EQ(detail::worker_count(3, 10), 3u);
  EXPECT_EQ(detail::worker_count(3, 2), 2u);
  EXPECT_EQ(detail::worker_count(5, 0), 1u);
  EXPECT_GE(detail::worker_count(0, 1000), 1u);  // all cores
  // The mesh adapter's options are unsigned: the same rule, no wrap-around.
  EXPECT_EQ(detail::worker_count(3u, 10), 3u);
  EXPECT_EQ(detail::worker_count(4000000000u, 7), 7u);
  EXPECT_EQ(detail::worker_count(0u, 1000), detail::worker_count(0, 1000));
  EXPECT_EQ(detail::chunk_count(0, 8), 0u);
  EXPECT_EQ(detail::chunk_count(17, 8), 3u);
}
