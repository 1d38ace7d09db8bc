#include "geometry/proxy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>

#include "core/error.h"

namespace pfc {
namespace {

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
        // (almost) no legal collapse left; at least one per pass (below 2,000 alive vertices
        // alive / 2000 is 0, and vertices that cannot go, stray ones, islands, looped for ever)
        if (bound >= max_edge && collapsed < std::max(1, alive / 2000)) break;
        bound = std::min(max_edge, bound * 1.25);
      }
    }
  }

  // The proxy: surviving vertices in input order, surviving faces in theirs.
  std::vector<int> new_id(n, -1);
  std::vector<int> kept;
  for (int v = 0; v < n; ++v)
    if (!w.status(Mesh::VertexHandle(v)).deleted()) {
      new_id[v] = static_cast<int>(kept.size());
      kept.push_back(v);
    }
  std::vector<std::array<int, 3>> faces;
  for (int f = 0; f < static_cast<int>(w.n_faces()); ++f) {
    const Mesh::FaceHandle fh(f);
    if (w.status(fh).deleted()) continue;
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : w.fv_range(fh)) t[k++] = new_id[v.idx()];
    faces.push_back(t);
  }
  const double target_edge = out.target_edge;
  out = proxy_from_parts(mesh, std::move(kept), faces);
  out.target_edge = target_edge;
  return out;
}

GeodesicProxy proxy_from_parts(const Mesh& mesh, std::vector<int> kept,
                               const std::vector<std::array<int, 3>>& faces) {
  const int n = static_cast<int>(mesh.n_vertices());
  const int m = static_cast<int>(kept.size());
  for (int i = 0; i < m; ++i)
    if (kept[i] < 0 || kept[i] >= n || (i > 0 && kept[i] <= kept[i - 1]))
      throw Error("geodesic proxy: vertex " + std::to_string(i) + " (" + std::to_string(kept[i]) +
                  ") is not an increasing input vertex id in [0, " + std::to_string(n) + ")");
  GeodesicProxy out;
  out.kept = std::move(kept);
  out.mesh.reserve(m, faces.size() * 3 / 2 + 16, faces.size());
  for (int v : out.kept) out.mesh.add_vertex(mesh.point(Mesh::VertexHandle(v)));
  // OpenMesh reports a face it cannot add on std::cerr; the error below says it in one line.
  // std::cerr is global: two proxies built at once (pfc-dense prepares both meshes on two
  // threads) must not swap its buffer in turn, or the later restore leaves it on a dead sink.
  static std::mutex cerr_mutex;
  const std::lock_guard<std::mutex> cerr_lock(cerr_mutex);
  std::ostringstream sink;
  std::streambuf* const cerr_buf = std::cerr.rdbuf(sink.rdbuf());
  struct Restore {
    std::streambuf* buf;
    ~Restore() { std::cerr.rdbuf(buf); }
  } restore{cerr_buf};
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    for (int v : t)
      if (v < 0 || v >= m)
        throw Error("geodesic proxy: face " + std::to_string(f) + " has vertex " + std::to_string(v) +
                    " outside [0, " + std::to_string(m) + ")");
    if (!out.mesh
             .add_face(Mesh::VertexHandle(t[0]), Mesh::VertexHandle(t[1]), Mesh::VertexHandle(t[2]))
             .is_valid())
      throw Error("geodesic proxy: face " + std::to_string(f) + " makes the proxy non-manifold");
  }
  double area = 0;
  for (auto f : out.mesh.faces()) area += out.mesh.calc_face_area(f);
  out.target_edge = m > 0 ? std::sqrt(2 * area / (std::sqrt(3.0) * m)) : 0;

  // Representatives: a breadth-first search over the input's edges from all
  // proxy vertices at once labels every input vertex with a proxy vertex a
  // few edges away; from there a descent over proxy neighbours to the one
  // nearest to it (Euclidean; ties to the lower id) gives the representative. Vertices no
  // proxy vertex reaches (a component the proxy lacks) are refused.
  std::vector<int> label(n, -1), queue;
  queue.reserve(n);
  for (int i = 0; i < m; ++i) {
    label[out.kept[i]] = i;
    queue.push_back(out.kept[i]);
  }
  for (size_t head = 0; head < queue.size(); ++head) {
    const int u = queue[head];
    for (auto w : mesh.vv_range(Mesh::VertexHandle(u)))
      if (label[w.idx()] < 0) {
        label[w.idx()] = label[u];
        queue.push_back(w.idx());
      }
  }
  out.represent.resize(n);
  for (int v = 0; v < n; ++v) {
    if (label[v] < 0)
      throw Error("geodesic proxy: input vertex " + std::to_string(v) + " is connected to no proxy vertex");
    const auto pv = mesh.point(Mesh::VertexHandle(v));
    int best = label[v];
    double best_d = (out.mesh.point(Mesh::VertexHandle(best)) - pv).sqrnorm();
    for (int step = 0; step < 16; ++step) {  // descent over proxy neighbours
      const int from = best;
      for (auto u : out.mesh.vv_range(Mesh::VertexHandle(from))) {
        const double d = (out.mesh.point(u) - pv).sqrnorm();
        if (d < best_d || (d == best_d && u.idx() < best)) {
          best = u.idx();
          best_d = d;
        }
      }
      if (best == from) break;
    }
    out.represent[v] = best;
  }
  return out;
}

}  // namespace pfc
