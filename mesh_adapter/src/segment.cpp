// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/segment.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <utility>

#include <CGAL/Polygon_mesh_processing/measure.h>

#include <mrf/error.hpp>
#include <mrf/regions.hpp>
#include <mrf/mesh/clique_weights.hpp>
#include <mrf/mesh/element_attribute.hpp>
#include <mrf/mesh/element_sites.hpp>

#include "dihedral_angles.hpp"

namespace mrf::mesh {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The region adjacency graph of a partition of the faces, and greedy merging
// on it (segment.hpp). Regions are merged into the larger one (ties: the lower
// id); a merged-away region is dead.
class RegionMerger {
 public:
  RegionMerger(const Eigen::MatrixXd& y, const std::vector<std::uint32_t>& region, std::size_t count, double price)
      : n_(count, 0), sum_(count, Eigen::VectorXd::Zero(y.cols())), adjacent_(count), stamp_(count, 0),
        parent_(count), price_(price), alive_(count) {
    for (std::uint32_t r = 0; r < count; ++r) parent_[r] = r;
    for (Eigen::Index f = 0; f < y.rows(); ++f) {
      const std::uint32_t r = region[static_cast<std::size_t>(f)];
      ++n_[r];
      sum_[r] += y.row(f).transpose();
    }
    inverse_faces_ = 1.0 / static_cast<double>(y.rows());
  }

  // Adds a boundary edge of length l (ℓ_e / √A), concavity term w and crease
  // term k between regions a != b.
  void add_boundary(std::uint32_t a, std::uint32_t b, double l, double w, double k) {
    const Boundary e{w * l, l, k * l};
    adjacent_[a][b] += e;
    adjacent_[b][a] += e;
  }

  // The change of E by merging a and b.
  double energy_cost(std::uint32_t a, std::uint32_t b) const {
    const double na = static_cast<double>(n_[a]), nb = static_cast<double>(n_[b]);
    const double ward = na * nb / (na + nb) * (sum_[a] / na - sum_[b] / nb).squaredNorm();
    return ward * inverse_faces_ - price_ * adjacent_[a].at(b).weighted;
  }

  // Minus the mean crease term along the boundary of a and b.
  double crease_cost(std::uint32_t a, std::uint32_t b) const {
    const Boundary& e = adjacent_[a].at(b);
    return -e.crease / e.length;
  }

  // Absorbs every region of fewer than min_size faces into the neighbour of
  // lowest energy cost, smallest region first (ties: lower id).
  void absorb_small(std::size_t min_size) {
    using Entry = std::pair<std::size_t, std::uint32_t>;  // size, region
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    for (std::uint32_t r = 0; r < n_.size(); ++r)
      if (n_[r] < min_size) queue.push({n_[r], r});
    while (!queue.empty()) {
      const auto [size, r] = queue.top();
      queue.pop();
      if (parent_[r] != r || n_[r] != size || adjacent_[r].empty()) continue;  // stale, or a whole component
      std::uint32_t best = 0;
      double best_cost = INFINITY;
      for (const auto& [s, e] : adjacent_[r]) {
        const double c = energy_cost(r, s);
        if (c < best_cost || (c == best_cost && s < best)) best = s, best_cost = c;
      }
      const std::uint32_t kept = merge(r, best);
      if (n_[kept] < min_size) queue.push({n_[kept], kept});
    }
  }

  // Merges the pair of lowest cost(a, b) again and again while more than
  // `parts` regions are alive (parts = 0: no limit) and that cost is below
  // `limit`.
  template <class Cost>
  void merge_while(std::size_t parts, double limit, Cost cost) {
    using Entry = std::tuple<double, std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    auto push = [&](std::uint32_t a, std::uint32_t b) {
      if (a > b) std::swap(a, b);
      queue.push({cost(a, b), a, b, stamp_[a], stamp_[b]});
    };
    for (std::uint32_t a = 0; a < n_.size(); ++a)
      if (parent_[a] == a)
        for (const auto& [b, e] : adjacent_[a])
          if (a < b) push(a, b);
    while (!queue.empty() && (parts == 0 || alive_ > parts)) {
      const auto [c, a, b, sa, sb] = queue.top();
      queue.pop();
      if (parent_[a] != a || parent_[b] != b || stamp_[a] != sa || stamp_[b] != sb) continue;
      if (!(c < limit)) break;
      const std::uint32_t kept = merge(a, b);
      for (const auto& [d, e] : adjacent_[kept]) push(kept, d);
    }
  }

  std::uint32_t root(std::uint32_t r) const {
    while (parent_[r] != r) r = parent_[r];
    return r;
  }

 private:
  // Sums over the edges of a boundary: w ℓ, ℓ and k ℓ.
  struct Boundary {
    double weighted = 0, length = 0, crease = 0;
    Boundary& operator+=(const Boundary& o) {
      weighted += o.weighted, length += o.length, crease += o.crease;
      return *this;
    }
  };

  std::uint32_t merge(std::uint32_t a, std::uint32_t b) {
    if (n_[a] < n_[b] || (n_[a] == n_[b] && b < a)) std::swap(a, b);  // keep a
    n_[a] += n_[b];
    sum_[a] += sum_[b];
    for (const auto& [c, e] : adjacent_[b]) {
      if (c == a) continue;
      adjacent_[a][c] += e;
      auto& back = adjacent_[c];
      back.erase(b);
      back[a] += e;
    }
    adjacent_[a].erase(b);
    adjacent_[b].clear();
    parent_[b] = a;
    ++stamp_[a];
    --alive_;
    return a;
  }

