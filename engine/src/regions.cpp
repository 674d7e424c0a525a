// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/regions.hpp>

#include <algorithm>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <string>

#include <mrf/error.hpp>

namespace mrf {

Regions find_regions(const SiteGraph& graph, const Labelling& labels) {
  check_labelling_size(labels, graph.size());
  // A flood from each site not yet reached, in site order, so that regions
  // are numbered by their lowest site. The neighbour lists hold both
  // directions of every relation, so each flood is a whole region.
  constexpr std::uint32_t unreached = std::numeric_limits<std::uint32_t>::max();
  Regions r;
  r.region.assign(graph.size(), unreached);
  std::vector<SiteIndex> stack;
  for (SiteIndex s = 0; s < graph.size(); ++s) {
    if (r.region[s] != unreached) continue;
    const auto id = static_cast<std::uint32_t>(r.sizes.size());
    const Label label = labels[s];
    std::size_t size = 0;
    r.region[s] = id;
    stack.push_back(s);
    while (!stack.empty()) {
      const SiteIndex u = stack.back();
      stack.pop_back();
      ++size;
      for (const SiteIndex t : graph.neighbours(u))
        if (r.region[t] == unreached && labels[t] == label) {
          r.region[t] = id;
          stack.push_back(t);
        }
    }
    r.sizes.push_back(size);
    r.labels.push_back(label);
  }
  return r;
}

Labelling merge_small_regions(const SiteGraph& graph, Labelling labels, std::size_t min_size) {
  if (min_size <= 1) return labels;
  const Regions reg = find_regions(graph, labels);
  const std::size_t R = reg.count();
  std::vector<std::uint32_t> parent(R);
  std::iota(parent.begin(), parent.end(), 0u);
  std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  std::vector<std::size_t> size = reg.sizes;
  std::vector<Label> label = reg.labels;
  std::vector<std::vector<std::uint32_t>> adjacent(R);
  for (SiteIndex s = 0; s < graph.size(); ++s)
    for (SiteIndex t : graph.neighbours(s)) {
      const std::uint32_t a = reg.region[s], b = reg.region[t];
      if (a != b) adjacent[a].push_back(b);
    }
  using Entry = std::pair<std::size_t, std::uint32_t>;  // (size, region), smallest first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::uint32_t a = 0; a < R; ++a)
    if (size[a] < min_size) queue.push({size[a], a});
  while (!queue.empty()) {
    const auto [sz, a] = queue.top();
    queue.pop();
    if (find(a) != a || size[a] != sz || sz >= min_size) continue;  // stale entry
    std::uint32_t target = a;
    for (std::uint32_t b : adjacent[a]) {
      const std::uint32_t rb = find(b);
      if (rb == a) continue;
      if (target == a || size[rb] > size[target] || (size[rb] == size[target] && rb < target)) target = rb;
    }
    if (target == a) continue;  // a whole component: nothing to merge into
    // a's sites take target's label, so a's other neighbours with that label
    // join the same region too.
    std::vector<std::uint32_t> joining = {a};
    for (std::uint32_t b : adjacent[a]) {
      const std::uint32_t rb = find(b);
      if (rb != target && rb != a && label[rb] == label[target] &&
          std::find(joining.begin(), joining.end(), rb) == joining.end())
        joining.push_back(rb);
    }
    for (std::uint32_t j : joining) {
      parent[j] = target;
      size[target] += size[j];
      // Small-to-large keeps the adjacency merging near linear.
      if (adjacent[j].size() > adjacent[target].size()) adjacent[j].swap(adjacent[target]);
      adjacent[target].insert(adjacent[target].end(), adjacent[j].begin(), adjacent[j].end());
      std::vector<std::uint32_t>().swap(adjacent[j]);
    }
    if (size[target] < min_size) queue.push({size[target], target});
  }
  for (std::size_t s = 0; s < labels.size(); ++s) labels[s] = label[find(reg.region[s])];
  return labels;
}

}  // namespace mrf
