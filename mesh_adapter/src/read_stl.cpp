// SPDX-License-Identifier: GPL-3.0-or-later
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include <mrf/error.hpp>

#include "mesh_readers.hpp"

namespace mrf::mesh::detail {

// STL, parsed here: CGAL's reader merges points in a std::map<Point_3>, whose
// comparisons on a NaN coordinate fall through to exact arithmetic and abort.

Soup read_stl(const std::string& path, std::string_view bytes) {
  Soup soup;
  // Equal points are one vertex; -0.0 and 0.0 are equal.
  struct Hash {
    std::size_t operator()(const std::array<double, 3>& p) const {
      std::size_t h = 0;
      for (double c : p) h = h * 1000003u ^ std::hash<double>()(c);
      return h;
    }
  };
  std::unordered_map<std::array<double, 3>, std::int64_t, Hash> index_of;
  const auto add_triangle = [&](const std::array<std::array<double, 3>, 3>& corners, std::size_t t) {
    std::vector<std::int64_t> face;
    for (auto p : corners) {
      for (double& c : p) {
        if (!std::isfinite(c))
          throw Error(path + ": triangle " + std::to_string(t) + " has a non-finite coordinate");
        c += 0.0;
      }
      const auto [it, inserted] = index_of.emplace(p, static_cast<std::int64_t>(soup.points.size()));
      if (inserted) soup.points.push_back(p);
      face.push_back(it->second);
    }
    soup.faces.push_back(std::move(face));
  };

  // Binary STL is recognised by its exact size; its 80-byte header may start
  // with "solid" like an ASCII file.
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
    if (bytes.size() == 84 + 50 * std::uint64_t(n)) {
      for (std::uint32_t t = 0; t < n; ++t) {
        std::array<std::array<double, 3>, 3> corners;
        for (int v = 0; v < 3; ++v)
          for (int c = 0; c < 3; ++c) {
            std::uint32_t bits;
            std::memcpy(&bits, bytes.data() + 84 + 50 * std::size_t(t) + 12 + 12 * v + 4 * c, 4);
            if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
            corners[v][c] = std::bit_cast<float>(bits);
          }
        add_triangle(corners, t);
      }
      return soup;
    }
  }

  const auto words = split_words(bytes);
  if (words.empty() || words[0] != "solid")
    throw Error(path + ": not a valid STL file (neither ASCII 'solid' nor binary of 84 + 50 n bytes)");
  std::size_t t = 0;
  for (std::size_t i = 1; i < words.size(); ++i) {
    if (words[i] != "facet") continue;
    std::array<std::array<double, 3>, 3> corners;
    int count = 0;
    for (++i; i < words.size() && words[i] != "endfacet"; ++i) {
      if (words[i] != "vertex") continue;
      if (count == 3 || i + 3 >= words.size())
        throw Error(path + ": not a valid STL file (facet " + std::to_string(t) +
                    " is not a triangle)");
      for (int c = 0; c < 3; ++c)
        if (!parse_double(words[++i], corners[count][c]))
          throw Error(path + ": not a valid STL file (facet " + std::to_string(t) +
                      ": not a number: " + quote_input(words[i]) + ")");
      ++count;
    }
    if (count != 3)
      throw Error(path + ": not a valid STL file (facet " + std::to_string(t) + " has " +
                  std::to_string(count) + " vertices)");
    add_triangle(corners, t++);
  }
  return soup;
}

}  // namespace mrf::mesh::detail
