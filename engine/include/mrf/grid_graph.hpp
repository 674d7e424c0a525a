// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file grid_graph.hpp
/// The pixels of an image as MRF sites.

#include <cstddef>

#include <mrf/site_graph.hpp>

namespace mrf {

/// The 4-neighbour grid: one site per pixel (index y * width + x), one 2-site
/// clique per horizontally or vertically adjacent pixel pair.
SiteGraph grid_site_graph(std::size_t width, std::size_t height);

}  // namespace mrf
