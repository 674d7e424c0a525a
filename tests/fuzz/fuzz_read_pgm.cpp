// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: mrf::read_pgm_data, the PGM (P2, P5) reader of `meshmrf
// image` (read_pgm).

#include <mrf/pgm.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return mrf::fuzz::run([&] { mrf::read_pgm_data(mrf::fuzz::as_text(data, size), "fuzz.pgm"); });
}
