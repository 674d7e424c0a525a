// SPDX-License-Identifier: GPL-3.0-or-later
#include "site_order.hpp"

#include <cstddef>
#include <vector>

namespace mrf::detail {

HugeVector<SiteIndex> breadth_first_order(const SiteGraph& graph) {
  const std::size_t n = graph.size();
  HugeVector<SiteIndex> order;
  order.reserve(n);
  std::vector<bool> seen(n, false);
  // The output is the queue: order[head..] are reached but not yet expanded.
  for (SiteIndex root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = true;
    order.push_back(root);
    for (std::size_t head = order.size() - 1; head < order.size(); ++head)
      for (const SiteIndex t : graph.neighbours(order[head]))
        if (!seen[t]) seen[t] = true, order.push_back(t);
  }
  return order;
}

}  // namespace mrf::detail
