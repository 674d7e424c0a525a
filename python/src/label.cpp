// SPDX-License-Identifier: GPL-3.0-or-later
// meshmrf.label and meshmrf.label_graph: the pipeline of `meshmrf label` and
// `meshmrf graph` on arrays, with the tool's option parser and report.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/mesh/element_sites.hpp>

#include "bindings.hpp"
#include "common.hpp"
#include "label_mesh.hpp"
#include "report.hpp"
#include "weights.hpp"

namespace meshmrf_py {
namespace {

using meshmrf_cli::seconds_since;

// The tool's options that write files or talk to the terminal: the module
// returns its results instead.
const std::vector<std::string> refused_label_options = {
    "out", "out_format", "render", "render_each", "render_size", "render_view", "render_up", "regions",
    "labels", "confidence", "report", "quiet", "ascii", "attribute", "sites", "seed", "output_dir", "jobs"};

struct Result {
  py::object labels, regions, report, confidence;
};

// The module returns the confidence rather than writing it: a non-empty file
// name is what switches the tool's sampler on (make_label_options).
constexpr const char* returned_confidence = "(returned as Result.confidence)";

std::string result_repr(const Result& r) {
  const py::dict report = r.report.cast<py::dict>();
  std::string s = "<meshmrf.Result: " + std::to_string(py::len(r.labels)) + " " +
                  py::str(report["input"]["site_kind"]).cast<std::string>() + " sites, C = " +
                  py::str(report["labels"]).cast<std::string>() + ", energy " +
                  py::str(report["energy"]["final"]).cast<std::string>();
  if (!r.regions.is_none()) s += ", " + py::str(report["regions"]["count"]).cast<std::string>() + " regions";
  return s + ">";
}

// Per input element: the value of its site, -1 for an element without one.
template <class Out, class T>
py::array_t<Out> per_element(const std::vector<mrf::SiteIndex>& sites, const std::vector<T>& values) {
  py::array_t<Out> out(static_cast<py::ssize_t>(sites.size()));
  Out* p = out.mutable_data();
  for (std::size_t j = 0; j < sites.size(); ++j)
    p[j] = sites[j] == mrf::mesh::no_site ? Out(-1) : static_cast<Out>(values[sites[j]]);
  return out;
}

std::string element_noun(mrf::mesh::SiteKind kind) {
  return kind == mrf::mesh::SiteKind::vertex ? "vertex" : kind == mrf::mesh::SiteKind::face ? "face" : "edge";
}

Result label(const py::handle& V, const py::handle& F, const py::object& attribute, const py::object& k,
             const std::string& sites, const py::object& seed, bool confidence, const py::object& progress,
             const py::kwargs& options) {
  const auto start = std::chrono::steady_clock::now();
  meshmrf_cli::LabelArgs a;
  CLI::App cmd("meshmrf.label");
  meshmrf_cli::add_mesh_label_options(&cmd, a);
  std::vector<std::string> args = {"-k", option_text(k), "--sites=" + sites, "--seed=" + option_text(seed)};
  const bool spec = py::isinstance<py::str>(attribute);
  if (spec) args.push_back("--attribute=" + attribute.cast<std::string>());
  append_options(args, options, cmd, refused_label_options);
  parse_options(cmd, args);
  if (confidence) a.model.confidence_file = returned_confidence;
  a.mesh = "mesh";
  const MeshArrays arrays = mesh_arrays(V, F);
  const mrf::mesh::SiteKind kind = mrf::mesh::parse_site_kind(a.sites);
  meshmrf_cli::Progress hook = python_progress(progress);

  std::optional<mrf::mesh::MeshInput> input;
  std::optional<mrf::SiteGraph> graph;
  std::vector<mrf::SiteIndex> element_sites;
  mrf::LabelOptions o;
  double read_s = 0.0;
  {
    py::gil_scoped_release release;
    o = meshmrf_cli::make_label_options(a.model, hook);
    const auto t = std::chrono::steady_clock::now();
    input = arrays.build(a.mesh);
    graph = meshmrf_cli::mesh_site_graph(a, *input);
    element_sites = mrf::mesh::input_sites(*input, kind);
    read_s = seconds_since(t);
  }
  // An attribute array has a row per input element; the rows of elements
  // without a site (skipped faces) are left out.
  Eigen::MatrixXd y;
  if (!spec) {
    const auto rows = float_rows(attribute, "attribute", element_sites.size(), element_noun(kind));
    const Eigen::Index d = rows.ndim() == 2 ? static_cast<Eigen::Index>(rows.shape(1)) : 1;
    y.resize(static_cast<Eigen::Index>(graph->size()), d);
    const double* p = rows.data();
    for (std::size_t j = 0; j < element_sites.size(); ++j)
      if (element_sites[j] != mrf::mesh::no_site)
        for (Eigen::Index c = 0; c < d; ++c) y(element_sites[j], c) = p[j * d + c];
  }
  nlohmann::json report;
  std::optional<meshmrf_cli::LabelledMesh> m;
  {
    py::gil_scoped_release release;
    m = meshmrf_cli::label_mesh(a, o, *input, std::move(*graph), hook, true, spec ? nullptr : &y);
    meshmrf_cli::ReportInput r = meshmrf_cli::mesh_report_input(a, *input, *m);
    if (!spec) r.attribute = "array";
    r.seconds = {{"read", read_s}, {"attribute", m->attribute_seconds}, {"write", 0.0}, {"total", seconds_since(start)}};
    report = meshmrf_cli::make_report(r);
  }
  const std::vector<double>& sure = m->run.result.confidence;  // empty unless sampled
  return {per_element<std::int32_t>(element_sites, m->run.result.labels),
          per_element<std::int32_t>(element_sites, m->regions.region), to_python(report),
          sure.empty() ? py::none() : py::object(per_element<double>(element_sites, sure))};
}

// One clique array (m, 2) or (m, 3) into pairs or triples, checked against n sites.
void add_cliques(const py::handle& obj, const std::string& what, std::size_t n, std::vector<mrf::Pair>& pairs,
                 std::vector<mrf::Triple>& triples, std::vector<std::pair<int, std::size_t>>& widths) {
  py::array a = py::array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    raise_error(what + ": expected an integer array of shape (m, 2) or (m, 3)");
  }
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && !(a.size() == 0 && kind == 'f'))
    raise_error(what + ": expected site indices as integers, got an array of " +
                py::str(a.dtype()).cast<std::string>());
  if (a.ndim() != 2 || (a.shape(1) != 2 && a.shape(1) != 3))
    raise_error(what + ": expected an array of shape (m, 2) or (m, 3), got " + std::to_string(a.ndim()) +
                " dimensions" + (a.ndim() == 2 ? " of width " + std::to_string(a.shape(1)) : std::string()));
  const auto c = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  const std::size_t w = static_cast<std::size_t>(a.shape(1)), rows = static_cast<std::size_t>(a.shape(0));
  const std::int64_t* p = c.data();
  for (std::size_t r = 0; r < rows; ++r) {
    std::array<mrf::SiteIndex, 3> s{};
    for (std::size_t j = 0; j < w; ++j) {
      const std::int64_t v = p[r * w + j];
      if (v < 0 || static_cast<std::uint64_t>(v) >= n)
        raise_error(what + ": row " + std::to_string(r) + " has site index " + std::to_string(v) +
                    ", out of range [0, " + std::to_string(n) + ")");
      s[j] = static_cast<mrf::SiteIndex>(v);
    }
    if (w == 2)
      pairs.push_back({s[0], s[1]});
    else
      triples.push_back({s[0], s[1], s[2]});
  }
  widths.emplace_back(static_cast<int>(w), rows);
}

