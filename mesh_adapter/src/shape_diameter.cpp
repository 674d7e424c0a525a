// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/mesh/shape_diameter.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <string>

#include <embree3/rtcore.h>

#include <mrf/error.hpp>

#include "threads.hpp"

namespace mrf::mesh {
namespace {

using FI = SurfaceMesh::Face_index;

// Faces per task: a face casts 25 rays or gathers a window of faces, tens of
// microseconds.
constexpr std::size_t face_chunk = 256;

// Owns an Embree handle; Release is rtcReleaseDevice or rtcReleaseScene.
template <typename Handle, void (*Release)(Handle)>
struct Owned {
  Handle handle;
  explicit Owned(Handle h) : handle(h) {}
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  ~Owned() {
    if (handle) Release(handle);
  }
};

// The median of v (mean of the middle two for an even count); reorders v.
double median(std::vector<double>& v) {
  const std::size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h), v.end());
  double m = v[h];
  if (v.size() % 2 == 0) m = (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h))) / 2;
  return m;
}

// The faces sharing an edge with each face, #F lists.
std::vector<std::vector<std::uint32_t>> face_neighbours(const SurfaceMesh& mesh) {
  std::vector<std::vector<std::uint32_t>> next(mesh.number_of_faces());
  for (const FI f : mesh.faces())
    for (const auto h : mesh.halfedges_around_face(mesh.halfedge(f))) {
      const FI g = mesh.face(mesh.opposite(h));
      if (g != SurfaceMesh::null_face()) next[f.idx()].push_back(static_cast<std::uint32_t>(g.idx()));
    }
  return next;
}

// The postprocessing of CGAL::sdf_values_postprocessing, on values with −1
// for a face without a value: (1) in face order, such a face takes the mean
// of its edge neighbours that have a value by then; faces still without one
// take the least value. (2) Bilateral smoothing: with the window
// w = min(⌊√(#F / 2000)⌋ + 1, max_window), each face f takes the mean of the values v_g of the
// faces g within w edge steps (s_g steps away, f itself included), weighted
// by exp(−½ (s_g / (w/2))²) · exp(−½ ((v_g − v_f) / σ_f)²), σ_f = 1.5 times
// the root mean square of v_g − v_f over them (a face with σ_f = 0 keeps
// its value). (3) The values are mapped linearly to [0, 1].
void postprocess(const SurfaceMesh& mesh, std::vector<double>& value, std::size_t max_window, std::size_t threads) {
  const std::size_t faces = value.size();
  const auto next = face_neighbours(mesh);
  double least = INFINITY;
  for (const double v : value)
    if (v != -1.0) least = std::min(least, v);
  std::vector<std::size_t> still;
  for (std::size_t f = 0; f < faces; ++f) {
    if (value[f] != -1.0) continue;
    double sum = 0;
    int n = 0;
    for (const std::uint32_t g : next[f])
      if (value[g] != -1.0) sum += value[g], ++n;
    if (n > 0) value[f] = sum / n;
    else still.push_back(f);
  }
  for (const std::size_t f : still) value[f] = least;

  const std::size_t window =
      std::min(static_cast<std::size_t>(std::sqrt(static_cast<double>(faces) / 2000.0)) + 1, max_window);
  const double spatial = static_cast<double>(window) / 2.0;
  std::vector<double> spatial_weight(window + 1);
  for (std::size_t s = 0; s <= window; ++s) spatial_weight[s] = std::exp(-0.5 * CGAL::square(s / spatial));
  std::vector<double> smoothed(faces);
  // Per worker: seen[g] = f once g is gathered for f, and the gathered faces.
  std::vector<std::vector<std::uint32_t>> seen_of(threads);
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> near_of(threads);  // face, steps
  mrf::detail::for_chunks(faces, face_chunk, threads, [&](std::size_t begin, std::size_t end, std::size_t, std::size_t w) {
    std::vector<std::uint32_t>& seen = seen_of[w];
    if (seen.empty()) seen.assign(faces, UINT32_MAX);
    auto& near = near_of[w];
    for (std::size_t f = begin; f < end; ++f) {
      near.assign(1, {static_cast<std::uint32_t>(f), 0});
      seen[f] = static_cast<std::uint32_t>(f);
      for (std::size_t i = 0; i < near.size(); ++i) {
        const auto [g, steps] = near[i];
        if (steps == window) continue;
        for (const std::uint32_t h : next[g])
          if (seen[h] != f) seen[h] = static_cast<std::uint32_t>(f), near.push_back({h, steps + 1});
      }
      const double v = value[f];
      double deviation = 0;
      for (const auto& [g, steps] : near) deviation += (value[g] - v) * (value[g] - v);
      deviation = std::sqrt(deviation / static_cast<double>(near.size()));
      if (deviation == 0) {
        smoothed[f] = v;
        continue;
      }
      const double range = 1.5 * deviation;
      double sum = 0, weights = 0;
      for (const auto& [g, steps] : near) {
        const double b = (value[g] - v) / range;
        const double w = spatial_weight[steps] * std::exp(-0.5 * b * b);
        sum += value[g] * w;
        weights += w;
      }
      smoothed[f] = sum / weights;
    }
  });
  value = std::move(smoothed);
  const auto [lo, hi] = std::minmax_element(value.begin(), value.end());
  const double low = *lo, span = *hi - *lo;
  if (span > 0)
    for (double& v : value) v = (v - low) / span;
}

