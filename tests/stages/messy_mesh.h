#pragma once
// Messy meshes, as scans come: a surface plus small islands (closed blobs,
// open patches, one- and two-face scraps) and stray vertices no face uses.
// Vertex layout: [stray | islands | surface] with `debris_first`, else
// [surface | islands | stray]; two meshes made from two poses of one surface
// with the same parameters have the same layout, so the ground truth of the
// poses carries over (identity for pfc-shape's poses).
#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "core/mesh.h"
#include "synthetic/shape.h"

namespace pfc_test {

struct MessyParams {
  int islands = 30;            // islands appended, cycling closed blob / open patch / 1 face / 2 faces
  int stray = 1000;            // vertices without faces
  double island_size = 0.01;   // an island's radius, fraction of the surface's bounding-box diagonal
  bool debris_first = false;   // stray vertices and islands before the surface's vertices
  std::uint64_t seed = 1;      // positions of the islands and stray vertices
};

// The vertex offset of the surface in a mesh made by add_debris with `params`
// (0 unless debris_first).
inline int surface_offset(const MessyParams& params) {
  if (!params.debris_first) return 0;
  int n = params.stray;
  for (int k = 0; k < params.islands; ++k) n += k % 4 == 0 ? 42 : k % 4 == 1 ? 16 : k % 4 == 2 ? 3 : 4;
  return n;
}

// `surface` with islands and stray vertices added (see the file comment).
inline pfc::Mesh add_debris(const pfc::Mesh& surface, const MessyParams& params) {
  using P = pfc::Mesh::Point;
  const std::vector<P> sp = pfc::mesh_points(surface);
  const std::vector<pfc::Triangle> st = pfc::mesh_triangles(surface);
  P lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (const P& p : sp) {
    lo.minimize(p);
    hi.maximize(p);
  }
  const double diag = (hi - lo).norm(), r = params.island_size * diag;
  std::mt19937_64 rng(params.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto in_box = [&] {  // uniform in the bounding box grown by 20 %
    const P ext = (hi - lo) * 1.2, base = lo - (hi - lo) * 0.1;
    return P(base[0] + u(rng) * ext[0], base[1] + u(rng) * ext[1], base[2] + u(rng) * ext[2]);
  };
  // Islands and stray vertices, their own vertex ids from 0.
  std::vector<P> dp;
  std::vector<pfc::Triangle> dt;
  for (int k = 0; k < params.islands; ++k) {
    const P c = in_box();
    const int base = static_cast<int>(dp.size());
    pfc::Mesh piece;
    switch (k % 4) {
      case 0: piece = pfc::make_icosphere(r, 1); break;   // 42 vertices, closed
      case 1: piece = pfc::make_grid(2 * r, 4); break;    // 16 vertices, open patch
      default: break;
    }
    if (k % 4 <= 1) {
      for (const P& p : pfc::mesh_points(piece)) dp.push_back(c + p);
      for (pfc::Triangle t : pfc::mesh_triangles(piece)) dt.push_back({{base + t[0], base + t[1], base + t[2]}});
    } else {  // one face, or two sharing an edge
      dp.push_back(c);
      dp.push_back(c + P(r, 0, 0));
      dp.push_back(c + P(0, r, 0));
      dt.push_back({{base, base + 1, base + 2}});
      if (k % 4 == 3) {
        dp.push_back(c + P(r, r, 0.3 * r));
        dt.push_back({{base + 1, base + 3, base + 2}});
      }
    }
  }
  const int n_islands = static_cast<int>(dp.size());
  for (int k = 0; k < params.stray; ++k) dp.push_back(in_box());
  // Stray vertices go first or last; islands next to the surface.
  std::vector<P> points;
  std::vector<pfc::Triangle> tris;
  const int ns = static_cast<int>(sp.size());
  if (params.debris_first) {
    // [stray | islands | surface]
    points.insert(points.end(), dp.begin() + n_islands, dp.end());
    points.insert(points.end(), dp.begin(), dp.begin() + n_islands);
    points.insert(points.end(), sp.begin(), sp.end());
    const int island_base = params.stray, surface_base = params.stray + n_islands;
    for (pfc::Triangle t : dt) tris.push_back({{island_base + t[0], island_base + t[1], island_base + t[2]}});
    for (pfc::Triangle t : st) tris.push_back({{surface_base + t[0], surface_base + t[1], surface_base + t[2]}});
  } else {
    // [surface | islands | stray]
    points = sp;
    points.insert(points.end(), dp.begin(), dp.end());
    tris = st;
    for (pfc::Triangle t : dt) tris.push_back({{ns + t[0], ns + t[1], ns + t[2]}});
  }
  return pfc::mesh_from_triangles(points, tris, "add_debris");
}

// Two copies of `surface` side by side (a second body), shifted along x by
// 1.5 bounding-box widths; the second copy's vertex ids follow the first's.
inline pfc::Mesh two_bodies(const pfc::Mesh& surface, double second_scale = 1.0) {
  using P = pfc::Mesh::Point;
  std::vector<P> pts = pfc::mesh_points(surface);
  std::vector<pfc::Triangle> tris = pfc::mesh_triangles(surface);
  P lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (const P& p : pts) {
    lo.minimize(p);
    hi.maximize(p);
  }
  const int n = static_cast<int>(pts.size()), nt = static_cast<int>(tris.size());
  const P shift(1.5 * (hi[0] - lo[0]), 0, 0);
  for (int i = 0; i < n; ++i) pts.push_back(lo + shift + (pts[i] - lo) * second_scale);
  for (int f = 0; f < nt; ++f) tris.push_back({{tris[f][0] + n, tris[f][1] + n, tris[f][2] + n}});
  return pfc::mesh_from_triangles(pts, tris, "two_bodies");
}

}  // namespace pfc_test
