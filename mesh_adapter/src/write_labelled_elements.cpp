// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/write_labelled_elements.hpp>

#include <algorithm>
#include <array>
#include <functional>
#include <bit>
#include <charconv>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

#include <mrf/error.hpp>
#include <mrf/format.hpp>
#include <mrf/mesh/palette.hpp>
#include <mrf/text_io.hpp>

#include "threads.hpp"

namespace mrf::mesh {
namespace {

template <typename T>
void put_number(std::string& out, T value) {
  char digits[32];
  const auto [stop, ec] = std::to_chars(digits, digits + sizeof digits, value);  // shortest round trip
  out.append(digits, stop);
}

std::array<std::uint8_t, 3> colour_of(int label) {
  return label < 0 ? unlabelled_colour : label_colour(static_cast<unsigned>(label));
}

// One PLY body in memory, binary little-endian or ASCII, values appended in
// header order; each record ends with end_record().
class PlyBody {
 public:
  PlyBody(bool binary, std::string& text) : binary_(binary), text_(text) {}

  template <typename T>
  void put(T value) {
    if (binary_) {
      char bytes[sizeof(T)];
      std::memcpy(bytes, &value, sizeof(T));
      if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
      text_.append(bytes, sizeof(T));
      return;
    }
    if (!at_line_start_) text_ += ' ';
    put_number(text_, std::conditional_t<sizeof(T) == 1, unsigned, T>(value));  // uchar as a number
    at_line_start_ = false;
  }
  // label -1: an element without a site.
  void colour_and_label(int label) {
    for (const std::uint8_t c : colour_of(label)) put(c);
    put(std::int32_t(label));
  }
  void end_record() {
    if (!binary_) text_ += '\n';
    at_line_start_ = true;
  }
  void reserve(std::size_t bytes) { text_.reserve(bytes); }

