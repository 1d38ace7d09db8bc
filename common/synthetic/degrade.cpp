// GCC 12 warns falsely inside OpenMesh's add_vertex (the point property is
// default-constructed, then set); the warning's location is in libstdc++'s
// allocator, so it can only be silenced before the headers are read.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "synthetic/degrade.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "core/error.h"
#include "geometry/normals.h"
#include "synthetic/shape.h"

namespace pfc {

namespace {

using Tri = Triangle;  // 0-based vertex ids, counter-clockwise seen from outside
using Point = Mesh::Point;

// Seeded random numbers whose sequence is fixed by the seed alone (the
// standard distributions are implementation-defined, mt19937_64 is not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  // Uniform integer in [0, n), n >= 1.
  int index(int n) { return std::min(n - 1, static_cast<int>(uniform() * n)); }
  // Standard normal (Box-Muller, both values used in turn).
  double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

Degraded identity_result(Mesh mesh) {
  Degraded out;
  out.vertex_map.resize(mesh.n_vertices());
  for (size_t i = 0; i < out.vertex_map.size(); ++i) out.vertex_map[i] = static_cast<int>(i);
  out.mesh = std::move(mesh);
  return out;
}

// Number of boundary edges (edges of one kept face) at each vertex; #V values.
std::vector<int> boundary_edge_count(int nv, const std::vector<Tri>& tris, const std::vector<char>& keep) {
  std::unordered_map<std::uint64_t, int> count;
  count.reserve(tris.size() * 2);
  for (size_t f = 0; f < tris.size(); ++f)
    if (keep[f])
      for (int k = 0; k < 3; ++k) ++count[edge_key(tris[f][k], tris[f][(k + 1) % 3])];
  std::vector<int> n(nv, 0);
  for (const auto& kv : count)
    if (kv.second == 1) {
      ++n[static_cast<int>(kv.first >> 32)];
      ++n[static_cast<int>(kv.first & 0xffffffffu)];
    }
  return n;
}

// Keeps the faces with keep[f] set, then removes the faces around every vertex
// whose remaining faces form more than one fan (more than two boundary edges:
// a "bow tie" the reader would refuse), until none is left; drops vertices no
// face uses and renumbers the rest in their original order.
Degraded compact(const std::vector<Point>& pts, const std::vector<Tri>& tris, std::vector<char> keep) {
  const int nv = static_cast<int>(pts.size());
  for (;;) {
    const std::vector<int> nb = boundary_edge_count(nv, tris, keep);
    bool changed = false;
    for (size_t f = 0; f < tris.size(); ++f)
      if (keep[f] && (nb[tris[f][0]] > 2 || nb[tris[f][1]] > 2 || nb[tris[f][2]] > 2)) {
        keep[f] = 0;
        changed = true;
      }
    if (!changed) break;
  }
  std::vector<int> new_id(nv, -1);
  for (size_t f = 0; f < tris.size(); ++f)
    if (keep[f])
      for (int v : tris[f]) new_id[v] = 0;
  Degraded out;
  std::vector<Point> new_pts;
  for (int v = 0; v < nv; ++v)
    if (new_id[v] == 0) {
      new_id[v] = static_cast<int>(out.vertex_map.size());
      out.vertex_map.push_back(v);
      new_pts.push_back(pts[v]);
    }
  std::vector<Tri> new_tris;
  for (size_t f = 0; f < tris.size(); ++f)
    if (keep[f]) new_tris.push_back({new_id[tris[f][0]], new_id[tris[f][1]], new_id[tris[f][2]]});
  if (new_tris.empty()) throw Error("degrade: the degradation removed every face");
  out.mesh = mesh_from_triangles(new_pts, new_tris, "degrade");
  return out;
}

// Axis-aligned bounding box of the vertices that faces use (all if none).
void bounding_box(const Mesh& mesh, Point& lo, Point& hi) {
  const double inf = std::numeric_limits<double>::infinity();
  lo = Point(inf, inf, inf);
  hi = Point(-inf, -inf, -inf);
  bool any = false;
  for (int pass = 0; pass < 2 && !any; ++pass)
    for (auto vh : mesh.vertices()) {
      if (pass == 0 && mesh.is_isolated(vh)) continue;
      any = true;
      lo.minimize(mesh.point(vh));
      hi.maximize(mesh.point(vh));
    }
  if (!any) throw Error("degrade: the mesh has no vertices");
}

double bbox_diagonal(const Mesh& mesh) {
  Point lo, hi;
  bounding_box(mesh, lo, hi);
  return (hi - lo).norm();
}

void check_level(const DegradeParams& params) {
  if (params.level < 1 || params.level > 3)
    throw Error("degrade: level must be 1, 2 or 3 (got " + std::to_string(params.level) + ")");
}

// Vertex ids spread by Euclidean farthest-point sampling over the vertices with
// eligible[v], from a seeded random start; ties go to the lowest id.
std::vector<int> farthest_points(const std::vector<Point>& pts, const std::vector<char>& eligible, int count,
                                 Rng& rng) {
  std::vector<int> pool;
  for (int v = 0; v < static_cast<int>(pts.size()); ++v)
    if (eligible[v]) pool.push_back(v);
  std::vector<int> chosen;
  if (pool.empty() || count < 1) return chosen;
  count = std::min<int>(count, static_cast<int>(pool.size()));
  std::vector<double> dist(pool.size(), std::numeric_limits<double>::infinity());
  int next = rng.index(static_cast<int>(pool.size()));
  while (static_cast<int>(chosen.size()) < count) {
    chosen.push_back(pool[next]);
    const Point c = pts[pool[next]];
    int best = -1;
    double best_d = -1;
    for (size_t i = 0; i < pool.size(); ++i) {
      dist[i] = std::min(dist[i], (pts[pool[i]] - c).sqrnorm());
      if (dist[i] > best_d) {
        best_d = dist[i];
        best = static_cast<int>(i);
      }
    }
    if (best_d <= 0) break;  // every vertex is a sample already
    next = best;
  }
  return chosen;
}

}  // namespace

DegradeType parse_degrade_type(const std::string& name) {
  for (DegradeType t : {DegradeType::Noise, DegradeType::Outliers, DegradeType::Holes, DegradeType::Partial,
                        DegradeType::Topology})
    if (to_string(t) == name) return t;
  throw Error("unknown degradation '" + name + "' (noise, outliers, holes, partial, topology)");
}

std::string to_string(DegradeType type) {
  switch (type) {
    case DegradeType::Noise: return "noise";
    case DegradeType::Outliers: return "outliers";
    case DegradeType::Holes: return "holes";
    case DegradeType::Partial: return "partial";
    case DegradeType::Topology: return "topology";
  }
  return "?";
}

std::vector<std::string> degrade_type_names() { return {"noise", "outliers", "holes", "partial", "topology"}; }

Degraded degrade(const Mesh& mesh, const DegradeParams& params, const Mesh* reference) {
  switch (params.type) {
    case DegradeType::Noise: return add_noise(mesh, params);
    case DegradeType::Outliers: return add_outliers(mesh, params);
    case DegradeType::Holes: return make_holes(mesh, params);
    case DegradeType::Partial: return cut_partial(mesh, params, reference);
    case DegradeType::Topology: return add_handles(mesh, params);
  }
  throw Error("degrade: unknown type");
}

Degraded add_noise(const Mesh& mesh, const DegradeParams& params) {
  check_level(params);
  if (!(params.noise_sigma >= 0)) throw Error("degrade: noise sigma must be >= 0");
  const double sigma = params.level * params.noise_sigma * mean_edge_length(mesh);  // mesh units
  Rng rng(params.seed);
  Mesh out = mesh;
  for (auto vh : out.vertices()) {
    Point p = out.point(vh);
    for (int k = 0; k < 3; ++k) p[k] += sigma * rng.gaussian();
    out.set_point(vh, p);
  }
  return identity_result(std::move(out));
}

Degraded add_outliers(const Mesh& mesh, const DegradeParams& params) {
  check_level(params);
  if (!(params.outlier_probability >= 0 && params.outlier_probability <= 1))
    throw Error("degrade: outlier probability must be in [0, 1]");
  const double offset = params.level * params.outlier_offset * bbox_diagonal(mesh);  // mesh units
  // Area-weighted outer normals: sums of the faces' cross products (2 area x unit normal).
  const std::vector<Point> normal = face_normal_sums(mesh);
  Rng rng(params.seed);
  Mesh out = mesh;
  for (auto vh : out.vertices()) {
    const double u = rng.uniform();  // one draw per vertex, so the choice does not depend on the offset
    if (u >= params.outlier_probability) continue;
    const double len = normal[vh.idx()].norm();
    if (len <= 0) continue;
    out.set_point(vh, out.point(vh) + normal[vh.idx()] * (offset / len));
  }
  return identity_result(std::move(out));
}

Degraded make_holes(const Mesh& mesh, const DegradeParams& params) {
  check_level(params);
  if (params.hole_count < 1) throw Error("degrade: hole count must be >= 1");
  const std::vector<Point> pts = mesh_points(mesh);
  const std::vector<Tri> tris = mesh_triangles(mesh, "degrade");
  const int nv = static_cast<int>(pts.size());
  std::vector<char> used(nv, 0);
  for (const Tri& t : tris)
    for (int v : t) used[v] = 1;
  Rng rng(params.seed);
  const std::vector<int> centres = farthest_points(pts, used, params.hole_count, rng);
  std::vector<char> centre(nv, 0);
  for (int c : centres) centre[c] = 1;
  std::vector<char> keep(tris.size(), 1);
  for (size_t f = 0; f < tris.size(); ++f)
    if (centre[tris[f][0]] || centre[tris[f][1]] || centre[tris[f][2]]) keep[f] = 0;
  for (int grow = 1; grow < params.level; ++grow) {
    const std::vector<int> nb = boundary_edge_count(nv, tris, keep);
    std::vector<char> next = keep;
    for (size_t f = 0; f < tris.size(); ++f)
      if (keep[f] && (nb[tris[f][0]] > 0 || nb[tris[f][1]] > 0 || nb[tris[f][2]] > 0)) next[f] = 0;
    keep.swap(next);
  }
  return compact(pts, tris, keep);
}

Degraded cut_partial(const Mesh& mesh, const DegradeParams& params, const Mesh* reference) {
  check_level(params);
  if (params.partial_axis < 0 || params.partial_axis > 2) throw Error("degrade: axis must be 0, 1 or 2");
  if (static_cast<int>(params.partial_fraction.size()) < params.level)
    throw Error("degrade: no partial fraction for level " + std::to_string(params.level));
  const double fraction = params.partial_fraction[params.level - 1];
  if (!(fraction >= 0 && fraction < 1)) throw Error("degrade: partial fraction must be in [0, 1)");
  const Mesh& ref = reference ? *reference : mesh;
  if (ref.n_vertices() != mesh.n_vertices())
    throw Error("degrade: the reference mesh has " + std::to_string(ref.n_vertices()) + " vertices, the input " +
                std::to_string(mesh.n_vertices()) + " (they must share vertex ids)");
  Point lo, hi;
  bounding_box(ref, lo, hi);
  const int axis = params.partial_axis;
  const double extent = hi[axis] - lo[axis];  // mesh units
  // Cut plane: coordinate = c; the removed slab has width fraction * extent.
  const double c = params.partial_remove_high ? hi[axis] - fraction * extent : lo[axis] + fraction * extent;
  std::vector<char> removed(mesh.n_vertices(), 0);
  for (auto vh : ref.vertices()) {
    const double x = ref.point(vh)[axis];
    removed[vh.idx()] = params.partial_remove_high ? x > c : x < c;
  }
  const std::vector<Tri> tris = mesh_triangles(mesh, "degrade");
  std::vector<char> keep(tris.size(), 1);
  for (size_t f = 0; f < tris.size(); ++f)
    if (removed[tris[f][0]] || removed[tris[f][1]] || removed[tris[f][2]]) keep[f] = 0;
  return compact(mesh_points(mesh), tris, keep);
}

namespace {

// A site for one handle: two vertices and their Euclidean distance.
struct HandleSite {
  double distance = 0;  // mesh units
  int u = -1, w = -1;   // 0-based vertex ids
};

// Edge graph with Euclidean edge lengths, and truncated Dijkstra on it.
class EdgeGraph {
 public:
  EdgeGraph(const std::vector<Point>& pts, const std::vector<Tri>& tris) : adj_(pts.size()) {
    for (const Tri& t : tris)
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        if (has_edge(a, b)) continue;  // each undirected edge once
        const double len = (pts[a] - pts[b]).norm();
        adj_[a].push_back({b, len});
        adj_[b].push_back({a, len});
      }
    stamp_.assign(pts.size(), 0);
    dist_.assign(pts.size(), 0);
  }

