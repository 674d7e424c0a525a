// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/read_mesh.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>
#include <utility>

#include <CGAL/exceptions.h>

#include <mrf/error.hpp>
#include <mrf/memory_limit.hpp>

namespace mrf::mesh {
namespace {

namespace fs = std::filesystem;

/// What every reader produces before it becomes a halfedge mesh.
struct Soup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::int64_t>> faces;
  /// Per-vertex scalar properties (PLY only), each with #points values.
  std::vector<std::pair<std::string, std::vector<double>>> vertex_properties;
  /// Per-face scalar properties (PLY only), each with #faces values.
  std::vector<std::pair<std::string, std::vector<double>>> face_properties;
  /// Problems that did not stop reading.
  std::vector<std::string> warnings;
};

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  std::string data;
  if (!ec) {
    check_fits_in_memory(path + ": a file of " + std::to_string(size) + " bytes", size, 1);
    data.resize(static_cast<std::size_t>(size));
    in.read(data.data(), static_cast<std::streamsize>(size));
    data.resize(static_cast<std::size_t>(in.gcount()));
  }
  // Whatever is left (the size was unknown, or the file grew): read to the end.
  std::ostringstream rest;
  if (in && in.peek() != std::char_traits<char>::eof()) {
    rest << in.rdbuf();
    data += std::move(rest).str();
  }
  if (in.bad()) throw Error(path + ": read error");
  return data;
}

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// A piece of the input quoted in a message: at most 40 characters, and any byte
// that is not printable ASCII shown as '?', so that messages stay one line.
std::string printable(std::string_view text) {
  std::string s;
  for (const char c : text.substr(0, 40)) s += c >= 0x20 && c < 0x7f ? c : '?';
  if (text.size() > 40) s += "...";
  return s;
}
std::string quoted(std::string_view text) { return quote_input(text); }

// Least memory one vertex and one face of a file cost while reading: the
// point (or index list) in the soup plus its halfedge-mesh record.
constexpr std::uint64_t bytes_per_vertex = 2 * 3 * sizeof(double);
constexpr std::uint64_t bytes_per_face = sizeof(std::vector<std::int64_t>);

// Refuses header counts that cannot fit in memory before anything is allocated.
void check_header_counts(const std::string& path, std::uint64_t vertices, std::uint64_t faces) {
  check_fits_in_memory(path + ": header declares " + std::to_string(vertices) + " vertices", vertices,
                       bytes_per_vertex);
  check_fits_in_memory(path + ": header declares " + std::to_string(faces) + " faces", faces, bytes_per_face);
}

// ---------------------------------------------------------------------------
// Shared tokenising for the text formats (PLY ASCII, OBJ, STL ASCII).

bool parse_double(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
  const auto [stop, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec == std::errc::result_out_of_range && stop == token.data() + token.size()) {
    value = std::numeric_limits<double>::infinity();  // caught by the finiteness check
    return true;
  }
  return ec == std::errc() && stop == token.data() + token.size();
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) return words;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    words.push_back(line.substr(start, i - start));
  }
}