 private:
  bool binary_;
  bool at_line_start_ = true;
  std::string& text_;
};

constexpr const char* colour_label_properties =
    "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int label\n";

void check_faces(const std::string& path, const SurfaceMesh& mesh) {
  for (const auto f : mesh.faces())
    if (mesh.degree(f) > 255)
      throw Error(path + ": face " + std::to_string(f.idx()) + " has more than 255 vertices");
}

// An element's label as written: -1 for no site.
int label_of(SiteIndex site, std::span<const std::uint8_t> labels) { return site == no_site ? -1 : labels[site]; }

// Faces per task of the writers: enough to amortise a task, few enough to
// share the faces between threads.
constexpr std::size_t face_chunk = std::size_t{1} << 16;

// Where each skipped face goes in file order: before[k] is the mesh face that
// skipped face k precedes, the number of faces for those after the last one.
std::vector<std::size_t> skipped_positions(std::size_t faces, std::span<const SkippedFace> skipped) {
  std::vector<std::size_t> before(skipped.size(), faces);
  std::size_t face = 0, file_index = 0;  // file_index: the file index of mesh face `face`
  for (std::size_t k = 0; k < skipped.size(); ++k) {
    const std::size_t index = skipped[k].index;
    if (index < file_index || face + (index - file_index) >= faces) break;  // these go after the last face
    face += index - file_index;
    before[k] = face;
    file_index = index + 1;
  }
  return before;
}

// Calls fn(corners, site) for the faces of the file in file order from mesh
// face `first` to mesh face `last` (excluded): each mesh face (site = face
// index) after the skipped ones just before it (site = no_site), and after
// the last mesh face the skipped faces after it when `last` is the end.
// before: skipped_positions.
template <typename Fn>
void for_each_input_face(const SurfaceMesh& mesh, std::span<const SkippedFace> skipped,
                         const std::vector<std::size_t>& before, std::size_t first, std::size_t last, Fn&& fn) {
  std::vector<std::uint32_t> corners;
  std::size_t next = static_cast<std::size_t>(std::lower_bound(before.begin(), before.end(), first) - before.begin());
  for (std::size_t j = first; j < last; ++j) {
    for (; next < skipped.size() && before[next] == j; ++next)
      fn(std::span<const std::uint32_t>(skipped[next].vertices), no_site);
    corners.clear();
    const auto f = SurfaceMesh::Face_index(static_cast<SurfaceMesh::size_type>(j));
    for (const auto v : mesh.vertices_around_face(mesh.halfedge(f))) corners.push_back(v.idx());
    fn(std::span<const std::uint32_t>(corners), static_cast<SiteIndex>(j));
  }
  if (last == mesh.number_of_faces())
    for (; next < skipped.size(); ++next) fn(std::span<const std::uint32_t>(skipped[next].vertices), no_site);
}

// A section of a file: `elements` elements, formatted in fixed chunks of
// face_chunk elements by part(text, first, last), which appends elements
// [first, last) to text. The chunks do not depend on the thread count, nor
// their text. A section of no elements has one empty chunk (which writes the
// skipped faces of a mesh without faces).
struct Section {
  std::size_t elements;
  std::function<void(std::string&, std::size_t, std::size_t)> part;
};

// The text of a whole file: its header, then its sections in order.
struct FileText {
  std::string header;
  std::vector<Section> sections;
};

// Writes a file's text to os: its chunks in batches of a few per thread,
// each batch formatted on up to `threads` threads and then written in order
// into the same strings as the batch before, so the text never costs more
// than a batch of fresh memory (on a virtual machine, filling fresh pages
// costs more than formatting into them). The bytes are those of the chunks
// concatenated, for any number of threads.
void write_text(std::ostream& os, const FileText& file, int threads) {
  os.write(file.header.data(), static_cast<std::streamsize>(file.header.size()));
  struct Chunk {
    const Section* section;
    std::size_t first, last;
  };
  std::vector<Chunk> chunks;
  for (const Section& section : file.sections) {
    const std::size_t count = std::max<std::size_t>(1, mrf::detail::chunk_count(section.elements, face_chunk));
    for (std::size_t c = 0; c < count; ++c)
      chunks.push_back({&section, std::min(section.elements, c * face_chunk),
                        std::min(section.elements, (c + 1) * face_chunk)});
  }
  const std::size_t workers = mrf::detail::worker_count(threads, chunks.size());
  std::vector<std::string> texts(std::min(chunks.size(), 4 * workers));
  for (std::size_t first = 0; first < chunks.size(); first += texts.size()) {
    const std::size_t batch = std::min(texts.size(), chunks.size() - first);
    mrf::detail::run_tasks(workers, batch, [&](std::size_t t, std::size_t) {
      const Chunk& c = chunks[first + t];
      texts[t].clear();
      c.section->part(texts[t], c.first, c.last);
    });
    for (std::size_t t = 0; t < batch; ++t) os.write(texts[t].data(), static_cast<std::streamsize>(texts[t].size()));
  }
}

// What every format writes: the mesh, its skipped faces, the labels, and for
// edge sites the input edges.
struct Labelled {
  const SurfaceMesh& mesh;
  std::span<const SkippedFace> skipped;
  SiteKind kind;
  std::span<const std::uint8_t> labels;
  std::vector<std::uint8_t> vertex_labels;            // vertex and edge kinds: one per vertex
  std::vector<std::array<std::uint32_t, 2>> edge_vertices;  // edge kind: input edges
  std::vector<SiteIndex> edge_sites;                   // edge kind: site of each input edge
  std::size_t face_count = 0;                          // faces of the file
  std::span<const double> quality;                     // empty, or one per site (PLY only)
  std::vector<double> vertex_quality;                  // with quality, vertex and edge kinds: one per vertex
  std::vector<std::size_t> skipped_before;             // skipped_positions
  int threads = 1;
};

// The quality of an element: 0 for no site.
float quality_of(SiteIndex site, std::span<const double> quality) {
  return site == no_site ? 0.0f : static_cast<float>(quality[site]);
}

FileText ply_file(const Labelled& in, bool binary) {
  const SurfaceMesh& mesh = in.mesh;
  const bool vertex_colours = in.kind != SiteKind::face, face_colours = in.kind == SiteKind::face;
  const bool quality = !in.quality.empty();
  const char* comment = in.kind == SiteKind::vertex ? "meshmrf vertex labels"
                        : in.kind == SiteKind::face ? "meshmrf face labels"
                                                    : "meshmrf edge labels (vertices: majority of incident edges)";
  std::string header = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                       " 1.0\ncomment " + comment + "\nelement vertex " + std::to_string(mesh.number_of_vertices()) +
                       "\nproperty double x\nproperty double y\nproperty double z\n";
  const std::string quality_property = quality ? "property float quality\n" : "";
  if (vertex_colours) header += colour_label_properties + quality_property;
  header += "element face " + std::to_string(in.face_count) + "\nproperty list uchar int vertex_indices\n";
  if (face_colours) header += colour_label_properties + quality_property;
  if (in.kind == SiteKind::edge)
    header += "element edge " + std::to_string(in.edge_sites.size()) +
              "\nproperty int vertex1\nproperty int vertex2\n" + colour_label_properties + quality_property;
  header += "end_header\n";
  FileText out{std::move(header), {}};
  out.sections.push_back({mesh.number_of_vertices(), [&in, &mesh, binary, vertex_colours, quality](
                                                         std::string& text, std::size_t first, std::size_t last) {
    PlyBody body(binary, text);
    body.reserve((last - first) * 36);
    for (std::size_t i = first; i < last; ++i) {
      const Point& p = mesh.point(SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(i)));
      body.put(p.x()), body.put(p.y()), body.put(p.z());
      if (vertex_colours) body.colour_and_label(in.vertex_labels[i]);
      if (vertex_colours && quality) body.put(static_cast<float>(in.vertex_quality[i]));
      body.end_record();
    }
  }});
  out.sections.push_back({mesh.number_of_faces(), [&in, &mesh, binary, face_colours, quality](
                                                      std::string& text, std::size_t first, std::size_t last) {
    PlyBody body(binary, text);
    body.reserve((last - first) * 20);
    for_each_input_face(mesh, in.skipped, in.skipped_before, first, last,
                        [&](std::span<const std::uint32_t> corners, SiteIndex site) {
                          body.put(static_cast<std::uint8_t>(corners.size()));
                          for (const std::uint32_t c : corners) body.put(static_cast<std::int32_t>(c));
                          if (face_colours) body.colour_and_label(label_of(site, in.labels));
                          if (face_colours && quality) body.put(quality_of(site, in.quality));
                          body.end_record();
                        });
  }});
  out.sections.push_back({in.edge_sites.size(), [&in, binary, quality](std::string& text, std::size_t first,
                                                                       std::size_t last) {
    PlyBody body(binary, text);
    body.reserve((last - first) * 16);
    for (std::size_t i = first; i < last; ++i) {
      body.put(static_cast<std::int32_t>(in.edge_vertices[i][0])),
          body.put(static_cast<std::int32_t>(in.edge_vertices[i][1]));
      body.colour_and_label(label_of(in.edge_sites[i], in.labels));
      if (quality) body.put(quality_of(in.edge_sites[i], in.quality));
      body.end_record();
    }
  }});
  return out;
}

FileText off_file(const Labelled& in) {
  const SurfaceMesh& mesh = in.mesh;
  const bool face_colours = in.kind == SiteKind::face;
  FileText out{std::string(face_colours ? "OFF\n" : "COFF\n") + std::to_string(mesh.number_of_vertices()) + ' ' +
                   std::to_string(in.face_count) + " 0\n",
               {}};
  out.sections.push_back({mesh.number_of_vertices(), [&in, &mesh, face_colours](std::string& text, std::size_t first,
                                                                                std::size_t last) {
    text.reserve((last - first) * 64);
    for (std::size_t i = first; i < last; ++i) {
      const Point& p = mesh.point(SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(i)));
      put_number(text, p.x()), text += ' ', put_number(text, p.y()), text += ' ', put_number(text, p.z());
      if (!face_colours) {
        for (const unsigned c : label_colour(in.vertex_labels[i])) text += ' ', put_number(text, c);
        text += " 255";
      }
      text += '\n';
    }
  }});
  out.sections.push_back({mesh.number_of_faces(), [&in, &mesh, face_colours](std::string& text, std::size_t first,
                                                                             std::size_t last) {
    text.reserve((last - first) * 32);
    for_each_input_face(mesh, in.skipped, in.skipped_before, first, last,
                        [&](std::span<const std::uint32_t> corners, SiteIndex site) {
                          put_number(text, corners.size());
                          for (const std::uint32_t c : corners) text += ' ', put_number(text, c);
                          if (face_colours)
                            for (const unsigned c : colour_of(label_of(site, in.labels))) text += ' ', put_number(text, c);
                          text += '\n';
                        });
  }});
  return out;
}

