// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/memory_limit.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include <mrf/error.hpp>

namespace mrf {

std::uint64_t memory_budget() {
  static const std::uint64_t budget = [] {
    std::uint64_t bytes = std::numeric_limits<std::uint64_t>::max();
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) bytes = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
    for (const int resource : {RLIMIT_AS, RLIMIT_DATA}) {
      struct rlimit limit {};
      if (::getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
        bytes = std::min<std::uint64_t>(bytes, limit.rlim_cur);
    }
    return bytes;
  }();
  return budget;
}

std::string format_bytes(double bytes) {
  static const char* const units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB", "ZB"};
  std::size_t u = 0;
  while (bytes >= 1000 && u + 1 < std::size(units)) bytes /= 1000, ++u;
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %s", bytes, units[u]);
  return text;
}

void check_fits_in_memory(const std::string& what, std::uint64_t count, std::uint64_t bytes_each) {
  const std::uint64_t budget = memory_budget();
  if (bytes_each == 0 || count <= budget / bytes_each) return;
  const double need = static_cast<double>(count) * static_cast<double>(bytes_each);
  throw Error(what + ", at least " + format_bytes(need) + "; more than the " +
              format_bytes(static_cast<double>(budget)) + " of memory");
}

}  // namespace mrf
