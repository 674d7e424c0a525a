// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Orders of the sites with locality, for kernels that walk the neighbour graph
// (the minimum cut). Internal: not part of the library's interface.

#include <mrf/site_graph.hpp>

#include "huge_pages.hpp"

namespace mrf::detail {

/// The sites in breadth-first order over the neighbour graph, component by
/// component: each component from its lowest-numbered site, neighbours in the
/// graph's (increasing) order. Neighbouring sites end up within about one
/// breadth-first layer of each other, whatever the numbering of the input,
/// in O(n + #E) time. Returns n distinct sites: entry i is the site at position i.
HugeVector<SiteIndex> breadth_first_order(const SiteGraph& graph);

}  // namespace mrf::detail
