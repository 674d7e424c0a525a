// SPDX-License-Identifier: GPL-3.0-or-later
// The extension _meshmrf: errors, array conversion, option parsing, and the
// mesh functions (read_mesh, attribute). docs/python.md documents the module.

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/mesh/attribute_spec.hpp>
#include <mrf/mesh/read_mesh.hpp>

#include "bindings.hpp"

namespace meshmrf_py {

namespace {
PyObject* error_type = nullptr;  // meshmrf.Error, alive as long as the module
}  // namespace

void raise_error(const std::string& message) {
  PyErr_SetString(error_type, message.c_str());
  throw py::error_already_set();
}

namespace {

// The dtype's kind: 'f' float, 'i' signed, 'u' unsigned, 'b' bool, ...
char kind_of(const py::array& a) { return a.dtype().kind(); }

py::array as_numpy(const py::handle& obj, const std::string& what) {
  py::array a = py::array::ensure(obj);  // numpy.asarray: no copy of an array
  if (!a) {
    PyErr_Clear();
    raise_error(what + ": expected an array");
  }
  return a;
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

}  // namespace

py::array_t<double, py::array::c_style> float_rows(const py::handle& obj, const std::string& what,
                                                   std::optional<std::size_t> rows, const std::string& row_noun) {
  const py::array a = as_numpy(obj, what);
  const char k = kind_of(a);
  if (k != 'f' && k != 'i' && k != 'u')
    raise_error(what + ": expected numbers, got an array of " + dtype_text(a));
  if (a.ndim() != 1 && a.ndim() != 2)
    raise_error(what + ": expected an array of shape (n,) or (n, d), got shape " + shape_text(a));
  if (a.ndim() == 2 && a.shape(1) == 0) raise_error(what + ": the array has no columns");
  if (rows && static_cast<std::size_t>(a.shape(0)) != *rows)
    raise_error(what + ": " + std::to_string(a.shape(0)) + " rows, expected " + std::to_string(*rows) + " (one per " +
                row_noun + ")");
  if (a.shape(0) == 0) raise_error(what + ": no rows");
  auto out = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  const std::size_t cols = a.ndim() == 2 ? static_cast<std::size_t>(a.shape(1)) : 1;
  const double* p = out.data();
  for (std::size_t i = 0, n = static_cast<std::size_t>(out.size()); i < n; ++i)
    if (!std::isfinite(p[i]))
      raise_error(what + ": row " + std::to_string(i / cols) + ", column " + std::to_string(i % cols) +
                  " is not a finite number");
  return out;
}

MeshArrays mesh_arrays(const py::handle& V, const py::handle& F) {
  MeshArrays m;
  const py::array v = as_numpy(V, "V");
  if (kind_of(v) != 'f' && kind_of(v) != 'i' && kind_of(v) != 'u')
    raise_error("V: expected vertex positions as numbers, got an array of " + dtype_text(v));
  if (v.ndim() != 2 || v.shape(1) != 3)
    raise_error("V: expected an array of shape (#V, 3), got shape " + shape_text(v));
  m.points = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  const py::array f = as_numpy(F, "F");
  if (kind_of(f) != 'i' && kind_of(f) != 'u' && !(f.size() == 0 && kind_of(f) == 'f'))
    raise_error("F: expected vertex indices as integers, got an array of " + dtype_text(f));
  if (f.ndim() != 2 || (f.shape(1) < 3 && f.shape(0) > 0))
    raise_error("F: expected an array of shape (#F, 3) (or (#F, k), k >= 3), got shape " + shape_text(f));
  m.corners = std::max<std::size_t>(3, static_cast<std::size_t>(f.shape(1)));
  const bool contiguous = (f.flags() & py::array::c_style) != 0;
  if (contiguous && (py::isinstance<py::array_t<std::int32_t>>(f) || py::isinstance<py::array_t<std::int64_t>>(f)))
    m.faces = f;
  else
    m.faces = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(f);
  return m;
}

mrf::mesh::MeshInput MeshArrays::build(const std::string& name) const {
  const std::span<const double> p(points.data(), static_cast<std::size_t>(points.size()));
  const std::size_t n = static_cast<std::size_t>(faces.size());
  if (py::isinstance<py::array_t<std::int32_t>>(faces))
    return mrf::mesh::mesh_from_arrays(p, std::span(static_cast<const std::int32_t*>(faces.data()), n), corners, name);
  return mrf::mesh::mesh_from_arrays(p, std::span(static_cast<const std::int64_t*>(faces.data()), n), corners, name);
}

std::string option_text(const py::handle& value) { return py::str(value).cast<std::string>(); }

void append_options(std::vector<std::string>& args, const py::kwargs& options, const CLI::App& cmd,
                    const std::vector<std::string>& refused) {
  for (const auto& [key, value] : options) {
    const std::string name = key.cast<std::string>();
    std::string flag = name;
    for (char& c : flag)
      if (c == '_') c = '-';
    flag = "--" + flag;
    const bool known = cmd.get_option_no_throw(flag) != nullptr &&
                       std::find(refused.begin(), refused.end(), name) == refused.end();
    if (!known) {
      std::string list;
      for (const CLI::Option* o : cmd.get_options())
        for (std::string n : o->get_lnames()) {
          for (char& c : n)
            if (c == '-') c = '_';
          if (std::find(refused.begin(), refused.end(), n) == refused.end() && n != "help")
            list += (list.empty() ? "" : ", ") + n;
        }
      raise_error("unknown option '" + name + "' (options: " + list + ")");
    }
    if (value.is_none()) continue;
    if (py::isinstance<py::bool_>(value) || py::isinstance(value, py::module_::import("numpy").attr("bool_"))) {
      args.push_back(flag + (value.cast<bool>() ? "" : "=false"));
      continue;
    }
    if (!py::isinstance<py::str>(value) && !py::isinstance(value, py::module_::import("numbers").attr("Number")))
      raise_error("option '" + name + "': expected a number, a string or a bool, got " +
                  std::string(Py_TYPE(value.ptr())->tp_name));
    args.push_back(flag + "=" + option_text(value));
  }
}

void parse_options(CLI::App& cmd, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    cmd.parse(reversed);
  } catch (const CLI::ParseError& e) {
    raise_error(e.what());
  }
}

meshmrf_cli::Progress python_progress(const py::object& progress) {
  return meshmrf_cli::Progress([progress](const meshmrf_cli::ProgressEvent& e) {
    py::gil_scoped_acquire gil;
    const std::string kind = e.kind;
    if (!progress.is_none() && kind != "warning") {
      if (kind == "sweep")
        progress(e.text, e.sweep, e.sweeps, e.energy);
      else
        progress(e.text, 0, 0, std::numeric_limits<double>::quiet_NaN());
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  });
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      // The tool's JSON writes a non-finite number as null.
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());
    }
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const nlohmann::json& e : j) out.append(to_python(e));
      return std::move(out);
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = to_python(it.value());
      return std::move(out);
    }
    default: return py::none();
  }
}

