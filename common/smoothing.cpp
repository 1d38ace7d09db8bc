#include "smoothing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "error.h"
#include "parallel.h"
#include "shapes.h"

namespace pfc {

void check_smooth_params(const SmoothParams& params) {
  if (params.iterations < 0)
    throw Error("smooth: iterations must be >= 0 (got " + std::to_string(params.iterations) + ")");
  if (!(params.lambda > 0 && params.lambda < 1))
    throw Error("smooth: lambda must be in (0, 1) (got " + std::to_string(params.lambda) + ")");
  if (!(params.mu > -1 && params.mu < -params.lambda))
    throw Error("smooth: mu must be in (-1, -lambda) (got " + std::to_string(params.mu) + ")");
  if (!(params.min_noise >= 0) || !std::isfinite(params.min_noise))
    throw Error("smooth: min_noise must be >= 0 (got " + std::to_string(params.min_noise) + ")");
}

double estimate_noise(const Mesh& mesh) {
  const std::size_t n = mesh.n_vertices();
  const double e_mean = mean_edge_length(mesh);
  if (!(e_mean > 0)) return 0;

  // u_i for every vertex with neighbours (NaN: none, or no normal).
  std::vector<double> u(n, std::numeric_limits<double>::quiet_NaN());
  for (auto v : mesh.vertices()) {
    OpenMesh::Vec3d normal(0, 0, 0);
    for (auto f : mesh.vf_range(v)) {
      auto it = mesh.cfv_iter(f);
      const OpenMesh::Vec3d a = mesh.point(*it), b = mesh.point(*++it), c = mesh.point(*++it);
      normal += OpenMesh::cross(b - a, c - a);  // twice the area, outward for a consistent orientation
    }
    const double len = normal.norm();
    if (!(len > 0)) continue;
    OpenMesh::Vec3d mean(0, 0, 0);
    int k = 0;
    for (auto w : mesh.vv_range(v)) {
      mean += mesh.point(w);
      ++k;
    }
    if (k == 0) continue;
    u[static_cast<std::size_t>(v.idx())] =
        OpenMesh::dot(mean / static_cast<double>(k) - mesh.point(v), normal / len) / e_mean;
  }

  std::vector<double> r;
  r.reserve(n);
  for (auto v : mesh.vertices()) {
    const double ui = u[static_cast<std::size_t>(v.idx())];
    if (mesh.is_boundary(v) || std::isnan(ui)) continue;
    double sum = 0;
    int k = 0;
    for (auto w : mesh.vv_range(v)) {
      const double uj = u[static_cast<std::size_t>(w.idx())];
      if (std::isnan(uj)) continue;
      sum += uj;
      ++k;
    }
    if (k > 0) r.push_back(std::fabs(ui - sum / k));
  }
  if (r.empty()) return 0;
  auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  return *mid;
}

bool should_smooth(const SmoothParams& params, double noise) {
  return params.iterations > 0 && noise >= params.min_noise;
}

Mesh taubin_smooth(const Mesh& mesh, const SmoothParams& params) {
  check_smooth_params(params);
  Mesh out = mesh;
  if (params.iterations == 0 || mesh.n_vertices() == 0) return out;
  const std::size_t n = mesh.n_vertices();

  // Edge neighbours in compressed rows; a row stays empty for a vertex that
  // must not move (boundary, isolated).
  std::vector<std::size_t> start(n + 1, 0);
  std::vector<int> nbr;
  nbr.reserve(6 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = mesh.vertex_handle(static_cast<unsigned>(i));
    if (!mesh.is_boundary(v))
      for (auto w : mesh.vv_range(v)) nbr.push_back(w.idx());
    start[i + 1] = nbr.size();
  }

  std::vector<OpenMesh::Vec3d> p(n), q(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = mesh.point(mesh.vertex_handle(static_cast<unsigned>(i)));

  const int threads = worker_threads(params.threads, n / 4096 + 1);
  for (int it = 0; it < params.iterations; ++it) {
    for (const double w : {params.lambda, params.mu}) {
      run_threads(threads, [&](int t) {
        const std::size_t lo = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
        const std::size_t hi = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads);
        for (std::size_t i = lo; i < hi; ++i) {
          const std::size_t b = start[i], e = start[i + 1];
          if (b == e) {
            q[i] = p[i];
            continue;
          }
          OpenMesh::Vec3d sum(0, 0, 0);
          for (std::size_t k = b; k < e; ++k) sum += p[static_cast<std::size_t>(nbr[k])];
          q[i] = p[i] + w * (sum / static_cast<double>(e - b) - p[i]);
        }
      });
      p.swap(q);
    }
  }
  for (std::size_t i = 0; i < n; ++i) out.set_point(out.vertex_handle(static_cast<unsigned>(i)), p[i]);
  return out;
}

}  // namespace pfc
