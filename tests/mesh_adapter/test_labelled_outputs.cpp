// SPDX-License-Identifier: GPL-3.0-or-later
// Labelled meshes of a file with skipped faces: input_sites (one entry per
// input element), every input face kept by write_labelled_mesh in PLY, OFF and
// OBJ, the PLY element order, and the PLY as python3-meshio reads it.

#include <mrf/mesh/write_labelled_elements.hpp>

#include <cstdio>
#include <sstream>

#include <gtest/gtest.h>

#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/palette.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/mesh/vertex_attribute.hpp>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

// Six vertices, five faces: 0 and 1 make a square, 2 has a repeated vertex, 3
// is a third face on the edge 0-2 (non-manifold), 4 is kept. The mesh holds
// faces 0, 1, 4; its edges are 01 02 03 12 15 23 25, and the skipped face 3
// adds 04 and 24 (input edges 3 and 7).
const char* const five_faces_off =
    "OFF\n6 5 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n2 0.5 0\n"
    "3 0 1 2\n3 0 2 3\n3 1 1 2\n3 0 2 4\n3 2 1 5\n";

MeshInput five_faces() { return read_mesh_data(five_faces_off, "off", "five.off"); }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> words_of(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The faces of a mesh and its skipped faces, as the file lists them.
std::vector<std::vector<std::uint32_t>> file_faces(const MeshInput& in) {
  std::vector<std::vector<std::uint32_t>> kept;
  for (const auto f : in.mesh.faces()) {
    std::vector<std::uint32_t> c;
    for (const auto v : in.mesh.vertices_around_face(in.mesh.halfedge(f))) c.push_back(v.idx());
    kept.push_back(c);
  }
  std::vector<std::vector<std::uint32_t>> all;
  std::size_t k = 0, s = 0;
  while (k < kept.size() || s < in.skipped_faces.size()) {
    if (s < in.skipped_faces.size() && in.skipped_faces[s].index == all.size()) all.push_back(in.skipped_faces[s++].vertices);
    else all.push_back(kept[k++]);
  }
  return all;
}

using mrf::SiteIndex;
constexpr SiteIndex unset = no_site;

}  // namespace

