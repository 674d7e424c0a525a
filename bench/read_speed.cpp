// SPDX-License-Identifier: GPL-3.0-or-later
// Parsing speed of the text inputs: a million-row attribute file and a mesh in
// every format read_mesh reads.
//
//   bench_read_speed [MESH] [REPEATS] [FOLDER]    (default: bunny00.off, 5)
//   bench_read_speed --digest FILE...
//
// Writes a 1,000,000-row, 3-column attribute file to the temporary folder and
// reads it REPEATS times with mrf::read_matrix_file; then writes MESH (a
// triangle mesh) as ASCII OFF, ASCII PLY, binary PLY, OBJ, ASCII STL and
// binary STL there and reads each REPEATS times
// with mrf::mesh::read_mesh; prints the best time and MB/s of each. With a
// FOLDER the mesh files are written there and kept.
//
// --digest prints, per FILE, a hash of what read_mesh makes of it (the bits of
// every coordinate, the faces, the halfedge connectivity, the PLY properties,
// the skipped faces and the warnings) or its error message: two builds read the same files identically
// when their digests are equal.

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/text_io.hpp>

namespace {

namespace fs = std::filesystem;
using mrf::mesh::SurfaceMesh;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <class F>
double best_of(int repeats, F&& f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = now();
    f();
    best = std::min(best, now() - t0);
  }
  return best;
}

// FNV-1a over 64-bit words.
struct Digest {
  std::uint64_t h = 14695981039346656037ull;
  void add(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xff)) * 1099511628211ull;
  }
  void add(double v) { add(std::bit_cast<std::uint64_t>(v)); }
  void add(const std::string& s) {
    add(std::uint64_t(s.size()));
    for (unsigned char c : s) add(std::uint64_t(c));
  }
};

int digest(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    try {
      const mrf::mesh::MeshInput in = mrf::mesh::read_mesh(argv[i]);
      const SurfaceMesh& m = in.mesh;
      Digest d;
      d.add(std::uint64_t(m.number_of_vertices()));
      for (const auto v : m.vertices())
        for (int c = 0; c < 3; ++c) d.add(m.point(v)[c]);
      d.add(std::uint64_t(m.number_of_faces()));
      for (const auto f : m.faces()) {
        d.add(std::uint64_t(f.idx()));
        for (const auto v : m.vertices_around_face(m.halfedge(f))) d.add(std::uint64_t(v.idx()));
      }
      for (const std::string& name : mrf::mesh::ply_vertex_property_names(m)) {
        d.add(name);
        const auto map = m.property_map<SurfaceMesh::Vertex_index, double>(
            std::string(mrf::mesh::ply_property_prefix) + name);
        for (const auto v : m.vertices()) d.add(map.first[v]);
      }
      for (const std::string& name : mrf::mesh::ply_face_property_names(m)) {
        d.add(name);
        const auto map = m.property_map<SurfaceMesh::Face_index, double>(
            std::string(mrf::mesh::ply_face_property_prefix) + name);
        for (const auto f : m.faces()) d.add(map.first[f]);
      }
      // The whole halfedge structure, so that iteration orders (around a
      // vertex, along a border, over the edges) are compared too.
      d.add(std::uint64_t(m.number_of_halfedges()));
      for (const auto h : m.halfedges()) {
        d.add(std::uint64_t(m.target(h).idx()));
        d.add(std::uint64_t(m.next(h).idx()));
        d.add(std::uint64_t(m.prev(h).idx()));
        d.add(std::uint64_t(m.face(h).idx()));
      }
      for (const auto v : m.vertices()) d.add(std::uint64_t(m.halfedge(v).idx()));
      for (const auto f : m.faces()) d.add(std::uint64_t(m.halfedge(f).idx()));
      for (const auto& s : in.skipped_faces) {
        d.add(std::uint64_t(s.index));
        for (const auto v : s.vertices) d.add(std::uint64_t(v));
      }
      for (const std::string& w : in.warnings) d.add(w);
      std::printf("%s: %zu vertices, %zu faces, %zu warnings, digest %016llx\n", argv[i],
                  std::size_t(m.number_of_vertices()), std::size_t(m.number_of_faces()), in.warnings.size(),
                  static_cast<unsigned long long>(d.h));
    } catch (const mrf::Error& e) {
      std::printf("%s: error: %s\n", argv[i], e.what());
    }
  }
  return 0;
}

using Points = std::vector<std::array<double, 3>>;
using Triangles = std::vector<std::array<std::uint32_t, 3>>;

// The files of each format, written here: numbers in their shortest exact
// form, binary values little-endian (float coordinates, as scanners write).
void put(std::string& out, double v) {
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}
// "A B C" of a triangle's indices plus base.
void put_indices(std::string& out, const std::array<std::uint32_t, 3>& t, unsigned long long base) {
  char buf[24];
  for (int k = 0; k < 3; ++k) {
    if (k > 0) out += ' ';
    out.append(buf, std::to_chars(buf, buf + sizeof buf, t[k] + base).ptr);
  }
}
void put_point(std::string& out, const std::array<double, 3>& p) {
  put(out, p[0]), out += ' ', put(out, p[1]), out += ' ', put(out, p[2]);
}
template <class T>
void put_binary(std::string& out, T v) {
  static_assert(std::endian::native == std::endian::little);
  char buf[sizeof(T)];
  std::memcpy(buf, &v, sizeof(T));
  out.append(buf, sizeof(T));
}

std::string write_off(const Points& points, const Triangles& triangles) {
  std::string out = "OFF\n" + std::to_string(points.size()) + " " + std::to_string(triangles.size()) + " 0\n";
  for (const auto& p : points) put_point(out, p), out += '\n';
  for (const auto& t : triangles) out += "3 ", put_indices(out, t, 0), out += '\n';
  return out;
}

