// SPDX-License-Identifier: GPL-3.0-or-later
// The vertices of a mesh in a random order, written as OFF: the same surface
// with no locality in its vertex order, as meshes from merging or some
// exporters have (bench/whole_command.sh).
//
//   bench_shuffle_vertices MESH SEED OUT.off
//
// Vertex i of the input becomes vertex perm[i] of the output, perm a
// Fisher-Yates shuffle driven by std::mt19937_64(SEED); faces keep their
// order and orientation. Coordinates are written in their shortest exact form.

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <mrf/mesh/read_mesh.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: bench_shuffle_vertices MESH SEED OUT.off\n");
    return 2;
  }
  try {
    const mrf::mesh::SurfaceMesh mesh = mrf::mesh::read_mesh(argv[1]).mesh;
    const std::size_t n = mesh.number_of_vertices();
    std::vector<std::uint32_t> perm(n);
    for (std::size_t i = 0; i < n; ++i) perm[i] = static_cast<std::uint32_t>(i);
    std::mt19937_64 rng(std::stoull(argv[2]));
    for (std::size_t i = n; i > 1; --i) std::swap(perm[i - 1], perm[rng() % i]);
    std::vector<std::size_t> old_of(n);
    for (std::size_t i = 0; i < n; ++i) old_of[perm[i]] = i;

    std::string out = "OFF\n" + std::to_string(n) + " " + std::to_string(mesh.number_of_faces()) + " 0\n";
    char buf[32];
    for (std::size_t j = 0; j < n; ++j) {
      const auto& p = mesh.point(mrf::mesh::SurfaceMesh::Vertex_index(static_cast<std::uint32_t>(old_of[j])));
      for (int c = 0; c < 3; ++c) {
        out.append(buf, std::to_chars(buf, buf + sizeof buf, p[c]).ptr);
        out += c < 2 ? ' ' : '\n';
      }
    }
    for (const auto f : mesh.faces()) {
      out += std::to_string(mesh.degree(f));
      for (const auto v : mesh.vertices_around_face(mesh.halfedge(f))) out += ' ' + std::to_string(perm[v.idx()]);
      out += '\n';
    }
    std::ofstream os(argv[3], std::ios::binary);
    if (!os.write(out.data(), static_cast<std::streamsize>(out.size())) || !os.flush())
      throw std::runtime_error(std::string(argv[3]) + ": cannot write");
    std::fprintf(stderr, "%s: %zu vertices, %zu faces\n", argv[3], n, std::size_t(mesh.number_of_faces()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_shuffle_vertices: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
