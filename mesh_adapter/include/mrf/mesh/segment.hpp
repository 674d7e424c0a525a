// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file segment.hpp
/// Parts of a mesh as people draw them: the faces labelled by an MRF on a
/// face attribute (the shape diameter function by default), their connected
/// regions, then regions merged on the region adjacency graph by the energy a
/// merge saves, until a given number of parts remains or no merge saves any,
/// and parts that meet across smooth surface (along no crease) merged.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <mrf/label.hpp>
#include <mrf/mesh/clique_weights.hpp>
#include <mrf/mesh/read_mesh.hpp>

namespace mrf::mesh {

struct SegmentOptions {
  /// Face attribute (element_attribute, face sites) the faces are labelled by.
  std::string attribute = "sdf";
  /// A scalar attribute in [0, 1] (sdf) is log-normalised as CGAL's SDF
  /// segmentation does, y ← log(1 + a·y) / log(1 + a), spreading the thin
  /// parts, where people cut most; 0 = the values as they are.
  double log_normalisation = 5.0;
  /// Clusters C of the MRF labelling (1 ≤ C ≤ 255).
  int labels = 5;
  /// Parts wanted: merging stops at this many (fewer only when the labelling
  /// has fewer connected regions, or absorbing the small ones leaves fewer);
  /// 0 = auto, merging stops when no merge lowers the energy.
  std::size_t parts = 0;
  /// Regions of fewer faces than this fraction of the mesh are absorbed into
  /// the neighbour they fit best before any other merge: islands the
  /// labelling leaves are no parts.
  double min_part = 0.005;
  /// λ of the merge energy (see segment): the price of a boundary as long as
  /// the square root of the mesh's area, in the squared units of the
  /// observations (the log-normalised sdf lies in [0, 1]) per face. Larger:
  /// fewer parts.
  double boundary_price = 0.003;
  /// θ₀ (radians): cutting a concave edge of dihedral angle θ costs
  /// exp(−θ/θ₀) of a flat or convex one in the merge energy, so boundaries
  /// along concave creases are cheap; and the crease term of an edge is
  /// exp(−|θ|/θ₀), concave or convex.
  double concave_angle = 0.25;
  /// After the energy merge, parts whose common boundary has a mean crease
  /// term above this (it follows neither a concave crease nor a sharp edge,
  /// only smooth surface) are merged, the smoothest boundary first: people
  /// cut along creases (the minima rule) and sharp edges, not across a smooth
  /// surface where only the attribute changes. In (0, 1]; 1 = never.
  double smooth_boundary = 0.9;
  /// The clique weights of the labelling's face pairs (clique_weights.hpp);
  /// uniform by default: on the development set of docs/benchmarks.md §8,
  /// dihedral and contrast weights in the labelling score within the seeds'
  /// spread, the concave creases being priced by the merge instead.
  CliqueWeightOptions weights;
  /// The labelling's settings (seed, threads, estimation, optimizer); its
  /// `labels` is replaced by SegmentOptions::labels.
  LabelOptions label;
};

/// Wall-clock seconds of each stage.
struct SegmentSeconds {
  double attribute = 0, graph = 0, label = 0, merge = 0, total = 0;
};

struct SegmentResult {
  /// #F entries: the part of each face site (Face_index order, i.e. the input
  /// faces kept on reading, in file order), ids 0..P−1 numbered in order of
  /// their lowest face.
  std::vector<std::uint32_t> segments;
  /// P entries: faces per part.
  std::vector<std::size_t> sizes;
  /// Connected regions of the labelling, before any merge.
  std::size_t regions = 0;
  /// The labelling (its model, labels, energies, warnings).
  LabelResult labelling;
  /// The clique weights the labelling used (empty lists for uniform).
  CliqueWeightResult weights;
  /// The C used.
  int labels = 0;
  SegmentSeconds seconds;
  std::size_t count() const { return sizes.size(); }
};

/// Segments the faces of input.mesh.
///
/// 1. observations: element_attribute(input, face, options.attribute),
///    log-normalised when scalar and options.log_normalisation > 0;
/// 2. mrf::label on the face site graph with options.labels clusters;
/// 3. connected regions of equal label (mrf::find_regions);
/// 4. merging on the region adjacency graph. The energy of a segmentation is
///    E = (1/#F) Σ_f ‖y_f − μ_p(f)‖² + λ Σ_boundary w_e ℓ_e / √A, with μ_p
///    the mean observation of the part of face f, ℓ_e the length of a cut edge, w_e = 1 for
///    a flat or convex edge and exp(−θ/θ₀) for a concave one of angle θ,
///    A the mesh area. First every region below min_part is absorbed into the
///    neighbour whose merge raises E least (smallest first); then the merge
///    that lowers E most (raises it least) is made, again and again, until
///    `parts` remain, or (auto) until every merge would raise E.
/// 5. merging across smooth surface: with the crease term k_e = exp(−|θ|/θ₀)
///    of an edge of dihedral angle θ, the two parts whose common boundary has
///    the highest mean k̄ = Σ k_e ℓ_e / Σ ℓ_e are merged, again and again,
///    while that mean is above smooth_boundary and more than `parts` remain.
/// \param input  a triangle mesh (sdf needs triangles) with at least one face
/// \throws mrf::Error on a mesh without faces, a bad option, or the errors of
///         element_attribute and mrf::label
SegmentResult segment(const MeshInput& input, const SegmentOptions& options = {});

/// As above with the attribute given: #F by d observations in face site
/// order (the attribute before log-normalisation).
SegmentResult segment(const MeshInput& input, const Eigen::MatrixXd& attribute, const SegmentOptions& options = {});

}  // namespace mrf::mesh
