// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file clique_weights.hpp
/// Per-clique weights of a SiteGraph as lists, and their text file.

#include <string>
#include <string_view>
#include <vector>

#include <mrf/site_graph.hpp>

namespace mrf {

/// One weight per clique of a SiteGraph, in the graph's order: pairs[i]
/// weighs graph.pairs()[i] and triples[j] graph.triples()[j]. A list is either
/// empty (every clique of that size weighs 1, the unweighted prior) or has one
/// entry per clique of its size, each finite and >= 0.
struct CliqueWeights {
  std::vector<double> pairs;    ///< #P entries, or empty
  std::vector<double> triples;  ///< #T entries, or empty
};

/// Reads a clique weight file: one weight per line, first those of the 2-site
/// cliques in the order of graph.pairs(), then those of the 3-site cliques in
/// the order of graph.triples() (#P + #T lines). Blank lines and '#' comment
/// lines are skipped, as read_matrix_file skips them.
/// \param path   text file
/// \param graph  the graph the weights are for
/// \returns #P pair and #T triple weights (both lists filled, even if all 1)
/// \throws mrf::Error "FILE: ..." for a missing or unreadable file or a wrong
///         number of rows, and "FILE:LINE: ..." for a row that is not one
///         finite number >= 0
CliqueWeights read_clique_weights(const std::string& path, const SiteGraph& graph);

/// Parses text already in memory exactly as read_clique_weights parses a file
/// with that content; messages name `name` instead of a path.
CliqueWeights read_clique_weight_data(std::string_view text, const std::string& name, const SiteGraph& graph);

}  // namespace mrf
