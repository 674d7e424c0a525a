// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file labelling.hpp
/// Label types shared by every engine function.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mrf {

/// A label in [0, C). At most 255 labels: one byte per site keeps sweeps in cache.
using Label = std::uint8_t;
/// One label per site, in site order (n entries).
using Labelling = std::vector<Label>;
/// Largest supported number of labels C.
inline constexpr int max_labels = 255;

/// Number of sites carrying each label: C entries.
/// \param labels n labels, each < C
std::vector<std::size_t> label_counts(const Labelling& labels, int C);

/// \throws mrf::Error "labelling has N entries for n sites" unless labels has `sites` entries
void check_labelling_size(const Labelling& labels, std::size_t sites);

}  // namespace mrf