// ---------------------------------------------------------------------------
// OFF, parsed here: ASCII and binary, with the ST, C, N, 4 and n prefixes of
// the keyword (COFF, NOFF, 4OFF, STCNOFF...). CGAL's File_scanner_OFF, used
// before, computes a halfedge count from the header counts in int arithmetic
// (overflow for counts in the billions), takes a negative binary vertex count
// as a huge one, and converts face entries read as doubles to size_t (negative
// or huge ones are undefined behaviour; fuzzing found the first and the last).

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
      throw invalid(std::string("header: bad ") + what + " count " + quoted(t));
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
  if (keyword.substr(k) != "OFF") throw invalid("no OFF keyword, found " + quoted(keyword));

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

  Soup soup;
  // The header counts are not trusted: a vertex takes at least 6 bytes of the
  // file ("0 0 0" and a line end) and a face 2, so no more are reserved.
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
    } else {
      const auto words = split_words(record());
      if (words.size() < coordinates)
        throw invalid("cannot read " + where() + ": " + std::to_string(words.size()) + " numbers, expected " +
                      std::to_string(coordinates));
      for (std::size_t c = 0; c < coordinates; ++c)
        if (!parse_double(words[c], p[c])) throw invalid(where() + ": not a number: " + quoted(words[c]));
    }
    if (p[3] != 1) p[0] /= p[3], p[1] /= p[3], p[2] /= p[3];
    soup.points.push_back({p[0], p[1], p[2]});
  }

  soup.faces.reserve(std::min(m, left / 2 + 1));
  record_kind = "face", record_count = m;
  for (std::uint64_t f = 0; f < m; ++f) {
    record_index = f;
    std::vector<std::int64_t> face;
    if (binary) {
      const std::uint32_t size = word();
      if (size > (bytes.size() - pos) / 4)
        throw invalid("cannot read " + where() + ": " + std::to_string(size) + " vertices, past the end of the file");
      for (std::uint32_t j = 0; j < size; ++j) face.push_back(static_cast<std::int32_t>(word()));
      const std::uint32_t entries = word();
      if (entries > 4) throw invalid(where() + ": " + std::to_string(entries) + " colour entries, at most 4");
      for (std::uint32_t c = 0; c < entries; ++c) word();
    } else {
      const auto words = split_words(record());
      std::uint64_t size = 0;
      const auto [stop, ec] = std::from_chars(words[0].data(), words[0].data() + words[0].size(), size);
      if (ec != std::errc() || stop != words[0].data() + words[0].size())
        throw invalid(where() + ": bad vertex count " + quoted(words[0]));
      if (size > words.size() - 1)
        throw invalid("cannot read " + where() + ": " + std::to_string(size) + " vertices, " +
                      std::to_string(words.size() - 1) + " numbers on its line");
      for (std::size_t j = 1; j <= size; ++j) {
        std::int64_t index = 0;
        const std::string_view w = words[j];
        const auto [end, err] = std::from_chars(w.data(), w.data() + w.size(), index);
        if (end != w.data() + w.size() || (err != std::errc() && err != std::errc::result_out_of_range))
          throw invalid(where() + ": " + quoted(w) + " is not a vertex index");
        if (err == std::errc::result_out_of_range) index = w[0] == '-' ? -1 : std::numeric_limits<std::int64_t>::max();
        face.push_back(index);
      }
    }
    soup.faces.push_back(std::move(face));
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

// ---------------------------------------------------------------------------
// PLY, parsed here: CGAL's Surface_mesh PLY reader indexes its vertex table with
// unchecked face indices and gives up on the first face add_face rejects.

enum class PlyType { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

bool ply_type(std::string_view name, PlyType& type) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::Uint8},
      {"uint8", PlyType::Uint8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::Uint16}, {"uint16", PlyType::Uint16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::Uint32},     {"uint32", PlyType::Uint32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [n, t] : names)
    if (n == name) return type = t, true;
  return false;
}