  bool has_edge(int a, int b) const {
    for (const auto& e : adj_[a])
      if (e.first == b) return true;
    return false;
  }
  const std::vector<std::pair<int, double>>& neighbours(int v) const { return adj_[v]; }

  // Marks every vertex within graph distance `radius` of `source` as reached.
  void reach(int source, double radius) {
    ++current_;
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    stamp_[source] = current_;
    dist_[source] = 0;
    heap.push({0.0, source});
    while (!heap.empty()) {
      const auto [d, v] = heap.top();
      heap.pop();
      if (d > dist_[v]) continue;
      for (const auto& [w, len] : adj_[v]) {
        const double nd = d + len;
        if (nd > radius) continue;
        if (stamp_[w] != current_ || nd < dist_[w]) {
          stamp_[w] = current_;
          dist_[w] = nd;
          heap.push({nd, w});
        }
      }
    }
  }
  bool reached(int v) const { return stamp_[v] == current_; }

 private:
  std::vector<std::vector<std::pair<int, double>>> adj_;
  std::vector<int> stamp_;
  std::vector<double> dist_;
  int current_ = 0;
};


// Eligible handle ends: vertices with faces, off the boundary, whose
// neighbours are off the boundary too (so any triangle at them is interior). #V flags.
std::vector<char> eligible_ends(int nv, const std::vector<Tri>& tris, const EdgeGraph& graph) {
  std::vector<char> used(nv, 0), boundary(nv, 0), eligible(nv, 0);
  for (const Tri& t : tris)
    for (int v : t) used[v] = 1;
  {
    const std::vector<int> nb = boundary_edge_count(nv, tris, std::vector<char>(tris.size(), 1));
    for (int v = 0; v < nv; ++v) boundary[v] = nb[v] > 0;
  }
  for (int v = 0; v < nv; ++v) {
    if (!used[v] || boundary[v]) continue;
    bool ok = true;
    for (const auto& e : graph.neighbours(v)) ok = ok && !boundary[e.first];
    eligible[v] = ok;
  }
  return eligible;
}

// Candidate sites: from each of `n_candidates` farthest-point samples of the
// eligible vertices, the nearest (Euclidean) eligible vertex that graph
// distance `min_graph` (mesh units) does not reach, and back once; nearest first.
std::vector<HandleSite> handle_sites(const std::vector<Point>& pts, const std::vector<char>& eligible,
                                     EdgeGraph& graph, double min_graph, int n_candidates, Rng& rng) {
  const int nv = static_cast<int>(pts.size());
  // The eligible vertex nearest (Euclidean) to `from` that graph distance
  // min_graph does not reach from it; -1 if every eligible vertex is reached.
  auto nearest_far = [&](int from) {
    graph.reach(from, min_graph);
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int v = 0; v < nv; ++v) {
      if (!eligible[v] || graph.reached(v)) continue;
      const double d = (pts[v] - pts[from]).sqrnorm();
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
    return best;
  };
  const std::vector<int> candidates = farthest_points(pts, eligible, n_candidates, rng);
  std::vector<HandleSite> sites;
  for (int u : candidates) {
    const int w = nearest_far(u);
    if (w < 0) continue;
    const int u2 = nearest_far(w);  // one refinement step from the other end
    HandleSite s;
    s.u = u2 >= 0 ? u2 : u;
    s.w = w;
    if (s.u > s.w) std::swap(s.u, s.w);
    s.distance = (pts[s.u] - pts[s.w]).norm();
    sites.push_back(s);
  }
  std::sort(sites.begin(), sites.end(), [](const HandleSite& a, const HandleSite& b) {
    if (a.distance != b.distance) return a.distance < b.distance;
    if (a.u != b.u) return a.u < b.u;
    return a.w < b.w;
  });
  return sites;
}

// Up to `n_handles` pairs of faces to remove, one at each end of a site, in
// site order: ends at least `separation` (mesh units) from earlier ends, the
// two faces facing each other, sharing no vertex or edge, and not touching
// the faces already chosen or their neighbours.
std::vector<std::array<int, 2>> choose_handle_faces(const std::vector<Point>& pts, const std::vector<Tri>& tris,
                                                    const EdgeGraph& graph, const std::vector<HandleSite>& sites,
                                                    int n_handles, double separation) {
  const int nv = static_cast<int>(pts.size());
  // Faces around each vertex.
  std::vector<std::vector<int>> vertex_faces(nv);
  for (size_t f = 0; f < tris.size(); ++f)
    for (int v : tris[f]) vertex_faces[v].push_back(static_cast<int>(f));
  // The face at `v` whose centroid is nearest to `target`.
  auto face_towards = [&](int v, const Point& target) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int f : vertex_faces[v]) {
      const Point c = (pts[tris[f][0]] + pts[tris[f][1]] + pts[tris[f][2]]) / 3.0;
      const double d = (c - target).sqrnorm();
      if (d < best_d) {
        best_d = d;
        best = f;
      }
    }
    return best;
  };

  std::vector<std::array<int, 2>> chosen_faces;  // per handle: the removed face at each end
  std::vector<int> ends;                          // vertex ids of accepted ends
  std::vector<char> blocked(nv, 0);               // vertices of removed faces and their neighbours
  for (const HandleSite& s : sites) {
    if (static_cast<int>(chosen_faces.size()) == n_handles) break;
    bool far_enough = true;
    for (int e : ends)
      far_enough = far_enough && (pts[e] - pts[s.u]).norm() >= separation && (pts[e] - pts[s.w]).norm() >= separation;
    if (!far_enough) continue;
    const int f1 = face_towards(s.u, pts[s.w]);
    const int f2 = face_towards(s.w, pts[s.u]);
    if (f1 < 0 || f2 < 0) continue;
    bool free = true;
    for (int v : tris[f1]) free = free && !blocked[v];
    for (int v : tris[f2]) free = free && !blocked[v];
    for (int a : tris[f1])
      for (int b : tris[f2]) free = free && a != b && !graph.has_edge(a, b);
    if (!free) continue;
    for (int f : {f1, f2})
      for (int v : tris[f]) {
        blocked[v] = 1;
        for (const auto& e : graph.neighbours(v)) blocked[e.first] = 1;
      }
    chosen_faces.push_back({f1, f2});
    ends.push_back(s.u);
    ends.push_back(s.w);
  }
  return chosen_faces;
}

