#include "geometry/smooth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "geometry/normals.h"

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
  if (!(params.spike >= 0) || !std::isfinite(params.spike))
    throw Error("smooth: spike must be >= 0 (got " + std::to_string(params.spike) + ")");
  if (!(params.spike_ratio >= 1) || !std::isfinite(params.spike_ratio))
    throw Error("smooth: spike ratio must be >= 1 (got " + std::to_string(params.spike_ratio) + ")");
  if (!(params.spike_noise >= 0) || !std::isfinite(params.spike_noise))
    throw Error("smooth: spike noise factor must be >= 0 (got " + std::to_string(params.spike_noise) + ")");
  if (params.spike_rounds < 0)
    throw Error("smooth: spike rounds must be >= 0 (got " + std::to_string(params.spike_rounds) + ")");
}

namespace {

// The umbrella operator's normal part and what it is made of, by flat passes
// over faces and edges (no per-vertex circulators: at 1.8M vertices this is
// a tenth of the cost of reading the mesh).
struct Umbrella {
  double e_mean = 0;                  // mean edge length (0: no edges)
  std::vector<OpenMesh::Vec3d> mean;  // mean of the edge neighbours' positions
  std::vector<int> count;             // number of edge neighbours
  std::vector<char> boundary;         // on a boundary edge
  std::vector<double> u;              // n_i . (mean_i - p_i) / e_mean; NaN without neighbours or normal
};

Umbrella umbrella(const Mesh& mesh) {
  Umbrella um;
  const std::size_t n = mesh.n_vertices();
  if (n == 0 || mesh.n_edges() == 0) return um;
  const OpenMesh::Vec3d* p = mesh.points();

  // Area-weighted vertex normals (sum of the incident faces' cross products).
  const std::vector<OpenMesh::Vec3d> normal = face_normal_sums(mesh);

  // Neighbour sums and counts, boundary marks and the mean edge length in one pass over the edges.
  um.mean.assign(n, OpenMesh::Vec3d(0, 0, 0));
  um.count.assign(n, 0);
  um.boundary.assign(n, 0);
  double edge_sum = 0;
  for (auto e : mesh.edges()) {
    const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
    const std::size_t a = static_cast<std::size_t>(mesh.to_vertex_handle(h1).idx());
    const std::size_t b = static_cast<std::size_t>(mesh.to_vertex_handle(h0).idx());
    um.mean[a] += p[b];
    um.mean[b] += p[a];
    ++um.count[a];
    ++um.count[b];
    edge_sum += (p[a] - p[b]).norm();
    if (mesh.is_boundary(h0) || mesh.is_boundary(h1)) um.boundary[a] = um.boundary[b] = 1;
  }
  um.e_mean = edge_sum / static_cast<double>(mesh.n_edges());

  um.u.assign(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < n; ++i) {
    if (um.count[i] == 0) continue;
    um.mean[i] /= static_cast<double>(um.count[i]);
    const double len = normal[i].norm();
    if (!(len > 0) || !(um.e_mean > 0)) continue;
    um.u[i] = OpenMesh::dot(um.mean[i] - p[i], normal[i] / len) / um.e_mean;
  }
  return um;
}

// Vertex ids at the two ends of edge e.
inline std::pair<std::size_t, std::size_t> ends(const Mesh& mesh, OpenMesh::EdgeHandle e) {
  return {static_cast<std::size_t>(mesh.to_vertex_handle(mesh.halfedge_handle(e, 1)).idx()),
          static_cast<std::size_t>(mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)).idx())};
}

}  // namespace