std::size_t ply_size(PlyType type) {
  switch (type) {
    case PlyType::Int8: case PlyType::Uint8: return 1;
    case PlyType::Int16: case PlyType::Uint16: return 2;
    case PlyType::Int32: case PlyType::Uint32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type;
  bool is_list = false;
  PlyType count_type = PlyType::Uint8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

/// Reads successive PLY values from the data section.
class PlyCursor {
 public:
  PlyCursor(const std::string& path, std::string_view data, PlyFormat format)
      : path_(path), data_(data), format_(format) {}

  /// Sets the element item named in error messages.
  void at(const std::string& element, std::uint64_t item) { element_ = &element, item_ = item; }

  double read(PlyType type) {
    return format_ == PlyFormat::Ascii ? read_ascii(type) : read_binary(type);
  }

  bool at_end() const { return pos_ >= data_.size(); }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path_ + ": not a valid PLY file (" + printable(*element_) + " " + std::to_string(item_) + ": " +
                what + ")");
  }

  double read_ascii(PlyType type) {
    while (pos_ < data_.size() && is_space(data_[pos_])) ++pos_;
    if (pos_ == data_.size()) fail("unexpected end of file");
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    const std::string_view token = data_.substr(start, pos_ - start);
    double value = 0;
    if (!parse_double(token, value)) fail("not a number: " + quoted(token));
    if (type != PlyType::Float32 && type != PlyType::Float64 && value != std::floor(value))
      fail("not an integer: " + quoted(token));
    return value;
  }

  template <typename T>
  T take() {
    std::array<char, sizeof(T)> bytes;
    std::memcpy(bytes.data(), data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    const bool big = format_ == PlyFormat::BinaryBig;
    if (big != (std::endian::native == std::endian::big)) std::reverse(bytes.begin(), bytes.end());
    T value;
    std::memcpy(&value, bytes.data(), sizeof(T));
    return value;
  }

  double read_binary(PlyType type) {
    if (data_.size() - pos_ < ply_size(type)) fail("unexpected end of file");
    switch (type) {
      case PlyType::Int8: return take<std::int8_t>();
      case PlyType::Uint8: return take<std::uint8_t>();
      case PlyType::Int16: return take<std::int16_t>();
      case PlyType::Uint16: return take<std::uint16_t>();
      case PlyType::Int32: return take<std::int32_t>();
      case PlyType::Uint32: return take<std::uint32_t>();
      case PlyType::Float32: return take<float>();
      case PlyType::Float64: return take<double>();
    }
    return 0;
  }

  const std::string& path_;
  std::string_view data_;
  PlyFormat format_;
  std::size_t pos_ = 0;
  const std::string* element_ = nullptr;
  std::uint64_t item_ = 0;
};

Soup read_ply(const std::string& path, std::string_view bytes) {
  const auto invalid = [&](const std::string& why) {
    return Error(path + ": not a valid PLY file (" + why + ")");
  };

  // Header: text lines up to "end_header".
  std::size_t pos = 0, line_number = 0;
  PlyFormat format = PlyFormat::Ascii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  while (true) {
    if (pos >= bytes.size()) throw invalid("no end_header line");
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    const std::string_view line(bytes.data() + pos, eol - pos);
    pos = std::min(eol + 1, bytes.size());
    ++line_number;
    const auto words = split_words(line);
    if (line_number == 1) {
      if (words.size() != 1 || words[0] != "ply") throw invalid("first line is not 'ply'");
      continue;
    }
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    const std::string where = "header line " + std::to_string(line_number);
    if (words[0] == "end_header") break;
    if (words[0] == "format") {
      if (words.size() < 2) throw invalid(where + ": format without a name");
      if (words[1] == "ascii") format = PlyFormat::Ascii;
      else if (words[1] == "binary_little_endian") format = PlyFormat::BinaryLittle;
      else if (words[1] == "binary_big_endian") format = PlyFormat::BinaryBig;
      else throw invalid(where + ": unknown format " + quoted(words[1]));
      have_format = true;
    } else if (words[0] == "element") {
      std::uint64_t count = 0;
      if (words.size() != 3 ||
          std::from_chars(words[2].data(), words[2].data() + words[2].size(), count).ptr !=
              words[2].data() + words[2].size())
        throw invalid(where + ": expected 'element NAME COUNT'");
      elements.push_back({std::string(words[1]), count, {}});
    } else if (words[0] == "property") {
      if (elements.empty()) throw invalid(where + ": property before any element");
      PlyProperty property;
      bool ok;
      if (words.size() == 5 && words[1] == "list") {
        ok = ply_type(words[2], property.count_type) && ply_type(words[3], property.type);
        property.is_list = true;
        property.name = words[4];
      } else {
        ok = words.size() == 3 && ply_type(words[1], property.type);
        property.name = words.size() == 3 ? words[2] : "";
      }
      if (!ok) throw invalid(where + ": cannot parse " + quoted(line));
      elements.back().properties.push_back(std::move(property));
    } else {
      throw invalid(where + ": unknown keyword " + quoted(words[0]));
    }
  }
  if (!have_format) throw invalid("no format line");

  // Counts the file cannot hold fail here, before anything is allocated: first
  // against memory, then against the bytes after the header (ASCII values take
  // at least two bytes with their separator, binary ones their size).
  {
    std::uint64_t vertices = 0, faces = 0;
    for (const PlyElement& element : elements) {
      if (element.name == "vertex" && vertices == 0) vertices = element.count;
      if (element.name == "face" && faces == 0) faces = element.count;
    }
    check_header_counts(path, vertices, faces);
    const std::uint64_t slack = format == PlyFormat::Ascii ? 1 : 0;  // no separator after the last value
    const std::uint64_t available = bytes.size() - pos + slack;
    std::uint64_t needed = 0;
    for (const PlyElement& element : elements) {
      std::uint64_t item = 0;
      for (const PlyProperty& p : element.properties)
        item += format == PlyFormat::Ascii ? 2 : ply_size(p.is_list ? p.count_type : p.type);
      if (item == 0) continue;
      if (element.count > (available - needed) / item)
        throw invalid("header declares " + std::to_string(element.count) + " " + printable(element.name) +
                      " items, more than the " + std::to_string(bytes.size() - pos) +
                      " bytes after the header can hold");
      needed += element.count * item;
    }
  }

  PlyCursor cursor(path, std::string_view(bytes).substr(pos), format);
  Soup soup;
  bool have_vertices = false;
  const std::uint64_t reserve_cap = 1 << 20;  // the header count is not trusted
  for (const PlyElement& element : elements) {
    if (element.properties.empty()) continue;  // nothing to read, however many items
    const bool is_vertex = element.name == "vertex" && !have_vertices;
    const bool is_face = element.name == "face" && soup.faces.empty();
    // Where each property goes: 0..2 coordinates, 3+k vertex (or face)
    // property k, -2 face indices, -1 nowhere.
    std::vector<int> target(element.properties.size(), -1);
    int coordinates = 0;
    bool have_indices = false;
    for (std::size_t j = 0; j < element.properties.size(); ++j) {
      const PlyProperty& p = element.properties[j];
      if (is_vertex && !p.is_list) {
        if (p.name == "x" || p.name == "y" || p.name == "z") {
          target[j] = p.name[0] - 'x';
          ++coordinates;
        } else {
          target[j] = 3 + static_cast<int>(soup.vertex_properties.size());
          soup.vertex_properties.emplace_back(p.name, std::vector<double>());
          soup.vertex_properties.back().second.reserve(std::min(element.count, reserve_cap));
        }
      } else if (is_face && p.is_list && !have_indices &&
                 (p.name == "vertex_indices" || p.name == "vertex_index")) {
        target[j] = -2;
        have_indices = true;
      } else if (is_face && !p.is_list) {
        target[j] = 3 + static_cast<int>(soup.face_properties.size());
        soup.face_properties.emplace_back(p.name, std::vector<double>());
        soup.face_properties.back().second.reserve(std::min(element.count, reserve_cap));
      }
    }
    if (is_vertex) {
      if (coordinates != 3) throw invalid("the vertex element lacks one of x, y, z");
      have_vertices = true;
      soup.points.reserve(std::min(element.count, reserve_cap));
    }
    if (is_face) {
      if (!have_indices) throw invalid("the face element has no vertex_indices list");
      soup.faces.reserve(std::min(element.count, reserve_cap));
    }

    for (std::uint64_t item = 0; item < element.count; ++item) {
      cursor.at(element.name, item);
      std::array<double, 3> point{0, 0, 0};
      std::vector<std::int64_t> face;
      for (std::size_t j = 0; j < element.properties.size(); ++j) {
        const PlyProperty& p = element.properties[j];
        if (!p.is_list) {
          const double value = cursor.read(p.type);
          if (target[j] >= 3)
            (is_vertex ? soup.vertex_properties : soup.face_properties)[target[j] - 3].second.push_back(value);
          else if (target[j] >= 0) point[target[j]] = value;
          continue;
        }
        const double count = cursor.read(p.count_type);
        // A list cannot be longer than the file; this also rejects garbage counts.
        if (!(count >= 0 && count <= double(bytes.size())))
          throw invalid(printable(element.name) + " " + std::to_string(item) + ": bad list size");
        for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(count); ++k) {
          const double value = cursor.read(p.type);
          if (target[j] != -2) continue;
          if (!(std::abs(value) < 9e18))
            throw invalid("face " + std::to_string(item) + ": bad vertex index");
          face.push_back(static_cast<std::int64_t>(value));
        }
      }
      if (is_vertex) soup.points.push_back(point);
      if (is_face) soup.faces.push_back(std::move(face));
    }
  }
  if (!have_vertices) throw invalid("no vertex element");
  return soup;
}

