#include "synthetic/shape.h"

#include <array>
#include <cmath>
#include <map>
#include <random>

#include "core/error.h"

namespace pfc {

namespace {

using Vec = OpenMesh::Vec3d;

Mesh build(const std::vector<Vec>& pts, const std::vector<std::array<int, 3>>& tris) {
  Mesh mesh;
  std::vector<Mesh::VertexHandle> vh;
  vh.reserve(pts.size());
  for (const auto& p : pts) vh.push_back(mesh.add_vertex(p));
  for (const auto& t : tris) mesh.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
  return mesh;
}

void icosphere_soup(int subdivisions, std::vector<Vec>& pts, std::vector<std::array<int, 3>>& tris) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : pts) p.normalize();
  tris = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
          {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
          {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      Vec p = (pts[a] + pts[b]).normalized();
      pts.push_back(p);
      int id = static_cast<int>(pts.size()) - 1;
      mid[key] = id;
      return id;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(tris.size() * 4);
    for (const auto& f : tris) {
      int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    tris.swap(next);
  }
}

}  // namespace

Mesh make_icosphere(double radius, int subdivisions) {
  std::vector<Vec> pts;
  std::vector<std::array<int, 3>> tris;
  icosphere_soup(subdivisions, pts, tris);
  for (auto& p : pts) p *= radius;
  return build(pts, tris);
}

Mesh make_ellipsoid(double a, double b, double c, int subdivisions) {
  std::vector<Vec> pts;
  std::vector<std::array<int, 3>> tris;
  icosphere_soup(subdivisions, pts, tris);
  for (auto& p : pts) p = Vec(a * p[0], b * p[1], c * p[2]);
  return build(pts, tris);
}

Mesh make_torus(double R, double r, int nu, int nv) {
  std::vector<Vec> pts;
  std::vector<std::array<int, 3>> tris;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      pts.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((i + nu) % nu) * nv + (j + nv) % nv; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return build(pts, tris);
}

Mesh make_grid(double size, int n) {
  std::vector<Vec> pts;
  std::vector<std::array<int, 3>> tris;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) pts.emplace_back(size * i / (n - 1), size * j / (n - 1), 0.0);
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      int a = i * n + j, b = (i + 1) * n + j, c = (i + 1) * n + j + 1, d = i * n + j + 1;
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  return build(pts, tris);
}

Mesh make_creature(int pose, int subdivisions) {
  std::vector<Vec> pts;
  std::vector<std::array<int, 3>> tris;
  icosphere_soup(subdivisions, pts, tris);
  // Protrusions: direction on the unit sphere (before stretching), height, width.
  struct Bump {
    Vec dir;
    double height, width;
  };
  const Bump bumps[] = {
      {Vec(1, 0.15, 0.1).normalized(), 0.9, 0.35},    // head
      {Vec(-1, -0.1, 0.2).normalized(), 0.6, 0.30},   // tail
      {Vec(0.35, -1, 0.3).normalized(), 0.7, 0.28},   // front leg
      {Vec(-0.4, -1, -0.35).normalized(), 0.5, 0.25}, // hind leg
      {Vec(0.1, 0.6, 1).normalized(), 0.4, 0.22},     // fin
  };
  for (auto& p : pts) {
    double h = 1.0;
    for (const auto& b : bumps) {
      double d = (p - b.dir).norm();
      h += b.height * std::exp(-(d * d) / (b.width * b.width));
    }
    p = Vec(2.0 * h * p[0], 0.8 * h * p[1], 0.8 * h * p[2]);
  }
  // Bending about the z axis: the body's axis x=0.. keeps its length.
  if (pose != 0) {
    const double angle = pose * 25.0 * M_PI / 180.0;  // total bend between the two ends
    const double half_length = 3.0;
    const double bend_radius = half_length / (angle / 2.0);
    for (auto& p : pts) {
      double theta = p[0] / bend_radius;
      double rr = bend_radius - p[1];
      p = Vec(rr * std::sin(theta), bend_radius - rr * std::cos(theta), p[2]);
    }
  }
  return build(pts, tris);
}

double mean_edge_length(const Mesh& mesh) {
  double sum = 0;
  size_t n = 0;
  for (auto eh : mesh.edges()) {
    sum += mesh.calc_edge_length(eh);
    ++n;
  }
  return n ? sum / n : 0.0;
}

void jitter(Mesh& mesh, double fraction, std::uint64_t seed) {
  const double amp = fraction * mean_edge_length(mesh);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (auto vh : mesh.vertices()) {
    Vec d;
    do {
      d = Vec(uni(rng), uni(rng), uni(rng));
    } while (d.sqrnorm() > 1.0);
    mesh.point(vh) += amp * d;
  }
}

std::vector<std::string> shape_names() {
  return {"icosphere", "ellipsoid", "torus", "grid", "creature"};
}

Mesh run_shape(const ShapeParams& p) {
  Mesh mesh;
  if (p.shape == "icosphere") {
    mesh = make_icosphere(p.radius, p.subdivisions);
  } else if (p.shape == "ellipsoid") {
    if (!(p.axes.size() == 3 && p.axes[0] > 0 && p.axes[1] > 0 && p.axes[2] > 0))
      throw Error("--axes must be positive");
    mesh = make_ellipsoid(p.axes[0], p.axes[1], p.axes[2], p.subdivisions);
  } else if (p.shape == "torus") {
    if (!(p.minor < p.major)) throw Error("--minor must be smaller than --major");
    mesh = make_torus(p.major, p.minor, p.nu, p.nv);
  } else if (p.shape == "grid") {
    mesh = make_grid(p.size, p.n);
  } else {
    mesh = make_creature(p.pose, p.subdivisions);
  }
  if (p.jitter > 0) jitter(mesh, p.jitter, p.seed);
  return mesh;
}

}  // namespace pfc
