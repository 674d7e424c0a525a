// SPDX-License-Identifier: GPL-3.0-or-later
#include "common.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <tuple>
#include <utility>

#include <mrf/enum_names.hpp>
#include <mrf/error.hpp>
#include <mrf/format.hpp>
#include <mrf/optimize.hpp>
#include <mrf/text_io.hpp>

namespace meshmrf_cli {

namespace {

// "A:B" with 1 <= A <= B <= 255; throws mrf::Error naming what is wrong.
std::pair<int, int> parse_k_range(const std::string& text) {
  const std::size_t colon = text.find(':');
  auto number = [&](const std::string& part) {
    if (colon == std::string::npos || part.empty() || part.size() > 3 ||
        part.find_first_not_of("0123456789") != std::string::npos)
      throw mrf::Error("--k-range: expected A:B with integers 1 <= A <= B <= 255, got '" + text + "'");
    return std::stoi(part);
  };
  const int lo = number(text.substr(0, colon)), hi = number(text.substr(colon + 1));
  if (lo < 1) throw mrf::Error("--k-range: A must be at least 1, got " + std::to_string(lo));
  if (hi > 255) throw mrf::Error("--k-range: B must be at most 255, got " + std::to_string(hi));
  if (lo > hi) throw mrf::Error("--k-range: A must not exceed B, got " + text);
  return {lo, hi};
}

// -k: "auto" or an integer in [1, 255]; 0 for auto.
int parse_labels_spec(const std::string& text) {
  if (text == "auto") return 0;
  if (text.empty() || text.size() > 3 || text.find_first_not_of("0123456789") != std::string::npos)
    throw mrf::Error("-k: expected an integer from 1 to 255 or 'auto', got '" + text + "'");
  const int k = std::stoi(text);
  if (k < 1 || k > 255) throw mrf::Error("-k: " + text + " not in range 1 to 255 (or 'auto')");
  return k;
}

// CLI11 check of a real option: `ok` on the whole text read as a double
// (std::from_chars: no trailing characters), else "TEXT is not WHAT".
CLI::Validator number_check(bool (*ok)(double), const std::string& what) {
  return CLI::Validator(
      [ok, what](std::string& v) {
        double x = 0.0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        if (v.empty() || ec != std::errc() || end != v.data() + v.size() || !ok(x)) return v + " is not " + what;
        return std::string();
      },
      what);
}

// CLI11 check by one of the parsers above: its message without the `option`
// prefix, which CLI11 adds itself.
template <class Parse>
CLI::Validator parse_check(Parse parse, const std::string& option, const std::string& name) {
  return CLI::Validator(
      [parse, skip = option.size()](std::string& v) {
        try {
          parse(v);
        } catch (const mrf::Error& e) {
          return std::string(e.what()).substr(skip);
        }
        return std::string();
      },
      name);
}

// --decision, --confidence and the sampler's sweeps.
void add_marginal_options(CLI::App* cmd, ModelArgs& a, const std::string& order) {
  a.decision_option =
      add_enum_option(cmd, "--decision", a.decision, mrf::decision_names, "The labelling returned: ");
  cmd->add_option("--confidence", a.confidence_file,
                  "Write each site's confidence, the posterior marginal of its label in [0, 1] (Gibbs sampling at "
                  "T = 1 from the MAP labelling), one number per line, in " + order);
  a.burn_in_option = cmd->add_option("--burn-in", a.burn_in,
                                     "Sampler sweeps before the marginals are counted (--decision mpm, --confidence)")
                         ->capture_default_str()
                         ->check(integer_in(0, 1000000));
  a.sample_sweeps_option =
      cmd->add_option("--sample-sweeps", a.sample_sweeps,
                      "Sampler sweeps counted into the marginals (--decision mpm, --confidence)")
          ->capture_default_str()
          ->check(integer_in(1, 1000000));
}

// Writes lines of "%.6g"-style numbers (std::to_chars: the same in any locale).
void write_numbers(const std::string& path, std::size_t count, const std::function<double(std::size_t)>& value) {
  mrf::write_file_atomically(
      path,
      [&](std::ostream& os) {
        std::string text;
        text.reserve(count * 9);
        char digits[32];
        for (std::size_t i = 0; i < count; ++i) {
          const auto end = std::to_chars(digits, digits + sizeof digits, value(i), std::chars_format::general, 6).ptr;
          text.append(digits, end);
          text += '\n';
        }
        os.write(text.data(), static_cast<std::streamsize>(text.size()));
      },
      false);
}

}  // namespace

void write_confidence_per_input_element(const std::string& path, const std::vector<mrf::SiteIndex>& sites,
                                        const std::vector<double>& confidence) {
  write_numbers(path, sites.size(),
                [&](std::size_t i) { return sites[i] == mrf::mesh::no_site ? -1.0 : confidence[sites[i]]; });
}

void write_confidence_file(const std::string& path, const std::vector<double>& confidence) {
  write_numbers(path, confidence.size(), [&](std::size_t i) { return confidence[i]; });
}

void add_threads_and_quiet(CLI::App* cmd, int& threads, bool& quiet, const std::string& threads_help) {
  cmd->add_option("--threads", threads, threads_help)
      ->capture_default_str()
      ->check(integer_in(0, 1024));
  cmd->add_flag("-q,--quiet", quiet, "No progress on stderr");
}

CLI::Validator integer_in(std::uint64_t lo, std::uint64_t hi) {
  const std::string range = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& v) {
        std::uint64_t x = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || ec != std::errc() ||
            end != v.data() + v.size() || x < lo || x > hi)
          return v + " is not " + range;
        return std::string();
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void check_clique_weights(const ModelArgs& a, const mrf::SiteGraph& graph) {
  if (a.beta && graph.triples().empty())
    throw mrf::Error("--beta has no effect: the site graph has no 3-site cliques (--beta2 weighs its 2-site ones)");
  if (a.beta2 && graph.pairs().empty())
    throw mrf::Error("--beta2 has no effect: the site graph has no 2-site cliques (--beta weighs its 3-site ones)");
}

void add_model_options(CLI::App* cmd, ModelArgs& a, const std::string& sites, const std::string& order) {
  cmd->add_option("-k", a.labels_spec,
                  "Number of labels C (1 to 255, at most the number of " + sites +
                      "), or auto: label with every C of --k-range and keep the best by --k-criterion "
                      "(docs/algorithm.md)")
      ->required()
      ->check(parse_check(parse_labels_spec, "-k: ", "INT in [1 - 255] or auto"));
  a.k_range_option = cmd->add_option("--k-range", a.k_range, "With -k auto: the range A:B of C tried")
                         ->capture_default_str()
                         ->check(parse_check(parse_k_range, "--k-range: ", "A:B"));
  a.k_criterion_option = add_enum_option(cmd, "--k-criterion", a.k_criterion, mrf::label_criterion_names,
                                         "With -k auto: the score C is chosen by: ");
  cmd->add_option("--labels", a.labels_file, "Write the labels, one integer per line, in " + order);
  cmd->add_option("--report", a.report, "Write a JSON report (parameters, energies, timings)");
  a.seed_option = cmd->add_option("--seed", a.seed, "Random seed (k-means and annealing); same seed, same output")
      ->capture_default_str()
      ->check(integer_in(0, UINT64_MAX));
  a.iterations_option = cmd->add_option("--iterations", a.iterations, "Annealing sweeps i_max (anneal, gibbs)")
                            ->capture_default_str()
                            ->check(integer_in(0, 1000000));
  a.t1_option = cmd->add_option("--t1", a.t1, "Start temperature T(1) (anneal, gibbs)")
                    ->capture_default_str()
                    ->check(number_check([](double x) { return x > 0.0 && std::isfinite(x); }, "a number > 0"));
  a.cooling_option = cmd->add_option("--cooling", a.cooling, "Cooling factor K in T(i) = T(1) K^(i-1) (anneal, gibbs)")
                         ->capture_default_str()
                         ->check(number_check([](double x) { return x > 0.0 && x <= 1.0; }, "a number > 0 and <= 1"));
  const auto finite = number_check([](double x) { return std::isfinite(x); }, "a finite number");
  cmd->add_option("--beta", a.beta, "Fix beta, the 3-site (triangle) clique weight (default: estimated, see --estimation)")
      ->check(finite);
  cmd->add_option("--beta2", a.beta2, "Fix beta2, the 2-site clique weight (default: estimated, see --estimation)")
      ->check(finite);
  add_enum_option(cmd, "--preset", a.preset, mrf::label_preset_names, "Settings to start from: ",
                  ". Explicit options override it");
  a.observation_option =
      add_enum_option(cmd, "--observation", a.observation, mrf::observation_energy_names, "Observation energy: ");
  a.optimizer_option = add_enum_option(cmd, "--optimizer", a.optimizer, mrf::optimizer_names, "MAP optimizer: ");
  add_enum_option(cmd, "--site-order", a.site_order, mrf::site_order_names,
                  "The order the stages keep the sites in (results are in the input's order either way): ");
  a.estimation_option =
      add_enum_option(cmd, "--estimation", a.estimation, mrf::estimation_names, "Parameter estimation: ");
  a.polish_option =
      cmd->add_flag("--polish", a.polish, "After anneal or gibbs, run ICM to a local minimum (zero-temperature polish)");
  a.certify_option = cmd->add_flag("--certify", a.certify,
                "Also bound the minimum of the energy from below (exact for C <= 2 with beta >= 0, else TRW-S) and "
                "report energy.lower_bound, energy.gap and energy.gap_per_site");
  a.filter_passes_option = cmd->add_option("--filter-passes", a.filter_passes, "Median filter passes on the k-means labels")
      ->capture_default_str()
      ->check(integer_in(0, 1000));
  add_marginal_options(cmd, a, order);
  add_threads_and_quiet(cmd, a.threads, a.quiet,
                        "Threads for the site graph, k-means, the filter and the annealing sweeps, 0 = all cores "
                        "(same result for any count)");
}

std::optional<mrf::SelectLabelsOptions> label_selection(const ModelArgs& a) {
  if (parse_labels_spec(a.labels_spec) != 0) return std::nullopt;
  mrf::SelectLabelsOptions s;
  std::tie(s.min_labels, s.max_labels) = parse_k_range(a.k_range);
  s.criterion = mrf::parse_label_criterion(a.k_criterion);
  return s;
}

mrf::LabelOptions make_label_options(const ModelArgs& a, Progress& progress) {
  const int labels = parse_labels_spec(a.labels_spec);
  if (labels != 0 && a.k_range_option && a.k_range_option->count() > 0)
    throw mrf::Error("--k-range needs -k auto");
  if (labels != 0 && a.k_criterion_option && a.k_criterion_option->count() > 0)
    throw mrf::Error("--k-criterion needs -k auto");
  const auto given = [](const CLI::Option* option) { return option && option->count() > 0; };
  mrf::LabelOptions o = mrf::preset_options(mrf::parse_label_preset(a.preset));
  o.labels = labels;
  if (given(a.seed_option)) o.seed = a.seed;
  if (given(a.observation_option)) o.observation = mrf::parse_observation_energy(a.observation);
  if (given(a.estimation_option)) o.estimation.strategy = mrf::parse_estimation(a.estimation);
  if (given(a.filter_passes_option)) o.filter_passes = a.filter_passes;
  o.estimation.beta = a.beta;
  o.estimation.beta2 = a.beta2;
  if (given(a.optimizer_option)) o.optimizer.method = mrf::parse_optimizer(a.optimizer);
  if (given(a.polish_option)) o.optimizer.polish = a.polish;
  if (given(a.t1_option)) o.optimizer.schedule.t1 = a.t1;
  if (given(a.cooling_option)) o.optimizer.schedule.cooling = a.cooling;
  if (given(a.iterations_option)) o.optimizer.schedule.iterations = a.iterations;
  o.optimizer.schedule.threads = a.threads;  // batch mode sets it for each job
  if (given(a.certify_option)) o.certify = a.certify;
  if (given(a.decision_option)) o.decision = mrf::parse_decision(a.decision);
  o.site_order = mrf::parse_site_order(a.site_order);
  o.confidence = !a.confidence_file.empty() || a.sample_confidence;
  if (given(a.burn_in_option)) o.marginals.burn_in = a.burn_in;
  if (given(a.sample_sweeps_option)) o.marginals.samples = a.sample_sweeps;
  if (o.decision != mrf::Decision::mpm && !o.confidence)
    for (const CLI::Option* option : {a.burn_in_option, a.sample_sweeps_option})
      if (given(option))
        throw mrf::Error(option->get_name() +
                         " has no effect without --decision mpm or --confidence (it sets the sampler of the marginals)");
  // Options of anneal and gibbs given to an optimizer that has none (auto may
  // anneal, so it is checked after the run, in run_labelling).
  const mrf::Optimizer method = o.optimizer.method;
  if (method == mrf::Optimizer::icm || method == mrf::Optimizer::exact || method == mrf::Optimizer::expansion ||
      method == mrf::Optimizer::trws) {
    const std::string name(mrf::to_string(method));
    if (o.optimizer.polish)
      throw mrf::Error("--polish has no effect with --optimizer " + name + " (it polishes anneal and gibbs)");
    for (const CLI::Option* option : {a.iterations_option, a.t1_option, a.cooling_option})
      if (given(option))
        throw mrf::Error(option->get_name() + " has no effect with --optimizer " + name +
                         " (it sets the schedule of anneal and gibbs)");
  }
  o.on_stage = [&progress](std::string_view s) { progress.stage(std::string(s)); };
  o.optimizer.schedule.on_sweep = [&progress](const mrf::SweepInfo& i) {
    progress.sweep(i.sweep, i.sweeps, i.temperature, i.energy);
    return true;
  };
  o.marginals.on_sweep = o.optimizer.schedule.on_sweep;
  return o;
}

Labelling run_labelling(const ModelArgs& a, const mrf::LabelOptions& options, const mrf::SiteGraph& graph,
                        const Eigen::MatrixXd& y, Progress& progress) {
  check_clique_weights(a, graph);
  Labelling out;
  out.options = options;
  out.selection_options = label_selection(a);
  if (!out.selection_options) {
    out.result = mrf::label(graph, y, options);
  } else {
    mrf::SelectLabelsOptions s = *out.selection_options;
    s.on_candidate = [&progress, &s](int C, double score) {
      char line[96];
      std::snprintf(line, sizeof line, "C = %d: %s %.6g", C, std::string(mrf::to_string(s.criterion)).c_str(), score);
      progress.line(line);
    };
    out.selection = mrf::select_labels(graph, y, options, s);
    out.result = std::move(out.selection->result);
    out.selection->result = {};
    out.options.labels = out.selection->chosen;
    progress.line("chose C = " + std::to_string(out.selection->chosen));
    for (const std::string& w : out.selection->warnings) progress.warning(w);
  }
  // `auto` ran a minimum cut (or ICM): the schedule and --polish were void.
  const mrf::Optimizer ran = out.result.optimizer;
  if (options.optimizer.method == mrf::Optimizer::automatic && ran != mrf::Optimizer::anneal &&
      ran != mrf::Optimizer::gibbs) {
    const std::string why = " had no effect: the optimizer auto ran " + std::string(mrf::to_string(ran));
    if (a.polish && a.polish_option && a.polish_option->count() > 0) out.result.warnings.push_back("--polish" + why);
    for (const CLI::Option* option : {a.iterations_option, a.t1_option, a.cooling_option})
      if (option && option->count() > 0) out.result.warnings.push_back(option->get_name() + why);
  }
  for (const std::string& w : out.result.warnings) progress.warning(w);
  return out;
}

void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
  if (std::count(outputs.begin(), outputs.end(), "-") > 1)
    throw mrf::Error("'-' (standard output) is given for two outputs: at most one output can be '-'");
  // The file an output ends up in: links followed, also a dangling one's target.
  const auto target = [](const std::string& path) {
    return std::filesystem::weakly_canonical(mrf::resolve_output(path).path);
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].empty()) continue;
    mrf::check_writable(outputs[i]);
    if (outputs[i] == "-") continue;
    for (const std::string& in : inputs)
      if (!in.empty() && std::filesystem::exists(in)) mrf::check_distinct(outputs[i], in);
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].empty() && outputs[j] != "-" && target(outputs[i]) == target(outputs[j]))
        throw mrf::Error(outputs[i] + ": given for two outputs");
  }
}

