// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Per-label counts packed into the fields of one 64-bit word.
// Internal: not part of the library's interface.

#include <algorithm>
#include <cstdint>

#include <mrf/labelling.hpp>

namespace mrf::detail {

/// The layout of C counts c_0..c_{C−1} in one 64-bit word: count l is the
/// field of w = min(16, ⌊64 / C⌋) bits at bit l·w. Adding k to count l is adding
/// k·unit(l) to the word, and subtracting is adding its two's complement, so
/// a change of several counts is one add; every field stays exact while every
/// count stays within [0, max_count()].
class PackedCounts {
 public:
  /// \param labels C, 1 ≤ C ≤ 64
  explicit PackedCounts(int labels)
      : width_(std::min(16u, 64u / static_cast<unsigned>(labels))), mask_((std::uint64_t{1} << width_) - 1) {}

  /// True when counts up to `largest` fit the fields of C labels.
  static bool fits(int labels, std::uint64_t largest) {
    return labels >= 1 && labels <= 64 && largest <= PackedCounts(labels).max_count();
  }
  std::uint64_t max_count() const { return mask_; }

  /// The word of count 1 for label l, 0 for the others.
  std::uint64_t unit(Label l) const { return std::uint64_t{1} << (l * width_); }
  /// Count l of `word`.
  std::int32_t count(std::uint64_t word, Label l) const {
    return static_cast<std::int32_t>((word >> (l * width_)) & mask_);
  }

 private:
  unsigned width_;
  std::uint64_t mask_;
};

}  // namespace mrf::detail
