// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/clique_weights.hpp>


#include <mrf/error.hpp>
#include <mrf/format.hpp>
#include <mrf/text_io.hpp>

namespace mrf {
namespace {

// The line number (from 1) of data row `row` (from 0) of text, skipping the
// lines read_matrix_data skips: blank ones and '#' comments.
std::size_t line_of_row(std::string_view text, std::size_t row) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::size_t line = 0, rows = 0;
  for (std::size_t start = 0; start <= text.size();) {
    std::size_t stop = text.find('\n', start);
    if (stop == std::string_view::npos) stop = text.size();
    const std::string_view l = text.substr(start, stop - start);
    start = stop + 1;
    ++line;
    const std::size_t first = l.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || l[first] == '#') continue;
    if (rows++ == row) return line;
  }
  return line;
}

}  // namespace

CliqueWeights read_clique_weights(const std::string& path, const SiteGraph& graph) {
  return read_clique_weight_data(read_file(path), path, graph);
}

CliqueWeights read_clique_weight_data(std::string_view text, const std::string& name, const SiteGraph& graph) {
  const std::size_t P = graph.pairs().size(), T = graph.triples().size();
  const Eigen::MatrixXd w = read_matrix_data(
      text, name, P + T, "clique: " + std::to_string(P) + " 2-site, then " + std::to_string(T) + " 3-site");
  if (w.cols() != 1)
    throw Error(name + ":" + std::to_string(line_of_row(text, 0)) + ": " + std::to_string(w.cols()) +
                " values; a clique weight file has one weight per line");
  for (Eigen::Index i = 0; i < w.rows(); ++i)
    if (!(w(i, 0) >= 0.0))
      throw Error(name + ":" + std::to_string(line_of_row(text, static_cast<std::size_t>(i))) + ": weight " +
                  format_number(w(i, 0)) + " is negative (a clique weight is >= 0)");
  CliqueWeights out;
  out.pairs.assign(w.data(), w.data() + P);
  out.triples.assign(w.data() + P, w.data() + P + T);
  return out;
}

}  // namespace mrf