// The faces `cast` sorted by the Morton code (20 bits an axis) of their
// centroids in the bounding box, ties by index: faces near in this order are
// near in space. On a mesh whose face order has no locality (subdivided,
// merged) this makes the rays of a chunk meet the same parts of the tree:
// the rays of a 1.2M-face mesh take a fifth less time.
std::vector<std::uint32_t> morton_order(std::vector<std::uint32_t> cast, const std::vector<Point>& centre,
                                        const CGAL::Bbox_3& box, double diagonal) {
  std::vector<std::uint64_t> key(centre.size());
  for (const std::uint32_t f : cast) {
    const double x[3] = {centre[f].x() - box.xmin(), centre[f].y() - box.ymin(), centre[f].z() - box.zmin()};
    std::uint64_t code = 0;
    std::uint32_t q[3];
    for (int a = 0; a < 3; ++a) q[a] = static_cast<std::uint32_t>(std::clamp(x[a] / diagonal, 0.0, 1.0) * 0xFFFFF);
    for (int bit = 19; bit >= 0; --bit)
      for (int a = 0; a < 3; ++a) code = (code << 1) | ((q[a] >> bit) & 1u);
    key[f] = code;
  }
  std::sort(cast.begin(), cast.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });
  return cast;
}

void check(const SurfaceMesh& mesh, const ShapeDiameterOptions& o) {
  if (!(o.rays >= 1 && o.rays <= 1024)) throw Error("shape diameter: rays must be 1 to 1024");
  if (!(o.cone_angle > 0 && o.cone_angle <= std::numbers::pi))
    throw Error("shape diameter: the cone angle must be in (0, pi]");
  if (!(o.max_window >= 1)) throw Error("shape diameter: max_window must be at least 1");
  if (!(o.outlier_mads > 0) || !std::isfinite(o.outlier_mads))
    throw Error("shape diameter: outlier_mads must be a finite number > 0");
  if (mesh.has_garbage()) throw Error("shape diameter: the mesh has removed elements; call collect_garbage() first");
  if (mesh.number_of_faces() == 0) throw Error("shape diameter: the mesh has no faces");
  for (const FI f : mesh.faces())
    if (mesh.degree(f) != 3)
      throw Error("shape diameter: needs a triangle mesh, but face " + std::to_string(f.idx()) + " has " +
                  std::to_string(mesh.degree(f)) + " vertices");
}

}  // namespace

