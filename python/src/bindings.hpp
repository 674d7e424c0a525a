// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the translation units of the extension _meshmrf share: the error
// type, array conversion, option parsing and the progress hook.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <mrf/mesh/read_mesh.hpp>

#include "progress.hpp"

namespace meshmrf_py {

namespace py = pybind11;

/// Raises meshmrf.Error (a ValueError) with `message`.
[[noreturn]] void raise_error(const std::string& message);

/// A #V by 3 float64 array V and a #F by k integer array F (k ≥ 3) as the
/// module reads them: in place when C-contiguous float64 and int32 or int64,
/// else converted once (int64 for F). Keeps the arrays alive.
struct MeshArrays {
  py::array_t<double, py::array::c_style | py::array::forcecast> points;
  py::array faces;
  std::size_t corners = 3;
  /// The mesh (mrf::mesh::mesh_from_arrays); call without the GIL.
  mrf::mesh::MeshInput build(const std::string& name) const;
};
/// \throws meshmrf.Error naming V or F for another shape or a non-numeric dtype
MeshArrays mesh_arrays(const py::handle& V, const py::handle& F);

/// A float64 array of `rows` rows ((rows,) or (rows, d)), C-contiguous (one
/// converted copy for other dtypes or layouts).
/// \throws meshmrf.Error "WHAT: ..." for another shape, no columns, a
///         non-numeric dtype or a value that is not finite (naming its row and column)
py::array_t<double, py::array::c_style> float_rows(const py::handle& a, const std::string& what,
                                                   std::optional<std::size_t> rows, const std::string& row_noun);

/// The command-line arguments of `options` (snake_case keywords: --kebab-case
/// VALUE; True: the flag; None: left out) appended to args, each name checked
/// against the options `cmd` has; `refused` lists the tool's options the module
/// does not take (its outputs).
/// \throws meshmrf.Error "unknown option 'NAME' (options: ...)"
void append_options(std::vector<std::string>& args, const py::kwargs& options, const CLI::App& cmd,
                    const std::vector<std::string>& refused);

/// Parses args ("--name=value"...) with cmd as the tool parses its command line.
/// \throws meshmrf.Error with CLI11's message
void parse_options(CLI::App& cmd, const std::vector<std::string>& args);

/// The text of an option value: str(value) ("0.06", "3", "auto").
std::string option_text(const py::handle& value);

/// A Progress for a run without the GIL: each stage and sweep takes the GIL,
/// calls progress(stage, sweep, sweeps, energy) when given, and checks for
/// signals, so that Ctrl-C (KeyboardInterrupt), or any exception of the
/// callable, ends the run.
meshmrf_cli::Progress python_progress(const py::object& progress);

/// A JSON value as Python objects (dict, list, str, float, int, bool, None).
py::object to_python(const nlohmann::json& j);

/// A vector as a new 1-D NumPy array.
template <class T, class U>
py::array_t<T> to_array(const std::vector<U>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  T* p = out.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) p[i] = static_cast<T>(v[i]);
  return out;
}

void add_mesh_functions(py::module_& m);
void add_label_functions(py::module_& m);
void add_segment_function(py::module_& m);

}  // namespace meshmrf_py
