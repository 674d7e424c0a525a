// SPDX-License-Identifier: GPL-3.0-or-later
// The z-buffer rasteriser of render.hpp: camera, shading, triangles and lines.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mrf/error.hpp>

#include "render_internal.hpp"

namespace mrf::mesh::detail {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr double ambient = 0.25, diffuse = 0.75;

// Orthographic camera: screen x along right, screen y along up, depth along
// eye (towards the viewer, larger is nearer); light towards the light.
struct Camera {
  Vec3 eye, right, up, light;
};

// The front, right and up axes of each choice of up (see render.hpp).
struct Axes {
  Vec3 front, right, up;
};

Axes axes_of(RenderOptions::Up up) {
  switch (up) {
    case RenderOptions::Up::x: return {Vec3(0, 0, -1), Vec3(0, 1, 0), Vec3(1, 0, 0)};
    case RenderOptions::Up::z: return {Vec3(0, -1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)};
    case RenderOptions::Up::y: break;
  }
  return {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, 1, 0)};
}

Vec3 eye_of(RenderOptions::View view, const Axes& a) {
  switch (view) {
    case RenderOptions::View::front: return a.front;
    case RenderOptions::View::side: return a.right;
    case RenderOptions::View::top: return a.up;
    case RenderOptions::View::iso:
    case RenderOptions::View::automatic: break;
  }
  return (a.front + a.right + a.up).normalized();
}

// view is not automatic.
Camera make_camera(RenderOptions::View view, RenderOptions::Up up) {
  const Axes a = axes_of(up);
  Camera c;
  c.eye = eye_of(view, a);
  if (view == RenderOptions::View::top) {
    c.right = a.right;
    c.up = -a.front;
  } else {
    c.right = (-c.eye).cross(a.up).normalized();
    c.up = c.right.cross(-c.eye);
  }
  c.light = (c.eye + 0.4 * c.up - 0.3 * c.right).normalized();
  return c;
}

// The view of options.view == automatic (see render.hpp) from the face
// normals (Newell: length twice the area, so |n . d| / 2 is the projected area).
RenderOptions::View resolve_view(const RenderOptions& o, const std::vector<Vec3>& face_normals) {
  using View = RenderOptions::View;
  if (o.view != View::automatic) return o.view;
  const Axes a = axes_of(o.up);
  const auto projected = [&](View v) {
    const Vec3 d = eye_of(v, a);
    double sum = 0.0;
    for (const Vec3& n : face_normals) sum += std::abs(n.dot(d));
    return 0.5 * sum;
  };
  View best = View::iso;
  double best_area = 1.1 * projected(View::iso);
  for (const View v : {View::front, View::side, View::top})
    if (const double area = projected(v); area >= best_area && (best == View::iso || area > best_area))
      best = v, best_area = area;
  return best;
}


class Rasteriser {
 public:
  // world: the vertex positions (finite); band: rows at the bottom left free.
  Rasteriser(const SurfaceMesh& mesh, std::vector<Vec3> world, const RenderOptions& o, const Camera& cam, int band)
      : o_(o), cam_(cam), world_(std::move(world)) {
    const std::size_t nv = mesh.number_of_vertices();
    screen_.resize(nv);
    // Fit the projected vertices of the faces (isolated vertices are not drawn).
    double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
    double lo_z = lo_x, hi_z = -lo_x;
    for (const auto v : mesh.vertices()) {
      if (mesh.is_isolated(v)) continue;
      const Vec3& q = world_[v.idx()];
      const double x = q.dot(cam_.right), y = q.dot(cam_.up), z = q.dot(cam_.eye);
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
      lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
      lo_z = std::min(lo_z, z), hi_z = std::max(hi_z, z);
    }
    const double W = o.width, H = o.height - band;
    const double margin = 0.05 * std::min(W, H);
    const double aw = W - 2 * margin > 0 ? W - 2 * margin : W, ah = H - 2 * margin > 0 ? H - 2 * margin : H;
    const double w = hi_x - lo_x, h = hi_y - lo_y;
    double s = 1.0;
    if (w > 0 && h > 0) s = std::min(aw / w, ah / h);
    else if (w > 0) s = aw / w;
    else if (h > 0) s = ah / h;
    if (!std::isfinite(s) || s <= 0) s = 1.0;  // overflowing extents
    scale_ = s;
    const double cx = 0.5 * (lo_x + hi_x), cy = 0.5 * (lo_y + hi_y);
    band_ = band;
    for (std::size_t i = 0; i < nv; ++i) {
      const Vec3& q = world_[i];
      screen_[i] = project(q, cx, cy);
    }
    cx_ = cx, cy_ = cy;
    // Lines are accepted up to 2 pixels' worth of depth behind the surface.
    depth_tolerance_ = 2.0 / s + 1e-9 * std::max(1.0, hi_z - lo_z);
    image_.width = o.width, image_.height = o.height;
    image_.rgb.resize(std::size_t(o.width) * std::size_t(o.height) * 3);
    for (std::size_t i = 0; i < image_.rgb.size(); i += 3)
      std::memcpy(&image_.rgb[i], o.background.data(), 3);
    depth_.assign(std::size_t(o.width) * std::size_t(o.height), -std::numeric_limits<double>::infinity());
  }

