// SPDX-License-Identifier: GPL-3.0-or-later
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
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
  // Equal points are one vertex, numbered in the order of their first corner;
  // -0.0 and 0.0 are equal. The coordinates are finite and without -0.0 when
  // they are looked up, so equal points have equal bits, which the hash mixes.
  struct BitsHash {
    std::size_t operator()(const std::array<double, 3>& p) const {
      std::uint64_t h = 0;
      for (double c : p) h = (h ^ std::bit_cast<std::uint64_t>(c)) * 0x9E3779B97F4A7C15ull, h ^= h >> 29;
      return h;
    }
  };
  std::unordered_map<std::array<double, 3>, std::int64_t, BitsHash> index;
  const auto index_of = [&](const std::array<double, 3>& p) {
    const auto [it, added] = index.try_emplace(p, static_cast<std::int64_t>(soup.points.size()));
    if (added) soup.points.push_back(p);
    return it->second;
  };
  const auto add_triangle = [&](const std::array<std::array<double, 3>, 3>& corners, std::size_t t) {
    for (auto p : corners) {
      for (double& c : p) {
        if (!std::isfinite(c))
          throw Error(path + ": triangle " + std::to_string(t) + " has a non-finite coordinate");
        c += 0.0;
      }
      soup.corners.push_back(index_of(p));
    }
    soup.end_face();
  };

  // Binary STL is recognised by its exact size; its 80-byte header may start
  // with "solid" like an ASCII file.
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
    if (bytes.size() == 84 + 50 * std::uint64_t(n)) {
      soup.reserve_faces(n, 3 * std::size_t(n));
      soup.points.reserve(n / 2 + 1);  // a closed triangle mesh has about half as many vertices as triangles
      index.reserve(n / 2 + 1);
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

  // ASCII: the words of the file, read one after the other.
  std::size_t pos = 0;
  const auto next_word = [&](std::string_view& word) {
    while (pos < bytes.size() && is_space(bytes[pos])) ++pos;
    if (pos == bytes.size()) return false;
    const std::size_t start = pos;
    while (pos < bytes.size() && !is_space(bytes[pos])) ++pos;
    word = bytes.substr(start, pos - start);
    return true;
  };
  std::string_view word;
  if (!next_word(word) || word != "solid")
    throw Error(path + ": not a valid STL file (neither ASCII 'solid' nor binary of 84 + 50 n bytes)");
  std::size_t t = 0;
  while (next_word(word)) {
    if (word != "facet") continue;
    std::array<std::array<double, 3>, 3> corners;
    int count = 0;
    while (next_word(word) && word != "endfacet") {
      if (word != "vertex") continue;
      std::array<std::string_view, 3> numbers;
      const bool complete = next_word(numbers[0]) && next_word(numbers[1]) && next_word(numbers[2]);
      if (count == 3 || !complete)
        throw Error(path + ": not a valid STL file (facet " + std::to_string(t) +
                    " is not a triangle)");
      for (int c = 0; c < 3; ++c)
        if (!parse_double(numbers[c], corners[count][c]))
          throw Error(path + ": not a valid STL file (facet " + std::to_string(t) +
                      ": not a number: " + quote_input(numbers[c]) + ")");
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