std::string ply_header(const char* format, const char* coordinate, std::size_t n, std::size_t m) {
  return std::string("ply\nformat ") + format + " 1.0\nelement vertex " + std::to_string(n) + "\nproperty " + coordinate +
         " x\nproperty " + coordinate + " y\nproperty " + coordinate + " z\nelement face " + std::to_string(m) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string write_ascii_ply(const Points& points, const Triangles& triangles) {
  std::string out = ply_header("ascii", "double", points.size(), triangles.size());
  for (const auto& p : points) put_point(out, p), out += '\n';
  for (const auto& t : triangles) out += "3 ", put_indices(out, t, 0), out += '\n';
  return out;
}

std::string write_binary_ply(const Points& points, const Triangles& triangles) {
  std::string out = ply_header("binary_little_endian", "float", points.size(), triangles.size());
  for (const auto& p : points)
    for (double c : p) put_binary(out, float(c));
  for (const auto& t : triangles) {
    put_binary(out, std::uint8_t(3));
    for (auto v : t) put_binary(out, std::int32_t(v));
  }
  return out;
}

std::string write_obj(const Points& points, const Triangles& triangles) {
  std::string out;
  for (const auto& p : points) out += "v ", put_point(out, p), out += '\n';
  for (const auto& t : triangles)
out += "f ", put_indices(out, t, 1), out += '\n';
  return out;
}

std::string write_ascii_stl(const Points& points, const Triangles& triangles) {
  std::string out = "solid bench\n";
  for (const auto& t : triangles) {
    out += "facet normal 0 0 0\nouter loop\n";
    for (auto v : t) out += "vertex ", put_point(out, points[v]), out += '\n';
    out += "endloop\nendfacet\n";
  }
  return out + "endsolid bench\n";
}

std::string write_binary_stl(const Points& points, const Triangles& triangles) {
  std::string out(80, ' ');
  put_binary(out, std::uint32_t(triangles.size()));
  for (const auto& t : triangles) {
    for (int c = 0; c < 3; ++c) put_binary(out, 0.0f);
    for (auto v : t)
      for (double c : points[v]) put_binary(out, float(c));
    put_binary(out, std::uint16_t(0));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--digest") return digest(argc, argv);
  const std::string mesh = argc > 1 ? argv[1] : std::string(MESHMRF_DATA_DIR) + "/bunny00.off";
  const int repeats = argc > 2 ? std::stoi(argv[2]) : 5;
  const fs::path tmp = fs::temp_directory_path();
  const fs::path table = tmp / "bench_read_speed_rows.txt";
  {
    std::string text;
    text.reserve(1'000'000 * 30);
    for (int i = 0; i < 1'000'000; ++i) text += std::to_string(i * 0.001) + " " + std::to_string(-i) + " 1.5e-3\n";
    std::ofstream(table, std::ios::binary) << text;
  }
  const double table_mb = double(fs::file_size(table)) / 1e6;
  std::size_t rows = 0;
  const double t_table = best_of(repeats, [&] { rows = mrf::read_matrix_file(table.string()).rows(); });
  fs::remove(table);
  std::printf("attribute file: %zu rows, %.1f MB, best of %d: %.3f s (%.0f MB/s)\n", rows, table_mb, repeats,
              t_table, table_mb / t_table);

  const SurfaceMesh source = mrf::mesh::read_mesh(mesh).mesh;
  std::printf("mesh %s: %zu vertices, %zu faces\n", mesh.c_str(), std::size_t(source.number_of_vertices()),
              std::size_t(source.number_of_faces()));
  std::vector<std::array<double, 3>> points;
  for (const auto v : source.vertices()) points.push_back({source.point(v).x(), source.point(v).y(), source.point(v).z()});
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (const auto f : source.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (const auto v : source.vertices_around_face(source.halfedge(f)))
      if (k < 3) t[k++] = v.idx();
    triangles.push_back(t);
  }
  struct Format {
    const char* name;
    const char* file;
    std::string (*write)(const std::vector<std::array<double, 3>>&, const std::vector<std::array<std::uint32_t, 3>>&);
  };
  const Format formats[] = {
      {"ASCII OFF", "bench_read_speed.off", &write_off},     {"ASCII PLY", "bench_read_speed_ascii.ply", &write_ascii_ply},
      {"binary PLY", "bench_read_speed_binary.ply", &write_binary_ply}, {"OBJ", "bench_read_speed.obj", &write_obj},
      {"ASCII STL", "bench_read_speed_ascii.stl", &write_ascii_stl}, {"binary STL", "bench_read_speed_binary.stl", &write_binary_stl},
  };
  for (const Format& format : formats) {
    const fs::path file = (argc > 3 ? fs::path(argv[3]) : tmp) / format.file;
    {
      const std::string bytes = format.write(points, triangles);
      std::ofstream os(file, std::ios::binary);
      if (!os.write(bytes.data(), std::streamsize(bytes.size())) || !os.flush()) {
        std::fprintf(stderr, "bench_read_speed: cannot write %s\n", file.c_str());
        return 1;
      }
    }
    const double mb = double(fs::file_size(file)) / 1e6;
    std::size_t vertices = 0;
    const double t = best_of(repeats, [&] { vertices = mrf::mesh::read_mesh(file.string()).mesh.number_of_vertices(); });
    if (argc <= 3) fs::remove(file);
    std::printf("%-10s %9zu vertices, %7.1f MB, best of %d: %.3f s (%.0f MB/s)\n", format.name, vertices, mb,
                repeats, t, mb / t);
  }
  return 0;
}
