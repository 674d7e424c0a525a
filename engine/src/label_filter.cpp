// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/label_filter.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include <mrf/error.hpp>

#include <mrf/detail/parallel.hpp>

namespace mrf {

Labelling filter_labels(const SiteGraph& graph, Labelling labels, int C, FilterRule rule, int passes, int threads) {
  check_labelling_size(labels, graph.size());
  if (passes < 0) throw Error("filter passes must be >= 0");
  if (threads < 0) throw Error("threads must be >= 0");
  label_counts(labels, C);  // validates the range
  const SiteIndex* rowstart = graph.neighbour_offsets().data();
  const SiteIndex* column = graph.neighbour_sites().data();
  // Each site's new label depends on the previous pass only: chunks of sites
  // on any number of threads give the same labels.
  const std::size_t n = graph.size();
  const std::size_t workers = detail::worker_count(threads, n);
  Labelling next(labels.size());
  for (int pass = 0; pass < passes; ++pass) {
    detail::for_chunks(n, std::size_t{1} << 15, workers, [&](std::size_t begin, std::size_t end, std::size_t, std::size_t) {
      std::vector<std::uint32_t> hist(static_cast<std::size_t>(C));
      for (SiteIndex s = static_cast<SiteIndex>(begin); s < end; ++s) {
        std::fill(hist.begin(), hist.end(), 0);
        ++hist[labels[s]];
        for (SiteIndex e = rowstart[s]; e < rowstart[s + 1]; ++e) ++hist[labels[column[e]]];
        const std::uint32_t m = rowstart[s + 1] - rowstart[s] + 1;
        if (rule == FilterRule::median) {
          // Lower median: first label whose cumulative count reaches ceil(m/2);
          // upper median: first reaching floor(m/2)+1. Equal when m is odd.
          int lower = -1, upper = -1;
          std::uint32_t cum = 0;
          for (int l = 0; l < C && upper < 0; ++l) {
            cum += hist[l];
            if (lower < 0 && cum >= (m + 1) / 2) lower = l;
            if (cum >= m / 2 + 1) upper = l;
          }
          next[s] = static_cast<Label>(std::clamp<int>(labels[s], lower, upper));
        } else {
          int best = labels[s];
          for (int l = 0; l < C; ++l)
            if (hist[l] > hist[best]) best = l;
          next[s] = static_cast<Label>(best);
        }
      }
    });
    labels.swap(next);
  }
  return labels;
}

}  // namespace mrf
