// Geodesic distances: Dijkstra on edges, and fast marching with the exact
// planar point-source update and the obtuse-angle fix (unfolding to a
// non-obtuse virtual neighbour), both as one Dijkstra-ordered propagation over
// precomputed per-vertex "stencils".
#include "geometry/geodesic.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <utility>

#include "core/error.h"
#include "core/parallel.h"

namespace pfc {

GeodesicMethod parse_geodesic_method(const std::string& name) {
  if (name == "dijkstra") return GeodesicMethod::Dijkstra;
  if (name == "fmm") return GeodesicMethod::FastMarching;
  throw Error("unknown geodesic method '" + name + "' (expected one of: fmm, dijkstra)");
}

std::string to_string(GeodesicMethod method) {
  switch (method) {
    case GeodesicMethod::Dijkstra: return "dijkstra";
    case GeodesicMethod::FastMarching: return "fmm";
  }
  return "?";
}

std::vector<std::string> geodesic_method_names() { return {"fmm", "dijkstra"}; }

namespace {

struct Vec2 {
  double x = 0, y = 0;
};
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

// The point W with |W-X| = lx, |W-Y| = ly on the right of the directed line X->Y.
Vec2 unfold_right(Vec2 X, Vec2 Y, double lx, double ly) {
  const Vec2 d = Y - X;
  const double len = norm(d);
  const Vec2 e{d.x / len, d.y / len};
  const Vec2 n{-e.y, e.x};  // left normal
  const double t = (lx * lx - ly * ly + len * len) / (2 * len);
  const double h = std::sqrt(std::max(0.0, lx * lx - t * t));
  return {X.x + t * e.x - h * n.x, X.y + t * e.y - h * n.y};
}

}  // namespace

// An indexed 4-ary min-heap of vertices with decrease-key. A vertex's
// priority is (32-bit key, then the most recent push first): the order in
// which a lazy queue of (key, vertex) items popping the smallest key, ties
// last in first out, and skipping vertices already final, would hand them
// out (a later push of a vertex never has a larger key than its earlier ones,
// and of two equal keys the later comes out first), without the stale items.
// The push counter is 32 bits: a propagation pushes at most once per update
// entry (about 14 a vertex), far below 2^32 pushes for any mesh we can hold.
class IndexedHeap {
 public:
  void reset(int n) {
    if (static_cast<int>(pos_.size()) < n) pos_.assign(n, -1);
  }
  void clear() {
    for (const auto& it : items_) pos_[it.v] = -1;
    items_.clear();
    seq_ = 0;
  }
  bool empty() const { return items_.empty(); }
  // Sets v's key (never above its key in the heap, if any) as its latest push.
  void push(std::uint32_t key, int v) {
    const std::uint64_t prio = (static_cast<std::uint64_t>(key) << 32) | (0xffffffffu - seq_++);
    int i = pos_[v];
    if (i < 0) {
      i = static_cast<int>(items_.size());
      items_.push_back({prio, v});
    }
    sift_up(i, {prio, v});
  }
  void pop(std::uint32_t& key, int& v) {  // !empty()
    const Item top = items_[0];
    key = static_cast<std::uint32_t>(top.prio >> 32);
    v = top.v;
    pos_[v] = -1;
    const Item last = items_.back();
    items_.pop_back();
    if (!items_.empty()) sift_down(0, last);
  }

 private:
  struct Item {
    std::uint64_t prio;
    int v;
  };
  void sift_up(int i, Item it) {
    while (i > 0) {
      const int p = (i - 1) >> 2;
      if (items_[p].prio <= it.prio) break;
      items_[i] = items_[p];
      pos_[items_[i].v] = i;
      i = p;
    }
    items_[i] = it;
    pos_[it.v] = i;
  }
  void sift_down(int i, Item it) {
    const int size = static_cast<int>(items_.size());
    for (;;) {
      const int c0 = 4 * i + 1;
      if (c0 >= size) break;
      int best = c0;
      const int c_end = std::min(c0 + 4, size);
      for (int c = c0 + 1; c < c_end; ++c)
        if (items_[c].prio < items_[best].prio) best = c;
      if (items_[best].prio >= it.prio) break;
      items_[i] = items_[best];
      pos_[items_[i].v] = i;
      i = best;
    }
    items_[i] = it;
    pos_[it.v] = i;
  }
  std::vector<Item> items_;
  std::vector<int> pos_;  // #V heap positions, -1 when absent
  std::uint32_t seq_ = 0;
};

// One way to update vertex `v` once vertex `u` (the owner of the entry) is
// final: by the edge u-v (length lu), and, when `o` is final too, by the
// planar point source consistent with the distances at u and o (an entry
// for the edge alone has o = v and c = 0, and never passes that test). The
// geometry is in a 2D frame with u at (0,0), o at (c,0) and v at (vx,vy),
// vy < 0 (mesh units).
struct Entry {
  int v = 0;
  int o = -1;  // -1 while building; v for an edge-only entry once built
  float lu = 0;  // |u v|
  float c = 0;   // |u o|
  float vx = 0, vy = 0;
};

struct GeodesicSolver::Impl {
  GeodesicParams params;
  int n = 0;
  std::vector<int> first;      // #V+1 offsets into entries (CSR by owner u)
  std::vector<Entry> entries;  // update entries grouped by owner vertex

