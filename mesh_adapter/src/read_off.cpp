// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <mrf/error.hpp>

#include "mesh_readers.hpp"

namespace mrf::mesh::detail {

// OFF, parsed here: ASCII and binary, with the ST, C, N, 4 and n prefixes of
// the keyword (COFF, NOFF, 4OFF, STCNOFF...). Not CGAL's File_scanner_OFF: it
// computes a halfedge count from the header counts in int arithmetic (overflow
// for counts in the billions), takes a negative binary vertex count as a huge
// one, and converts face entries read as doubles to size_t (undefined
// behaviour for negative or huge ones).

Soup read_off(const std::string& path, std::string_view bytes) {
  const auto invalid = [&](const std::string& why) {
    return Error(path + ": not a valid OFF file (" + why + ")");
  };
  std::size_t pos = 0;
  // Skips white space and '#' comments (to the end of their line).
  const auto skip = [&] {
    while (pos < bytes.size()) {
      if (is_space(bytes[pos])) ++pos;
      else if (bytes[pos] == '#')
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      else break;
    }
  };
  const auto token = [&] {
    skip();
    const std::size_t start = pos;
    while (pos < bytes.size() && !is_space(bytes[pos]) && bytes[pos] != '#') ++pos;
    return bytes.substr(start, pos - start);
  };
  const auto unsigned_count = [&](std::string_view t, const char* what) {
    std::uint64_t value = 0;
    const auto [stop, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (t.empty() || ec != std::errc() || stop != t.data() + t.size())
      throw invalid(std::string("header: bad ") + what + " count " + quote_input(t));
    return value;
  };

  // Keyword: [ST][C][N][4][n]OFF.
  const std::string_view keyword = token();
  std::size_t k = 0;
  const bool textures = keyword.substr(k).starts_with("ST") && (k += 2, true);
  const bool colours = keyword.substr(k).starts_with("C") && (k += 1, true);
  const bool normals = keyword.substr(k).starts_with("N") && (k += 1, true);
  const bool homogeneous = keyword.substr(k).starts_with("4") && (k += 1, true);
  const bool dimensional = keyword.substr(k).starts_with("n") && (k += 1, true);
  (void)textures;  // texture coordinates follow the point; like CGAL, binary ones are not read
  if (keyword.substr(k) == "SKEL") throw invalid("SKEL files are not supported");
  if (keyword.substr(k) != "OFF") throw invalid("no OFF keyword, found " + quote_input(keyword));

  const std::size_t after_keyword = pos;
  skip();
  const std::size_t word_start = pos;
  while (pos < bytes.size() && std::isalnum(static_cast<unsigned char>(bytes[pos]))) ++pos;
  const bool binary = bytes.substr(word_start, pos - word_start) == "BINARY";  // then the rest of its line
  if (binary) {
    while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
    pos = std::min(pos + 1, bytes.size());
  } else {
    pos = after_keyword;
  }

  // The record being read, for messages, built only when one is needed.
  const char* record_kind = nullptr;  // "vertex", "face", or the header
  std::uint64_t record_index = 0, record_count = 0;
  const auto where = [&] {
    return record_kind ? std::string(record_kind) + " " + std::to_string(record_index) + " of " +
                             std::to_string(record_count)
                       : std::string("header");
  };

  // Big-endian 32-bit words of binary OFF.
  const auto word = [&] {
    if (bytes.size() - pos < 4) throw invalid("cannot read " + where() + ": unexpected end of file");
    std::uint32_t raw = 0;
    for (int b = 0; b < 4; ++b) raw = raw << 8 | static_cast<unsigned char>(bytes[pos + b]);
    pos += 4;
    return raw;
  };
  const auto binary_count = [&](const char* what) {
    const auto value = static_cast<std::int32_t>(word());
    if (value < 0) throw invalid("header: negative " + std::string(what) + " count " + std::to_string(value));
    return static_cast<std::uint64_t>(value);
  };
  const auto binary_float = [&] { return double(std::bit_cast<float>(word())); };

  std::uint64_t dimension = 3;
  if (dimensional) dimension = binary ? binary_count("dimension") : unsigned_count(token(), "dimension");
  if (dimension != 3) throw invalid("dimension " + std::to_string(dimension) + "; only 3 is supported");
  const std::uint64_t n = binary ? binary_count("vertex") : unsigned_count(token(), "vertex");
  const std::uint64_t m = binary ? binary_count("face") : unsigned_count(token(), "face");
  if (binary) binary_count("edge");
  else unsigned_count(token(), "edge");
  check_header_counts(path, n, m);

  // ASCII records are lines: the next one that is not blank or a comment,
  // without its trailing comment. Numbers past those read (normals, colours,
  // texture coordinates) are ignored.
  const auto record = [&] {
    skip();
    if (pos >= bytes.size()) throw invalid("cannot read " + where() + ": unexpected end of file");
    const std::size_t start = pos;
    while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
    std::string_view line = bytes.substr(start, pos - start);
    return line.substr(0, line.find('#'));
  };

  // The common ASCII records read in place: plain numbers, each ending in
  // white space, a comment or the end of the file. Anything else (a '+' sign,
  // a magnitude out of range, too few numbers, a bad token) returns false
  // with the output as it was and pos past white space and comments only, and
  // the record is read again by the general code below, which gives the value
  // or the message.
  const char* const end = bytes.data() + bytes.size();
  const auto ends_token = [&](const char* q) { return q == end || is_space(*q) || *q == '#'; };
  // The start of the next number on the current line, or null at its end.
  const auto next_on_line = [&](const char* q) -> const char* {
    while (q != end && *q != '\n' && is_space(*q)) ++q;
    return q == end || *q == '\n' || *q == '#' ? nullptr : q;
  };
  // Past the rest of the line (comment, extra numbers), up to its '\n'.
  const auto line_end = [&](const char* q) {
    const void* eol = std::memchr(q, '\n', static_cast<std::size_t>(end - q));
    return eol ? static_cast<const char*>(eol) : end;
  };
  const auto fast_vertex = [&](std::array<double, 4>& point, std::size_t count) {
    skip();
    const char* q = bytes.data() + pos;
    for (std::size_t c = 0; c < count; ++c) {
      q = next_on_line(q);
      if (!q) return false;
      const auto [stop, ec] = std::from_chars(q, end, point[c]);
      if (ec != std::errc() || !ends_token(stop)) return false;
      q = stop;
    }
    pos = static_cast<std::size_t>(line_end(q) - bytes.data());
    return true;
  };
  const auto fast_face = [&](std::vector<std::int64_t>& corners) {
    skip();
    const char* q = bytes.data() + pos;
    if (q == end) return false;
    std::uint64_t size = 0;
    const auto [stop, ec] = std::from_chars(q, end, size);
    if (ec != std::errc() || !ends_token(stop)) return false;
    q = stop;
    const std::size_t before = corners.size();
    for (std::uint64_t j = 0; j < size; ++j) {
      q = next_on_line(q);
      std::int64_t index = 0;
      const auto [at, err] = q ? std::from_chars(q, end, index) : std::from_chars_result{q, std::errc::invalid_argument};
      if (err != std::errc() || !ends_token(at)) {
        corners.resize(before);
        return false;
      }
      corners.push_back(index);
      q = at;
    }
    pos = static_cast<std::size_t>(line_end(q) - bytes.data());
    return true;
  };

  Soup soup;
  std::vector<std::string_view> words;  // of the current ASCII record
  // The header counts are not trusted: a vertex takes at least 6 bytes of the
  // file ("0 0 0" and a line end), a face 2 and a corner 2, so no more are
  // reserved.
  const std::uint64_t left = bytes.size() - pos;
  soup.points.reserve(std::min(n, left / 6 + 1));
  const std::size_t coordinates = homogeneous ? 4 : 3;
  record_kind = "vertex", record_count = n;
  for (std::uint64_t i = 0; i < n; ++i) {
    record_index = i;
    std::array<double, 4> p{0, 0, 0, 1};
    if (binary) {
      for (std::size_t c = 0; c < coordinates; ++c) p[c] = binary_float();
      if (normals)
        for (std::size_t c = 0; c < coordinates; ++c) binary_float();
      if (colours) {
        const std::uint32_t entries = word();
        if (entries > 4) throw invalid(where() + ": " + std::to_string(entries) + " colour entries, at most 4");
        for (std::uint32_t c = 0; c < entries; ++c) binary_float();
      }
    } else if (!fast_vertex(p, coordinates)) {
      split_words(record(), words);
      if (words.size() < coordinates)
        throw invalid("cannot read " + where() + ": " + std::to_string(words.size()) + " numbers, expected " +
                      std::to_string(coordinates));
      for (std::size_t c = 0; c < coordinates; ++c)
        if (!parse_double(words[c], p[c])) throw invalid(where() + ": not a number: " + quote_input(words[c]));
    }
    if (p[3] != 1) p[0] /= p[3], p[1] /= p[3], p[2] /= p[3];
    soup.points.push_back({p[0], p[1], p[2]});
  }

  soup.reserve_faces(std::min(m, left / 2 + 1), std::min(3 * m, left / 2 + 1));
  record_kind = "face", record_count = m;
  for (std::uint64_t f = 0; f < m; ++f) {
    record_index = f;
    if (binary) {
      const std::uint32_t size = word();
      if (size > (bytes.size() - pos) / 4)
        throw invalid("cannot read " + where() + ": " + std::to_string(size) + " vertices, past the end of the file");
      for (std::uint32_t j = 0; j < size; ++j) soup.corners.push_back(static_cast<std::int32_t>(word()));
      const std::uint32_t entries = word();
      if (entries > 4) throw invalid(where() + ": " + std::to_string(entries) + " colour entries, at most 4");
      for (std::uint32_t c = 0; c < entries; ++c) word();
    } else if (!fast_face(soup.corners)) {
      split_words(record(), words);
      std::uint64_t size = 0;
      const auto [stop, ec] = std::from_chars(words[0].data(), words[0].data() + words[0].size(), size);
      if (ec != std::errc() || stop != words[0].data() + words[0].size())
        throw invalid(where() + ": bad vertex count " + quote_input(words[0]));
      if (size > words.size() - 1)
        throw invalid("cannot read " + where() + ": " + std::to_string(size) + " vertices, " +
                      std::to_string(words.size() - 1) + " numbers on its line");
      for (std::size_t j = 1; j <= size; ++j) {
        std::int64_t index = 0;
        const std::string_view w = words[j];
        const auto [end, err] = std::from_chars(w.data(), w.data() + w.size(), index);
        if (end != w.data() + w.size() || (err != std::errc() && err != std::errc::result_out_of_range))
          throw invalid(where() + ": " + quote_input(w) + " is not a vertex index");
        if (err == std::errc::result_out_of_range) index = w[0] == '-' ? -1 : std::numeric_limits<std::int64_t>::max();
        soup.corners.push_back(index);
      }
    }
    soup.end_face();
  }
  // What follows the faces the header declares is not read: say so, since it
  // usually means a wrong count.
  skip();
  if (pos < bytes.size()) {
    std::size_t lines = 0;
    if (binary) {
      soup.warnings.push_back("ignored " + std::to_string(bytes.size() - pos) + " bytes after the " +
                              std::to_string(m) + (m == 1 ? " face" : " faces") + " the header declares");
    } else {
      for (; pos < bytes.size(); skip()) ++lines, record();
      soup.warnings.push_back("ignored " + std::to_string(lines) + (lines == 1 ? " line" : " lines") + " after the " +
                              std::to_string(m) + (m == 1 ? " face" : " faces") + " the header declares");
    }
  }
  return soup;
}

}  // namespace mrf::mesh::detail