  // Screen position (pixel units, y down) and depth.
  Vec3 project(const Vec3& q, double cx, double cy) const {
    return Vec3(0.5 * o_.width + (q.dot(cam_.right) - cx) * scale_,
                0.5 * (o_.height - band_) - (q.dot(cam_.up) - cy) * scale_, q.dot(cam_.eye));
  }
  Vec3 project(const Vec3& q) const { return project(q, cx_, cy_); }

  double shade(const Vec3& n) const {
    const double len = n.norm();
    if (!(len > 0) || !std::isfinite(len)) return ambient + diffuse;
    return ambient + diffuse * std::abs(n.dot(cam_.light)) / len;
  }

  const Vec3& world(std::size_t v) const { return world_[v]; }
  const Vec3& screen(std::size_t v) const { return screen_[v]; }

  // Fills triangle (a, b, c) (screen positions and depths); colour_at(w0, w1, w2)
  // gives the RGB (as doubles 0..255) for barycentric weights.
  template <typename ColourAt>
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c, const ColourAt& colour_at) {
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (!(std::abs(area) > 1e-12)) return;
    const int x0 = std::max(0, int(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(o_.width - 1, int(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, int(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(o_.height - 1, int(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    const double inv = 1.0 / area;
    constexpr double eps = -1e-9;
    for (int y = y0; y <= y1; ++y) {
      const double py = y + 0.5;
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5;
        const double w0 = ((c.x() - b.x()) * (py - b.y()) - (c.y() - b.y()) * (px - b.x())) * inv;
        const double w1 = ((a.x() - c.x()) * (py - c.y()) - (a.y() - c.y()) * (px - c.x())) * inv;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < eps || w1 < eps || w2 < eps) continue;
        const double z = w0 * a.z() + w1 * b.z() + w2 * c.z();
        const std::size_t i = std::size_t(y) * std::size_t(o_.width) + std::size_t(x);
        if (!(z > depth_[i])) continue;
        depth_[i] = z;
        const std::array<double, 3> rgb = colour_at(w0, w1, w2);
        for (int k = 0; k < 3; ++k)
          image_.rgb[3 * i + k] = std::uint8_t(std::clamp(std::lround(rgb[k]), 0L, 255L));
      }
    }
  }

  // A depth-tested line between two world points.
  void line(const Vec3& p, const Vec3& q, const Colour& colour = {0, 0, 0}) {
    const Vec3 a = project(p), b = project(q);
    const int thickness = std::min(o_.width, o_.height) >= 600 ? 2 : 1;
    const double len = std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y()));
    if (!std::isfinite(len)) return;
    const int steps = int(std::ceil(2.0 * len)) + 1;
    for (int s = 0; s <= steps; ++s) {
      const double t = double(s) / steps;
      const double x = a.x() + t * (b.x() - a.x()), y = a.y() + t * (b.y() - a.y()), z = a.z() + t * (b.z() - a.z());
      const int xs = thickness == 1 ? int(std::floor(x)) : int(std::floor(x - 0.5));
      const int ys = thickness == 1 ? int(std::floor(y)) : int(std::floor(y - 0.5));
      for (int dy = 0; dy < thickness; ++dy)
        for (int dx = 0; dx < thickness; ++dx) {
          const int px = xs + dx, py = ys + dy;
          if (px < 0 || py < 0 || px >= o_.width || py >= o_.height) continue;
          const std::size_t i = std::size_t(py) * std::size_t(o_.width) + std::size_t(px);
          if (z + depth_tolerance_ < depth_[i]) continue;
          std::memcpy(&image_.rgb[3 * i], colour.data(), 3);
        }
    }
  }

  Image take() { return std::move(image_); }

 private:
  const RenderOptions& o_;
  Camera cam_;
  std::vector<Vec3> world_, screen_;
  double scale_ = 1.0, cx_ = 0.0, cy_ = 0.0, depth_tolerance_ = 0.0;
  int band_ = 0;
  Image image_;
  std::vector<double> depth_;
};

// Newell normal of a face: its direction is the face normal, its length twice
// the area of a planar polygon.
Vec3 newell_normal(const std::vector<std::size_t>& corners, const std::vector<Vec3>& world) {
  Vec3 n = Vec3::Zero();
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const Vec3& p = world[corners[k]];
    const Vec3& q = world[corners[(k + 1) % corners.size()]];
    n += Vec3((p.y() - q.y()) * (p.z() + q.z()), (p.z() - q.z()) * (p.x() + q.x()), (p.x() - q.x()) * (p.y() + q.y()));
  }
  return n;
}

}  // namespace

