// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared by the libFuzzer targets: run one parser on the input and accept
// exactly two outcomes, a result or an mrf::Error with a one-line, printable message.
// Anything else (another exception, a crash, a sanitizer report, a leak, a
// hang) is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include <mrf/error.hpp>

namespace mrf::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

template <typename F>
int run(F&& parse) {
  try {
    parse();
  } catch (const mrf::Error& e) {
    // Messages are one line of printable ASCII (the input's name here is
    // plain ASCII, and input quoted in a message goes through quote_input):
    // the CLI prints them as they are.
    for (const char* c = e.what(); *c != '\0'; ++c)
      if (*c < 0x20 || *c >= 0x7f) {
        std::fprintf(stderr, "mrf::Error message with a control or non-ASCII byte 0x%02x: %s\n",
                     static_cast<unsigned char>(*c), e.what());
        std::abort();
      }
  }
  // Any other exception escapes to libFuzzer, which reports it as a crash.
  return 0;
}

}  // namespace mrf::fuzz
