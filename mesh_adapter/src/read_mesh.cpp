// SPDX-License-Identifier: GPL-3.0-or-later
// read_mesh: the reader of each format chosen by extension (read_off.cpp,
// read_ply.cpp, read_obj.cpp, read_stl.cpp), then build_mesh.cpp.
#include <mrf/mesh/read_mesh.hpp>

#include <filesystem>
#include <string>

#include <CGAL/exceptions.h>

#include <mrf/error.hpp>
#include <mrf/text_io.hpp>

#include "mesh_readers.hpp"

namespace mrf::mesh {
namespace {

namespace fs = std::filesystem;
using detail::Soup;

using Reader = Soup (*)(const std::string&, std::string_view);

// The reader of a format given as an extension (".off", "off", ".PLY"...), or
// null; ext is the lower-case extension with its dot.
Reader reader_for(std::string_view format, std::string& ext) {
  ext = lowercase_ascii(format);
  if (!ext.empty() && ext[0] != '.') ext.insert(ext.begin(), '.');
  if (ext == ".off") return &detail::read_off;
  if (ext == ".ply") return &detail::read_ply;
  if (ext == ".obj") return &detail::read_obj;
  if (ext == ".stl") return &detail::read_stl;
  return nullptr;
}

// "OFF" for ".off".
std::string format_name(const std::string& ext) {
  std::string name = ext.substr(1);
  for (char& c : name)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return name;
}

MeshInput parse_mesh(const std::string& path, const std::string& ext, Reader reader, std::string_view data) {
  try {
    return detail::build_mesh(path, reader(path, data));
  } catch (const Error&) {
    throw;
  } catch (const CGAL::Failure_exception& e) {
    // CGAL assertions are exceptions by default; garbage input must not crash.
    const std::string reason = e.message().empty() ? e.expression() : e.message();
    throw Error(path + ": not a valid " + format_name(ext) + " file (CGAL: " + reason + ")");
  } catch (const std::bad_alloc&) {
    throw Error(path + ": out of memory while reading");
  } catch (const std::exception& e) {
    throw Error(path + ": cannot read (" + std::string(e.what()) + ")");
  }
}

}  // namespace

MeshInput read_mesh(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a folder, not a mesh file");
  std::string ext;
  const Reader reader = reader_for(lowercase_extension(path), ext);
  if (!reader) throw Error(path + ": unknown mesh format '" + ext + "' (known: .off, .ply, .obj, .stl)");
  std::string data;
  try {
    data = read_file(path);
  } catch (const std::bad_alloc&) {
    throw Error(path + ": out of memory while reading");
  }
  return parse_mesh(path, ext, reader, data);
}

MeshInput read_mesh_data(std::string_view data, std::string_view format, const std::string& name) {
  std::string ext;
  const Reader reader = reader_for(format, ext);
  if (!reader) throw Error(name + ": unknown mesh format '" + ext + "' (known: .off, .ply, .obj, .stl)");
  return parse_mesh(name, ext, reader, data);
}

}  // namespace mrf::mesh
