// pfc-bench-proxy: the geodesic proxy's own edge collapses
// (pfc::make_geodesic_proxy) beside OpenMesh's Decimater, by time and by
// what the proxy is for, geodesic distances (prints figures; not a test).
//   pfc-bench-proxy [--reps N] [--sources K] MESH TARGET_VERTICES
//   pfc-bench-proxy --only pfc|quadric|edge-length MESH TARGET_VERTICES   (one build, for timing from outside)
// Three ways to reach TARGET_VERTICES, each keeping input vertices at their
// positions, each followed by the same representatives (proxy_from_parts):
//   pfc          make_geodesic_proxy: passes of short-edge collapses under a
//                growing length bound, shape and normal checks, no queue
//   quadric      OpenMesh Decimater, ModQuadric + ModNormalFlipping (as pfc::decimate)
//   edge-length  OpenMesh Decimater, ModEdgeLength (shortest edge first) + ModNormalFlipping
// For each: vertices reached, median build time of N runs (default 3), the
// worst triangle shape (2 sqrt(3) area / sum of squared sides, 1 =
// equilateral) and the error of proxy distances d_P(rep(s), rep(v)) against
// the full mesh's d(s, v) (fast marching on both) from K sources (default 5):
// mean and 95th percentile relative error over v with d(s, v) > 10 % of the
// largest, and the mean absolute error as a % of the largest distance.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModEdgeLengthT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>

#include "core/mesh.h"
#include "geometry/geodesic.h"
#include "geometry/proxy.h"
#include "io/mesh_io.h"
#include "synthetic/remesh.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The proxy from a decimated copy: survivors (input ids, increasing) and faces.
pfc::GeodesicProxy proxy_of_decimated(const pfc::Mesh& mesh, const pfc::Mesh& work) {
  std::vector<int> new_id(work.n_vertices(), -1), kept;
  for (auto vh : work.vertices()) {
    if (work.is_isolated(vh)) continue;
    new_id[vh.idx()] = static_cast<int>(kept.size());
    kept.push_back(vh.idx());
  }
  std::vector<std::array<int, 3>> faces;
  for (auto fh : work.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto vh : work.fv_range(fh)) t[k++] = new_id[vh.idx()];
    faces.push_back(t);
  }
  return pfc::proxy_from_parts(mesh, std::move(kept), faces);
}

pfc::GeodesicProxy edge_length_proxy(const pfc::Mesh& mesh, int target) {
  pfc::Mesh work = mesh;
  work.request_face_normals();
  work.update_face_normals();
  OpenMesh::Decimater::DecimaterT<pfc::Mesh> decimater(work);
  OpenMesh::Decimater::ModEdgeLengthT<pfc::Mesh>::Handle length;
  OpenMesh::Decimater::ModNormalFlippingT<pfc::Mesh>::Handle no_flips;
  decimater.add(length);
  decimater.add(no_flips);
  decimater.module(length).set_binary(false);  // the priority: shortest edge first
  decimater.initialize();
  decimater.decimate_to(static_cast<size_t>(target));
  return proxy_of_decimated(mesh, work);
}

pfc::GeodesicProxy build(const std::string& method, const pfc::Mesh& mesh, int target) {
  if (method == "pfc") return pfc::make_geodesic_proxy(mesh, target);
  if (method == "quadric") {
    const pfc::Decimated d = pfc::decimate(mesh, {target});
    std::vector<std::array<int, 3>> faces;
    for (auto fh : d.mesh.faces()) {
      std::array<int, 3> t{};
      int k = 0;
      for (auto vh : d.mesh.fv_range(fh)) t[k++] = vh.idx();
      faces.push_back(t);
    }
    return pfc::proxy_from_parts(mesh, d.vertex_map, faces);
  }
  if (method == "edge-length") return edge_length_proxy(mesh, target);
  std::fprintf(stderr, "pfc-bench-proxy: error: unknown method '%s'\n", method.c_str());
  std::exit(2);
}

double worst_shape(const pfc::Mesh& m) {
  double worst = 1;
  for (auto f : m.faces()) {
    auto it = m.cfv_begin(f);
    const auto a = m.point(*it), b = m.point(*++it), c = m.point(*++it);
    const double s = (b - a).sqrnorm() + (c - b).sqrnorm() + (a - c).sqrnorm();
    const double q = s > 0 ? 2 * std::sqrt(3.0) * ((b - a) % (c - a)).norm() / s : 0;
    worst = std::min(worst, q);
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 3, n_sources = 5;
  std::string only;
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--reps" && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--sources" && i + 1 < argc) {
      n_sources = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else {
      pos.push_back(arg);
    }
  }
  if (pos.size() != 2) {
    std::fprintf(stderr, "usage: pfc-bench-proxy [--reps N] [--sources K] [--only pfc|quadric|edge-length]"
                         " MESH TARGET_VERTICES\n");
    return 2;
  }
  const pfc::Mesh mesh = pfc::read_mesh(pos[0]);
  const int target = std::atoi(pos[1].c_str());
  if (!only.empty()) {
    std::printf("%zu\n", build(only, mesh, target).mesh.n_vertices());
    return 0;
  }
  const int n = static_cast<int>(mesh.n_vertices());
  std::printf("%s: %d vertices, target %d\n", pos[0].c_str(), n, target);

  // Reference distances on the full mesh.
  const pfc::GeodesicSolver full(mesh);
  std::vector<int> sources;
  for (int k = 0; k < n_sources; ++k) sources.push_back(static_cast<int>((k * 7919L + 11) % n));
  std::vector<std::vector<double>> ref;
  for (int s : sources) ref.push_back(full.distances({s}));

  for (const std::string method : {"pfc", "quadric", "edge-length"}) {
    std::vector<double> times;
    pfc::GeodesicProxy proxy;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = Clock::now();
      proxy = build(method, mesh, target);
      times.push_back(seconds_since(t0));
    }
    std::sort(times.begin(), times.end());
    const pfc::GeodesicSolver coarse(proxy.mesh);
    std::vector<double> rel;
    double abs_sum = 0;
    long abs_n = 0;
    for (size_t k = 0; k < sources.size(); ++k) {
      const std::vector<double> dp = coarse.distances({proxy.represent[sources[k]]});
      double dmax = 0;
      for (double d : ref[k])
        if (std::isfinite(d)) dmax = std::max(dmax, d);
      for (int v = 0; v < n; ++v) {
        const double d = ref[k][v], e = dp[proxy.represent[v]];
        if (!std::isfinite(d) || !std::isfinite(e)) continue;
        abs_sum += std::abs(e - d) / dmax;
        ++abs_n;
        if (d > 0.1 * dmax) rel.push_back(std::abs(e - d) / d);
      }
    }
    double mean = 0;
    for (double e : rel) mean += e;
    mean /= std::max<size_t>(1, rel.size());
    std::sort(rel.begin(), rel.end());
    std::printf("  %-11s %7zu vertices  build %8.1f ms (median of %d)  worst shape %.3f  "
                "distance error: mean %.3f%%  p95 %.3f%%  |abs| %.3f%% of the largest\n",
                method.c_str(), proxy.mesh.n_vertices(), 1e3 * times[times.size() / 2], reps,
                worst_shape(proxy.mesh), 100 * mean, rel.empty() ? 0.0 : 100 * rel[rel.size() * 95 / 100],
                100 * abs_sum / std::max<long>(1, abs_n));
  }
  return 0;
}