FileText obj_file(const Labelled& in) {
  const SurfaceMesh& mesh = in.mesh;
  const bool face_labels = in.kind == SiteKind::face;
  std::string out = std::string("# meshmrf ") + std::string(to_string(in.kind)) + " labels" +
                    (in.kind == SiteKind::edge ? " (vertices: majority of incident edges)" : "") + "\n";
  out.reserve(mesh.number_of_vertices() * 72 + in.face_count * 24);
  for (const auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    out += "v ", put_number(out, p.x()), out += ' ', put_number(out, p.y()), out += ' ', put_number(out, p.z());
    if (!face_labels)
      for (const unsigned c : label_colour(in.vertex_labels[v.idx()])) out += ' ', put_number(out, c / 255.0);
    out += '\n';
  }
  int run = -2;  // label of the current run of faces
  for_each_input_face(mesh, in.skipped, in.skipped_before, 0, mesh.number_of_faces(),
                      [&](std::span<const std::uint32_t> corners, SiteIndex site) {
    if (face_labels) {
      const int label = label_of(site, in.labels);
      if (label != run) {
        const std::string name = label < 0 ? "skipped" : "label_" + std::to_string(label);
        out += "g " + name + "\nusemtl " + name + "\n";
        run = label;
      }
    }
    out += 'f';
    for (const std::uint32_t c : corners) out += ' ', put_number(out, std::uint64_t{c} + 1);
    out += '\n';
  });
  return {std::move(out), {}};
}