Result label_graph(const py::handle& cliques, const py::handle& observations, const py::object& k,
                   const py::object& seed, const py::object& weights, bool confidence, const py::object& progress,
                   const py::kwargs& options) {
  const auto start = std::chrono::steady_clock::now();
  meshmrf_cli::ModelArgs model;
  std::string weight_spec = "uniform";
  CLI::App cmd("meshmrf.label_graph");
  meshmrf_cli::add_weights_option(&cmd, weight_spec, false);
  meshmrf_cli::add_model_options(&cmd, model, "sites", "site order");
  std::vector<std::string> args = {"-k", option_text(k), "--seed=" + option_text(seed)};
  const bool weight_arrays = !weights.is_none() && !py::isinstance<py::str>(weights);
  if (!weights.is_none() && !weight_arrays) args.push_back("--weights=" + weights.cast<std::string>());
  append_options(args, options, cmd, {"labels", "confidence", "report", "quiet", "weights", "seed"});
  parse_options(cmd, args);
  if (confidence) model.confidence_file = returned_confidence;

  const auto y_rows = float_rows(observations, "observations", std::nullopt, "site");
  const std::size_t n = static_cast<std::size_t>(y_rows.shape(0));
  const Eigen::Index d = y_rows.ndim() == 2 ? static_cast<Eigen::Index>(y_rows.shape(1)) : 1;
  Eigen::MatrixXd y(static_cast<Eigen::Index>(n), d);
  for (std::size_t i = 0; i < n; ++i)
    for (Eigen::Index c = 0; c < d; ++c) y(static_cast<Eigen::Index>(i), c) = y_rows.data()[i * d + c];

  // Cliques: one array, or a list of them (their rows in list order).
  std::vector<mrf::Pair> pairs;
  std::vector<mrf::Triple> triples;
  std::vector<std::pair<int, std::size_t>> widths;  // width and rows of each clique array
  // A list is one array when NumPy reads it as one of 2 dimensions ([[0, 1], [1, 2]]).
  bool list = py::isinstance<py::list>(cliques) || py::isinstance<py::tuple>(cliques);
  if (list) {
    const py::array whole = py::array::ensure(cliques);
    if (!whole) PyErr_Clear();
    list = !whole || whole.ndim() != 2;
  }
  if (list) {
    std::size_t i = 0;
    for (const py::handle c : cliques) add_cliques(c, "cliques[" + std::to_string(i++) + "]", n, pairs, triples, widths);
  } else {
    add_cliques(cliques, "cliques", n, pairs, triples, widths);
  }
  // Weights as arrays: one per clique array, in its row order.
  std::vector<double> pair_weights, triple_weights;
  if (weight_arrays) {
    std::vector<py::object> parts;
    if (list) {
      for (const py::handle w : weights) parts.push_back(py::reinterpret_borrow<py::object>(w));
      if (parts.size() != widths.size())
        raise_error("weights: " + std::to_string(parts.size()) + " arrays for " + std::to_string(widths.size()) +
                    " clique arrays");
    } else {
      parts.push_back(weights);
    }
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const auto [width, count] = widths[i];
      const std::string what = list ? "weights[" + std::to_string(i) + "]" : "weights";
      const auto w = float_rows(parts[i], what, count, "clique");
      if (w.ndim() != 1) raise_error(what + ": expected one weight per clique, shape (" + std::to_string(count) + ",)");
      std::vector<double>& out = width == 2 ? pair_weights : triple_weights;
      out.insert(out.end(), w.data(), w.data() + count);
    }
    if (pair_weights.empty() && !pairs.empty()) pair_weights.assign(pairs.size(), 1.0);
    if (triple_weights.empty() && !triples.empty()) triple_weights.assign(triples.size(), 1.0);
  }
  meshmrf_cli::Progress hook = python_progress(progress);
  nlohmann::json report;
  std::optional<meshmrf_cli::Labelling> run;
  {
    py::gil_scoped_release release;
    const mrf::LabelOptions o = meshmrf_cli::make_label_options(model, hook);
    mrf::SiteGraph graph = weight_arrays ? mrf::SiteGraph(n, std::move(pairs), std::move(pair_weights),
                                                          std::move(triples), std::move(triple_weights))
                                         : mrf::SiteGraph(n, std::move(pairs), std::move(triples));
    const double read_s = seconds_since(start);
    // As meshmrf graph --weights: uniform, contrast or a clique weight file.
    const mrf::mesh::CliqueWeightOptions weight_options = meshmrf_cli::parse_weights(weight_spec, false);
    nlohmann::json clique_weights = nullptr;
    if (weight_options.scheme != mrf::mesh::WeightScheme::uniform) {
      const mrf::mesh::CliqueWeightResult w = meshmrf_cli::graph_weights(weight_options, graph, y);
      graph = graph.with_weights(w.weights.pairs, w.weights.triples);
      clique_weights = meshmrf_cli::weights_json(weight_options, w);
    }
    run = meshmrf_cli::run_labelling(model, o, graph, y, hook);
    meshmrf_cli::ReportInput r;
    r.input_path = "cliques";
    r.sites = graph.size();
    r.site_kind = "graph";
    r.attribute = "observations";
    r.attribute_dimension = static_cast<long>(y.cols());
    r.seed = model.seed;
    r.preset = model.preset;
    r.options = &run->options;
    r.result = &run->result;
    r.selection = run->selection ? &*run->selection : nullptr;
    r.selection_options = run->selection_options ? &*run->selection_options : nullptr;
    r.clique_weights = clique_weights;
    r.seconds = {{"read", read_s}, {"attribute", 0.0}, {"write", 0.0}, {"total", seconds_since(start)}};
    report = meshmrf_cli::make_report(r);
  }
  py::object sure = py::none();
  if (!run->result.confidence.empty()) sure = to_array<double>(run->result.confidence);
  return {to_array<std::int32_t>(run->result.labels), py::none(), to_python(report), sure};
}

}  // namespace

