// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/clique_file.hpp>

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/memory_limit.hpp>
#include <mrf/text_io.hpp>

namespace mrf {

SiteGraph read_clique_file(const std::string& path, std::size_t sites) {
  return read_clique_data(read_file(path), path, sites);
}

SiteGraph read_clique_data(std::string_view text, const std::string& name, std::size_t sites) {
  // The site graph costs more than 16 bytes per site (row starts, offsets).
  check_fits_in_memory(name + ": a graph of " + std::to_string(sites) + " sites", sites, 16);
  std::vector<Pair> pairs;
  std::vector<Triple> triples;
  std::vector<double> pair_weights, triple_weights;  // 1 where a line gives none
  std::size_t line_no = 0;
  std::vector<unsigned long long> ids;
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  for (std::size_t start = 0; start < text.size();) {
    std::size_t stop = text.find('\n', start);
    if (stop == std::string_view::npos) stop = text.size();
    const std::string_view line = text.substr(start, stop - start);
    start = stop + 1;
    ++line_no;
    const std::string where = name + ":" + std::to_string(line_no) + ": ";
    ids.clear();
    double weight = 1.0;
    const char* p = line.data();
    const char* end = p + line.size();
    auto token_at = [&](const char* q) {
      const char* token_end = q;
      while (token_end < end && !blank(*token_end)) ++token_end;
      return quote_input(std::string_view(q, static_cast<std::size_t>(token_end - q)));
    };
    while (p < end && blank(*p)) ++p;
    if (p == end || *p == '#') continue;
    while (p < end) {
      if (*p == '#') break;
      if (*p == ':') {  // the clique's weight, then nothing but a comment
        ++p;
        while (p < end && blank(*p)) ++p;
        if (p == end || *p == '#') throw Error(where + "no weight after ':'");
        const auto [next, ec] = std::from_chars(p, end, weight);
        if (ec != std::errc() || (next < end && !blank(*next) && *next != '#'))
          throw Error(where + "weight " + token_at(p) + " is not a number");
        if (!std::isfinite(weight) || weight < 0.0)
          throw Error(where + "weight " + token_at(p) + " is not a finite number >= 0");
        weight += 0.0;  // -0 is 0
        p = next;
        while (p < end && blank(*p)) ++p;
        if (p < end && *p != '#') throw Error(where + token_at(p) + " after the weight");
        break;
      }
      unsigned long long v = 0;
      const auto [next, ec] = std::from_chars(p, end, v);
      if (ec != std::errc() || (next < end && !blank(*next) && *next != '#' && *next != ':'))
        throw Error(where + token_at(p) + " is not a site index");
      if (v >= sites)
        throw Error(where + "site " + std::to_string(v) + " out of range (" + std::to_string(sites) + " sites)");
      ids.push_back(v);
      p = next;
      while (p < end && blank(*p)) ++p;
    }
    if (ids.size() != 2 && ids.size() != 3)
      throw Error(where + std::to_string(ids.size()) + " indices; a clique has 2 or 3 sites");
    for (std::size_t a = 0; a < ids.size(); ++a)
      for (std::size_t b = a + 1; b < ids.size(); ++b)
        if (ids[a] == ids[b]) throw Error(where + "site " + std::to_string(ids[a]) + " repeated in the clique");
    if (ids.size() == 2) {
      pairs.push_back({static_cast<SiteIndex>(ids[0]), static_cast<SiteIndex>(ids[1])});
      pair_weights.push_back(weight);
    } else {
      triples.push_back({static_cast<SiteIndex>(ids[0]), static_cast<SiteIndex>(ids[1]), static_cast<SiteIndex>(ids[2])});
      triple_weights.push_back(weight);
    }
  }
  return SiteGraph(sites, std::move(pairs), std::move(pair_weights), std::move(triples), std::move(triple_weights));
}

}  // namespace mrf
