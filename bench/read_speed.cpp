// SPDX-License-Identifier: GPL-3.0-or-later
// Parsing speed of the text inputs: a million-row attribute file and a mesh.
//
//   bench_read_speed [MESH] [REPEATS]     (default: bunny00.off, 5)
//
// Writes a 1,000,000-row, 3-column attribute file to the temporary folder and
// reads it REPEATS times with mrf::read_matrix_file, then reads MESH REPEATS
// times with mrf::mesh::read_mesh; prints the best time and MB/s of each.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <mrf/mesh/read_mesh.hpp>
#include <mrf/text_io.hpp>

namespace {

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

}  // namespace

int main(int argc, char** argv) {
  const std::string mesh = argc > 1 ? argv[1] : std::string(MESHMRF_DATA_DIR) + "/bunny00.off";
  const int repeats = argc > 2 ? std::stoi(argv[2]) : 5;
  const std::filesystem::path table = std::filesystem::temp_directory_path() / "bench_read_speed_rows.txt";
  {
    std::string text;
    text.reserve(1'000'000 * 30);
    for (int i = 0; i < 1'000'000; ++i) text += std::to_string(i * 0.001) + " " + std::to_string(-i) + " 1.5e-3\n";
    std::ofstream(table, std::ios::binary) << text;
  }
  const double table_mb = double(std::filesystem::file_size(table)) / 1e6;
  std::size_t rows = 0;
  const double t_table = best_of(repeats, [&] { rows = mrf::read_matrix_file(table.string()).rows(); });
  std::filesystem::remove(table);
  std::printf("attribute file: %zu rows, %.1f MB, best of %d: %.3f s (%.0f MB/s)\n", rows, table_mb, repeats,
              t_table, table_mb / t_table);

  const double mesh_mb = double(std::filesystem::file_size(mesh)) / 1e6;
  std::size_t vertices = 0;
  const double t_mesh = best_of(repeats, [&] { vertices = mrf::mesh::read_mesh(mesh).mesh.number_of_vertices(); });
  std::printf("mesh %s: %zu vertices, %.1f MB, best of %d: %.3f s (%.0f MB/s)\n", mesh.c_str(), vertices, mesh_mb,
              repeats, t_mesh, mesh_mb / t_mesh);
  return 0;
}
