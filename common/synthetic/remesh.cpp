// GCC 12 warns falsely inside OpenMesh's add_vertex (see synthetic/degrade.cpp).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "synthetic/remesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include "core/error.h"
#include "synthetic/degrade.h"

namespace pfc {

namespace {

using Tri = Triangle;  // 0-based vertex ids in the mesh's winding
using Point = Mesh::Point;

// A mesh as plain arrays, the form subdivision works on between levels.
struct Soup {
  std::vector<Point> pts;  // #V positions, mesh units
  std::vector<Tri> tris;   // #F triangles
};

Soup soup_of(const Mesh& mesh, const char* what) { return Soup{mesh_points(mesh), mesh_triangles(mesh, what)}; }

Mesh mesh_of(const Soup& s, const char* what) { return mesh_from_triangles(s.pts, s.tris, what); }

// The edges of a triangle list, numbered in order of first appearance over
// faces 0..#F-1 and their sides (v0 v1), (v1 v2), (v2 v0).
struct Edges {
  std::vector<int> face_edge;           // #F x 3: edge of side k of face f at 3f + k
  std::vector<std::array<int, 2>> end;  // #E endpoints, as first met
  std::vector<std::array<int, 2>> opp;  // #E third vertices of the (up to two) faces; -1 = none
};

// Linear time: the sides are bucketed by their smaller vertex (counting sort),
// and a side is looked up among the few edges already in its bucket.
Edges number_edges(int nv, const std::vector<Tri>& tris, const char* what) {
  const size_t nh = tris.size() * 3;
  std::vector<int> start(static_cast<size_t>(nv) + 1, 0);  // bucket offsets per smaller vertex
  for (const Tri& t : tris)
    for (int k = 0; k < 3; ++k) ++start[std::min(t[k], t[(k + 1) % 3]) + 1];
  for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<int> fill(nv, 0);        // edges so far in each bucket
  std::vector<int> bucket_other(nh);   // larger vertex of each bucketed edge
  std::vector<int> bucket_edge(nh);    // its edge id
  Edges e;
  e.face_edge.resize(nh);
  e.end.reserve(nh / 2 + 2);
  e.opp.reserve(nh / 2 + 2);
  for (size_t f = 0; f < tris.size(); ++f) {
    const Tri& t = tris[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      const int lo = std::min(a, b), hi = std::max(a, b);
      const int first = start[lo], last = first + fill[lo];
      int id = -1;
      for (int i = first; i < last; ++i)
        if (bucket_other[i] == hi) {
          id = bucket_edge[i];
          break;
        }
      if (id < 0) {
        id = static_cast<int>(e.end.size());
        bucket_other[last] = hi;
        bucket_edge[last] = id;
        ++fill[lo];
        e.end.push_back({a, b});
        e.opp.push_back({c, -1});
      } else {
        if (e.opp[id][1] >= 0)
          throw Error(std::string(what) + ": edge (" + std::to_string(lo) + ", " + std::to_string(hi) +
                      ") has more than two faces");
        e.opp[id][1] = c;
      }
      e.face_edge[3 * f + k] = id;
    }
  }
  return e;
}

// One Loop level's faces: face f (v0 v1 v2) with edge vertices m01 m12 m20
// (vertex nv + edge id) becomes faces 4f..4f+3, corners first, then the middle.
std::vector<Tri> split_faces(const std::vector<Tri>& tris, const Edges& edges, int nv) {
  std::vector<Tri> out(tris.size() * 4);
  for (size_t f = 0; f < tris.size(); ++f) {
    const Tri& t = tris[f];
    const int m01 = nv + edges.face_edge[3 * f], m12 = nv + edges.face_edge[3 * f + 1],
              m20 = nv + edges.face_edge[3 * f + 2];
    out[4 * f] = {t[0], m01, m20};
    out[4 * f + 1] = {t[1], m12, m01};
    out[4 * f + 2] = {t[2], m20, m12};
    out[4 * f + 3] = {m01, m12, m20};
  }
  return out;
}

// The mesh of `s` with its halfedge structure set directly from the edge
// numbering (linear time, no per-face searches); the same faces, face
// halfedges and edge order as add_face would give. Falls back to add_face
// where a vertex has more than one boundary fan.
Mesh mesh_of_edges(const Soup& s, const Edges& edges, const char* what) {
  const int nv = static_cast<int>(s.pts.size());
  const int ne = static_cast<int>(edges.end.size());
  using HH = Mesh::HalfedgeHandle;
  using VH = Mesh::VertexHandle;
  // Face halfedge of side k of face f: 2e if it runs as the edge was first met, else 2e + 1.
  auto side = [&](size_t f, int k) {
    const int e = edges.face_edge[3 * f + k];
    return HH(2 * e + (edges.end[e][0] == s.tris[f][k] ? 0 : 1));
  };
  // The boundary halfedge of each boundary edge: the face side's opposite.
  std::vector<int> boundary_out(nv, -1);  // outgoing boundary halfedge per vertex
  bool one_fan = true;                    // no vertex where two boundary fans meet
  for (size_t f = 0; f < s.tris.size() && one_fan; ++f)
    for (int k = 0; k < 3; ++k) {
      const int e = edges.face_edge[3 * f + k];
      if (edges.opp[e][1] >= 0) continue;
      const int hb = side(f, k).idx() ^ 1;  // from the side's end vertex
      const int from = s.tris[f][(k + 1) % 3];
      if (boundary_out[from] >= 0) one_fan = false;
      boundary_out[from] = hb;
    }
  Mesh mesh;  // one return statement: constructed in place (OpenMesh meshes copy, not move)
  if (!one_fan) {
    mesh = mesh_of(s, what);
    return mesh;
  }
  mesh.reserve(nv, ne, s.tris.size());
  for (const Point& p : s.pts) mesh.add_vertex(p);
  for (int e = 0; e < ne; ++e) mesh.new_edge(VH(edges.end[e][0]), VH(edges.end[e][1]));
  for (size_t f = 0; f < s.tris.size(); ++f) {
    const auto fh = mesh.new_face();
    const HH h[3] = {side(f, 0), side(f, 1), side(f, 2)};
    for (int k = 0; k < 3; ++k) {
      mesh.set_face_handle(h[k], fh);
      mesh.set_next_halfedge_handle(h[k], h[(k + 1) % 3]);
      mesh.set_halfedge_handle(VH(s.tris[f][k]), h[k]);
    }
    mesh.set_halfedge_handle(fh, h[2]);
  }
  for (int v = 0; v < nv; ++v) {
    if (boundary_out[v] < 0) continue;
    const HH hb(boundary_out[v]);
    mesh.set_halfedge_handle(VH(v), hb);  // boundary vertices start at their boundary halfedge
    mesh.set_next_halfedge_handle(hb, HH(boundary_out[mesh.to_vertex_handle(hb).idx()]));
  }
  return mesh;
}

// One Loop level.
Soup loop_level(const Soup& in) {
  const int nv = static_cast<int>(in.pts.size());
  const Edges edges = number_edges(nv, in.tris, "loop");
  const int ne = static_cast<int>(edges.end.size());
  Soup out;
  out.pts.resize(static_cast<size_t>(nv) + ne);

  // Even vertices: neighbour sums over all edges and over boundary edges.
  std::vector<Point> sum(nv, Point(0, 0, 0)), boundary_sum(nv, Point(0, 0, 0));
  std::vector<int> valence(nv, 0), n_boundary(nv, 0);
  for (int id = 0; id < ne; ++id) {
    const int a = edges.end[id][0], b = edges.end[id][1];
    sum[a] += in.pts[b];
    sum[b] += in.pts[a];
    ++valence[a];
    ++valence[b];
    if (edges.opp[id][1] < 0) {
      boundary_sum[a] += in.pts[b];
      boundary_sum[b] += in.pts[a];
      ++n_boundary[a];
      ++n_boundary[b];
    }
  }
  for (int v = 0; v < nv; ++v) {
    const Point& p = in.pts[v];
    if (valence[v] == 0) {
      out.pts[v] = p;  // isolated
    } else if (n_boundary[v] == 0) {
      const double n = valence[v];
      const double c = 3.0 / 8.0 + 0.25 * std::cos(2.0 * M_PI / n);
      const double beta = (5.0 / 8.0 - c * c) / n;
      out.pts[v] = p * (1.0 - n * beta) + sum[v] * beta;
    } else if (n_boundary[v] == 2) {
      out.pts[v] = p * 0.75 + boundary_sum[v] * 0.125;
    } else {
      out.pts[v] = p;  // where boundary fans meet: a corner
    }
  }
  // Odd vertices.
  for (int id = 0; id < ne; ++id) {
    const Point& a = in.pts[edges.end[id][0]];
    const Point& b = in.pts[edges.end[id][1]];
    const int c = edges.opp[id][0], d = edges.opp[id][1];
    out.pts[static_cast<size_t>(nv) + id] =
        d < 0 ? (a + b) * 0.5 : (a + b) * 0.375 + (in.pts[c] + in.pts[d]) * 0.125;
  }
  out.tris = split_faces(in.tris, edges, nv);
  return out;
}

}  // namespace

std::int64_t loop_vertex_count(const Mesh& mesh, int levels) {
  std::int64_t v = mesh.n_vertices(), e = mesh.n_edges(), f = mesh.n_faces();
  for (int l = 0; l < levels; ++l) {
    v += e;
    e = 2 * e + 3 * f;
    f *= 4;
    if (v > (std::int64_t{1} << 40)) break;  // far beyond any limit; avoid overflow
  }
  return v;
}

Mesh loop_subdivide(const Mesh& mesh, const LoopParams& params) {
  if (params.levels < 0) throw Error("loop: levels must be >= 0, not " + std::to_string(params.levels));
  const std::int64_t limit = std::min<std::int64_t>(params.max_vertices, 2147483647);
  const std::int64_t n = loop_vertex_count(mesh, params.levels);
  if (n > limit)
    throw Error("loop: " + std::to_string(params.levels) + " levels would give " + std::to_string(n) +
                " vertices, more than the limit of " + std::to_string(limit));
  if (params.levels == 0) return mesh;
  Soup s = soup_of(mesh, "loop");
  for (int l = 0; l < params.levels; ++l) s = loop_level(s);
  const Edges edges = number_edges(static_cast<int>(s.pts.size()), s.tris, "loop");
  return mesh_of_edges(s, edges, "loop");
}

std::vector<int> loop_subdivide_map(const Mesh& mesh, const std::vector<int>& map, int levels) {
  if (levels < 0) throw Error("loop: levels must be >= 0, not " + std::to_string(levels));
  if (map.size() != mesh.n_vertices())
    throw Error("loop: the vertex map has " + std::to_string(map.size()) + " entries for " +
                std::to_string(mesh.n_vertices()) + " vertices");
  std::vector<int> m = map;
  std::vector<Tri> tris = mesh_triangles(mesh, "loop");
  int nv = static_cast<int>(mesh.n_vertices());
  for (int l = 0; l < levels; ++l) {
    for (int x : m)
      if (x < -1 || x >= nv) throw Error("loop: vertex map entry " + std::to_string(x) + " out of range");
    const Edges edges = number_edges(nv, tris, "loop");
    const int ne = static_cast<int>(edges.end.size());
    // Edge by its endpoints: bucketed by the smaller one (counting sort).
    std::vector<int> start(static_cast<size_t>(nv) + 1, 0);
    for (const auto& e : edges.end) ++start[static_cast<size_t>(std::min(e[0], e[1])) + 1];
    for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<int> fill(start.begin(), start.end() - 1), other(static_cast<size_t>(ne)), id(static_cast<size_t>(ne));
    for (int e = 0; e < ne; ++e) {
      const int lo = std::min(edges.end[e][0], edges.end[e][1]), hi = std::max(edges.end[e][0], edges.end[e][1]);
      other[static_cast<size_t>(fill[lo])] = hi;
      id[static_cast<size_t>(fill[lo]++)] = e;
    }
    auto find_edge = [&](int a, int b) {
      const int lo = std::min(a, b), hi = std::max(a, b);
      for (int k = start[lo]; k < start[lo + 1]; ++k)
        if (other[static_cast<size_t>(k)] == hi) return id[static_cast<size_t>(k)];
      return -1;
    };
    std::vector<int> next(static_cast<size_t>(nv + ne), -1);
    for (int v = 0; v < nv; ++v) next[static_cast<size_t>(v)] = m[static_cast<size_t>(v)];
    for (int e = 0; e < ne; ++e) {
      const int a = m[static_cast<size_t>(edges.end[e][0])], b = m[static_cast<size_t>(edges.end[e][1])];
      const int f = a >= 0 && b >= 0 && a != b ? find_edge(a, b) : -1;
      next[static_cast<size_t>(nv + e)] = f >= 0 ? nv + f : -1;
    }
    tris = split_faces(tris, edges, nv);
    m.swap(next);
    nv += ne;
  }
  return m;
}

std::vector<int> restrict_map_nearest(const Mesh& mesh, const std::vector<int>& map,
                                      const std::vector<int>& kept) {
  if (map.size() != mesh.n_vertices())
    throw Error("the vertex map has " + std::to_string(map.size()) + " entries for " +
                std::to_string(mesh.n_vertices()) + " vertices");
  const int nv = static_cast<int>(mesh.n_vertices());
  std::vector<int> new_id(static_cast<size_t>(nv), -1);
  for (size_t i = 0; i < kept.size(); ++i) {
    if (kept[i] < 0 || kept[i] >= nv) throw Error("kept vertex " + std::to_string(kept[i]) + " out of range");
    new_id[static_cast<size_t>(kept[i])] = static_cast<int>(i);
  }
  // A uniform grid over the kept vertices for the nearest-vertex queries.
  const size_t nk = kept.size();
  Point lo = mesh.point(Mesh::VertexHandle(kept.empty() ? 0 : kept[0])), hi = lo;
  for (int k : kept) {
    lo.minimize(mesh.point(Mesh::VertexHandle(k)));
    hi.maximize(mesh.point(Mesh::VertexHandle(k)));
  }
  const double cell = std::max(1e-300, std::cbrt(std::max(1e-300, (hi[0] - lo[0] + 1e-12) * (hi[1] - lo[1] + 1e-12) *
                                                                      (hi[2] - lo[2] + 1e-12) / std::max<size_t>(1, nk))));
  const int gx = static_cast<int>((hi[0] - lo[0]) / cell) + 1, gy = static_cast<int>((hi[1] - lo[1]) / cell) + 1,
            gz = static_cast<int>((hi[2] - lo[2]) / cell) + 1;
  auto cell_of = [&](const Point& p, int& x, int& y, int& z) {
    x = std::clamp(static_cast<int>((p[0] - lo[0]) / cell), 0, gx - 1);
    y = std::clamp(static_cast<int>((p[1] - lo[1]) / cell), 0, gy - 1);
    z = std::clamp(static_cast<int>((p[2] - lo[2]) / cell), 0, gz - 1);
  };
  const size_t n_cells = static_cast<size_t>(gx) * gy * gz;
  std::vector<int> start(n_cells + 1, 0), items(nk);
  std::vector<size_t> cell_id(nk);
  for (size_t i = 0; i < nk; ++i) {
    int x, y, z;
    cell_of(mesh.point(Mesh::VertexHandle(kept[i])), x, y, z);
    cell_id[i] = (static_cast<size_t>(z) * gy + y) * gx + x;
    ++start[cell_id[i] + 1];
  }
  for (size_t c = 0; c < n_cells; ++c) start[c + 1] += start[c];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < nk; ++i) items[static_cast<size_t>(fill[cell_id[i]]++)] = static_cast<int>(i);
  }
  auto nearest = [&](const Point& p) {
    int x, y, z;
    cell_of(p, x, y, z);
    int best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= std::max({gx, gy, gz}); ++r) {
      // Shell r of cells around (x, y, z); stop once no closer point can lie further out.
      for (int dz = -r; dz <= r; ++dz)
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
            const int cx = x + dx, cy = y + dy, cz = z + dz;
            if (cx < 0 || cy < 0 || cz < 0 || cx >= gx || cy >= gy || cz >= gz) continue;
            const size_t c = (static_cast<size_t>(cz) * gy + cy) * gx + cx;
            for (int k = start[c]; k < start[c + 1]; ++k) {
              const int i = items[static_cast<size_t>(k)];
              const double d2 = (mesh.point(Mesh::VertexHandle(kept[static_cast<size_t>(i)])) - p).sqrnorm();
              if (d2 < best_d2 || (d2 == best_d2 && i < best)) {
                best_d2 = d2;
                best = i;
              }
            }
          }
      if (best >= 0 && best_d2 <= (r * cell) * (r * cell)) break;
    }
    return best;
  };
  std::vector<int> out(nk, -1);
  for (size_t i = 0; i < nk; ++i) {
    const int target = map[static_cast<size_t>(kept[i])];
    if (target < 0) continue;
    if (target >= nv) throw Error("vertex map entry " + std::to_string(target) + " out of range");
    out[i] = new_id[static_cast<size_t>(target)] >= 0 ? new_id[static_cast<size_t>(target)]
                                                      : nearest(mesh.point(Mesh::VertexHandle(target)));
  }
  return out;
}

