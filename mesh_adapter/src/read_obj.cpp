// SPDX-License-Identifier: GPL-3.0-or-later
#include <array>
#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

#include <mrf/error.hpp>

#include "mesh_readers.hpp"

namespace mrf::mesh::detail {

// OBJ, parsed here: CGAL's reader accepts the index one past the last vertex,
// splits face corners on ' ' only, and rejects files without faces.

Soup read_obj(const std::string& path, std::string_view bytes) {
  Soup soup;
  std::vector<std::string_view> words;  // of the current line
  std::size_t pos = 0, line_number = 0;
  while (pos < bytes.size()) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    const std::string_view line(bytes.data() + pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    const auto fail = [&](const std::string& what) {
      return Error(path + ":" + std::to_string(line_number) + ": " + what);
    };
    split_words(line, words);
    if (words.empty()) continue;
    if (words[0] == "v") {
      std::array<double, 3> p;
      if (words.size() < 4) throw fail("vertex with fewer than 3 coordinates");
      for (int k = 0; k < 3; ++k)
        if (!parse_double(words[k + 1], p[k]))
          throw fail("not a number: " + quote_input(words[k + 1]));
      soup.points.push_back(p);
    } else if (words[0] == "f") {
      for (std::size_t k = 1; k < words.size(); ++k) {
        const std::string_view corner = words[k].substr(0, words[k].find('/'));  // v/vt/vn
        std::int64_t index = 0;
        const auto [stop, ec] = std::from_chars(corner.data(), corner.data() + corner.size(), index);
        if (ec != std::errc() || stop != corner.data() + corner.size() || index == 0)
          throw fail("bad face vertex " + quote_input(words[k]));
        // Negative indices count back from the last vertex read so far.
        soup.corners.push_back(index > 0 ? index - 1 : static_cast<std::int64_t>(soup.points.size()) + index);
      }
      soup.end_face();
    }
    // Anything else (vt, vn, g, o, s, usemtl, l, p, comments...) carries no
    // vertex or face of the surface.
  }
  return soup;
}

}  // namespace mrf::mesh::detail
