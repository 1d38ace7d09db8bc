// Geodesic farthest-point sampling with local updates of the distance field.
#include "geometry/sample.h"

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "geometry/proxy.h"

namespace pfc {

namespace {

// A connected component of the faces: its vertices (ascending ids) and area.
struct Component {
  std::vector<int> vertices;
  double area = 0;             // mesh units^2
  OpenMesh::Vec3d centroid{0, 0, 0};  // area-weighted centroid, mesh units
};

std::vector<Component> face_components(const Mesh& mesh) {
  const int n = static_cast<int>(mesh.n_vertices());
  std::vector<int> comp(n, -1);
  std::vector<Component> out;
  for (auto seed : mesh.vertices()) {
    if (comp[seed.idx()] >= 0 || mesh.is_isolated(seed)) continue;
    const int id = static_cast<int>(out.size());
    out.emplace_back();
    auto& verts = out.back().vertices;
    comp[seed.idx()] = id;
    verts.push_back(seed.idx());
    for (size_t head = 0; head < verts.size(); ++head) {
      for (auto w : mesh.vv_range(Mesh::VertexHandle(verts[head]))) {
        if (comp[w.idx()] < 0) {
          comp[w.idx()] = id;
          verts.push_back(w.idx());
        }
      }
    }
    std::sort(verts.begin(), verts.end());
  }
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_begin(f);
    const auto a = mesh.point(*it), b = mesh.point(*++it), c = mesh.point(*++it);
    const double area = 0.5 * ((b - a) % (c - a)).norm();
    Component& k = out[comp[mesh.cfv_begin(f)->idx()]];
    k.area += area;
    k.centroid += area * (a + b + c) / 3.0;
  }
  for (auto& k : out) {
    if (k.area > 0) {
      k.centroid /= k.area;
    } else {  // degenerate: plain mean of the vertices
      k.centroid = OpenMesh::Vec3d(0, 0, 0);
      for (int v : k.vertices) k.centroid += mesh.point(Mesh::VertexHandle(v));
      k.centroid /= static_cast<double>(k.vertices.size());
    }
  }
  // Larger components first; ties by smallest vertex id.
  std::stable_sort(out.begin(), out.end(),
                   [](const Component& x, const Component& y) { return x.area > y.area; });
  return out;
}

// The vertex of `verts` with the largest finite `dist` (ties: lowest id), or -1.
int farthest(const std::vector<int>& verts, const std::vector<double>& dist) {
  int best = -1;
  double best_d = -1;
  for (int v : verts) {
    if (dist[v] > best_d && dist[v] != kUnreachable) {
      best_d = dist[v];
      best = v;
    }
  }
  return best;
}

}  // namespace

