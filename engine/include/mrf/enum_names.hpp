// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file enum_names.hpp
/// Names of enum values: one table per enum, {value, name, help} per entry,
/// from which to_string, parsing, the command line's choices and its help are
/// all made, so that a name is written once.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <mrf/error.hpp>

namespace mrf {

template <class E>
struct EnumName {
  E value;
  /// The spelling of the value in names, reports and on the command line.
  std::string_view name;
  /// One phrase for the help of an option taking the name (may be empty).
  std::string_view help;
};

/// The name of `value` in `table` ("?" if the table lacks it).
template <class E, std::size_t N>
constexpr std::string_view enum_name(const std::array<EnumName<E>, N>& table, E value) {
  for (const EnumName<E>& entry : table)
    if (entry.value == value) return entry.name;
  return "?";
}

/// The table's names in order.
template <class E, std::size_t N>
std::vector<std::string> enum_names(const std::array<EnumName<E>, N>& table) {
  std::vector<std::string> names;
  for (const EnumName<E>& entry : table) names.emplace_back(entry.name);
  return names;
}

/// "a, b or c" from the table's names.
template <class E, std::size_t N>
std::string enum_name_list(const std::array<EnumName<E>, N>& table) {
  std::string list;
  for (std::size_t i = 0; i < N; ++i) list += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(table[i].name);
  return list;
}

/// "a (help of a), b (help of b)" from the table, for an option's help; an
/// entry without help is its name alone.
template <class E, std::size_t N>
std::string enum_help(const std::array<EnumName<E>, N>& table) {
  std::string help;
  for (std::size_t i = 0; i < N; ++i) {
    help += (i == 0 ? "" : ", ") + std::string(table[i].name);
    if (!table[i].help.empty()) help += " (" + std::string(table[i].help) + ")";
  }
  return help;
}

/// The value named `name` in `table`.
/// \throws mrf::Error "unknown WHAT 'NAME' (expected a, b or c)" for any other name
template <class E, std::size_t N>
E parse_enum(const std::array<EnumName<E>, N>& table, std::string_view name, std::string_view what) {
  for (const EnumName<E>& entry : table)
    if (entry.name == name) return entry.value;
  throw Error("unknown " + std::string(what) + " '" + std::string(name) + "' (expected " + enum_name_list(table) +
              ")");
}

}  // namespace mrf
