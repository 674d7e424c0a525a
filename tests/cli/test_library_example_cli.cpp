// SPDX-License-Identifier: GPL-3.0-or-later
// The first example of docs/library.md, run through the library, gives the
// labels of `meshmrf label` with the same settings, bit for bit.

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mrf/label.hpp>
#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/element_sites.hpp>
#include <mrf/mesh/read_mesh.hpp>
#include <mrf/text_io.hpp>

#include "cli_support.hpp"

namespace {

// The labelling of the example, statement for statement (the page's lines are
// checked below, so the two cannot drift apart).
mrf::Labelling example_labels(const std::string& path) {
  using namespace mrf::mesh;
  const MeshInput input = read_mesh(path);
  const mrf::SiteGraph faces = site_graph(input.mesh, SiteKind::face);
  const Eigen::MatrixXd y = element_attribute(input, SiteKind::face, "vertex:mean-curvature");
  mrf::LabelOptions options;
  options.labels = 3;
  options.seed = 1;
  return mrf::label(faces, y, options).labels;
}

// The statements of example_labels as the page writes them.
const std::vector<std::string> example_statements = {
    "const MeshInput input = read_mesh(argv[1]);",
    "const mrf::SiteGraph faces = site_graph(input.mesh, SiteKind::face);",
    "const Eigen::MatrixXd y = element_attribute(input, SiteKind::face, \"vertex:mean-curvature\");",
    "mrf::LabelOptions options;",
    "options.labels = 3;",
    "options.seed = 1;",
    "const mrf::LabelResult result = mrf::label(faces, y, options);",
};

// The first ```cpp block of docs/library.md.
std::string first_example() {
  const std::string page = mrf::test::read_text(std::string(mrf::test::test_data_dir()) + "/../../docs/library.md");
  const std::size_t begin = page.find("```cpp\n");
  if (begin == std::string::npos) return {};
  const std::size_t end = page.find("```\n", begin + 7);
  return page.substr(begin + 7, end == std::string::npos ? std::string::npos : end - begin - 7);
}

}  // namespace

TEST(LibraryExampleCli, FirstExampleIsTheCodeTested) {
  const std::string example = first_example();
  ASSERT_FALSE(example.empty()) << "docs/library.md has no ```cpp block";
  for (const std::string& statement : example_statements)
    EXPECT_NE(example.find(statement), std::string::npos) << "docs/library.md's first example lacks: " << statement;
  // No other option is set there.
  std::istringstream lines(example);
  for (std::string line; std::getline(lines, line);)
    if (line.find("options.") != std::string::npos && line.find("options.labels = 3;") == std::string::npos &&
        line.find("options.seed = 1;") == std::string::npos)
      ADD_FAILURE() << "docs/library.md's first example sets an option this test does not: " << line;
}

TEST(LibraryExampleCli, FirstExampleReproducesTheCommand) {
  mrf::test::TempDir dir;
  const std::string mesh = mrf::test::sample_mesh("elephant.off");
  const mrf::test::Run r =
      mrf::test::run_cli(dir, "label " + mrf::test::q(mesh) +
                                  " -k 3 --seed 1 --sites face --attribute vertex:mean-curvature -q --labels " +
                                  mrf::test::q(dir / "labels.txt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Eigen::MatrixXd cli = mrf::read_matrix_file(dir / "labels.txt");
  const mrf::Labelling library = example_labels(mesh);
  ASSERT_EQ(static_cast<std::size_t>(cli.rows()), library.size());
  ASSERT_EQ(cli.cols(), 1);
  std::size_t differ = 0;
  for (std::size_t s = 0; s < library.size(); ++s) differ += cli(static_cast<Eigen::Index>(s), 0) != library[s];
  EXPECT_EQ(differ, 0u) << "of " << library.size() << " faces";
}