  std::vector<std::size_t> n_;
  std::vector<Eigen::VectorXd> sum_;
  std::vector<std::unordered_map<std::uint32_t, Boundary>> adjacent_;
  std::vector<std::uint32_t> stamp_, parent_;
  double price_ = 0, inverse_faces_ = 0;
  std::size_t alive_ = 0;
};

}  // namespace

SegmentResult segment(const MeshInput& input, const SegmentOptions& options) {
  const auto t = std::chrono::steady_clock::now();
  const AttributeOptions attribute_options{static_cast<unsigned>(std::max(0, options.label.optimizer.schedule.threads)),
                                           {}};
  const Eigen::MatrixXd y = element_attribute(input, SiteKind::face, options.attribute, nullptr, attribute_options);
  const double attribute_seconds = seconds_since(t);
  SegmentResult result = segment(input, y, options);
  result.seconds.attribute = attribute_seconds;
  result.seconds.total += attribute_seconds;
  return result;
}

SegmentResult segment(const MeshInput& input, const Eigen::MatrixXd& attribute, const SegmentOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const SurfaceMesh& mesh = input.mesh;
  const std::size_t faces = mesh.number_of_faces();
  if (faces == 0) throw Error(input.path + ": no faces to segment");
  if (static_cast<std::size_t>(attribute.rows()) != faces || attribute.cols() < 1)
    throw Error("segment: the attribute has " + std::to_string(attribute.rows()) + " rows, expected one per face (" +
                std::to_string(faces) + ")");
  if (!(options.log_normalisation >= 0) || !std::isfinite(options.log_normalisation))
    throw Error("segment: log_normalisation must be a finite number >= 0");
  if (!(options.min_part >= 0 && options.min_part < 1)) throw Error("segment: min_part must be in [0, 1)");
  if (!(options.boundary_price >= 0) || !std::isfinite(options.boundary_price))
    throw Error("segment: boundary_price must be a finite number >= 0");
  if (!(options.concave_angle > 0) || !std::isfinite(options.concave_angle))
    throw Error("segment: concave_angle must be a finite number > 0");
  if (!(options.smooth_boundary > 0 && options.smooth_boundary <= 1))
    throw Error("segment: smooth_boundary must be in (0, 1]");

  SegmentResult result;
  Eigen::MatrixXd y = attribute;
  if ((options.attribute == "sdf" || options.attribute == "sdf-cgal") && options.log_normalisation > 0 &&
      y.cols() == 1) {
    const double a = options.log_normalisation;
    for (Eigen::Index f = 0; f < y.rows(); ++f) y(f, 0) = std::log1p(a * std::max(0.0, y(f, 0))) / std::log1p(a);
  }

  auto t = std::chrono::steady_clock::now();
  const int threads = options.label.optimizer.schedule.threads;
  SiteGraph graph = site_graph(mesh, SiteKind::face, threads);
  result.weights = clique_weights(mesh, SiteKind::face, graph, y, options.weights);
  if (options.weights.scheme != WeightScheme::uniform)
    graph = graph.with_weights(result.weights.weights.pairs, result.weights.weights.triples, threads);
  result.seconds.graph = seconds_since(t);

  t = std::chrono::steady_clock::now();
  LabelOptions label_options = options.label;
  label_options.labels = std::min<int>(options.labels, static_cast<int>(faces));
  result.labels = label_options.labels;
  result.labelling = label(graph, y, label_options);
  result.seconds.label = seconds_since(t);

  t = std::chrono::steady_clock::now();
  const Regions regions = find_regions(graph, result.labelling.labels);
  result.regions = regions.count();
  const double scale = 1.0 / std::sqrt(std::max(CGAL::Polygon_mesh_processing::area(mesh), 1e-300));
  RegionMerger merger(y, regions.region, regions.count(), options.boundary_price);
  const std::vector<double> angle = detail::signed_dihedral_angles(mesh);  // < 0 concave
  const std::vector<double> length = detail::edge_lengths(mesh);
  for (const auto e : mesh.edges()) {
    if (mesh.is_border(e)) continue;
    const auto h = mesh.halfedge(e, 0);
    const std::uint32_t a = regions.region[mesh.face(h).idx()], b = regions.region[mesh.face(mesh.opposite(h)).idx()];
    if (a == b) continue;
    const double beta = angle[e.idx()];
    merger.add_boundary(a, b, length[e.idx()] * scale, concavity(beta, options.concave_angle),
                        concavity(-std::abs(beta), options.concave_angle));
  }
  const std::size_t parts = options.parts;
  merger.absorb_small(static_cast<std::size_t>(std::ceil(options.min_part * static_cast<double>(faces))));
  merger.merge_while(parts, parts == 0 ? 0.0 : INFINITY, [&](auto a, auto b) { return merger.energy_cost(a, b); });
  merger.merge_while(parts, -options.smooth_boundary, [&](auto a, auto b) { return merger.crease_cost(a, b); });

  // Parts numbered in order of their lowest face.
  std::vector<std::uint32_t> id(regions.count(), UINT32_MAX);
  result.segments.resize(faces);
  for (std::size_t f = 0; f < faces; ++f) {
    const std::uint32_t r = merger.root(regions.region[f]);
    if (id[r] == UINT32_MAX) {
      id[r] = static_cast<std::uint32_t>(result.sizes.size());
      result.sizes.push_back(0);
    }
    result.segments[f] = id[r];
    ++result.sizes[id[r]];
  }
  result.seconds.merge = seconds_since(t);
  result.seconds.total = seconds_since(start);
  return result;
}

}  // namespace mrf::mesh
