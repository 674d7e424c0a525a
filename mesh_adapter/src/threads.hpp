// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal: the adapter's chunk size. Its loops run on the engine's
// mrf::detail::for_chunks, its thread counts come from mrf::detail::worker_count.

#include <cstddef>

#include <mrf/detail/parallel.hpp>

namespace mrf::mesh::detail {

/// Chunk of vertices per task of the attribute loops: small, as a vertex's
/// neighbourhood search costs microseconds and vertices differ a lot.
inline constexpr std::size_t vertex_chunk = 256;

}  // namespace mrf::mesh::detail
