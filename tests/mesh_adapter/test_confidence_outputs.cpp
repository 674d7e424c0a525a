// SPDX-License-Identifier: GPL-3.0-or-later
// The confidence of a labelling in the mesh outputs: the "quality" property of
// write_labelled_mesh's PLY, and render_confidence.

#include <mrf/mesh/render.hpp>
#include <mrf/mesh/write_labelled_elements.hpp>

#include <gtest/gtest.h>

#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/read_mesh.hpp>

#include "io_test_util.hpp"

using namespace mrf::mesh;
using namespace mrf::mesh::io_test;

namespace {

// Values that a float holds exactly, so that the read-back compares with ==.
const std::vector<double> vertex_quality{0.5, 0.75, 1.0, 0.375, 0.625, 0.25};

Eigen::MatrixXd read_attribute(const std::string& path, SiteKind kind, const std::string& name) {
  return element_attribute(read_mesh(path), kind, name);
}

}  // namespace

TEST(ConfidenceOutputs, VertexQualityRoundTripsInBothPlyEncodings) {
  for (const bool binary : {true, false}) {
    TempDir dir;
    const std::string path = dir.file("v.ply");
    const std::vector<std::uint8_t> labels{0, 1, 1, 0, 2, 1};
    write_labelled_mesh(path, MeshInput{sample_mesh()}, SiteKind::vertex, labels, MeshFormat::ply, binary,
                        vertex_quality);
    EXPECT_CONTAINS(slurp(path), "property int label\nproperty float quality\nelement face 2\n");
    const Eigen::MatrixXd q = read_attribute(path, SiteKind::vertex, "ply:quality");
    const Eigen::MatrixXd l = read_attribute(path, SiteKind::vertex, "ply:label");
    ASSERT_EQ(q.rows(), 6);
    for (int v = 0; v < 6; ++v) {
      EXPECT_EQ(q(v, 0), vertex_quality[v]) << binary;
      EXPECT_EQ(l(v, 0), labels[v]) << binary;
    }
  }
}

