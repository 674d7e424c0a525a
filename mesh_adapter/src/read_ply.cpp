// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <mrf/error.hpp>

#include "mesh_readers.hpp"

namespace mrf::mesh::detail {

// PLY, parsed here: CGAL's Surface_mesh PLY reader indexes its vertex table with
// unchecked face indices and gives up on the first face add_face rejects.

namespace {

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

// Bytes of a binary value, in PlyType's order.
std::size_t ply_size(PlyType type) {
  constexpr std::size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return sizes[static_cast<int>(type)];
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
    throw Error(path_ + ": not a valid PLY file (" + printable_input(*element_) + " " + std::to_string(item_) + ": " +
                what + ")");
  }

  double read_ascii(PlyType type) {
    while (pos_ < data_.size() && is_space(data_[pos_])) ++pos_;
    if (pos_ == data_.size()) fail("unexpected end of file");
    // A plain number ending in white space or the end of the data is read in
    // place; anything else again as a whole token below, for its message.
    {
      const char* const first = data_.data() + pos_;
      const char* const last = data_.data() + data_.size();
      double value = 0;
      const auto [stop, ec] = std::from_chars(first, last, value);
      if (ec == std::errc() && (stop == last || is_space(*stop)) &&
          (type == PlyType::Float32 || type == PlyType::Float64 || value == std::floor(value))) {
        pos_ += static_cast<std::size_t>(stop - first);
        return value;
      }
    }
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    const std::string_view token = data_.substr(start, pos_ - start);
    double value = 0;
    if (!parse_double(token, value)) fail("not a number: " + quote_input(token));
    if (type != PlyType::Float32 && type != PlyType::Float64 && value != std::floor(value))
      fail("not an integer: " + quote_input(token));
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
}  // namespace

Soup read_ply(const std::string& path, std::string_view bytes) {
  const auto invalid = [&](const std::string& why) {
    return Error(path + ": not a valid PLY file (" + why + ")");
  };

  // Header: text lines up to "end_header".
  std::size_t pos = 0, line_number = 0;
  PlyFormat format = PlyFormat::Ascii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  std::vector<std::string_view> words;  // of the current header line
  while (true) {
    if (pos >= bytes.size()) throw invalid("no end_header line");
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    const std::string_view line(bytes.data() + pos, eol - pos);
    pos = std::min(eol + 1, bytes.size());
    ++line_number;
    split_words(line, words);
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
      else throw invalid(where + ": unknown format " + quote_input(words[1]));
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
      if (!ok) throw invalid(where + ": cannot parse " + quote_input(line));
      elements.back().properties.push_back(std::move(property));
    } else {
      throw invalid(where + ": unknown keyword " + quote_input(words[0]));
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
        throw invalid("header declares " + std::to_string(element.count) + " " + printable_input(element.name) +
                      " items, more than the " + std::to_string(bytes.size() - pos) +
                      " bytes after the header can hold");
      needed += element.count * item;
    }
  }

  PlyCursor cursor(path, std::string_view(bytes).substr(pos), format);
  Soup soup;
  bool have_vertices = false;
  // The counts were checked against the bytes after the header above, and a
  // list entry takes at least as many bytes as in an empty list, so reserving
  // them allocates no more than the file can fill.
  const std::uint64_t after_header = bytes.size() - pos;
  for (const PlyElement& element : elements) {
    if (element.properties.empty()) continue;  // nothing to read, however many items
    const bool is_vertex = element.name == "vertex" && !have_vertices;
    const bool is_face = element.name == "face" && soup.face_count() == 0;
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
          soup.vertex_properties.back().second.reserve(element.count);
        }
      } else if (is_face && p.is_list && !have_indices &&
                 (p.name == "vertex_indices" || p.name == "vertex_index")) {
        target[j] = -2;
        have_indices = true;
      } else if (is_face && !p.is_list) {
        target[j] = 3 + static_cast<int>(soup.face_properties.size());
        soup.face_properties.emplace_back(p.name, std::vector<double>());
        soup.face_properties.back().second.reserve(element.count);
      }
    }
    if (is_vertex) {
      if (coordinates != 3) throw invalid("the vertex element lacks one of x, y, z");
      have_vertices = true;
      soup.points.reserve(element.count);
    }
    if (is_face) {
      if (!have_indices) throw invalid("the face element has no vertex_indices list");
      // Room for triangles, as far as the file can hold their indices.
      std::uint64_t index_bytes = 2;
      for (std::size_t j = 0; j < element.properties.size(); ++j)
        if (target[j] == -2 && format != PlyFormat::Ascii) index_bytes = ply_size(element.properties[j].type);
      soup.reserve_faces(element.count, std::min(3 * element.count, after_header / index_bytes));
    }

    for (std::uint64_t item = 0; item < element.count; ++item) {
      cursor.at(element.name, item);
      std::array<double, 3> point{0, 0, 0};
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
          throw invalid(printable_input(element.name) + " " + std::to_string(item) + ": bad list size");
        for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(count); ++k) {
          const double value = cursor.read(p.type);
          if (target[j] != -2) continue;
          if (!(std::abs(value) < 9e18))
            throw invalid("face " + std::to_string(item) + ": bad vertex index");
          soup.corners.push_back(static_cast<std::int64_t>(value));
        }
      }
      if (is_vertex) soup.points.push_back(point);
      if (is_face) soup.end_face();
    }
  }
  if (!have_vertices) throw invalid("no vertex element");
  return soup;
}

}  // namespace mrf::mesh::detail

namespace mrf::mesh {
namespace {

template <class Index>
std::vector<std::string> ply_property_names(const SurfaceMesh& mesh, std::string_view prefix) {
  std::vector<std::string> names;
  for (const std::string& name : mesh.properties<Index>())
    if (name.starts_with(prefix)) names.push_back(name.substr(prefix.size()));
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

std::vector<std::string> ply_vertex_property_names(const SurfaceMesh& mesh) {
  return ply_property_names<SurfaceMesh::Vertex_index>(mesh, ply_property_prefix);
}

std::vector<std::string> ply_face_property_names(const SurfaceMesh& mesh) {
  return ply_property_names<SurfaceMesh::Face_index>(mesh, ply_face_property_prefix);
}

}  // namespace mrf::mesh
