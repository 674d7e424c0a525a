// SPDX-License-Identifier: GPL-3.0-or-later
#include "weights.hpp"

#include <algorithm>
#include <filesystem>
#include <vector>

#include <mrf/clique_weights.hpp>
#include <mrf/contrast_weights.hpp>
#include <mrf/error.hpp>
#include <mrf/format.hpp>

namespace meshmrf_cli {
namespace {

using mrf::mesh::WeightScheme;

struct Summary {
  double min = 1, median = 1, max = 1;
};

// Over the pair and triple weights together; the median of an even count is
// the mean of the two middle values.
Summary summarise(const mrf::CliqueWeights& w) {
  std::vector<double> all = w.pairs;
  all.insert(all.end(), w.triples.begin(), w.triples.end());
  Summary s;
  if (all.empty()) return s;
  const std::size_t mid = all.size() / 2;
  std::nth_element(all.begin(), all.begin() + mid, all.end());
  s.median = all[mid];
  if (all.size() % 2 == 0) s.median = (s.median + *std::max_element(all.begin(), all.begin() + mid)) / 2;
  const auto [lo, hi] = std::minmax_element(all.begin(), all.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

std::string scheme_name(const mrf::mesh::CliqueWeightOptions& o) {
  return o.scheme == WeightScheme::file ? "file" : std::string(mrf::enum_name(mrf::mesh::weight_scheme_names, o.scheme));
}

}  // namespace

void add_weights_option(CLI::App* cmd, std::string& weights, bool mesh) {
  std::string help = "Clique weights w_c of the prior (beta sums w_c over the cliques): uniform (every clique 1; "
                     "default)";
  if (mesh) help += ", dihedral (by the dihedral angle: concave creases cheap to cut, flat and convex edges dear)";
  help += ", contrast (exp(-|y_s - y_t|^2 / 2 sigma^2) from the observations, sigma^2 their mean squared "
          "difference over the cliques), or FILE (one weight per clique, the 2-site cliques first, in the "
          "order of docs/cli.md)";
  cmd->add_option("--weights", weights, help)->capture_default_str();
}

mrf::mesh::CliqueWeightOptions parse_weights(const std::string& spec, bool mesh) {
  mrf::mesh::CliqueWeightOptions o;
  for (const auto& entry : mrf::mesh::weight_scheme_names)
    if (entry.name == spec) {
      if (entry.value == WeightScheme::dihedral && !mesh)
        throw mrf::Error("--weights dihedral needs a mesh: here the weights are uniform, contrast or a file");
      o.scheme = entry.value;
      return o;
    }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec, ec))
    throw mrf::Error("--weights " + spec + ": no such file, and not " +
                     (mesh ? std::string("uniform, dihedral or contrast") : std::string("uniform or contrast")));
  o.scheme = WeightScheme::file;
  o.file = spec;
  return o;
}

mrf::mesh::CliqueWeightResult graph_weights(const mrf::mesh::CliqueWeightOptions& options, const mrf::SiteGraph& graph,
                                            const Eigen::MatrixXd& observations) {
  mrf::mesh::CliqueWeightResult out;
  if (options.scheme == WeightScheme::contrast) {
    mrf::ContrastWeightResult c = mrf::contrast_weights(graph, observations, {.sigma = options.sigma});
    out.weights = std::move(c.weights);
    out.sigma = c.sigma;
  } else if (options.scheme == WeightScheme::file) {
    out.weights = mrf::read_clique_weights(options.file, graph);
  }
  return out;
}

nlohmann::json weights_json(const mrf::mesh::CliqueWeightOptions& options,
                            const mrf::mesh::CliqueWeightResult& weights) {
  if (options.scheme == WeightScheme::uniform) return nullptr;
  const Summary s = summarise(weights.weights);
  nlohmann::json j = {{"scheme", scheme_name(options)}, {"min", s.min}, {"median", s.median}, {"max", s.max}};
  if (options.scheme == WeightScheme::dihedral) j["concave_angle"] = options.concave_angle;
  if (options.scheme == WeightScheme::contrast) j["sigma"] = weights.sigma;
  if (options.scheme == WeightScheme::file) j["file"] = options.file;
  return j;
}

std::string weights_line(const mrf::mesh::CliqueWeightOptions& options, const mrf::mesh::CliqueWeightResult& weights) {
  const Summary s = summarise(weights.weights);
  std::string line = "clique weights " + scheme_name(options) + ": min " + mrf::format_number(s.min, 4) + ", median " +
                     mrf::format_number(s.median, 4) + ", max " + mrf::format_number(s.max, 4);
  if (options.scheme == WeightScheme::contrast) line += " (sigma " + mrf::format_number(weights.sigma, 4) + ")";
  return line;
}

}  // namespace meshmrf_cli