TEST(ConfidenceOutputs, FaceAndEdgeQuality) {
  TempDir dir;
  const std::string faces = dir.file("f.ply");
  write_labelled_mesh(faces, MeshInput{sample_mesh()}, SiteKind::face, std::vector<std::uint8_t>{1, 0},
                      MeshFormat::ply, false, std::vector<double>{0.875, 0.5});
  EXPECT_CONTAINS(slurp(faces), "property int label\nproperty float quality\nend_header\n");
  const Eigen::MatrixXd fq = read_attribute(faces, SiteKind::face, "ply:quality");
  ASSERT_EQ(fq.rows(), 2);
  EXPECT_EQ(fq(0, 0), 0.875);
  EXPECT_EQ(fq(1, 0), 0.5);

  // Edges 01 03 12 14 23 24: on the edge element, and each vertex the mean of its edges.
  const std::string edges = dir.file("e.ply");
  const std::vector<double> eq{0.5, 1.0, 0.75, 0.25, 0.5, 1.0};
  write_labelled_mesh(edges, MeshInput{sample_mesh()}, SiteKind::edge, std::vector<std::uint8_t>(6, 0),
                      MeshFormat::ply, false, eq);
  const std::string text = slurp(edges);
  EXPECT_CONTAINS(text, "property int vertex2\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                        "property int label\nproperty float quality\nend_header\n");
  EXPECT_CONTAINS(text, "\n0 1 ");  // the edge records follow the faces
  const Eigen::MatrixXd vq = read_attribute(edges, SiteKind::vertex, "ply:quality");
  ASSERT_EQ(vq.rows(), 6);
  EXPECT_DOUBLE_EQ(vq(0, 0), (0.5 + 1.0) / 2);          // 01 03
  EXPECT_DOUBLE_EQ(vq(1, 0), (0.5 + 0.75 + 0.25) / 3);  // 01 12 14
  EXPECT_DOUBLE_EQ(vq(2, 0), (0.75 + 0.5 + 1.0) / 3);   // 12 23 24
  EXPECT_DOUBLE_EQ(vq(5, 0), 0.0);                      // no edges
}

TEST(ConfidenceOutputs, NoQualityWithoutValuesNorInOffAndWrongCountsThrow) {
  TempDir dir;
  const MeshInput in{sample_mesh()};
  const std::vector<std::uint8_t> labels(6, 0);
  write_labelled_mesh(dir.file("plain.ply"), in, SiteKind::vertex, labels, MeshFormat::ply, false);
  EXPECT_EQ(slurp(dir.file("plain.ply")).find("quality"), std::string::npos);
  write_labelled_mesh(dir.file("v.off"), in, SiteKind::vertex, labels, MeshFormat::off, false, vertex_quality);
  EXPECT_EQ(read_mesh(dir.file("v.off")).mesh.number_of_vertices(), 6u);
  EXPECT_THROW(write_labelled_mesh(dir.file("bad.ply"), in, SiteKind::vertex, labels, MeshFormat::ply, false,
                                   std::vector<double>(5, 1.0)),
               mrf::Error);
  EXPECT_FALSE(fs::exists(dir.file("bad.ply")));
}

namespace {

// A flat square in the plane z = 0 as two triangles, seen from the front.
SurfaceMesh square() {
  SurfaceMesh m;
  using VI = SurfaceMesh::Vertex_index;
  const double corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& c : corners) m.add_vertex(Point(c[0], c[1], 0));
  m.add_face(VI(0), VI(1), VI(2));
  m.add_face(VI(0), VI(2), VI(3));
  return m;
}

// Mean red minus mean green over the covered (not white) pixels.
double red_excess(const Image& im) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < im.rgb.size(); i += 3) {
    if (im.rgb[i] == 255 && im.rgb[i + 1] == 255 && im.rgb[i + 2] == 255) continue;
    sum += double(im.rgb[i]) - double(im.rgb[i + 1]);
    ++n;
  }
  return n ? sum / double(n) : 0.0;
}

}  // namespace

TEST(ConfidenceOutputs, RenderUnsureRedSureGrey) {
  RenderOptions o;
  o.width = 120, o.height = 100;
  o.view = RenderOptions::View::front;
  o.legend = false;
  const SurfaceMesh m = square();
  const Image sure = render_confidence(m, SiteKind::vertex, std::vector<double>(4, 1.0), {}, o);
  const Image unsure = render_confidence(m, SiteKind::vertex, std::vector<double>(4, 0.5), {}, o);
  ASSERT_EQ(sure.rgb.size(), std::size_t(120 * 100 * 3));
  EXPECT_LT(std::abs(red_excess(sure)), 10.0);
  EXPECT_GT(red_excess(unsure), 80.0);
  const Image faces = render_confidence(m, SiteKind::face, std::vector<double>{0.5, 1.0}, {}, o);
  EXPECT_NE(faces.rgb, sure.rgb);
  EXPECT_NE(faces.rgb, unsure.rgb);
  // The legend band takes rows at the bottom.
  o.legend = true;
  EXPECT_NE(render_confidence(m, SiteKind::vertex, std::vector<double>(4, 1.0), {}, o).rgb, sure.rgb);
}

TEST(ConfidenceOutputs, RenderRejectsBadInput) {
  const SurfaceMesh m = square();
  const RenderOptions o;
  EXPECT_THROW(render_confidence(m, SiteKind::vertex, std::vector<double>(3, 1.0), {}, o), mrf::Error);
  EXPECT_THROW(render_confidence(m, SiteKind::vertex, std::vector<double>{1.0, 0.5, 1.5, 1.0}, {}, o), mrf::Error);
  EXPECT_THROW(render_confidence(m, SiteKind::vertex, std::vector<double>(4, 1.0), std::vector<std::uint8_t>(2, 0), o),
               mrf::Error);
  EXPECT_THROW(render_confidence(m, SiteKind::edge, std::vector<double>(5, 1.0), {}, o), mrf::Error);
}