double estimate_noise(const Mesh& mesh) {
  const Umbrella um = umbrella(mesh);
  if (!(um.e_mean > 0)) return 0;
  const std::size_t n = mesh.n_vertices();

  // Mean of u over each vertex's neighbours that have one.
  std::vector<double> u_sum(n, 0);
  std::vector<int> u_count(n, 0);
  for (auto e : mesh.edges()) {
    const auto [a, b] = ends(mesh, e);
    if (!std::isnan(um.u[b])) u_sum[a] += um.u[b], ++u_count[a];
    if (!std::isnan(um.u[a])) u_sum[b] += um.u[a], ++u_count[b];
  }

  std::vector<double> r;
  r.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (!um.boundary[i] && !std::isnan(um.u[i]) && u_count[i] > 0)
      r.push_back(std::fabs(um.u[i] - u_sum[i] / u_count[i]));
  if (r.empty()) return 0;
  auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  return *mid;
}

int remove_spikes(Mesh& mesh, const SmoothParams& params) {
  check_smooth_params(params);
  if (!(params.spike > 0)) return 0;
  return remove_spikes(mesh, params, estimate_noise(mesh));
}

int remove_spikes(Mesh& mesh, const SmoothParams& params, double noise) {
  check_smooth_params(params);
  if (!(params.spike > 0)) return 0;
  const std::size_t n = mesh.n_vertices();
  // A spike must stand out from the noise as well (the median is blind to
  // the few spikes, so this is measured once, before any is moved).
  const double threshold = std::max(params.spike, params.spike_noise * noise);
  int moved = 0;
  for (int round = 0; round < params.spike_rounds; ++round) {
    const Umbrella um = umbrella(mesh);
    if (!(um.e_mean > 0)) break;
    // The largest |u| among each vertex's neighbours.
    std::vector<double> nb_max(n, 0);
    for (auto e : mesh.edges()) {
      const auto [a, b] = ends(mesh, e);
      if (!std::isnan(um.u[b])) nb_max[a] = std::max(nb_max[a], std::fabs(um.u[b]));
      if (!std::isnan(um.u[a])) nb_max[b] = std::max(nb_max[b], std::fabs(um.u[a]));
    }
    // Decided on this round's positions, then moved: two neighbours can never
    // both be spikes (each would need a larger |u| than the other; spike_ratio >= 1).
    std::vector<std::size_t> spikes;
    for (std::size_t i = 0; i < n; ++i) {
      const double ui = std::fabs(um.u[i]);
      if (um.boundary[i] || std::isnan(ui)) continue;
      if (ui > threshold && ui > params.spike_ratio * nb_max[i]) spikes.push_back(i);
    }
    if (spikes.empty()) break;
    for (std::size_t i : spikes) mesh.set_point(mesh.vertex_handle(static_cast<unsigned>(i)), um.mean[i]);
    moved += static_cast<int>(spikes.size());
  }
  return moved;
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

SmoothResult run_smooth(Mesh mesh, const SmoothParams& params, bool measure_only) {
  const double noise_in = estimate_noise(mesh);
  const int spikes = remove_spikes(mesh, params, noise_in);
  const double noise = spikes == 0 ? noise_in : estimate_noise(mesh);
  if (!measure_only && should_smooth(params, noise)) return {taubin_smooth(mesh, params), spikes, noise, true};
  return {std::move(mesh), spikes, noise, false};
}

std::string format_noise(double noise) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", noise);
  return buf;
}

std::string smooth_summary(const SmoothResult& r, const SmoothParams& params) {
  char limit[64];
  std::snprintf(limit, sizeof limit, "%.4g", params.min_noise);
  const std::string spiked = std::to_string(r.spikes) + (r.spikes == 1 ? " spike" : " spikes") + " removed; ";
  if (r.smoothed)
    return spiked + "noise estimate " + format_noise(r.noise) + " mean edge lengths >= " + limit + ": " +
           std::to_string(params.iterations) + " lambda|mu iterations";
  return spiked + "noise estimate " + format_noise(r.noise) + " mean edge lengths" +
         (params.iterations > 0 ? std::string(" < ") + limit : std::string()) + ": not smoothed" +
         (r.spikes == 0 ? ", unchanged" : "");
}

}  // namespace pfc