Sampling farthest_point_samples(const GeodesicSolver& solver, const Mesh& mesh,
                                const SamplingParams& params, const std::vector<char>& keep) {
  if (params.count < 1) throw Error("sample count must be >= 1, got " + std::to_string(params.count));
  if (solver.n_vertices() != static_cast<int>(mesh.n_vertices()))
    throw Error("geodesic solver and mesh disagree on the number of vertices");
  if (!keep.empty() && keep.size() != mesh.n_vertices())
    throw Error("farthest_point_samples: " + std::to_string(keep.size()) + " keep flags for " +
                std::to_string(mesh.n_vertices()) + " vertices");
  auto comps = face_components(mesh);
  if (!keep.empty())
    comps.erase(std::remove_if(comps.begin(), comps.end(),
                               [&](const Component& k) { return !keep[k.vertices.front()]; }),
                comps.end());
  Sampling out;
  out.distance.assign(mesh.n_vertices(), kUnreachable);
  std::vector<int> usable;  // vertices of the sampled components, ascending ids
  for (const auto& k : comps) {
    if (static_cast<int>(out.samples.size()) >= params.count) break;
    // Start: the farthest vertex from the vertex nearest the centroid.
    int centre = k.vertices.front();
    double best = std::numeric_limits<double>::infinity();
    for (int v : k.vertices) {
      const double d2 = (mesh.point(Mesh::VertexHandle(v)) - k.centroid).sqrnorm();
      if (d2 < best) {
        best = d2;
        centre = v;
      }
    }
    const int start = farthest(k.vertices, solver.distances({centre}));
    out.samples.push_back(start >= 0 ? start : centre);
    solver.add_source(out.samples.back(), out.distance);
    usable.insert(usable.end(), k.vertices.begin(), k.vertices.end());
  }
  std::sort(usable.begin(), usable.end());
  // farthest(usable, out.distance) kept incrementally: the largest finite
  // distance of each block of kBlock consecutive usable vertices, recomputed
  // only for the blocks a new source reached; the first block holding the
  // overall largest, then its first vertex holding it, is the lowest id of
  // the largest distance, as a scan of all of them finds.
  constexpr int kBlock = 64;
  const int n_usable = static_cast<int>(usable.size());
  const int n_blocks = (n_usable + kBlock - 1) / kBlock;
  std::vector<int> slot(mesh.n_vertices(), -1);  // vertex -> its position in `usable`
  for (int k = 0; k < n_usable; ++k) slot[usable[k]] = k;
  std::vector<double> block_max(n_blocks, -1);
  std::vector<char> dirty(n_blocks, 1);
  std::vector<int> reached;
  auto refresh = [&](int b) {
    double m = -1;
    const int end = std::min(n_usable, (b + 1) * kBlock);
    for (int k = b * kBlock; k < end; ++k) {
      const double d = out.distance[usable[k]];
      if (d > m && d != kUnreachable) m = d;
    }
    block_max[b] = m;
    dirty[b] = 0;
  };
  for (int b = 0; b < n_blocks; ++b) refresh(b);
  while (static_cast<int>(out.samples.size()) < params.count) {
    int best_block = -1;
    double best_d = -1;
    for (int b = 0; b < n_blocks; ++b) {
      if (block_max[b] > best_d) {
        best_d = block_max[b];
        best_block = b;
      }
    }
    int next = -1;
    if (best_block >= 0) {
      const int end = std::min(n_usable, (best_block + 1) * kBlock);
      for (int k = best_block * kBlock; k < end && next < 0; ++k)
        if (out.distance[usable[k]] == best_d) next = usable[k];
    }
    if (next < 0 || !(out.distance[next] > 0)) break;  // every usable vertex is a sample
    out.samples.push_back(next);
    // Every usable vertex is finite by now, so best_d bounds the component's distances.
    reached.clear();
    solver.add_source(next, out.distance, best_d, &reached);
    for (int v : reached) {
      const int k = slot[v];
      if (k >= 0 && !dirty[k / kBlock]) dirty[k / kBlock] = 1;
    }
    for (int b = 0; b < n_blocks; ++b)
      if (dirty[b]) refresh(b);
  }
  for (int v : usable)
    if (out.distance[v] != kUnreachable) out.covering_radius = std::max(out.covering_radius, out.distance[v]);
  return out;
}

SampleResult run_sample(const Mesh& mesh, const SampleParams& params) {
  GeodesicParams gp;
  gp.method = params.geodesic;
  SampleResult out;
  const ComponentRestriction restriction = restrict_to_largest_component(mesh);
  out.components = restriction.summary;
  out.has_components = true;
  const bool restrict = restriction.summary.restricts();
  Sampling s;
  if (params.proxy_vertices > 0 && static_cast<int>(mesh.n_vertices()) > params.proxy_vertices) {
    const GeodesicProxy proxy = make_geodesic_proxy(mesh, std::max(4, params.proxy_vertices));
    const GeodesicSolver solver(proxy.mesh, gp);
    std::vector<char> keep;  // proxy vertex i is input vertex proxy.kept[i]
    if (restrict)
      for (int v : proxy.kept) keep.push_back(restriction.kept[v]);
    s = farthest_point_samples(solver, proxy.mesh, params, keep);
    for (int& v : s.samples) v = proxy.kept[v];  // proxy vertices are input vertices
    out.has_proxy = true;
    out.proxy_vertices = proxy.kept;
    out.proxy_faces.reserve(proxy.mesh.n_faces());
    for (auto f : proxy.mesh.faces()) {
      std::array<int, 3> t{{-1, -1, -1}};
      int k = 0;
      for (auto v : proxy.mesh.fv_range(f)) t[k++] = v.idx();
      out.proxy_faces.push_back(t);
    }
  } else {
    const GeodesicSolver solver(mesh, gp);
    s = farthest_point_samples(solver, mesh, params, restrict ? restriction.kept : std::vector<char>{});
  }
  out.samples = std::move(s.samples);
  out.covering_radius = s.covering_radius;
  return out;
}

}  // namespace pfc
