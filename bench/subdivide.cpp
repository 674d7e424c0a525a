// SPDX-License-Identifier: GPL-3.0-or-later
// Loop subdivision of a mesh (CGAL), written as OFF: finer meshes for
// experiments at the paper's vertex counts and for scale runs.
//
//   bench_subdivide MESH LEVELS OUT.off

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <fstream>
#include <string>

#include <CGAL/IO/OFF.h>

#include <mrf/mesh/generate.hpp>
#include <mrf/mesh/read_mesh.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: bench_subdivide MESH LEVELS OUT.off\n");
    return 2;
  }
  try {
    const mrf::mesh::MeshInput in = mrf::mesh::read_mesh(argv[1]);
    const mrf::mesh::SurfaceMesh out = mrf::mesh::loop_subdivide(in.mesh, std::stoi(argv[2]));
    std::ofstream os(argv[3]);
    if (!CGAL::IO::write_OFF(os, out, CGAL::parameters::stream_precision(17)) || !os.flush())
      throw std::runtime_error(std::string(argv[3]) + ": cannot write");
    std::fprintf(stderr, "%s: %zu vertices, %zu faces\n", argv[3], std::size_t(out.number_of_vertices()),
                 std::size_t(out.number_of_faces()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_subdivide: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