Decimated decimate(const Mesh& mesh, const DecimateParams& params) {
  if (params.target_vertices < 4)
    throw Error("decimate: target must be >= 4 vertices, not " + std::to_string(params.target_vertices));
  if (mesh.n_faces() == 0) throw Error("decimate: the mesh has no faces");
  Mesh work = mesh;
  int n_isolated = 0;
  for (auto vh : work.vertices())
    if (work.is_isolated(vh)) ++n_isolated;
  const size_t n_used = work.n_vertices() - n_isolated;
  if (static_cast<size_t>(params.target_vertices) < n_used) {
    work.request_face_normals();  // ModNormalFlipping's; computed here, so it prints no notice
    work.update_face_normals();
    using Decimater = OpenMesh::Decimater::DecimaterT<Mesh>;
    Decimater decimater(work);
    OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle no_flips;
    decimater.add(quadric);
    decimater.add(no_flips);
    decimater.module(quadric).unset_max_err();
    if (!decimater.initialize()) throw Error("decimate: internal error: the decimater did not initialise");
    decimater.decimate_to(static_cast<size_t>(params.target_vertices) + n_isolated);
  }
  // Survivors in input order; faces remapped.
  Decimated out;
  std::vector<int> new_id(work.n_vertices(), -1);
  Soup s;
  for (auto vh : work.all_vertices()) {
    if (work.status(vh).deleted() || work.is_isolated(vh)) continue;
    new_id[vh.idx()] = static_cast<int>(out.vertex_map.size());
    out.vertex_map.push_back(vh.idx());
    s.pts.push_back(mesh.point(vh));  // the input's position (collapses move no survivor)
  }
  for (auto fh : work.all_faces()) {
    if (work.status(fh).deleted()) continue;
    Tri t{};
    int k = 0;
    for (auto vh : work.fv_range(fh))
      if (k < 3) t[k++] = new_id[vh.idx()];
    s.tris.push_back(t);
  }
  out.mesh = mesh_of(s, "decimate");
  return out;
}

