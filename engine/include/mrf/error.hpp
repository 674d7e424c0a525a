// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file error.hpp
/// The one exception type of meshmrf.

#include <stdexcept>
#include <string>
#include <string_view>

namespace mrf {

/// Thrown by every meshmrf function on a violated precondition or bad input.
/// The message names the file, line or element at fault where there is one,
/// and fits on one line so that the CLI can print it as is.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// A piece of the input as an Error message shows it: at most 40 characters
/// (then "..."), every byte other than printable ASCII shown as '?', so that a
/// message about a binary or garbled file stays one clean line.
inline std::string printable_input(std::string_view text) {
  std::string s;
  for (const char c : text.substr(0, 40)) s += c >= 0x20 && c < 0x7f ? c : '?';
  if (text.size() > 40) s += "...";
  return s;
}

/// printable_input(text) in single quotes.
inline std::string quote_input(std::string_view text) { return "'" + printable_input(text) + "'"; }

}  // namespace mrf