PictureFormat picture_format(const std::string& option, const std::string& path,
                             const std::vector<PictureFormat>& formats) {
  if (path == "-") return formats.front();
  const auto name = [](PictureFormat f) { return std::string(mrf::enum_name(picture_format_names, f)); };
  const std::string ext = mrf::lowercase_extension(path);
  for (const PictureFormat f : formats)
    if (ext == "." + name(f)) return f;
  std::string accepted;
  for (std::size_t i = 0; i < formats.size(); ++i)
    accepted += (i == 0 ? "." : i + 1 == formats.size() ? " or ." : ", .") + name(formats[i]);
  throw mrf::Error(option + " " + path + ": cannot write a picture " +
                   (ext.empty() ? std::string("without an extension") : "as '" + ext + "'") + "; formats accepted: " +
                   accepted + " (or - for standard output, as ." + name(formats.front()) + ")");
}

void OutputSet::add(const std::string& path) {
  try {
    const mrf::OutputTarget t = mrf::resolve_output(path);
    if (t.kind == mrf::OutputTarget::Kind::regular) written_.push_back(t.path);
  } catch (const mrf::Error&) {
    // Not a file of ours any more: nothing to remove.
  }
}

OutputSet::~OutputSet() {
  std::error_code ec;
  for (const std::string& p : written_) std::filesystem::remove(p, ec);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void print_summary(Progress& progress, const mrf::LabelResult& r, const mrf::SiteGraph& graph, double seconds,
                   const std::vector<std::string>& outputs) {
  std::string counts;
  for (std::size_t l = 0; l < r.label_counts.size(); ++l) counts += (l ? ", " : "") + std::to_string(r.label_counts[l]);
  // The weight of each kind of clique the graph has (a weight without cliques means nothing).
  std::string weights;
  if (!graph.triples().empty()) weights += "beta " + mrf::format_number(r.model.beta, 4) + ", ";
  if (!graph.pairs().empty()) weights += "beta2 " + mrf::format_number(r.model.beta2, 4) + ", ";
  char summary[320];
  std::snprintf(summary, sizeof summary, "done in %.3f s: %senergy %.6g -> %.6g, label counts [%s]", seconds,
                weights.c_str(), r.kmeans_energy, r.final_energy, counts.c_str());
  progress.line(summary);
  if (r.lower_bound) {
    std::snprintf(summary, sizeof summary, "%s %.10g, gap %.4g%% (%.3g per site)",
                  r.optimum ? "exact minimum" : "lower bound (TRW-S)", *r.lower_bound, 100.0 * *r.gap,
                  *r.gap_per_site);
    progress.line(summary);
  }
  if (!r.confidence.empty()) {
    double sum = 0.0;
    std::size_t sure = 0;
    for (const double c : r.confidence) sum += c, sure += c >= 0.9;
    const double n = static_cast<double>(r.confidence.size());
    std::string changed;
    if (r.decision == mrf::Decision::mpm)
      changed = std::to_string(r.mpm_changes) + " sites relabelled from the MAP labelling, ";
    std::snprintf(summary, sizeof summary, "decision %s: %sconfidence mean %.4f, %.1f%% of sites >= 0.9",
                  std::string(mrf::to_string(r.decision)).c_str(), changed.c_str(), sum / n, 100.0 * sure / n);
    progress.line(summary);
  }
  bool any = false;
  for (const std::string& p : outputs)
    if (!p.empty()) progress.line("wrote " + (p == "-" ? std::string("standard output") : p)), any = true;
  if (!any) progress.line("no output requested");
}

}  // namespace meshmrf_cli