// ---------------------------------------------------------------------------
// OBJ, parsed here: CGAL's reader accepts the index one past the last vertex,
// splits face corners on ' ' only, and rejects files without faces.

Soup read_obj(const std::string& path, std::string_view bytes) {
  Soup soup;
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
    const auto words = split_words(line);
    if (words.empty()) continue;
    if (words[0] == "v") {
      std::array<double, 3> p;
      if (words.size() < 4) throw fail("vertex with fewer than 3 coordinates");
      for (int k = 0; k < 3; ++k)
        if (!parse_double(words[k + 1], p[k]))
          throw fail("not a number: " + quoted(words[k + 1]));
      soup.points.push_back(p);
    } else if (words[0] == "f") {
      std::vector<std::int64_t> face;
      for (std::size_t k = 1; k < words.size(); ++k) {
        const std::string_view corner = words[k].substr(0, words[k].find('/'));  // v/vt/vn
        std::int64_t index = 0;
        const auto [stop, ec] = std::from_chars(corner.data(), corner.data() + corner.size(), index);
        if (ec != std::errc() || stop != corner.data() + corner.size() || index == 0)
          throw fail("bad face vertex " + quoted(words[k]));
        // Negative indices count back from the last vertex read so far.
        face.push_back(index > 0 ? index - 1 : static_cast<std::int64_t>(soup.points.size()) + index);
      }
      soup.faces.push_back(std::move(face));
    }
    // Anything else (vt, vn, g, o, s, usemtl, l, p, comments...) carries no
    // vertex or face of the surface.
  }
  return soup;
}

