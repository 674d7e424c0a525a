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
  // The common "v X Y Z" and "f A B C" lines (corners A or A/...) read in
  // place: plain numbers, each ending in white space (or '/' for a corner),
  // the end of the line. Anything else returns false, with the soup as it was,
  // and the line is read again by the general code below, which gives the
  // value or the message.
  const auto read_plain_line = [&](std::string_view line) {
    if (line.size() < 2 || (line[0] != 'v' && line[0] != 'f') || !is_space(line[1])) return false;
    const char* q = line.data() + 1;
    const char* const end = line.data() + line.size();
    const auto next_word = [&] {
      while (q != end && is_space(*q)) ++q;
      return q != end;
    };
    if (line[0] == 'v') {
      std::array<double, 3> p;
      for (double& c : p) {
        if (!next_word()) return false;
        const auto [stop, ec] = std::from_chars(q, end, c);
        if (ec != std::errc() || (stop != end && !is_space(*stop))) return false;
        q = stop;
      }
      soup.points.push_back(p);
      return true;
    }
    const std::size_t before = soup.corners.size();
    while (next_word()) {
      std::int64_t index = 0;
      const auto [stop, ec] = std::from_chars(q, end, index);
      if (ec != std::errc() || index == 0 || (stop != end && !is_space(*stop) && *stop != '/')) {
        soup.corners.resize(before);
        return false;
      }
      soup.corners.push_back(index > 0 ? index - 1 : static_cast<std::int64_t>(soup.points.size()) + index);
      q = stop;
      while (q != end && !is_space(*q)) ++q;  // the rest of v/vt/vn
    }
    soup.end_face();
    return true;
  };

  std::size_t pos = 0, line_number = 0;
  while (pos < bytes.size()) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    const std::string_view line(bytes.data() + pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    if (read_plain_line(line)) continue;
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
