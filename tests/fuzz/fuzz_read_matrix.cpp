// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: mrf::read_matrix_data, the parser of attribute,
// observation and scalar files (read_matrix_file).

#include <mrf/text_io.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return mrf::fuzz::run([&] { mrf::read_matrix_data(mrf::fuzz::as_text(data, size), "fuzz.txt"); });
}
