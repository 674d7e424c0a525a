// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file label_filter.hpp
/// "Median filtering of the labels" (Algorithm 1, step 2), on any site graph.

#include <mrf/labelling.hpp>
#include <mrf/site_graph.hpp>

namespace mrf {

enum class FilterRule {
  /// Median of the labels of a site and its neighbours. Labels are ordered by
  /// their mean (see kmeans), so the median is a value between neighbouring
  /// clusters. With an even count the two middle labels bound the result and
  /// the site keeps its label if it lies between them (clamped otherwise).
  median,
  /// Most frequent label of the site and its neighbours (ties: the site's own
  /// label if tied, else the smallest). For vector attributes, whose labels
  /// have no natural order.
  majority,
};

/// Applies `passes` synchronous passes of the filter (each reads the previous
/// pass's labels only).
/// \param graph  n sites; neighbours as in graph.neighbours(s)
/// \param labels n labels, each < C
/// \param C      number of labels
/// \param threads threads (0 = all cores); the labels are the same for any number
/// \return n filtered labels
/// \throws mrf::Error on a labelling of the wrong size or range, passes < 0 or threads < 0
Labelling filter_labels(const SiteGraph& graph, Labelling labels, int C, FilterRule rule, int passes = 1,
                       int threads = 1);

}  // namespace mrf