void write_labelled(const std::string& path, const SurfaceMesh& mesh, const MeshInput* input, SiteKind kind,
                    std::span<const std::uint8_t> labels, MeshFormat format, bool binary,
                    std::span<const double> quality, int threads) {
  if (mesh.has_garbage()) throw Error(path + ": cannot write a mesh with removed elements");
  const std::size_t n = site_count(mesh, kind);
  if (labels.size() != n)
    throw Error(path + ": " + std::to_string(labels.size()) + " labels for " + std::to_string(n) + " " +
                (kind == SiteKind::vertex && n != 1 ? "vertices" : std::string(to_string(kind)) + (n == 1 ? "" : "s")));
  if (!quality.empty() && quality.size() != n)
    throw Error(path + ": " + std::to_string(quality.size()) + " quality values for " + std::to_string(n) + " sites");
  const std::span<const SkippedFace> skipped =
      input ? std::span<const SkippedFace>(input->skipped_faces) : std::span<const SkippedFace>();
  if (format == MeshFormat::ply) {
    check_faces(path, mesh);
    for (const SkippedFace& f : skipped)
      if (f.vertices.size() > 255)
        throw Error(path + ": face " + std::to_string(f.index) + " has more than 255 vertices");
  }
  Labelled in{mesh, skipped, kind, labels, {}, {}, {}, mesh.number_of_faces() + skipped.size(),
               format == MeshFormat::ply ? quality : std::span<const double>(), {},
               skipped_positions(mesh.number_of_faces(), skipped), threads};
  if (kind == SiteKind::vertex) in.vertex_labels.assign(labels.begin(), labels.end());
  if (kind == SiteKind::edge) {
    in.vertex_labels = vertex_labels_from_edges(mesh, labels);
    if (input) {
      in.edge_sites = input_sites(*input, kind, &in.edge_vertices);
    } else {
      in.edge_vertices = edge_vertex_pairs(mesh);
      in.edge_sites.resize(in.edge_vertices.size());
      for (std::size_t i = 0; i < in.edge_sites.size(); ++i) in.edge_sites[i] = static_cast<SiteIndex>(i);
    }
  }
  if (!in.quality.empty() && kind == SiteKind::vertex) in.vertex_quality.assign(quality.begin(), quality.end());
  if (!in.quality.empty() && kind == SiteKind::edge) {
    // A vertex: the mean quality of its edges (0 without edges).
    const auto pairs = edge_vertex_pairs(mesh);
    std::vector<std::uint32_t> count(mesh.number_of_vertices(), 0);
    in.vertex_quality.assign(mesh.number_of_vertices(), 0.0);
    for (std::size_t e = 0; e < pairs.size(); ++e)
      for (const std::uint32_t v : pairs[e]) in.vertex_quality[v] += quality[e], ++count[v];
    for (std::size_t v = 0; v < count.size(); ++v)
      if (count[v] > 0) in.vertex_quality[v] /= count[v];
  }
  const FileText file = format == MeshFormat::ply ? ply_file(in, binary)
                        : format == MeshFormat::off ? off_file(in)
                                                    : obj_file(in);
  write_file_atomically(path, [&](std::ostream& os) { write_text(os, file, threads); }, format == MeshFormat::ply);
}

}  // namespace

