// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file format.hpp
/// Numbers and lists in messages. Numbers: the shortest text that reads back as the same double,
/// so that a value the user typed is shown as typed ("-0.1", not
/// "-0.10000000000000001").

#include <charconv>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace mrf {

/// Shortest round-trip decimal of x (std::to_chars without a format):
/// "0.1", "1e-07", "nan", "inf".
inline std::string format_number(double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

/// x with at most `digits` significant digits (printf's %g), for computed
/// values whose last digits mean nothing: format_number(0.021934, 3) = "0.0219".
inline std::string format_number(double x, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

/// The parts separated by `sep` ("a, b, c"), or `none` if there is no part.
inline std::string join(const std::vector<std::string>& parts, std::string_view sep = ", ",
                        std::string_view none = "") {
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i) text += (i == 0 ? "" : std::string(sep)) + parts[i];
  return parts.empty() ? std::string(none) : text;
}

}  // namespace mrf