// Bridges the triangular holes left by faces a and b with a straight tube:
// appends its inner rings' vertices to `out_pts` and its faces to `out_tris`.
void add_tube(const std::vector<Point>& pts, const Tri& a, const Tri& b, std::vector<Point>& out_pts,
              std::vector<Tri>& out_tris) {
  // a_i pairs with b_{(s - i) mod 3}: the reversed cyclic order keeps the
  // orientation consistent across the tube; s minimises the twist.
  int best_s = 0;
  double best_len = std::numeric_limits<double>::infinity();
  for (int s = 0; s < 3; ++s) {
    double len = 0;
    for (int i = 0; i < 3; ++i) len += (pts[a[i]] - pts[b[((s - i) % 3 + 3) % 3]]).norm();
    if (len < best_len) {
      best_len = len;
      best_s = s;
    }
  }
  Tri bm;  // b reordered to pair with a
  for (int i = 0; i < 3; ++i) bm[i] = b[((best_s - i) % 3 + 3) % 3];
  double edge = 0;  // mean edge length of the two end triangles, mesh units
  for (int i = 0; i < 3; ++i)
    edge += (pts[a[i]] - pts[a[(i + 1) % 3]]).norm() + (pts[b[i]] - pts[b[(i + 1) % 3]]).norm();
  edge /= 6;
  const double length = best_len / 3;  // mean distance of paired vertices
  const int segments = std::max(1, std::min(64, static_cast<int>(std::lround(length / std::max(edge, 1e-300)))));
  Tri ring = a;
  for (int k = 1; k <= segments; ++k) {
    Tri next;
    if (k == segments) {
      next = bm;
    } else {
      const double t = static_cast<double>(k) / segments;
      for (int i = 0; i < 3; ++i) {
        next[i] = static_cast<int>(out_pts.size());
        out_pts.push_back(pts[a[i]] * (1 - t) + pts[bm[i]] * t);
      }
    }
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      out_tris.push_back({ring[i], ring[j], next[j]});
      out_tris.push_back({ring[i], next[j], next[i]});
    }
    ring = next;
  }
}

}  // namespace