namespace {

py::tuple read_mesh(const std::string& path) {
  std::optional<mrf::mesh::MeshInput> input;
  {
    py::gil_scoped_release release;
    input = mrf::mesh::read_mesh(path);
  }
  const mrf::mesh::SurfaceMesh& mesh = input->mesh;
  const std::size_t n = mesh.number_of_vertices();
  py::array_t<double> V({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  double* v = V.mutable_data();
  for (const auto vi : mesh.vertices()) {
    const auto& p = mesh.point(vi);
    v[3 * vi.idx()] = p.x(), v[3 * vi.idx() + 1] = p.y(), v[3 * vi.idx() + 2] = p.z();
  }
  // File order: the mesh's faces with the skipped ones put back in place.
  std::vector<std::vector<std::uint32_t>> faces;
  faces.reserve(mesh.number_of_faces() + input->skipped_faces.size());
  std::size_t s = 0;
  for (const auto f : mesh.faces()) {
    while (s < input->skipped_faces.size() && input->skipped_faces[s].index == faces.size())
      faces.push_back(input->skipped_faces[s++].vertices);
    std::vector<std::uint32_t>& face = faces.emplace_back();
    for (const auto vi : vertices_around_face(mesh.halfedge(f), mesh)) face.push_back(vi.idx());
  }
  for (; s < input->skipped_faces.size(); ++s) faces.push_back(input->skipped_faces[s].vertices);
  std::size_t k = faces.empty() ? 3 : faces.front().size();
  for (std::size_t j = 0; j < faces.size(); ++j)
    if (faces[j].size() != k)
      raise_error(path + ": face " + std::to_string(j) + " has " + std::to_string(faces[j].size()) +
                  " vertices, face 0 has " + std::to_string(k) + ": read_mesh returns faces of one size");
  py::array_t<std::int64_t> F({static_cast<py::ssize_t>(faces.size()), static_cast<py::ssize_t>(k)});
  std::int64_t* f = F.mutable_data();
  for (const auto& face : faces)
    for (const std::uint32_t vi : face) *f++ = vi;
  return py::make_tuple(V, F);
}

py::array_t<double> attribute(const py::handle& V, const py::handle& F, const std::string& kind,
                              const py::object& measure, const py::object& radius, int threads) {
  const MeshArrays arrays = mesh_arrays(V, F);
  if (threads < 0 || threads > 1024) raise_error("threads: " + std::to_string(threads) + " is not an integer from 0 to 1024");
  const std::string spec = kind + ":" + (measure.is_none() ? std::string() : option_text(measure)) + ":" +
                           (radius.is_none() ? std::string() : option_text(radius));
  Eigen::VectorXd values;
  {
    py::gil_scoped_release release;
    // As `meshmrf attribute --kind KIND --measure M --radius P` parses them.
    mrf::mesh::AttributeSpec parsed = mrf::mesh::parse_attribute_spec(spec);
    parsed.threads = static_cast<unsigned>(threads);
    const mrf::mesh::MeshInput input = arrays.build("mesh");
    mrf::mesh::AttributeReport report;
    values = mrf::mesh::compute_attribute(input.mesh, parsed, report);
  }
  py::array_t<double> out(values.size());
  std::copy(values.data(), values.data() + values.size(), out.mutable_data());
  return out;
}

}  // namespace

void add_mesh_functions(py::module_& m) {
  m.def("read_mesh", &read_mesh, py::arg("path"),
        R"(Reads a mesh file (.off, .ply, .obj, .stl) as meshmrf label reads it.

Returns (V, F): V the #V by 3 float64 vertex positions, F the #F by k int64
0-based vertex indices of every face of the file (k = 3 for triangles),
both in file order (faces that the labelling skips included). Raises
meshmrf.Error for a file that does not read, or faces of different sizes.)");
  m.def("attribute", &attribute, py::arg("V"), py::arg("F"), py::arg("kind") = "curvature", py::kw_only(),
        py::arg("measure") = py::none(), py::arg("radius") = py::none(), py::arg("threads") = 0,
        R"(A per-vertex field, as meshmrf attribute computes it.

V: #V by 3 vertex positions; F: #F by k vertex indices (k >= 3).
kind: curvature, curvature-jet or roughness; measure: max, min, mean, gauss
or absmax (curvature kinds; None: the tool's default); radius: the
neighbourhood radius as a fraction of the bounding box's largest side (None
or 0: the ring neighbourhood); threads: 0 = all cores (same result for any).
Returns the #V float64 values in vertex order.)");
}

}  // namespace meshmrf_py

PYBIND11_MODULE(_meshmrf, m) {
  namespace py = pybind11;
  m.doc() = "meshmrf: Markov random field labelling of meshes and graphs (see docs/python.md).";
  meshmrf_py::error_type = PyErr_NewExceptionWithDoc(
      "meshmrf.Error", "A bad input or option, with meshmrf's one-line message.", PyExc_ValueError, nullptr);
  m.attr("Error") = py::reinterpret_borrow<py::object>(meshmrf_py::error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mrf::Error& e) {
      PyErr_SetString(meshmrf_py::error_type, e.what());
    } catch (const CLI::Error& e) {
      PyErr_SetString(meshmrf_py::error_type, e.what());
    }
  });
  m.attr("__version__") = MESHMRF_VERSION;
  meshmrf_py::add_mesh_functions(m);
  meshmrf_py::add_label_functions(m);
  meshmrf_py::add_segment_function(m);
}