void add_label_functions(py::module_& m) {
  py::class_<Result>(m, "Result", "The outcome of a labelling: labels, regions and the report.")
      .def_readonly("labels", &Result::labels,
                    "int32 array, the label 0..C-1 of each input element (vertex, face or edge per sites; "
                    "graph: each site); -1 for a face the mesh could not hold")
      .def_readonly("regions", &Result::regions,
                    "int32 array, the connected region of each input element (-1 as in labels); None for a graph")
      .def_readonly("report", &Result::report, "dict with the keys of meshmrf's JSON report (docs/cli.md)")
      .def_readonly("confidence", &Result::confidence,
                    "float64 array, the posterior marginal of each input element's label in [0, 1] (-1 as in "
                    "labels), when asked for with confidence=True or decision=\"mpm\"; else None")
      .def("__repr__", &result_repr);
  m.def("label", &label, py::arg("V"), py::arg("F"), py::arg("attribute"), py::arg("k"), py::kw_only(),
        py::arg("sites") = "vertex", py::arg("seed") = 1, py::arg("confidence") = false, py::arg("progress") = py::none(),
        R"(Labels the vertices, faces or edges of a mesh as meshmrf label does.

V: #V by 3 vertex positions; F: #F by k 0-based vertex indices (k >= 3).
attribute: a #S or #S by d array, one row per input element of the sites
(vertex: #V rows, face: #F rows, edge: one per edge in docs/cli.md's
order), or a spec string as meshmrf label --attribute takes it
("curvature:max:0.06", "mean-curvature", "sdf", "vertex:SPEC", ...).
k: the number of labels C (1 to 255) or "auto" (see k_range, k_criterion).
sites: "vertex", "face" or "edge"; seed: the random seed.
confidence: sample the posterior marginals and return each element's
confidence (Result.confidence), as meshmrf label --confidence writes it.
progress: None, or a callable progress(stage, sweep, sweeps, energy) called
once per stage (sweep = 0) and once per sweep or cycle.
options: meshmrf label's options in snake_case (optimizer="icm",
estimation="fixed", preset="paper", weights="dihedral", threads=2,
k_range="2:6", k_criterion="bic", beta=0.5, polish=True, min_region=10, ...).
Returns a Result. Raises meshmrf.Error with the tool's message for a bad
array, option or value; KeyboardInterrupt (Ctrl-C) ends the run.)");
  m.def("label_graph", &label_graph, py::arg("cliques"), py::arg("observations"), py::arg("k"), py::kw_only(),
        py::arg("seed") = 1, py::arg("weights") = py::none(), py::arg("confidence") = false,
        py::arg("progress") = py::none(),
        R"(Labels the sites of any graph as meshmrf graph does.

cliques: an #P by 2 or #T by 3 integer array of site indices in [0, n), or a
list of such arrays (their rows in list order). observations: an n or n by
d array, one row per site. k: C or "auto". weights: None (uniform),
"uniform", "contrast", a clique weight file, or one float array per clique
array (one weight >= 0 per row). confidence, progress and options as for label.
Returns a Result (regions None).)");
}

}  // namespace meshmrf_py
