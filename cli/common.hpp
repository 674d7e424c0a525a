// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What every labelling command shares: the model and optimizer options, the
// run of the one label pipeline, output checks and all-or-nothing outputs.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <mrf/enum_names.hpp>
#include <mrf/label.hpp>
#include <mrf/select_labels.hpp>
#include <mrf/text_io.hpp>
#include <mrf/mesh/element_sites.hpp>

#include "progress.hpp"

namespace meshmrf_cli {

// The option values; the defaults shown in --help are those of mrf::LabelOptions{}.
struct ModelArgs {
  // -k: an integer C, or "auto" (choose C in --k-range; see select_labels).
  std::string labels_spec;
  std::string k_range = "2:8";
  std::string k_criterion{mrf::to_string(mrf::SelectLabelsOptions{}.criterion)};
  std::uint64_t seed = mrf::LabelOptions{}.seed;
  int iterations = mrf::LabelOptions{}.optimizer.schedule.iterations;
  double t1 = mrf::LabelOptions{}.optimizer.schedule.t1, cooling = mrf::LabelOptions{}.optimizer.schedule.cooling;
  std::optional<double> beta, beta2;
  std::string observation{mrf::to_string(mrf::LabelOptions{}.observation)};
  std::string preset{mrf::to_string(mrf::LabelPreset::standard)};
  std::string optimizer{mrf::to_string(mrf::LabelOptions{}.optimizer.method)};
  std::string estimation{mrf::to_string(mrf::LabelOptions{}.estimation.strategy)};
  bool polish = false, certify = false;
  int filter_passes = mrf::LabelOptions{}.filter_passes;
  int threads = mrf::LabelOptions{}.optimizer.schedule.threads;
  bool quiet = false;
  std::string labels_file, report;
  CLI::Option *k_range_option = nullptr, *k_criterion_option = nullptr;
  // Options given on the command line override the preset; the others keep its values.
  CLI::Option *optimizer_option = nullptr, *observation_option = nullptr, *polish_option = nullptr,
              *estimation_option = nullptr, *seed_option = nullptr, *filter_passes_option = nullptr,
              *certify_option = nullptr;
  // The schedule of anneal and gibbs: refused where it has no effect.
  CLI::Option *iterations_option = nullptr, *t1_option = nullptr, *cooling_option = nullptr;
  // --decision, --confidence FILE and the sampler of the marginals (refused
  // unless the marginals are sampled: decision mpm or a confidence file).
  std::string site_order{mrf::to_string(mrf::LabelOptions{}.site_order)};  // --site-order
  std::string decision{mrf::to_string(mrf::LabelOptions{}.decision)};
  std::string confidence_file;
  bool sample_confidence = false;  // the confidence is needed without --confidence (label --render-confidence)
  int burn_in = mrf::LabelOptions{}.marginals.burn_in, sample_sweeps = mrf::LabelOptions{}.marginals.samples;
  CLI::Option *decision_option = nullptr, *burn_in_option = nullptr, *sample_sweeps_option = nullptr;
};

/// CLI11 check of an integer option: only digits (no sign, no fraction), at
/// most `hi`, at least `lo`; the message names the range ("-1 is not an
/// integer from 0 to 1024"). Unsigned options need it: CLI11 wraps -1 around.
CLI::Validator integer_in(std::uint64_t lo, std::uint64_t hi);

/// Registers --threads (0 = all cores, at most 1024; help `threads_help`) and -q,--quiet on a subcommand.
void add_threads_and_quiet(CLI::App* cmd, int& threads, bool& quiet,
                           const std::string& threads_help = "Threads, 0 = all cores (same result for any count)");

/// Registers option `name` taking a name of `table` (checked by CLI11, default
/// shown), with help `what` + mrf::enum_help(table) + `after`.
template <class E, std::size_t N>
CLI::Option* add_enum_option(CLI::App* cmd, const std::string& name, std::string& value,
                             const std::array<mrf::EnumName<E>, N>& table, const std::string& what,
                             const std::string& after = "") {
  return cmd->add_option(name, value, what + mrf::enum_help(table) + after)
      ->capture_default_str()
      ->check(CLI::IsMember(mrf::enum_names(table)));
}

/// Registers -k, --seed, the schedule, the model and optimizer options,
/// --labels, --report and --quiet on a subcommand. `sites` names the sites in
/// the plural ("pixels"), `order` the order of the labels file ("pixel order,
/// row by row").
void add_model_options(CLI::App* cmd, ModelArgs& a, const std::string& sites, const std::string& order);

/// Throws mrf::Error when --beta or --beta2 is given for a graph without the
/// cliques it weighs (no 3-site or no 2-site cliques): it would have no effect.
void check_clique_weights(const ModelArgs& a, const mrf::SiteGraph& graph);

/// The pipeline options for these arguments: those of the preset, with the
/// options given on the command line replacing its values, and progress
/// callbacks. With -k auto, labels is 0. Throws mrf::Error on inconsistent options (--k-range
/// without -k auto, --polish with an optimizer it does not polish, ...).
mrf::LabelOptions make_label_options(const ModelArgs& a, Progress& progress);

/// -k auto: the selection settings (range of --k-range), or nullopt for a given C.
std::optional<mrf::SelectLabelsOptions> label_selection(const ModelArgs& a);

/// The outcome of one labelling run: the labelling, the options it ran with
/// (labels = the C used), and with -k auto the scores of every C tried.
struct Labelling {
  mrf::LabelResult result;
  mrf::LabelOptions options;
  std::optional<mrf::SelectLabelsOptions> selection_options;
  std::optional<mrf::SelectLabelsResult> selection;  // its `result` is moved into `result`
};

/// Runs mrf::label with options (from make_label_options), or mrf::select_labels
/// for -k auto (progress: one line per C tried), and prints the warnings. Options
/// that `--optimizer auto` made void (the schedule and --polish when it ran a
/// minimum cut or ICM) add a warning to the result's.
Labelling run_labelling(const ModelArgs& a, const mrf::LabelOptions& options, const mrf::SiteGraph& graph,
                        const Eigen::MatrixXd& observations, Progress& progress);

/// Throws mrf::Error before any computation when an output cannot be written
/// (mrf::check_writable), would overwrite an input, is given twice (also as a
/// symbolic link and its target), or when more than one output is "-"
/// (standard output). Empty paths are ignored.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);

/// The formats of picture outputs, named as their extensions (without the dot).
enum class PictureFormat { png, pgm };
inline constexpr std::array<mrf::EnumName<PictureFormat>, 2> picture_format_names{{
    {PictureFormat::png, "png", ""},
    {PictureFormat::pgm, "pgm", ""},
}};

/// The picture format of the output `path` of `option`, by its extension
/// (mrf::lowercase_extension) among `formats`; "-" (standard output) takes
/// formats.front(), the command's default.
/// \throws mrf::Error "OPTION PATH: ..." naming the formats accepted, for any
///         other extension or none
PictureFormat picture_format(const std::string& option, const std::string& path,
                             const std::vector<PictureFormat>& formats);

/// Outputs written so far in this run; removed again unless commit() is
/// reached, so a failed run leaves no output behind. Only regular files (the
/// target, for a symbolic link) are removed, the ones this run created or
/// replaced: never a link, a pipe, a device or standard output, which a run
/// writes into and cannot take back.
class OutputSet {
 public:
  void add(const std::string& path);
  /// Unless `path` is empty (the output is not asked for): runs write(), then add(path).
  template <class Write>
  void write(const std::string& path, Write&& write) {
    if (path.empty()) return;
    write();
    add(path);
  }
  void commit() { written_.clear(); }
  ~OutputSet();

