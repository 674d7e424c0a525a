// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The settings of a geometric attribute as report JSON.

#include <nlohmann/json.hpp>

#include <mrf/mesh/attribute_spec.hpp>

namespace meshmrf_cli {

inline nlohmann::json attribute_settings_json(const mrf::mesh::AttributeReport& r) {
  nlohmann::json j = {{"spec", r.spec},
                      {"kind", r.kind},
                      {"measure", r.measure},
                      {"estimator", r.estimator},
                      {"neighbourhood", r.neighbourhood},
                      {"radius_fraction", r.radius_fraction},
                      {"radius", r.radius},
                      {"bbox_max_side", r.bbox_max_side},
                      {"mean_edge_length", r.mean_edge_length},
                      {"threads", r.threads},
                      {"warnings", r.warnings}};
  if (r.kind == "roughness")
    j["smoothing"] = {{"iterations", r.smoothing_iterations}, {"lambda", r.smoothing_lambda}, {"mu", r.smoothing_mu}};
  return j;
}

}  // namespace meshmrf_cli