// ---------------------------------------------------------------------------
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
                      ": not a number: " + quoted(words[i]) + ")");
      ++count;
    }
    if (count != 3)
      throw Error(path + ": not a valid STL file (facet " + std::to_string(t) + " has " +
                  std::to_string(count) + " vertices)");
    add_triangle(corners, t++);
  }
  return soup;
}

// ---------------------------------------------------------------------------

MeshInput build_mesh(const std::string& path, Soup soup) {
  MeshInput input;
  input.path = path;
  input.warnings = std::move(soup.warnings);
  const std::size_t n = soup.points.size();
  if (n == 0) throw Error(path + ": no vertices");
  if (n >= std::numeric_limits<std::uint32_t>::max()) throw Error(path + ": too many vertices");

  SurfaceMesh& mesh = input.mesh;
  mesh.reserve(static_cast<SurfaceMesh::size_type>(n), 0, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = soup.points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(path + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
    mesh.add_vertex(Point(p[0], p[1], p[2]));
  }
  for (const auto& [name, values] : soup.vertex_properties) {
    auto [map, created] = mesh.add_property_map<SurfaceMesh::Vertex_index, double>(
        std::string(ply_property_prefix) + name, 0.0);
    if (!created) {
      input.warnings.push_back("PLY vertex property '" + name + "' is repeated; the first is kept");
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) map[SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(i))] = values[i];
  }

  std::size_t degenerate = 0, rejected = 0, first_degenerate = 0, first_rejected = 0;
  std::vector<SurfaceMesh::Vertex_index> corners;
  std::vector<std::size_t> kept;  // file index of each face of the mesh
  kept.reserve(soup.faces.size());
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    corners.clear();
    for (std::int64_t v : soup.faces[f]) {
      if (v < 0 || static_cast<std::uint64_t>(v) >= n)
        throw Error(path + ": face " + std::to_string(f) + " has vertex index " + std::to_string(v) +
                    ", out of range [0, " + std::to_string(n) + ")");
      corners.emplace_back(static_cast<SurfaceMesh::size_type>(v));
    }
    std::vector<SurfaceMesh::Vertex_index> distinct = corners;
    std::sort(distinct.begin(), distinct.end());
    const auto skip = [&] {
      SkippedFace& s = input.skipped_faces.emplace_back();
      s.index = f;
      for (const auto v : corners) s.vertices.push_back(static_cast<std::uint32_t>(v.idx()));
    };
    if (distinct.size() < 3 || std::adjacent_find(distinct.begin(), distinct.end()) != distinct.end()) {
      if (degenerate++ == 0) first_degenerate = f;
      skip();
      continue;
    }
    if (mesh.add_face(corners) != SurfaceMesh::null_face()) {
      kept.push_back(f);
    } else {
      if (rejected++ == 0) first_rejected = f;
      skip();
    }
  }
  for (const auto& [name, values] : soup.face_properties) {
    auto [map, created] = mesh.add_property_map<SurfaceMesh::Face_index, double>(
        std::string(ply_face_property_prefix) + name, 0.0);
    if (!created) {
      input.warnings.push_back("PLY face property '" + name + "' is repeated; the first is kept");
      continue;
    }
    for (std::size_t i = 0; i < kept.size(); ++i)
      map[SurfaceMesh::Face_index(static_cast<SurfaceMesh::size_type>(i))] = values[kept[i]];
  }
  if (degenerate > 0)
    input.warnings.push_back("skipped " + std::to_string(degenerate) +
                             (degenerate == 1 ? " face" : " faces") +
                             " with fewer than 3 distinct vertices (first: face " +
                             std::to_string(first_degenerate) + ")");
  if (rejected > 0)
    input.warnings.push_back("skipped " + std::to_string(rejected) +
                             (rejected == 1 ? " face that" : " faces that") +
                             " would make the mesh non-manifold or inconsistently oriented (first: face " +
                             std::to_string(first_rejected) + ")");
  return input;
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string format_name(std::string ext) {
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return ext.substr(1);
}

}  // namespace

