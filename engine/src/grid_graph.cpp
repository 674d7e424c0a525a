// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/grid_graph.hpp>

#include <utility>
#include <vector>

namespace mrf {

SiteGraph grid_site_graph(std::size_t width, std::size_t height) {
  std::vector<Pair> pairs;
  pairs.reserve(2 * width * height);
  for (std::size_t y = 0; y < height; ++y)
    for (std::size_t x = 0; x < width; ++x) {
      const auto s = static_cast<SiteIndex>(y * width + x);
      if (x + 1 < width) pairs.push_back({s, s + 1});
      if (y + 1 < height) pairs.push_back({s, static_cast<SiteIndex>(s + width)});
    }
  return SiteGraph(width * height, std::move(pairs), {});
}

}  // namespace mrf