 private:
  std::vector<std::string> written_;
};

double seconds_since(std::chrono::steady_clock::time_point t);

/// Writes one line per input element (`sites`, as mrf::mesh::input_sites
/// gives them): the value of its site, or -1 for an element without a site;
/// atomically.
template <typename T>
void write_per_input_element(const std::string& path, const std::vector<mrf::SiteIndex>& sites,
                             const std::vector<T>& values) {
  mrf::write_file_atomically(
      path,
      [&](std::ostream& os) {
        std::string text;
        text.reserve(sites.size() * 3);
        for (const mrf::SiteIndex s : sites) {
          text += s == mrf::mesh::no_site ? std::string("-1") : std::to_string(static_cast<unsigned long>(values[s]));
          text += '\n';
        }
        os.write(text.data(), static_cast<std::streamsize>(text.size()));
      },
      false);
}

/// Writes one confidence value in [0, 1] per input element (`sites`, as
/// write_per_input_element), or -1 for an element without a site; atomically.
void write_confidence_per_input_element(const std::string& path, const std::vector<mrf::SiteIndex>& sites,
                                        const std::vector<double>& confidence);

/// Writes one confidence value in [0, 1] per site, in site order; atomically.
void write_confidence_file(const std::string& path, const std::vector<double>& confidence);

/// "done in … s: …" (with the β of the graph's 3-site cliques and the β₂ of
/// its 2-site ones, each named) and "wrote …" lines.
void print_summary(Progress& progress, const mrf::LabelResult& r, const mrf::SiteGraph& graph, double seconds,
                   const std::vector<std::string>& outputs);

}  // namespace meshmrf_cli