namespace {

using Reader = Soup (*)(const std::string&, std::string_view);

// The reader of a format given as an extension (".off", "off", ".PLY"...), or null.
Reader reader_for(std::string_view format, std::string& ext) {
  ext = std::string(format);
  if (!ext.empty() && ext[0] != '.') ext.insert(ext.begin(), '.');
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".off") return &read_off;
  if (ext == ".ply") return &read_ply;
  if (ext == ".obj") return &read_obj;
  if (ext == ".stl") return &read_stl;
  return nullptr;
}

MeshInput parse_mesh(const std::string& path, const std::string& ext, Reader reader, std::string_view data) {
  try {
    return build_mesh(path, reader(path, data));
  } catch (const Error&) {
    throw;
  } catch (const CGAL::Failure_exception& e) {
    // CGAL assertions are exceptions by default; garbage input must not crash.
    const std::string reason = e.message().empty() ? e.expression() : e.message();
    throw Error(path + ": not a valid " + format_name(ext) + " file (CGAL: " + reason + ")");
  } catch (const std::bad_alloc&) {
    throw Error(path + ": out of memory while reading");
  } catch (const std::exception& e) {
    throw Error(path + ": cannot read (" + std::string(e.what()) + ")");
  }
}

}  // namespace

MeshInput read_mesh(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a folder, not a mesh file");
  std::string ext;
  const Reader reader = reader_for(lower_extension(path), ext);
  if (!reader) throw Error(path + ": unknown mesh format '" + ext + "' (known: .off, .ply, .obj, .stl)");
  std::string data;
  try {
    data = read_bytes(path);
  } catch (const std::bad_alloc&) {
    throw Error(path + ": out of memory while reading");
  }
  return parse_mesh(path, ext, reader, data);
}

MeshInput read_mesh_data(std::string_view data, std::string_view format, const std::string& name) {
  std::string ext;
  const Reader reader = reader_for(format, ext);
  if (!reader) throw Error(name + ": unknown mesh format '" + ext + "' (known: .off, .ply, .obj, .stl)");
  return parse_mesh(name, ext, reader, data);
}

std::vector<std::string> ply_vertex_property_names(const SurfaceMesh& mesh) {
  std::vector<std::string> names;
  for (const std::string& name : mesh.properties<SurfaceMesh::Vertex_index>())
    if (name.starts_with(ply_property_prefix)) names.push_back(name.substr(ply_property_prefix.size()));
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> ply_face_property_names(const SurfaceMesh& mesh) {
  std::vector<std::string> names;
  for (const std::string& name : mesh.properties<SurfaceMesh::Face_index>())
    if (name.starts_with(ply_face_property_prefix))
      names.push_back(name.substr(ply_face_property_prefix.size()));
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace mrf::mesh
