// SPDX-License-Identifier: GPL-3.0-or-later
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "curvature_test_util.hpp"
#include "mrf/error.hpp"
#include "mrf/mesh/attribute_spec.hpp"
#include "mrf/mesh/generate.hpp"
#include "mrf/mesh/normal_cycle_curvature.hpp"

using namespace mrf::mesh;

namespace {

// The message of the mrf::Error thrown by parse_attribute_spec(text), "" if none.
std::string parse_error(const std::string& text) {
  try {
    parse_attribute_spec(text);
  } catch (const mrf::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AttributeSpec, ParsesFieldsAndDefaults) {
  AttributeSpec s = parse_attribute_spec("curvature:max:0.06");
  EXPECT_EQ(s.kind, AttributeKind::curvature);
  EXPECT_EQ(s.measure, CurvatureMeasure::max);
  EXPECT_DOUBLE_EQ(s.radius, 0.06);
  s = parse_attribute_spec("curvature-jet:mean");
  EXPECT_EQ(s.kind, AttributeKind::curvature_jet);
  EXPECT_EQ(s.measure, CurvatureMeasure::mean);
  EXPECT_EQ(s.radius, 0.0);
  s = parse_attribute_spec("roughness::0.01");
  EXPECT_EQ(s.kind, AttributeKind::roughness);
  EXPECT_DOUBLE_EQ(s.radius, 0.01);
  s = parse_attribute_spec("curvature");
  EXPECT_EQ(s.measure, CurvatureMeasure::max);
  EXPECT_EQ(s.radius, 0.0);
  s = parse_attribute_spec("curvature::0.05");
  EXPECT_EQ(s.measure, CurvatureMeasure::max);
  EXPECT_DOUBLE_EQ(s.radius, 0.05);
  EXPECT_EQ(parse_attribute_spec("curvature:gauss:").measure, CurvatureMeasure::gauss);
  EXPECT_EQ(parse_attribute_spec("curvature:absmax").measure, CurvatureMeasure::absmax);
  EXPECT_EQ(parse_attribute_spec("curvature:min:1e-2").radius, 0.01);
  EXPECT_EQ(parse_attribute_spec("roughness").kind, AttributeKind::roughness);
  // Radius 0 is the ring neighbourhood, as no radius.
  EXPECT_EQ(parse_attribute_spec("curvature:max:0").radius, 0.0);
  EXPECT_EQ(to_string(parse_attribute_spec("roughness::0")), "roughness");
}

TEST(AttributeSpec, CanonicalStrings) {
  EXPECT_EQ(to_string(parse_attribute_spec("curvature")), "curvature:max");
  EXPECT_EQ(to_string(parse_attribute_spec("curvature:mean:0.06")), "curvature:mean:0.06");
  EXPECT_EQ(to_string(parse_attribute_spec("roughness::0.01")), "roughness::0.01");
  EXPECT_EQ(to_string(parse_attribute_spec("roughness")), "roughness");
  for (const char* s : {"curvature-jet:min:0.5", "curvature:absmax"})
    EXPECT_EQ(to_string(parse_attribute_spec(to_string(parse_attribute_spec(s)))), s);
}

TEST(AttributeSpec, ErrorsNameTheSpecAndTheFault) {
  struct Case {
    const char* spec;
    const char* fault;
  };
  for (const Case& c : {Case{"curvatur:max", "unknown kind \"curvatur\""},
                        Case{"", "unknown kind \"\""},
                        Case{"curvature:maximum", "unknown measure \"maximum\""},
                        Case{"curvature:max:abc", "radius \"abc\" is not a number"},
                        Case{"curvature:max:0.05x", "is not a number"},
                        Case{"curvature:max:nan", "is not a number"},
                        Case{"curvature:max:inf", "is not a number"},
                        Case{"curvature:max:-0.1", "radius -0.1 must be >= 0"},
                        Case{"curvature:max:11", "absurd"},
                        Case{"curvature:max:0.1:2", "too many fields"},
                        Case{"roughness:max:0.01", "roughness takes no measure"},
                        Case{"Curvature", "unknown kind"}}) {
    const std::string msg = parse_error(c.spec);
    EXPECT_NE(msg.find(std::string("\"") + c.spec + "\""), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.fault), std::string::npos) << c.spec << " -> " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
}

TEST(AttributeSpec, RecognisesGeometricSpecs) {
  EXPECT_TRUE(is_geometric_attribute_spec("curvature"));
  EXPECT_TRUE(is_geometric_attribute_spec("curvature-jet:mean"));
  EXPECT_TRUE(is_geometric_attribute_spec("roughness::0.01"));
  EXPECT_FALSE(is_geometric_attribute_spec("mean-curvature"));
  EXPECT_FALSE(is_geometric_attribute_spec("ply:quality"));
  EXPECT_FALSE(is_geometric_attribute_spec("values.txt"));
}

TEST(AttributeSpec, ComputeReportsSettingsAndMatchesTheEstimator) {
  const SurfaceMesh m = icosphere(5, 2.0);
  AttributeReport rep;
  const Eigen::VectorXd v = compute_attribute(m, parse_attribute_spec("curvature:mean:0.05"), rep);
  ASSERT_EQ(v.size(), static_cast<Eigen::Index>(m.number_of_vertices()));
  EXPECT_EQ(v, normal_cycle_curvature(m, {.radius = 0.05}).mean);
  EXPECT_EQ(rep.spec, "curvature:mean:0.05");
  EXPECT_EQ(rep.kind, "curvature");
  EXPECT_EQ(rep.measure, "mean");
  EXPECT_EQ(rep.neighbourhood, "ball");
  EXPECT_DOUBLE_EQ(rep.radius_fraction, 0.05);
  EXPECT_NEAR(rep.bbox_max_side, 4.0, 0.01);
  EXPECT_DOUBLE_EQ(rep.radius, 0.05 * rep.bbox_max_side);
  EXPECT_GT(rep.mean_edge_length, 0.0);
  EXPECT_GE(rep.threads, 1u);
  EXPECT_TRUE(rep.warnings.empty());

  const Eigen::VectorXd j = compute_attribute(m, parse_attribute_spec("curvature-jet:gauss"), rep);
  EXPECT_NEAR(j.mean(), 0.25, 0.01);
  EXPECT_EQ(rep.neighbourhood, "2-ring");
  EXPECT_EQ(rep.radius, 0.0);

  const Eigen::VectorXd r = compute_attribute(m, parse_attribute_spec("roughness::0.02"), rep);
  EXPECT_EQ(rep.measure, "");
  EXPECT_EQ(rep.smoothing_iterations, 1);
  EXPECT_GE(r.minCoeff(), 0.0);

  compute_attribute(m, parse_attribute_spec("curvature::0.001"), rep);
  ASSERT_FALSE(rep.warnings.empty());
  EXPECT_NE(rep.warnings[0].find("mean edge lengths"), std::string::npos);
}

TEST(AttributeSpec, OnStageNamesEachStep) {
  const SurfaceMesh m = icosphere(3, 2.0);
  std::vector<std::string> steps;
  AttributeSpec spec = parse_attribute_spec("roughness");
  spec.on_stage = [&](std::string_view s) { steps.emplace_back(s); };
  AttributeReport rep;
  const Eigen::VectorXd with = compute_attribute(m, spec, rep);
  EXPECT_EQ(steps, (std::vector<std::string>{"roughness: Taubin smoothing", "roughness: normal displacement",
                                             "roughness: window median"}));
  EXPECT_EQ(with, compute_attribute(m, parse_attribute_spec("roughness"), rep));  // progress changes nothing
  steps.clear();
  spec = parse_attribute_spec("curvature:max:0.05");
  spec.on_stage = [&](std::string_view s) { steps.emplace_back(s); };
  compute_attribute(m, spec, rep);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].rfind("normal-cycle curvature, ball r = ", 0), 0u) << steps[0];
}