std::vector<std::uint8_t> vertex_labels_from_edges(const SurfaceMesh& mesh,
                                                   std::span<const std::uint8_t> edge_labels) {
  const auto pairs = edge_vertex_pairs(mesh);  // throws on garbage
  if (edge_labels.size() != pairs.size())
    throw Error("vertex_labels_from_edges: " + std::to_string(edge_labels.size()) + " labels for " +
                std::to_string(pairs.size()) + " edges");
  // Counts per (vertex, label) over the labels in use only.
  const unsigned C = edge_labels.empty() ? 1u : 1u + *std::max_element(edge_labels.begin(), edge_labels.end());
  std::vector<std::uint32_t> counts(mesh.number_of_vertices() * C, 0);
  for (std::size_t i = 0; i < pairs.size(); ++i)
    for (const std::uint32_t v : pairs[i]) ++counts[std::size_t(v) * C + edge_labels[i]];
  std::vector<std::uint8_t> out(mesh.number_of_vertices(), 0);
  for (std::size_t v = 0; v < out.size(); ++v) {
    const auto first = counts.begin() + static_cast<std::ptrdiff_t>(v * C);
    // max_element returns the first maximum: the smallest label among ties,
    // and label 0 for a vertex without edges.
    out[v] = static_cast<std::uint8_t>(std::max_element(first, first + C) - first);
  }
  return out;
}

MeshFormat parse_mesh_format(std::string_view name) {
  for (const auto& [format, format_name, help] : mesh_format_names)
    if (format_name == name) return format;
  throw Error("mesh format '" + std::string(name) + "': unknown (known: " + join(enum_names(mesh_format_names)) + ")");
}

std::optional<MeshFormat> mesh_format_of(std::string_view path) {
  const std::string ext = lowercase_extension(path);
  for (const auto& [format, name, help] : mesh_format_names)
    if (ext == "." + std::string(name)) return format;
  return std::nullopt;
}

void write_labelled_mesh(const std::string& path, const MeshInput& input, SiteKind kind,
                        std::span<const std::uint8_t> labels, MeshFormat format, bool binary,
                        std::span<const double> quality, int threads) {
  write_labelled(path, input.mesh, &input, kind, labels, format, binary, quality, threads);
}

void write_labelled_mesh(const std::string& path, const SurfaceMesh& mesh, SiteKind kind,
                        std::span<const std::uint8_t> labels, bool binary) {
  write_labelled(path, mesh, nullptr, kind, labels, MeshFormat::ply, binary, {}, 1);
}

}  // namespace mrf::mesh