void check_size(int width, int height, const std::string& who) {
  if (width < 1 || width > max_side || height < 1 || height > max_side)
    throw Error(who + ": picture size " + std::to_string(width) + "x" + std::to_string(height) +
                " out of range (1.." + std::to_string(max_side) + " each)");
}

Image render(const Scene& scene, const RenderOptions& o) {
  const SurfaceMesh& mesh = *scene.mesh;
  check_size(o.width, o.height, "render");
  if (mesh.has_garbage()) throw Error("render: mesh has removed elements");
  if (mesh.number_of_faces() == 0) throw Error("render: mesh has no faces");
  const std::size_t n = scene.per_face ? mesh.number_of_faces() : mesh.number_of_vertices();
  if (scene.colours.size() != n)
    throw Error("render: " + std::to_string(scene.colours.size()) + " colours for " + std::to_string(n) +
                (scene.per_face ? " faces" : " vertices"));
  std::vector<Vec3> world(mesh.number_of_vertices());
  for (const auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    world[v.idx()] = Vec3(p.x(), p.y(), p.z());
    if (!world[v.idx()].allFinite())
      throw Error("render: vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
  }

  // Corner lists, face normals and the faces around each vertex.
  std::vector<std::vector<std::size_t>> faces;
  faces.reserve(mesh.number_of_faces());
  std::vector<Vec3> face_normal;
  face_normal.reserve(mesh.number_of_faces());
  std::vector<std::vector<std::size_t>> vertex_faces(mesh.number_of_vertices());
  for (const auto f : mesh.faces()) {
    std::vector<std::size_t> corners;
    for (const auto v : mesh.vertices_around_face(mesh.halfedge(f))) corners.push_back(v.idx());
    for (const std::size_t v : corners) vertex_faces[v].push_back(faces.size());
    face_normal.push_back(newell_normal(corners, world));
    faces.push_back(std::move(corners));
  }
  const Camera camera = make_camera(resolve_view(o, face_normal), o.up);
  Rasteriser r(mesh, std::move(world), o, camera, scene.bottom_band);

  // Shade at each corner: the normals of the faces around the vertex within
  // the crease angle of this face's (always this face itself).
  const double crease = std::clamp(std::isfinite(o.crease_degrees) ? o.crease_degrees : 0.0, 0.0, 180.0);
  const double cos_crease = crease >= 180.0 ? -2.0 : std::cos(crease * 3.14159265358979323846 / 180.0);
  std::vector<std::vector<double>> corner_shade(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Vec3& nf = face_normal[f];
    const double flat = r.shade(nf);
    for (const std::size_t v : faces[f]) {
      if (crease <= 0.0) {
        corner_shade[f].push_back(flat);
        continue;
      }
      Vec3 n = nf;
      for (const std::size_t g : vertex_faces[v]) {
        const Vec3& ng = face_normal[g];
        if (g != f && nf.dot(ng) >= cos_crease * nf.norm() * ng.norm()) n += ng;
      }
      // A vertex whose normals cancel out takes the face's own.
      corner_shade[f].push_back(n.squaredNorm() > 0 ? r.shade(n) : flat);
    }
  }

  const bool lines = o.label_edges && !scene.keys.empty();
  std::vector<std::pair<Vec3, Vec3>> segments;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::vector<std::size_t>& c = faces[f];
    for (std::size_t k = 1; k + 1 < c.size(); ++k) {
      const std::array<std::size_t, 3> t{c[0], c[k], c[k + 1]};
      const std::array<double, 3> shade{corner_shade[f][0], corner_shade[f][k], corner_shade[f][k + 1]};
      const auto at = [&](double w0, double w1, double w2) {
        const double s = w0 * shade[0] + w1 * shade[1] + w2 * shade[2];
        std::array<double, 3> rgb{};
        if (scene.per_face) {
          const Colour& col = scene.colours[f];
          for (int j = 0; j < 3; ++j) rgb[j] = s * col[j];
        } else if (scene.crisp) {
          const std::array<double, 3> w{w0, w1, w2};
          int best = 0;
          double best_w = -1.0;
          for (int j = 0; j < 3; ++j) {
            double sum = 0.0;
            for (int m = 0; m < 3; ++m)
              if (scene.keys[t[m]] == scene.keys[t[j]]) sum += w[m];
            if (sum > best_w) best_w = sum, best = j;
          }
          const Colour& col = scene.colours[t[best]];
          for (int j = 0; j < 3; ++j) rgb[j] = s * col[j];
        } else {
          for (int j = 0; j < 3; ++j)
            rgb[j] = s * (w0 * scene.colours[t[0]][j] + w1 * scene.colours[t[1]][j] + w2 * scene.colours[t[2]][j]);
        }
        return rgb;
      };
      r.triangle(r.screen(t[0]), r.screen(t[1]), r.screen(t[2]), at);
      if (lines && !scene.per_face) {
        // Label-change curve: midpoints of the edges whose endpoints differ.
        std::vector<Vec3> mids;
        for (int j = 0; j < 3; ++j) {
          const std::size_t a = t[j], b = t[(j + 1) % 3];
          if (scene.keys[a] != scene.keys[b]) mids.push_back(0.5 * (r.world(a) + r.world(b)));
        }
        if (mids.size() == 2) segments.emplace_back(mids[0], mids[1]);
        if (mids.size() == 3) {
          const Vec3 centre = (r.world(t[0]) + r.world(t[1]) + r.world(t[2])) / 3.0;
          for (const Vec3& m : mids) segments.emplace_back(m, centre);
        }
      }
    }
  }
  if (lines && scene.per_face)
    for (const auto e : mesh.edges()) {
      const auto h = mesh.halfedge(e);
      if (mesh.is_border(e)) continue;
      const auto f = mesh.face(h), g = mesh.face(mesh.opposite(h));
      if (scene.keys[f.idx()] != scene.keys[g.idx()])
        segments.emplace_back(r.world(mesh.source(h).idx()), r.world(mesh.target(h).idx()));
    }
  for (const auto& [p, q] : segments) r.line(p, q);
  for (std::size_t e = 0; e < scene.edge_lines.size(); ++e)
    r.line(r.world(scene.edge_lines[e][0]), r.world(scene.edge_lines[e][1]), scene.edge_colours[e]);
  return r.take();
}

}  // namespace mrf::mesh::detail
