#include "proxy.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "error.h"

namespace pfc {
namespace {

int find_root(std::vector<int>& parent, int v) {
  int r = v;
  while (parent[r] != r) r = parent[r];
  while (parent[v] != r) {
    const int next = parent[v];
    parent[v] = r;
    v = next;
  }
  return r;
}

// Whether collapsing h (its from-vertex into its to-vertex) keeps every
// surviving face around the from-vertex within 60 degrees of its normal and
// non-degenerate, and every new edge at most max_edge long.
bool collapse_keeps_shape(const Mesh& m, Mesh::HalfedgeHandle h, double max_edge) {
  const auto from = m.from_vertex_handle(h);
  const auto to = m.to_vertex_handle(h);
  const OpenMesh::Vec3d pt = m.point(to);
  for (auto w : m.vv_range(from)) {
    if (w != to && (m.point(w) - pt).sqrnorm() > max_edge * max_edge) return false;
  }
  for (auto f : m.vf_range(from)) {
    OpenMesh::Vec3d p[3], q[3];
    int k = 0;
    bool has_to = false;
    for (auto v : m.fv_range(f)) {
      p[k] = m.point(v);
      q[k] = v == from ? pt : p[k];
      has_to = has_to || v == to;
      ++k;
    }
    if (has_to) continue;  // removed by the collapse
    const OpenMesh::Vec3d n0 = OpenMesh::cross(p[1] - p[0], p[2] - p[0]);
    const OpenMesh::Vec3d n1 = OpenMesh::cross(q[1] - q[0], q[2] - q[0]);
    const double l0 = n0.norm(), l1 = n1.norm();
    if (!(l1 > 1e-12 * l0)) return false;
    if (OpenMesh::dot(n0, n1) < 0.5 * l0 * l1) return false;
    // Shape: 2 sqrt(3) |n| / (sum of squared sides) is 1 for an equilateral
    // triangle and 0 for a degenerate one; no collapse makes a face worse
    // than 0.2 unless it was already.
    auto quality = [](const OpenMesh::Vec3d* t, double twice_area) {
      const double s = (t[1] - t[0]).sqrnorm() + (t[2] - t[1]).sqrnorm() + (t[0] - t[2]).sqrnorm();
      return s > 0 ? 2 * std::sqrt(3.0) * twice_area / s : 0.0;
    };
    const double q1 = quality(q, l1);
    if (q1 < 0.2 && q1 < quality(p, l0)) return false;
  }
  return true;
}

// Whether the boundary through boundary vertex v turns by less than about 10
// degrees there (so removing v moves the boundary little).
bool straight_boundary(const Mesh& m, Mesh::VertexHandle v) {
  const auto out = m.halfedge_handle(v);  // a boundary vertex's is a boundary halfedge
  if (!m.is_boundary(out)) return false;
  const auto in = m.prev_halfedge_handle(out);
  const OpenMesh::Vec3d a = m.point(v) - m.point(m.from_vertex_handle(in));
  const OpenMesh::Vec3d b = m.point(m.to_vertex_handle(out)) - m.point(v);
  const double la = a.norm(), lb = b.norm();
  return la > 0 && lb > 0 && OpenMesh::dot(a, b) > 0.985 * la * lb;
}

}  // namespace

GeodesicProxy make_geodesic_proxy(const Mesh& mesh, int target_vertices) {
  if (target_vertices < 4)
    throw Error("geodesic proxy: target of " + std::to_string(target_vertices) + " vertices (need >= 4)");
  const int n = static_cast<int>(mesh.n_vertices());
  GeodesicProxy out;
  Mesh w = mesh;
  std::vector<int> parent(n);
  for (int v = 0; v < n; ++v) parent[v] = v;

  double area = 0, edge_sum = 0;
  for (auto f : w.faces()) {
    auto it = w.cfv_begin(f);
    const auto a = w.point(*it), b = w.point(*++it), c = w.point(*++it);
    area += 0.5 * ((b - a) % (c - a)).norm();
  }
  for (auto e : w.edges()) edge_sum += w.calc_edge_length(e);
  // A regular triangulation with V vertices over area A has edges of
  // sqrt(2 A / (sqrt(3) V)).
  out.target_edge = std::sqrt(2 * area / (std::sqrt(3.0) * target_vertices));
  const double max_edge = 2 * out.target_edge;

  int alive = n;
  if (n > target_vertices && w.n_edges() > 0) {
    std::vector<int> stamp(n, -1);
    // The edges still there, rescanned each pass (collapses delete edges).
    std::vector<int> live(w.n_edges());
    for (size_t e = 0; e < live.size(); ++e) live[e] = static_cast<int>(e);
    double bound = std::min(out.target_edge, edge_sum / static_cast<double>(w.n_edges()));
    for (int pass = 0; alive > target_vertices; ++pass) {
      int collapsed = 0;
      for (const int e : live) {
        if (alive <= target_vertices) break;
        const Mesh::EdgeHandle eh(e);
        if (w.status(eh).deleted()) continue;
        auto h = w.halfedge_handle(eh, 0);
        auto from = w.from_vertex_handle(h), to = w.to_vertex_handle(h);
        if (stamp[from.idx()] == pass || stamp[to.idx()] == pass) continue;
        if ((w.point(from) - w.point(to)).sqrnorm() >= bound * bound) continue;
        const bool bf = w.is_boundary(from), bt = w.is_boundary(to);
        if (bf && bt && !w.is_boundary(eh)) continue;  // would pinch the surface
        if (bf && bt && !straight_boundary(w, from) && !straight_boundary(w, to)) continue;  // corners stay
        if ((bf && !bt) || (bf && bt && !straight_boundary(w, from))) {
          // Keep the boundary where it is: remove the interior end, or the
          // boundary vertex where the boundary is straight.
          h = w.opposite_halfedge_handle(h);
          std::swap(from, to);
        }
        if (!collapse_keeps_shape(w, h, max_edge)) {
          // The other way round, unless that would move the boundary.
          if (bf != bt || (bf && !straight_boundary(w, to))) continue;
          h = w.opposite_halfedge_handle(h);
          std::swap(from, to);
          if (!collapse_keeps_shape(w, h, max_edge)) continue;
        }
        if (!w.is_collapse_ok(h)) continue;
        w.collapse(h);
        parent[from.idx()] = to.idx();
        stamp[to.idx()] = pass;
        for (auto v : w.vv_range(to)) stamp[v.idx()] = pass;
        --alive;
        ++collapsed;
      }
      live.erase(std::remove_if(live.begin(), live.end(),
                                [&](int e) { return w.status(Mesh::EdgeHandle(e)).deleted(); }),
                 live.end());
      // Up to the target edge length pass by pass; beyond it (towards the
      // longest edge allowed) only while passes at a bound stop paying.
      if (bound < out.target_edge) {
        bound = std::min(out.target_edge, bound * 1.25);
      } else if (collapsed < alive / 200) {
        if (bound >= max_edge && collapsed < alive / 2000) break;  // (almost) no legal collapse left
        bound = std::min(max_edge, bound * 1.25);
      }
    }
  }

  // The proxy: surviving vertices in input order, surviving faces in theirs.
  std::vector<int> new_id(n, -1);
  for (int v = 0; v < n; ++v) {
    if (w.status(Mesh::VertexHandle(v)).deleted()) continue;
    new_id[v] = static_cast<int>(out.kept.size());
    out.kept.push_back(v);
    out.mesh.add_vertex(w.point(Mesh::VertexHandle(v)));
  }
  std::vector<Mesh::VertexHandle> fv;
  for (int f = 0; f < static_cast<int>(w.n_faces()); ++f) {
    const Mesh::FaceHandle fh(f);
    if (w.status(fh).deleted()) continue;
    fv.clear();
    for (auto v : w.fv_range(fh)) fv.push_back(Mesh::VertexHandle(new_id[v.idx()]));
    out.mesh.add_face(fv);
  }
  // Each input vertex is represented by the proxy vertex nearest to it among
  // the one it was (transitively) collapsed into and that one's neighbours
  // on the proxy (closer than the first alone, and nearly always the nearest
  // proxy vertex of all; ties to the lower id).
  out.represent.resize(n);
  for (int v = 0; v < n; ++v) {
    const auto pv = mesh.point(Mesh::VertexHandle(v));
    const Mesh::VertexHandle root(new_id[find_root(parent, v)]);
    int best = root.idx();
    double best_d = (out.mesh.point(root) - pv).sqrnorm();
    for (auto u : out.mesh.vv_range(root)) {
      const double d = (out.mesh.point(u) - pv).sqrnorm();
      if (d < best_d || (d == best_d && u.idx() < best)) {
        best = u.idx();
        best_d = d;
      }
    }
    out.represent[v] = best;
  }
  return out;
}

}  // namespace pfc