Mesh transfer_connectivity(const Mesh& like, const std::vector<int>& map, const Mesh& pose) {
  if (map.size() != like.n_vertices())
    throw Error("transfer: the map has " + std::to_string(map.size()) + " entries but the mesh has " +
                std::to_string(like.n_vertices()) + " vertices");
  const int nv = static_cast<int>(pose.n_vertices());
  for (size_t i = 0; i < map.size(); ++i)
    if (map[i] < 0 || map[i] >= nv)
      throw Error("transfer: map entry " + std::to_string(i) + " is " + std::to_string(map[i]) +
                  ", outside [0, " + std::to_string(nv) + ") of the pose");
  Mesh out = like;
  for (auto vh : out.all_vertices()) out.set_point(vh, pose.point(Mesh::VertexHandle(map[vh.idx()])));
  return out;
}

std::string mesh_counts(const Mesh& m) {
  return std::to_string(m.n_vertices()) + " vertices, " + std::to_string(m.n_faces()) +
         " faces, Euler characteristic " + std::to_string(euler_characteristic(m));
}

RemeshResult run_remesh_loop(const Mesh& mesh, const LoopParams& params, const std::vector<int>& sym) {
  RemeshResult out;
  if (!sym.empty()) out.sym = loop_subdivide_map(mesh, sym, params.levels);
  out.mesh = loop_subdivide(mesh, params);
  return out;
}

RemeshResult run_remesh_decimate(const Mesh& mesh, const DecimateParams& params, const std::vector<int>& sym) {
  Decimated d = decimate(mesh, params);
  RemeshResult out;
  if (!sym.empty()) out.sym = restrict_map_nearest(mesh, sym, d.vertex_map);
  out.mesh = std::move(d.mesh);
  out.vertex_map = std::move(d.vertex_map);
  return out;
}

Mesh run_remesh_transfer(const Mesh& like, const std::vector<int>& map, const Mesh& pose,
                         const std::string& map_path, const std::string& like_path) {
  for (size_t i = 0; i < map.size(); ++i)
    if (map[i] < 0)
      throw Error("'" + map_path + "' entry " + std::to_string(i) + " is -1: vertex " + std::to_string(i) +
                  " of '" + like_path + "' has no original to take the position from");
  return transfer_connectivity(like, map, pose);
}

}  // namespace pfc
