// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: mrf::mesh::read_mesh_data on OBJ input (the bytes of a
// .obj file), through the whole reader: parsing and the halfedge mesh build.

#include <mrf/mesh/read_mesh.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return mrf::fuzz::run([&] { mrf::mesh::read_mesh_data(mrf::fuzz::as_text(data, size), "obj", "fuzz.obj"); });
}
