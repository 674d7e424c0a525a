// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: mrf::read_clique_data, the parser of `meshmrf graph
// --cliques` files (read_clique_file), and the SiteGraph it builds. The first
// byte picks the number of sites (1..256) so that indices are in and out of
// range; the rest is the file.

#include <mrf/clique_file.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t sites = std::size_t{data[0]} + 1;
  return mrf::fuzz::run([&] { mrf::read_clique_data(mrf::fuzz::as_text(data + 1, size - 1), "fuzz.txt", sites); });
}