Degraded add_handles(const Mesh& mesh, const DegradeParams& params) {
  check_level(params);
  if (params.handles_per_level < 1) throw Error("degrade: handles per level must be >= 1");
  if (params.handle_candidates < 1) throw Error("degrade: handle candidates must be >= 1");
  const int n_handles = params.level * params.handles_per_level;
  const std::vector<Point> pts = mesh_points(mesh);
  std::vector<Tri> tris = mesh_triangles(mesh, "degrade");
  const int nv = static_cast<int>(pts.size());
  const double diag = bbox_diagonal(mesh);
  const double min_graph = params.handle_min_graph_distance * diag;  // mesh units
  const double separation = params.handle_separation * diag;         // mesh units

  EdgeGraph graph(pts, tris);
  const std::vector<char> eligible = eligible_ends(nv, tris, graph);
  Rng rng(params.seed);
  const std::vector<HandleSite> sites = handle_sites(pts, eligible, graph, min_graph, params.handle_candidates, rng);
  const std::vector<std::array<int, 2>> chosen_faces =
      choose_handle_faces(pts, tris, graph, sites, n_handles, separation);
  if (static_cast<int>(chosen_faces.size()) < n_handles)
    throw Error("degrade: found room for only " + std::to_string(chosen_faces.size()) + " of " +
                std::to_string(n_handles) + " handles (lower the minimum graph distance or the separation)");

  // Remove the end faces; bridge each pair of triangular holes with a tube.
  std::vector<Point> out_pts = pts;
  std::vector<char> keep(tris.size(), 1);
  for (const auto& cf : chosen_faces) keep[cf[0]] = keep[cf[1]] = 0;
  std::vector<Tri> out_tris;
  out_tris.reserve(tris.size() + 64 * n_handles);
  for (size_t f = 0; f < tris.size(); ++f)
    if (keep[f]) out_tris.push_back(tris[f]);
  for (const auto& cf : chosen_faces) add_tube(pts, tris[cf[0]], tris[cf[1]], out_pts, out_tris);
  Degraded out;
  out.mesh = mesh_from_triangles(out_pts, out_tris, "degrade");
  out.vertex_map.assign(out_pts.size(), -1);
  for (int v = 0; v < nv; ++v) out.vertex_map[v] = v;
  return out;
}

int euler_characteristic(const Mesh& mesh) {
  return static_cast<int>(mesh.n_vertices()) - static_cast<int>(mesh.n_edges()) + static_cast<int>(mesh.n_faces());
}

std::string degrade_summary(const Mesh& before, const Mesh& after) {
  return std::to_string(before.n_vertices()) + " -> " + std::to_string(after.n_vertices()) + " vertices, " +
         std::to_string(before.n_faces()) + " -> " + std::to_string(after.n_faces()) +
         " faces, Euler characteristic " + std::to_string(euler_characteristic(before)) + " -> " +
         std::to_string(euler_characteristic(after));
}

Degraded run_degrade(const Mesh& mesh, const DegradeParams& params, const Mesh* reference) {
  return degrade(mesh, params, reference);
}

}  // namespace pfc
