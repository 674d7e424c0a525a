// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/write_labelled_mesh.hpp>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <ostream>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/mesh/palette.hpp>
#include <mrf/text_io.hpp>

namespace mrf::mesh {
namespace {

// Appends the little-endian bytes of value.
template <typename T>
void put_binary(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

template <typename T>
void put_text(std::string& out, T value) {
  char digits[32];
  // Shortest form that reads back to the same double.
  const auto [stop, ec] = std::to_chars(digits, digits + sizeof digits, value);
  out.append(digits, stop);
}

}  // namespace

void write_labelled_ply(const std::string& path, const SurfaceMesh& mesh,
                       std::span<const std::uint8_t> vertex_labels, bool binary) {
  if (mesh.has_garbage()) throw Error(path + ": cannot write a mesh with removed elements");
  const std::size_t n = mesh.number_of_vertices();
  if (vertex_labels.size() != n)
    throw Error(path + ": " + std::to_string(vertex_labels.size()) + " labels for " +
                std::to_string(n) + " vertices");
  for (const auto f : mesh.faces())
    if (mesh.degree(f) > 255)
      throw Error(path + ": face " + std::to_string(f.idx()) + " has more than 255 vertices");

  // Built in memory first so that the atomic writer sees one block.
  std::string body;
  body.reserve(n * (binary ? 31 : 48) + mesh.number_of_faces() * (binary ? 13 : 16));
  for (const auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    const std::uint8_t label = vertex_labels[v.idx()];
    const auto rgb = label_colour(label);
    if (binary) {
      put_binary(body, p.x()), put_binary(body, p.y()), put_binary(body, p.z());
      body.append(reinterpret_cast<const char*>(rgb.data()), 3);
      put_binary(body, std::int32_t(label));
    } else {
      for (double c : {p.x(), p.y(), p.z()}) put_text(body, c), body += ' ';
      for (unsigned c : rgb) put_text(body, c), body += ' ';
      put_text(body, unsigned(label)), body += '\n';
    }
  }
  std::vector<std::int32_t> corners;
  for (const auto f : mesh.faces()) {
    corners.clear();
    for (const auto v : mesh.vertices_around_face(mesh.halfedge(f)))
      corners.push_back(static_cast<std::int32_t>(v.idx()));
    if (binary) {
      body.push_back(static_cast<char>(corners.size()));
      for (std::int32_t c : corners) put_binary(body, c);
    } else {
      put_text(body, corners.size());
      for (std::int32_t c : corners) body += ' ', put_text(body, c);
      body += '\n';
    }
  }

  const std::string header = std::string("ply\nformat ") +
                             (binary ? "binary_little_endian" : "ascii") +
                             " 1.0\ncomment meshmrf vertex labels\nelement vertex " +
                             std::to_string(n) +
                             "\nproperty double x\nproperty double y\nproperty double z\n"
                             "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                             "property int label\nelement face " +
                             std::to_string(mesh.number_of_faces()) +
                             "\nproperty list uchar int vertex_indices\nend_header\n";
  write_file_atomically(
      path,
      [&](std::ostream& os) {
        os.write(header.data(), static_cast<std::streamsize>(header.size()));
        os.write(body.data(), static_cast<std::streamsize>(body.size()));
      },
      true);
}

}  // namespace mrf::mesh