  // Per-thread scratch: #V tentative distances (kUnreachable when untouched)
  // and accepted flags; restored to that state after each propagation.
  // (Two arrays rather than one of structs: 9 bytes a vertex instead of 16
  // keeps more of the front in cache.)
  struct Scratch {
    std::vector<double> value;        // #V tentative (or final, when done) distances
    std::vector<std::uint8_t> done;   // #V accepted flags
    std::vector<int> touched;
    IndexedHeap heap;
  };

  void build(const Mesh& mesh);
  std::vector<int> comp_first;     // #components+1 offsets into comp_vertices
  std::vector<int> comp_vertices;  // vertex ids grouped by connected component
  std::vector<int> comp;           // #V component ids (0-based)
  std::vector<int> order, rank;    // solver id -> mesh id, and back (see build)

  // Runs the propagation from `seeds` (distance 0) up to distance `limit`,
  // lowering `dist` (#V values) to the new distances where smaller.
  // Appends the mesh ids of the accepted vertices to `*accepted` unless null.
  void propagate(const std::vector<int>& seeds, double limit, std::vector<double>& dist,
                 std::vector<int>* accepted = nullptr) const {
    run<true>(seeds, limit, &dist, accepted, nullptr, nullptr);
  }
  // The propagation itself. kWrite: lowers `*dist` as propagate says; else
  // writes nothing per vertex and, once done, `query_out[i]` = the distance
  // at mesh vertex `(*queries)[i]` (kUnreachable where not reached).
  template <bool kWrite>
  void run(const std::vector<int>& seeds, double limit, std::vector<double>* dist, std::vector<int>* accepted,
           const std::vector<int>* queries, double* query_out) const;
  void check_source(int source) const;
};

namespace {

// A stencil of vertex v: two vertices p, q with their 2D positions P, Q in a
// frame where v is at the origin.
struct Stencil {
  int p, q;
  Vec2 P, Q;
};

// Stencils of the corner at v of the face whose halfedge h leaves v:
// the face itself, or, when its angle at v is obtuse, two virtual faces
// through an unfolded vertex inside the angle.
void corner_stencils(const Mesh& mesh, Mesh::HalfedgeHandle h, std::vector<Stencil>& out) {
  const auto v = mesh.from_vertex_handle(h);
  const auto hab = mesh.next_halfedge_handle(h);
  const auto a = mesh.to_vertex_handle(h);
  const auto b = mesh.to_vertex_handle(hab);
  const auto pv = mesh.point(v);
  const double la = (mesh.point(a) - pv).norm();
  const double lb = (mesh.point(b) - pv).norm();
  const double lab = (mesh.point(b) - mesh.point(a)).norm();
  if (la <= 0 || lb <= 0 || lab <= 0) return;  // degenerate face: no update through it
  const double cos_t = std::clamp((la * la + lb * lb - lab * lab) / (2 * la * lb), -1.0, 1.0);
  const double sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
  const Vec2 A{la, 0};
  const Vec2 B{lb * cos_t, lb * sin_t};
  if (cos_t >= 0 || sin_t <= 0) {
    out.push_back({a.idx(), b.idx(), A, B});
    return;
  }
  // Obtuse at v: unfold the faces beyond a-b until a vertex lies inside the angle.
  auto hx = hab;
  Vec2 X = A, Y = B;
  constexpr int kMaxUnfold = 12;
  for (int it = 0; it < kMaxUnfold; ++it) {
    const auto o = mesh.opposite_halfedge_handle(hx);
    if (mesh.is_boundary(o)) break;
    const auto x = mesh.from_vertex_handle(hx);
    const auto y = mesh.to_vertex_handle(hx);
    const auto w = mesh.to_vertex_handle(mesh.next_halfedge_handle(o));
    if (w == v) break;
    const auto pw = mesh.point(w);
    const Vec2 W = unfold_right(X, Y, (pw - mesh.point(x)).norm(), (pw - mesh.point(y)).norm());
    if (!std::isfinite(W.x) || !std::isfinite(W.y)) break;
    if (cross(A, W) > 0 && cross(W, B) > 0) {
      out.push_back({a.idx(), w.idx(), A, W});
      out.push_back({w.idx(), b.idx(), W, B});
      return;
    }
    if (cross(A, W) <= 0) {
      hx = mesh.next_halfedge_handle(mesh.next_halfedge_handle(o));  // w -> y
      X = W;
    } else {
      hx = mesh.next_halfedge_handle(o);  // x -> w
      Y = W;
    }
  }
  out.push_back({a.idx(), b.idx(), A, B});
}

// The entry updating v (at the origin) from u at U, with o at O (or -1).
Entry make_entry(int v, int o, Vec2 U, Vec2 O) {
  Entry e;
  e.v = v;
  e.o = o;
  e.lu = static_cast<float>(norm(U));
  if (o < 0) return e;
  const Vec2 d = O - U;
  const double c = norm(d);
  const Vec2 ex{d.x / c, d.y / c};
  const Vec2 rel = Vec2{0, 0} - U;
  e.c = static_cast<float>(c);
  e.vx = static_cast<float>(dot(rel, ex));
  e.vy = static_cast<float>(-std::abs(cross(ex, rel)));  // mirrored so that v is below the u-o line
  return e;
}

// Distance at v from the planar point source at distances du from u = (0,0)
// and dout from o = (c,0), on the far side of the u-o line from v; infinity
// when no such source exists or its ray to v misses the segment u-o.
inline double planar_update(const Entry& e, double du, double dout) {
  const double c = e.c;
  if (!(c > 0)) return kUnreachable;
  const double sx = (du * du - dout * dout + c * c) / (2 * c);
  const double h2 = du * du - sx * sx;
  if (!(h2 >= 0)) return kUnreachable;
  const double sy = std::sqrt(h2);
  // The ray from the source (sx, sy) to v crosses the x axis at
  // sx + (vx - sx) sy / (sy - vy), which lies in [0, c] exactly when
  // 0 <= sy vx - sx vy <= c (sy - vy) (sy - vy > 0 since vy < 0): no division.
  const double dy = sy - e.vy;
  const double a = sy * e.vx - sx * e.vy;
  if (a < 0 || a > c * dy) return kUnreachable;
  const double dx = sx - e.vx;
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

void GeodesicSolver::Impl::build(const Mesh& mesh) {
  n = static_cast<int>(mesh.n_vertices());
  // Connected components of the edge graph (an isolated vertex is its own).
  comp.assign(n, -1);
  comp_first.assign(1, 0);
  comp_vertices.clear();
  comp_vertices.reserve(n);
  for (auto seed : mesh.vertices()) {
    if (comp[seed.idx()] >= 0) continue;
    const int id = static_cast<int>(comp_first.size()) - 1;
    size_t head = comp_vertices.size();
    comp[seed.idx()] = id;
    comp_vertices.push_back(seed.idx());
    while (head < comp_vertices.size()) {
      const auto vh = Mesh::VertexHandle(comp_vertices[head++]);
      for (auto w : mesh.vv_range(vh)) {
        if (comp[w.idx()] < 0) {
          comp[w.idx()] = id;
          comp_vertices.push_back(w.idx());
        }
      }
    }
    comp_first.push_back(static_cast<int>(comp_vertices.size()));
  }
  // The solver numbers vertices in that breadth-first order (`order`: solver
  // id -> mesh id, `rank`: the inverse), so that a propagation front touches
  // nearby memory whatever the file's numbering.
  order = comp_vertices;
  rank.assign(n, 0);
  for (int k = 0; k < n; ++k) rank[order[k]] = k;

  // Every update entry, as (owner u, entry), in a fixed order: the entries
  // of items [lo, hi) (vertices for fast marching, halfedges for Dijkstra)
  // are passed to `emit` twice with the same sequence, first to count the
  // entries of each owner, then to place them, grouped by owner (in solver
  // ids) and in item order within an owner. (Two passes instead of one list
  // of all entries to sort: at 1.8M vertices that list alone was 600 MB.)
  // Contiguous item ranges run on threads; the placement is the same for
  // any split.
  const bool dijkstra = params.method == GeodesicMethod::Dijkstra;
  auto each_entry = [&](int lo, int hi, std::vector<Stencil>& st, auto&& emit) {
    if (dijkstra) {
      for (int i = lo; i < hi; ++i) {
        const Mesh::HalfedgeHandle h(i);
        Entry e;
        e.v = mesh.to_vertex_handle(h).idx();
        e.lu = static_cast<float>(mesh.calc_edge_length(h));
        emit(mesh.from_vertex_handle(h).idx(), e);
      }
      return;
    }
    for (int v = lo; v < hi; ++v) {
      const Mesh::VertexHandle vh(v);
      st.clear();
      for (auto h : mesh.voh_range(vh)) {
        if (!mesh.is_boundary(h)) corner_stencils(mesh, h, st);
      }
      for (const auto& sc : st) {
        emit(sc.p, make_entry(v, sc.q, sc.P, sc.Q));
        emit(sc.q, make_entry(v, sc.p, sc.Q, sc.P));
      }
      // Edge updates for neighbours not in any stencil (e.g. only degenerate faces).
      for (auto h : mesh.vih_range(vh)) {
        const int u = mesh.from_vertex_handle(h).idx();
        bool covered = false;
        for (const auto& sc : st) covered = covered || sc.p == u || sc.q == u;
        if (!covered) {
          Entry e;
          e.v = v;
          e.lu = static_cast<float>(mesh.calc_edge_length(h));
          emit(u, e);
        }
      }
    }
  };
  const int items = dijkstra ? static_cast<int>(mesh.n_halfedges()) : n;
  const int chunks = worker_threads(0, static_cast<size_t>(std::max(1, items / 200000)));
  auto chunk_lo = [&](int c) { return static_cast<int>(static_cast<long long>(items) * c / chunks); };
  // count[c][r]: entries of owner r (solver id) from chunk c; then where they start.
  std::vector<std::vector<int>> count(chunks, std::vector<int>(n, 0));
  run_threads(chunks, [&](int c) {
    std::vector<Stencil> st;
    auto& cnt = count[c];
    each_entry(chunk_lo(c), chunk_lo(c + 1), st, [&](int u, const Entry&) { ++cnt[rank[u]]; });
  });
  first.assign(n + 1, 0);
  for (int r = 0; r < n; ++r) {
    int at = first[r];
    for (int c = 0; c < chunks; ++c) {
      const int k = count[c][r];
      count[c][r] = at;
      at += k;
    }
    first[r + 1] = at;
  }
  entries.assign(static_cast<size_t>(first[n]), Entry{});
  run_threads(chunks, [&](int c) {
    std::vector<Stencil> st;
    auto& fill = count[c];
    each_entry(chunk_lo(c), chunk_lo(c + 1), st, [&](int u, Entry e) {
      e.v = rank[e.v];
      e.o = e.o >= 0 ? rank[e.o] : e.v;  // edge-only entry: o = v, never done when used
      entries[static_cast<size_t>(fill[rank[u]]++)] = e;
    });
  });
}

template <bool kWrite>
void GeodesicSolver::Impl::run(const std::vector<int>& seeds, double limit, std::vector<double>* dist,
                               std::vector<int>* accepted, const std::vector<int>* queries,
                               double* query_out) const {
  thread_local Scratch s;
  if (static_cast<int>(s.value.size()) < n) {
    s.value.assign(n, kUnreachable);
    s.done.assign(n, 0);
  }
  double* value = s.value.data();
  std::uint8_t* done = s.done.data();
  // A heap over the distance rounded to float (its bits order like the
  // value, being >= 0); the exact value is in `value`. Keys never go below
  // the last one popped (a key that would, from rounding, is raised to it).
  // Ties: the vertex pushed last comes out first.
  IndexedHeap& heap = s.heap;
  heap.reset(n);
  auto key_of = [](double d) {
    const float f = static_cast<float>(d);
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    return bits;
  };
  for (int seed_mesh : seeds) {
    const int seed = rank[seed_mesh];
    if (value[seed] != 0) {
      value[seed] = 0;
      s.touched.push_back(seed);
      heap.push(0u, seed);
    }
  }
  // Every vertex beyond `limit` is no closer to the seeds than `dist` says:
  // stopping there leaves exactly min(dist, full field), since a vertex's
  // value depends only on vertices accepted before it, and the vertices
  // accepted are a prefix of those of the full run.
  const std::uint32_t stop = key_of(limit);
  const bool fmm = params.method != GeodesicMethod::Dijkstra;
  const Entry* entries_data = entries.data();
  const int* first_data = first.data();
  while (!heap.empty()) {
    std::uint32_t key;
    int u;
    heap.pop(key, u);
    if (key > stop) break;
    const double du = value[u];
    done[u] = 1;
    if (kWrite) {
      double& du_out = (*dist)[order[u]];
      if (du < du_out) du_out = du;
      if (accepted) accepted->push_back(order[u]);
    }
    const Entry* e_end = entries_data + first_data[u + 1];
    for (const Entry* e = entries_data + first_data[u]; e != e_end; ++e) {
      const int v = e->v;
      const int o = e->o;
      const bool live = !done[v];
      // (One test of `live` per branch: half the entries point behind the
      // front, and skipping them early mispredicts more than it saves.)
      double cand = du + e->lu;
      if (fmm & live & (done[o] != 0)) cand = std::min(cand, planar_update(*e, du, value[o]));
      if (live & (cand < value[v])) {
        if (value[v] == kUnreachable) {
          s.touched.push_back(v);
          // v joins the front: fetch its entries now, long before it is popped
          // (the front is small enough to stay in cache; it only speeds up).
          const char* p = reinterpret_cast<const char*>(entries_data + first_data[v]);
          const char* p_end = reinterpret_cast<const char*>(entries_data + first_data[v + 1]);
          for (; p < p_end; p += 64) __builtin_prefetch(p, 0, 2);
        }
        value[v] = cand;
        heap.push(std::max(key, key_of(cand)), v);
      }
    }
  }
  heap.clear();
  if (!kWrite)
    for (size_t i = 0; i < queries->size(); ++i) query_out[i] = value[rank[(*queries)[i]]];
  for (int t : s.touched) {
    value[t] = kUnreachable;
    done[t] = 0;
  }
  s.touched.clear();
}

void GeodesicSolver::Impl::check_source(int source) const {
  if (source < 0 || source >= n)
    throw Error("geodesic source " + std::to_string(source) + " out of range [0, " +
                std::to_string(n) + ")");
}

GeodesicSolver::GeodesicSolver(const Mesh& mesh, const GeodesicParams& params)
    : impl_(new Impl) {
  impl_->params = params;
  impl_->build(mesh);
}

GeodesicSolver::~GeodesicSolver() { delete impl_; }

GeodesicSolver::GeodesicSolver(GeodesicSolver&& other) noexcept : impl_(other.impl_) {
  other.impl_ = nullptr;
}

int GeodesicSolver::n_vertices() const { return impl_->n; }

const GeodesicParams& GeodesicSolver::params() const { return impl_->params; }

std::vector<double> GeodesicSolver::distances(const std::vector<int>& sources) const {
  for (int src : sources) impl_->check_source(src);
  std::vector<double> dist(impl_->n, kUnreachable);
  impl_->propagate(sources, kUnreachable, dist);
  return dist;
}

void GeodesicSolver::distances_at(const std::vector<int>& sources, const std::vector<int>& queries,
                                  std::vector<double>& out) const {
  for (int src : sources) impl_->check_source(src);
  for (int q : queries)
    if (q < 0 || q >= impl_->n)
      throw Error("geodesic query vertex " + std::to_string(q) + " out of range [0, " +
                  std::to_string(impl_->n) + ")");
  out.resize(queries.size());
  impl_->run<false>(sources, kUnreachable, nullptr, nullptr, &queries, out.data());
}

void GeodesicSolver::add_source(int source, std::vector<double>& dist) const {
  if (static_cast<int>(dist.size()) != impl_->n) {
    throw Error("add_source: distance field has " + std::to_string(dist.size()) +
                " values, mesh has " + std::to_string(impl_->n) + " vertices");
  }
  impl_->check_source(source);
  // Only vertices of the source's component can change, and none farther
  // than the largest distance there.
  const int c = impl_->comp[source];
  double limit = 0;
  for (int k = impl_->comp_first[c]; k < impl_->comp_first[c + 1]; ++k)
    limit = std::max(limit, dist[impl_->comp_vertices[k]]);
  impl_->propagate({source}, limit, dist);
}

void GeodesicSolver::add_source(int source, std::vector<double>& dist, double bound,
                                std::vector<int>* lowered) const {
  if (static_cast<int>(dist.size()) != impl_->n) {
    throw Error("add_source: distance field has " + std::to_string(dist.size()) +
                " values, mesh has " + std::to_string(impl_->n) + " vertices");
  }
  impl_->check_source(source);
  // Any limit at or above the largest distance of the component stops with
  // the same result (see propagate).
  impl_->propagate({source}, bound, dist, lowered);
}

}  // namespace pfc