TEST(InputSites, SkippedFacesAndTheirEdgesHaveNoSite) {
  const MeshInput in = five_faces();
  ASSERT_EQ(in.mesh.number_of_faces(), 3u);
  ASSERT_EQ(in.skipped_faces.size(), 2u);
  EXPECT_EQ(in.skipped_faces[0].index, 2u);
  EXPECT_EQ(in.skipped_faces[0].vertices, (std::vector<std::uint32_t>{1, 1, 2}));
  EXPECT_EQ(in.skipped_faces[1].index, 3u);
  EXPECT_EQ(in.skipped_faces[1].vertices, (std::vector<std::uint32_t>{0, 2, 4}));

  EXPECT_EQ(input_sites(in, SiteKind::vertex), (std::vector<SiteIndex>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(input_sites(in, SiteKind::face), (std::vector<SiteIndex>{0, 1, unset, unset, 2}));
  std::vector<std::array<std::uint32_t, 2>> pairs;
  EXPECT_EQ(input_sites(in, SiteKind::edge, &pairs), (std::vector<SiteIndex>{0, 1, 2, unset, 3, 4, 5, unset, 6}));
  EXPECT_EQ(pairs, (std::vector<std::array<std::uint32_t, 2>>{
                       {0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 2}, {1, 5}, {2, 3}, {2, 4}, {2, 5}}));

  // Without skipped faces, input element j is site j.
  const MeshInput clean = read_mesh_data("OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n", "off", "sq");
  EXPECT_EQ(input_sites(clean, SiteKind::face), (std::vector<SiteIndex>{0, 1}));
  EXPECT_EQ(input_sites(clean, SiteKind::edge), (std::vector<SiteIndex>{0, 1, 2, 3, 4}));
}

TEST(LabelledOutputs, EveryFormatKeepsEveryInputFaceInFileOrder) {
  const MeshInput in = five_faces();
  const std::vector<std::uint8_t> vertex_labels{0, 1, 2, 3, 4, 5}, face_labels{1, 2, 3},
      edge_labels{0, 1, 2, 3, 4, 5, 6};
  TempDir dir;
  for (const MeshFormat format : {MeshFormat::ply, MeshFormat::off, MeshFormat::obj})
    for (const SiteKind kind : {SiteKind::vertex, SiteKind::face, SiteKind::edge}) {
      const std::string name = std::string(to_string(kind)) + "." + std::string(to_string(format));
      const std::string path = dir.file(name);
      const auto& labels = kind == SiteKind::vertex ? vertex_labels : kind == SiteKind::face ? face_labels : edge_labels;
      write_labelled_mesh(path, in, kind, labels, format, /*binary=*/false);
      const MeshInput back = read_mesh(path);
      ASSERT_EQ(back.mesh.number_of_vertices(), 6u) << name;
      for (const auto v : in.mesh.vertices()) EXPECT_EQ(back.mesh.point(v), in.mesh.point(v)) << name;
      EXPECT_EQ(file_faces(back), file_faces(in)) << name;
      EXPECT_EQ(back.warnings, in.warnings) << name;

      // Colours: per vertex (vertex sites; edge sites by majority) or per face.
      const std::vector<std::string> lines = lines_of(slurp(path));
      const std::vector<std::uint8_t> per_vertex =
          kind == SiteKind::vertex ? vertex_labels : vertex_labels_from_edges(in.mesh, edge_labels);
      if (format == MeshFormat::off) {
        EXPECT_EQ(lines[0], kind == SiteKind::face ? "OFF" : "COFF") << name;
        for (int f = 0; f < 5; ++f) {
          const auto w = words_of(lines[2 + 6 + f]);
          if (kind != SiteKind::face) {
            EXPECT_EQ(w.size(), 4u) << name;  // no face colour
            continue;
          }
          ASSERT_EQ(w.size(), 7u) << name << " face " << f;
          const auto rgb = f == 2 || f == 3 ? unlabelled_colour : label_colour(face_labels[f < 2 ? f : 2]);
          for (int c = 0; c < 3; ++c) EXPECT_EQ(std::stoi(w[4 + c]), rgb[c]) << name << " face " << f;
        }
        if (kind != SiteKind::face)
          for (int v = 0; v < 6; ++v) {
            const auto w = words_of(lines[2 + v]);
            ASSERT_EQ(w.size(), 7u) << name;
            for (int c = 0; c < 3; ++c) EXPECT_EQ(std::stoi(w[3 + c]), label_colour(per_vertex[v])[c]) << name;
            EXPECT_EQ(w[6], "255");
          }
      }
      if (format == MeshFormat::obj) {
        std::vector<std::string> v_lines, f_lines, groups;
        for (const std::string& l : lines) {
          if (l.starts_with("v ")) v_lines.push_back(l);
          if (l.starts_with("f ")) f_lines.push_back(l);
          if (l.starts_with("usemtl ")) groups.push_back(l.substr(7) + "@" + std::to_string(f_lines.size()));
        }
        ASSERT_EQ(v_lines.size(), 6u);
        EXPECT_EQ(f_lines[3], "f 1 3 5") << name;  // the non-manifold face, 1-based, in its place
        if (kind == SiteKind::face) {
          // Runs of equal label in face order: 1, 2, skipped (faces 2-3), 3.
          EXPECT_EQ(groups, (std::vector<std::string>{"label_1@0", "label_2@1", "skipped@2", "label_3@4"}));
          EXPECT_EQ(words_of(v_lines[0]).size(), 4u);
        } else {
          EXPECT_TRUE(groups.empty());
          for (int v = 0; v < 6; ++v) {
            const auto w = words_of(v_lines[v]);
            ASSERT_EQ(w.size(), 7u) << name;
            for (int c = 0; c < 3; ++c)
              EXPECT_NEAR(std::stod(w[4 + c]) * 255, label_colour(per_vertex[v])[c], 1e-9) << name;
          }
        }
      }
      if (format == MeshFormat::ply) {
        const std::string text = slurp(path);
        EXPECT_CONTAINS(text, "element face 5\n");
        if (kind == SiteKind::face) {
          // The skipped faces in their place, grey, label -1.
          EXPECT_CONTAINS(text, "\n3 1 1 2 128 128 128 -1\n3 0 2 4 128 128 128 -1\n");
          const Eigen::MatrixXd label = element_attribute(back, SiteKind::face, "ply:label");
          for (int f = 0; f < 3; ++f) EXPECT_EQ(label(f, 0), face_labels[f]);
        } else {
          const Eigen::MatrixXd label = element_attribute(back, SiteKind::vertex, "ply:label");
          for (int v = 0; v < 6; ++v) EXPECT_EQ(label(v, 0), per_vertex[v]) << name;
        }
        if (kind == SiteKind::edge) {
          // Every input edge in input edge order; 04 and 24 without a site.
          EXPECT_CONTAINS(text, "element edge 9\n");
          EXPECT_CONTAINS(text, "\n0 3 " + [] {
            std::string s;
            for (unsigned c : label_colour(2)) s += std::to_string(c) + " ";
            return s;
          }() + "2\n0 4 128 128 128 -1\n1 2 ");
          EXPECT_CONTAINS(text, "\n2 4 128 128 128 -1\n2 5 ");
        }
      }
    }
}

TEST(LabelledOutputs, PlyElementsAreVertexFaceEdge) {
  const MeshInput in = five_faces();
  TempDir dir;
  for (const bool binary : {true, false}) {
    write_labelled_mesh(dir.file("e.ply"), in, SiteKind::edge, std::vector<std::uint8_t>(7, 1), MeshFormat::ply, binary);
    const std::string text = slurp(dir.file("e.ply"));
    const std::size_t vertex = text.find("element vertex 6\n"), face = text.find("element face 5\n"),
                      edge = text.find("element edge 9\n"), end = text.find("end_header\n");
    ASSERT_NE(edge, std::string::npos);
    EXPECT_LT(vertex, face);
    EXPECT_LT(face, edge);
    EXPECT_LT(edge, end);
  }
}

TEST(MeshFormats, ByNameAndExtension) {
  EXPECT_EQ(parse_mesh_format("off"), MeshFormat::off);
  EXPECT_THROW(parse_mesh_format("stl"), mrf::Error);
  EXPECT_EQ(mesh_format_of("a/b.PLY"), MeshFormat::ply);
  EXPECT_EQ(mesh_format_of("x.obj"), MeshFormat::obj);
  EXPECT_EQ(mesh_format_of("x.Off"), MeshFormat::off);
  EXPECT_EQ(mesh_format_of("x.txt"), std::nullopt);
  EXPECT_EQ(mesh_format_of("-"), std::nullopt);
  EXPECT_EQ(mesh_format_of("dir.ply/x"), std::nullopt);
  EXPECT_EQ(mesh_format_of("dir/.ply"), std::nullopt);  // a dot file has no extension
}

// python3-meshio reads the vertex- and face-labelled PLYs (point or cell data
// "label" and the counts). Its PLY reader takes no per-face property of a
// binary file, and no element other than vertex and face: it refuses the edge
// PLY for its edge element ("Expected `element vertex` or `element face`"),
// wherever the element stands. So for the edge PLY the test takes what meshio
// reads, or that refusal and then the same file without the edge element's
// header lines: its vertices and faces must come first and read as such.
TEST(LabelledOutputs, MeshioReadsTheLabelledPly) {
  // The interpreter on the PATH, else Debian's, whichever has meshio.
  std::string python;
  for (const std::string candidate : {"python3", "/usr/bin/python3"})
    if (std::system((candidate + " -c 'import meshio' >/dev/null 2>&1").c_str()) == 0) {
      python = candidate;
      break;
    }
  if (python.empty()) GTEST_SKIP() << "python3 with meshio (Debian python3-meshio) not found";
  const MeshInput in = read_mesh(std::string(mrf::test::data_dir()) + "/elephant.off");
  const std::size_t V = in.mesh.number_of_vertices(), F = in.mesh.number_of_faces(), E = in.mesh.number_of_edges();
  std::vector<std::uint8_t> vertex_labels(V), face_labels(F), edge_labels(E);
  for (std::size_t i = 0; i < V; ++i) vertex_labels[i] = static_cast<std::uint8_t>(i * 7 % 5);
  for (std::size_t i = 0; i < F; ++i) face_labels[i] = static_cast<std::uint8_t>(i * 3 % 4);
  for (std::size_t i = 0; i < E; ++i) edge_labels[i] = static_cast<std::uint8_t>(i % 3);
  TempDir dir;
  // Prints "#points #cells" and the labels of `where`, or "refused:" after
  // meshio's own message.
  const std::string script = dir.write("read.py",
                                       "import meshio, sys\n"
                                       "try:\n"
                                       "    m = meshio.read(sys.argv[1], file_format='ply')\n"
                                       "except BaseException as e:  # meshio exits on a file it cannot read\n"
                                       "    print('refused:', e)\n"
                                       "    sys.exit(0)\n"
                                       "cells = sum(len(c.data) if hasattr(c, 'data') else len(c[1]) for c in m.cells)\n"
                                       "labels = getattr(m, sys.argv[2])['label']\n"
                                       "if sys.argv[2] == 'cell_data':\n"
                                       "    labels = [x for block in labels for x in block]\n"
                                       "print(len(m.points), cells)\n"
                                       "print(' '.join(str(int(x)) for x in labels))\n");
  const auto meshio = [&](const std::string& path, const std::string& where) {
    const std::string out = dir.file("meshio.txt");
    const int status =
        std::system((python + " '" + script + "' '" + path + "' " + where + " > '" + out + "' 2>&1").c_str());
    EXPECT_EQ(status, 0) << slurp(out);
    return slurp(out);
  };
  const auto join = [](const std::vector<std::uint8_t>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + std::to_string(unsigned(v[i]));
    return s;
  };
  const std::string counts = std::to_string(V) + " " + std::to_string(F) + "\n";
  for (const bool binary : {true, false}) {
    write_labelled_mesh(dir.file("v.ply"), in, SiteKind::vertex, vertex_labels, MeshFormat::ply, binary);
    EXPECT_EQ(meshio(dir.file("v.ply"), "point_data"), counts + join(vertex_labels) + "\n") << "binary " << binary;

    write_labelled_mesh(dir.file("e.ply"), in, SiteKind::edge, edge_labels, MeshFormat::ply, binary);
    const std::string majority = join(vertex_labels_from_edges(in.mesh, edge_labels));
    std::string text = meshio(dir.file("e.ply"), "point_data");
    if (text.find("refused:") != std::string::npos) {
      EXPECT_CONTAINS(text, "element edge");
      std::string ply = slurp(dir.file("e.ply"));
      const std::size_t from = ply.find("element edge"), to = ply.find("end_header\n");
      ASSERT_LT(from, to);
      ply.erase(from, to - from);
      text = meshio(dir.write("e-without-edge-header.ply", ply), "point_data");
    }
    EXPECT_EQ(text, counts + majority + "\n") << "binary " << binary;
  }
  write_labelled_mesh(dir.file("f.ply"), in, SiteKind::face, face_labels, MeshFormat::ply, false);
  EXPECT_EQ(meshio(dir.file("f.ply"), "cell_data"), counts + join(face_labels) + "\n");
}

// Large files are written in chunks of 65,536 vertices and faces on several
// threads: skipped faces at the start, at chunk borders and at the end keep
// their place, and the bytes do not depend on the thread count.
TEST(LabelledOutputs, ChunkedWritingKeepsFileOrderOnAnyThreadCount) {
  const int w = 300, h = 250;  // 150,000 triangles: three face chunks
  std::vector<std::string> faces;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const int a = j * (w + 1) + i, b = a + 1, c = a + w + 2, d = a + w + 1;
      faces.push_back("3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c));
      faces.push_back("3 " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d));
    }
  for (const std::size_t at : {std::size_t{0}, std::size_t{65536}, std::size_t{65537}, std::size_t{131073},
                               faces.size()})
    faces.insert(faces.begin() + static_cast<std::ptrdiff_t>(at), "3 5 5 6");  // a repeated vertex: skipped
  std::string off = "OFF\n" + std::to_string((w + 1) * (h + 1)) + " " + std::to_string(faces.size()) + " 0\n";
  for (int j = 0; j <= h; ++j)
    for (int i = 0; i <= w; ++i) off += std::to_string(i) + " " + std::to_string(0.5 * j) + " 0\n";
  for (const std::string& f : faces) off += f + "\n";
  const MeshInput in = read_mesh_data(off, "off", "grid.off");
  ASSERT_EQ(in.skipped_faces.size(), 5u);
  std::vector<std::uint8_t> labels(in.mesh.number_of_faces());
  for (std::size_t f = 0; f < labels.size(); ++f) labels[f] = static_cast<std::uint8_t>(f % 3);
  TempDir dir;
  for (const MeshFormat format : {MeshFormat::ply, MeshFormat::off, MeshFormat::obj})
    for (const bool binary : {true, false}) {
      const std::string name = std::string(to_string(format)) + (binary ? "-binary" : "-ascii");
      const std::string one = dir.file("one-" + name + "." + std::string(to_string(format)));
      const std::string three = dir.file("three-" + name + "." + std::string(to_string(format)));
      write_labelled_mesh(one, in, SiteKind::face, labels, format, binary, {}, 1);
      write_labelled_mesh(three, in, SiteKind::face, labels, format, binary, {}, 3);
      EXPECT_EQ(slurp(one), slurp(three)) << name;
      const MeshInput back = read_mesh(three);
      EXPECT_EQ(file_faces(back), file_faces(in)) << name;
      ASSERT_EQ(back.skipped_faces.size(), in.skipped_faces.size()) << name;
      for (std::size_t k = 0; k < in.skipped_faces.size(); ++k)
        EXPECT_EQ(back.skipped_faces[k].index, in.skipped_faces[k].index) << name;
    }
}
