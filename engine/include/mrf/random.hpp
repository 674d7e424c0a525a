// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file random.hpp
/// Counter-based random numbers: the value drawn for (seed, sweep, site) does
/// not depend on the order in which sites are visited, so a parallel sweep can
/// reproduce a sequential one exactly.

#include <cstdint>

namespace mrf {

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

/// The key of stream (seed, a), e.g. (seed, sweep): a random 64-bit start state.
constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint64_t a) {
  return mix64(mix64(seed ^ 0x9e3779b97f4a7c15ULL) + a * 0xd1b54a32d192ed03ULL);
}

/// Draw b of the stream with key `key`: SplitMix64's output for the state
/// key + (b + 1)·γ, so a stream is a SplitMix64 sequence started at a random
/// state, and a draw costs one mix64 once the key is known.
constexpr std::uint64_t stream_bits(std::uint64_t key, std::uint64_t b) {
  return mix64(key + (b + 1) * 0x9e3779b97f4a7c15ULL);
}

/// 64 random bits keyed by (seed, a, b), e.g. (seed, sweep, site).
constexpr std::uint64_t random_bits(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return stream_bits(stream_key(seed, a), b);
}

/// Uniform double in [0, 1) from the high 53 bits of r.
constexpr double unit_double(std::uint64_t r) { return static_cast<double>(r >> 11) * 0x1.0p-53; }

/// Uniform integer in [0, m) from the low 32 bits of r (Lemire's multiply-shift;
/// bias below m / 2^32).
constexpr std::uint32_t below(std::uint64_t r, std::uint32_t m) {
  return static_cast<std::uint32_t>(((r & 0xffffffffULL) * m) >> 32);
}

/// A small sequential generator (SplitMix64) for the few non-sweep draws
/// (k-means seeding); deterministic across platforms, unlike std distributions.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return mix64(state_ += 0x9e3779b97f4a7c15ULL); }
  /// Uniform double in [0, 1).
  double uniform() { return unit_double(next()); }

 private:
  std::uint64_t state_;
};

}  // namespace mrf