ShapeDiameterResult shape_diameter(const SurfaceMesh& mesh, const ShapeDiameterOptions& options) {
  check(mesh, options);
  const std::size_t faces = mesh.number_of_faces();
  const std::size_t threads = mrf::detail::worker_count(options.threads, mrf::detail::chunk_count(faces, face_chunk));

  // Per face: centroid, outward unit normal, degenerate or not.
  std::vector<Point> centre(faces);
  std::vector<Vector> normal(faces);
  std::vector<char> degenerate(faces, 0);
  ShapeDiameterResult result;
  result.threads = static_cast<unsigned>(threads);
  for (const FI f : mesh.faces()) {
    const auto h = mesh.halfedge(f);
    const Point &a = mesh.point(mesh.source(h)), &b = mesh.point(mesh.target(h)),
                &c = mesh.point(mesh.target(mesh.next(h)));
    centre[f.idx()] = CGAL::centroid(a, b, c);
    const Vector n = CGAL::cross_product(b - a, c - a);
    const double length = std::sqrt(n.squared_length());
    if (CGAL::collinear(a, b, c) || !(length > 0)) {
      degenerate[f.idx()] = 1;
      ++result.degenerate_faces;
    } else {
      normal[f.idx()] = n / length;
    }
  }
  if (result.degenerate_faces == faces) throw Error("shape diameter: every face of the mesh is degenerate");

  // The scene: the non-degenerate faces; face_of[primitive id] is the face.
  const std::string config = "threads=" + std::to_string(threads);
  Owned<RTCDevice, rtcReleaseDevice> device(rtcNewDevice(config.c_str()));
  if (!device.handle) throw Error("shape diameter: Embree could not start (rtcNewDevice failed)");
  Owned<RTCScene, rtcReleaseScene> scene(rtcNewScene(device.handle));
  rtcSetSceneFlags(scene.handle, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geometry = rtcNewGeometry(device.handle, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertex = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), mesh.number_of_vertices()));
  std::vector<std::uint32_t> face_of;
  face_of.reserve(faces - result.degenerate_faces);
  for (std::size_t f = 0; f < faces; ++f)
    if (!degenerate[f]) face_of.push_back(static_cast<std::uint32_t>(f));
  auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), face_of.size()));
  if (!vertex || !index) {
    rtcReleaseGeometry(geometry);
    throw Error("shape diameter: Embree could not allocate the mesh's buffers");
  }
  CGAL::Bbox_3 box;
  for (const auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) vertex[3 * v.idx() + k] = static_cast<float>(p[k]);
    box += p.bbox();
  }
  for (const std::uint32_t f : face_of)
    for (const auto v : mesh.vertices_around_face(mesh.halfedge(FI(f)))) *index++ = static_cast<unsigned>(v.idx());
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene.handle, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene.handle);
  const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                    CGAL::square(box.zmax() - box.zmin()));
  // Rays start this far from their face's centroid: past the face itself
  // (whose float coordinates may put the centroid a rounding error off its
  // plane), far nearer than any other face of a mesh that does not cut
  // itself.
  const float skip = static_cast<float>(1e-5 * diagonal);

  // The ray pattern on the unit disk.
  const int rays = options.rays;
  std::vector<double> disk_x(rays), disk_y(rays);
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < rays; ++i) {
    const double rho = static_cast<double>(i) / rays, phi = i * golden;
    disk_x[i] = rho * std::cos(phi);
    disk_y[i] = rho * std::sin(phi);
  }
  const double along = std::cos(options.cone_angle / 2), across = std::sin(options.cone_angle / 2);

  result.values.assign(faces, -1.0);
  std::vector<std::size_t> cast(threads, 0), counted(threads, 0), missing(threads, 0);
  // Chunks of faces in Morton order; a packet holds the same ray of 8 faces
  // that follow each other there (near origins, nearly parallel directions).
  // A face's value depends on that face alone, whichever chunk and packet
  // carry its rays, so the result does not depend on the thread count.
  const std::vector<std::uint32_t> order = morton_order(face_of, centre, box, diagonal);
  auto work = [&](std::size_t begin, std::size_t end, std::size_t, std::size_t t) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    const std::uint32_t* const cone = order.data() + begin;  // the chunk's faces
    const std::size_t m = end - begin;
    std::vector<Vector> u(m), v(m);
    for (std::size_t k = 0; k < m; ++k) {
      const Kernel::Plane_3 plane(centre[cone[k]], -normal[cone[k]]);
      u[k] = plane.base1() / std::sqrt(plane.base1().squared_length());
      v[k] = plane.base2() / std::sqrt(plane.base2().squared_length());
    }
    // length[k * rays + i]: the length of ray i of face cone[k], −1 if it counts not.
    std::vector<double> length(m * static_cast<std::size_t>(rays), -1.0);
    for (int i = 0; i < rays; ++i)
      for (std::size_t first = 0; first < m; first += 8) {
        alignas(32) RTCRayHit8 packet;
        alignas(32) int valid[8];
        Vector d[8];
        for (std::size_t j = 0; j < 8; ++j) {
          const std::size_t k = std::min(first + j, m - 1);
          const std::uint32_t f = cone[k];
          valid[j] = first + j < m ? -1 : 0;
          d[j] = along * -normal[f] + across * (disk_x[i] * u[k] + disk_y[i] * v[k]);
          d[j] = d[j] / std::sqrt(d[j].squared_length());
          packet.ray.org_x[j] = static_cast<float>(centre[f].x());
          packet.ray.org_y[j] = static_cast<float>(centre[f].y());
          packet.ray.org_z[j] = static_cast<float>(centre[f].z());
          packet.ray.dir_x[j] = static_cast<float>(d[j].x());
          packet.ray.dir_y[j] = static_cast<float>(d[j].y());
          packet.ray.dir_z[j] = static_cast<float>(d[j].z());
          packet.ray.tnear[j] = skip;
          packet.ray.tfar[j] = static_cast<float>(diagonal);
          packet.ray.time[j] = 0.0f;
          packet.ray.mask[j] = 0xFFFFFFFFu;
          packet.ray.id[j] = 0;
          packet.ray.flags[j] = 0;
          packet.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
          packet.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect8(valid, scene.handle, &context, &packet);
        for (std::size_t j = 0; j < 8 && first + j < m; ++j) {
          if (packet.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
          if (!(CGAL::scalar_product(d[j], normal[face_of[packet.hit.primID[j]]]) > 0)) continue;  // from outside
          length[(first + j) * rays + i] = packet.ray.tfar[j];
        }
      }
    cast[t] += m * static_cast<std::size_t>(rays);
    std::vector<double> lengths, sorted, deviation;
    for (std::size_t k = 0; k < m; ++k) {
      lengths.clear();
      for (int i = 0; i < rays; ++i)
        if (const double l = length[k * rays + i]; l >= 0) lengths.push_back(l);
      counted[t] += lengths.size();
      if (lengths.empty()) {
        ++missing[t];
        continue;
      }
      sorted = lengths;
      const double mid = median(sorted);
      deviation.clear();
      for (const double l : lengths) deviation.push_back(std::abs(l - mid));
      const double limit = options.outlier_mads * median(deviation);
      double sum = 0;
      std::size_t kept = 0;
      for (const double l : lengths)
        if (std::abs(l - mid) <= limit) sum += l, ++kept;
      result.values[cone[k]] = kept > 0 && sum > 0 ? sum / static_cast<double>(kept) : mid;
    }
  };
  mrf::detail::for_chunks(order.size(), face_chunk, threads, work);
  for (std::size_t t = 0; t < threads; ++t) {
    result.rays_cast += cast[t];
    result.rays_counted += counted[t];
    result.faces_without_value += missing[t];
  }
  if (result.faces_without_value + result.degenerate_faces == faces)
    throw Error("shape diameter: no ray of any face met the mesh from inside (is it closed and outward-oriented?)");

  if (options.postprocess)
    postprocess(mesh, result.values, static_cast<std::size_t>(options.max_window), threads);
  return result;
}

}  // namespace mrf::mesh
