// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Helpers shared by the mesh I/O tests: a temporary folder, byte builders for
// binary files, a hand-built sphere, and error-message capture.

#include <stdlib.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <mrf/error.hpp>
#include <mrf/mesh/surface_mesh.hpp>

#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace mrf::mesh::io_test {

namespace fs = std::filesystem;

using mrf::test::error_of;
using mrf::test::TempDir;
inline std::string slurp(const std::string& path) { return mrf::test::read_text(path); }

// Awkward coordinates (1/3, 1e-300, -1e300), a quad, a triangle and an isolated
// vertex: vertices 0..5, faces (0 1 2 3) and (1 4 2); edges 01 03 12 14 23 24.
inline SurfaceMesh sample_mesh() {
  using VI = SurfaceMesh::Vertex_index;
  SurfaceMesh m;
  const double c[6][3] = {{0.1, 0.2, 0.3}, {1.0 / 3, 0, 0}, {1, 1, 1e-300}, {0, 1, -1e300}, {2, 0.5, 0}, {7, 8, 9}};
  for (const auto& p : c) m.add_vertex(Point(p[0], p[1], p[2]));
  m.add_face(VI(0), VI(1), VI(2), VI(3));
  m.add_face(VI(1), VI(4), VI(2));
  return m;
}

// Little- or big-endian binary records.
class Bytes {
 public:
  explicit Bytes(bool big_endian = false) : big_(big_endian) {}
  Bytes& text(const std::string& s) {
    data_ += s;
    return *this;
  }
  template <typename T>
  Bytes& put(T value) {
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_ != (std::endian::native == std::endian::big))
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    data_.append(b, sizeof(T));
    return *this;
  }
  const std::string& str() const { return data_; }

 private:
  bool big_;
  std::string data_;
};

// Icosahedron with each triangle split in 4 `levels` times, projected to the
// sphere of radius r; faces counter-clockwise seen from outside.
inline SurfaceMesh test_sphere(int levels, double r) {
  std::vector<std::array<double, 3>> p;
  std::vector<std::array<std::size_t, 3>> t;
  const double g = (1 + std::sqrt(5.0)) / 2;
  p = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
       {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  t = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
       {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
       {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> middle;
    const auto mid = [&](std::size_t a, std::size_t b) {
      const auto key = std::minmax(a, b);
      const auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      p.push_back({(p[a][0] + p[b][0]) / 2, (p[a][1] + p[b][1]) / 2, (p[a][2] + p[b][2]) / 2});
      return middle[key] = p.size() - 1;
    };
    std::vector<std::array<std::size_t, 3>> next;
    for (const auto& [a, b, c] : t) {
      const std::size_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    t = std::move(next);
  }
  SurfaceMesh mesh;
  for (auto& q : p) {
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    mesh.add_vertex(Point(r * q[0] / len, r * q[1] / len, r * q[2] / len));
  }
  for (const auto& [a, b, c] : t)
    if (mesh.add_face(SurfaceMesh::Vertex_index(a), SurfaceMesh::Vertex_index(b),
                      SurfaceMesh::Vertex_index(c)) == SurfaceMesh::null_face())
      throw std::runtime_error("test_sphere: add_face failed");
  return mesh;
}

inline std::string data_file(const std::string& name) { return std::string(mrf::test::data_dir()) + "/" + name; }

}  // namespace mrf::mesh::io_test
