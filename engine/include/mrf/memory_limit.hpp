// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file memory_limit.hpp
/// Refusing, before allocating, inputs whose declared size cannot fit in memory.

#include <cstdint>
#include <string>

namespace mrf {

/// Bytes this process can plan to allocate: the machine's physical memory
/// (sysconf(_SC_PHYS_PAGES) × page size), or less where RLIMIT_AS or
/// RLIMIT_DATA is lower. Computed once.
std::uint64_t memory_budget();

/// Throws when `count` items of at least `bytes_each` bytes each cannot fit in
/// memory_budget(): the product overflows or exceeds it. `bytes_each` is a
/// lower bound of what one item costs, so an input that fits is never refused.
/// \param what   the claim at fault, e.g. "FILE: header declares 1000000000000 vertices"
/// \throws mrf::Error "WHAT, at least 64 TB; more than the 23.4 GB of memory"
void check_fits_in_memory(const std::string& what, std::uint64_t count, std::uint64_t bytes_each);

/// "1.5 GB", "64 TB": bytes in decimal units with 3 significant digits.
std::string format_bytes(double bytes);

}  // namespace mrf
