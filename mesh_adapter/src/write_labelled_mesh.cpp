// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/write_labelled_mesh.hpp>

#include <mrf/mesh/write_labelled_elements.hpp>

namespace mrf::mesh {

void write_labelled_ply(const std::string& path, const SurfaceMesh& mesh,
                       std::span<const std::uint8_t> vertex_labels, bool binary) {
  write_labelled_mesh(path, mesh, SiteKind::vertex, vertex_labels, binary);
}

}  // namespace mrf::mesh
