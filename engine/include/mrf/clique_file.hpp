// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file clique_file.hpp
/// Reading the cliques of a non-mesh graph from a text file.

#include <cstddef>
#include <string>
#include <string_view>

#include <mrf/site_graph.hpp>

namespace mrf {

/// Reads a clique file: one clique per line, 2 or 3 site indices in [0, sites)
/// separated by spaces, tabs or commas, optionally followed by ':' and the
/// clique's weight w ≥ 0 (1 when absent: "0 1 : 2.5", "0 1 2:0"); blank lines
/// and '#' comments are skipped. Builds the SiteGraph of those cliques, weighted
/// when some weight is not 1.
/// \param path   text file
/// \param sites  number of sites n
/// \throws mrf::Error "FILE:LINE: …" for a non-integer token, an index out of
///         range, a site repeated in a clique, a line with other than 2 or 3
///         indices, or a weight that is missing after ':', not a number, negative
///         or not finite, or followed by more; "FILE: …" for a missing or unreadable file, or a number of
///         sites whose graph cannot fit in memory (mrf/memory_limit.hpp)
SiteGraph read_clique_file(const std::string& path, std::size_t sites);

/// Parses text already in memory exactly as read_clique_file parses a file
/// with that content; messages name `name` instead of a path.
SiteGraph read_clique_data(std::string_view text, const std::string& name, std::size_t sites);

}  // namespace mrf
