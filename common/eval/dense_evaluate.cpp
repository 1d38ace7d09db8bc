#include "eval/dense_evaluate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/parallel.h"
#include "geometry/curvature.h"  // surface_area
#include "geometry/sample.h"
#include "geometry/target_distances.h"

namespace pfc {

namespace {

// The vertex ids of `points` (#V(target)), checked against the target's size.
std::vector<int> image_vertices(const std::vector<SurfacePoint>& points, int n_target, const std::string& what) {
  std::vector<int> out(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const int v = points[i].vertex;
    if (!has_image(points[i])) {
      out[i] = -1;
      continue;
    }
    if (v < 0 || v >= n_target)
      throw Error(what + ": image vertex " + std::to_string(v) + " of vertex " + std::to_string(i) +
                  " out of range [0, " + std::to_string(n_target) + ")");
    out[i] = v;
  }
  return out;
}

}  // namespace

DenseSubset dense_subset(const GeodesicSolver& solver, const Mesh& mesh, int all_up_to, int samples,
                         const std::vector<char>& keep) {
  DenseSubset subset;
  const int nv = static_cast<int>(mesh.n_vertices());
  if (nv <= all_up_to || samples <= 0 || nv <= samples) {
    subset.method = "all";
    subset.vertices.resize(static_cast<size_t>(nv));
    for (int v = 0; v < nv; ++v) subset.vertices[static_cast<size_t>(v)] = v;
    return subset;
  }
  SamplingParams sp;
  sp.count = samples;
  subset.method = "farthest_point_samples";
  subset.vertices = farthest_point_samples(solver, mesh, sp, keep).samples;
  std::sort(subset.vertices.begin(), subset.vertices.end());
  return subset;
}

DenseEvaluation evaluate_dense_errors(const std::vector<int>& image, const std::vector<int>& truth,
                                      const std::vector<int>& sym, const DenseSubset& subset,
                                      double diameter, double area, const TargetDistances& distances,
                                      const DenseEvaluationParams& params) {
  if (!(diameter > 0) || !std::isfinite(diameter))
    throw Error("dense evaluation: the geodesic diameter must be finite and > 0");
  if (!(area > 0) || !std::isfinite(area)) throw Error("dense evaluation: the area of mesh a must be > 0");
  if (!(params.cumulative_step > 0) || !(params.cumulative_max >= 0))
    throw Error("dense evaluation: the cumulative curve needs a step > 0 and a maximum >= 0");
  const int na = static_cast<int>(image.size());
  const bool has_symmetric = !sym.empty();
  if (has_symmetric && static_cast<int>(sym.size()) != na)
    throw Error("dense evaluation: the symmetric map has " + std::to_string(sym.size()) +
                " entries, mesh a " + std::to_string(na) + " vertices");
  DenseEvaluation ev;
  ev.has_symmetric = has_symmetric;
  ev.geodesic_diameter = diameter;
  ev.area = area;
  ev.subset = subset;
  ev.within_threshold = params.within_threshold;
  // The vertices with ground truth and their targets t, sym[t].
  struct Item {
    int a, t, s;
    double g = 0, gs = 0;
  };
  std::vector<Item> items;
  for (int a : subset.vertices) {
    if (a < 0 || a >= na) throw Error("dense evaluation: subset vertex " + std::to_string(a) + " out of range");
    const int b = image[static_cast<size_t>(a)];
    if (b == -1) {
      ++ev.n_without_image;
      continue;
    }
    int t = b;
    if (!truth.empty()) {
      if (b < 0 || b >= static_cast<int>(truth.size()))
        throw Error("dense evaluation: image vertex " + std::to_string(b) + " outside the truth map");
      t = truth[static_cast<size_t>(b)];
    }
    if (t < 0) {
      ++ev.n_no_truth;
      continue;
    }
    if (t >= na) throw Error("dense evaluation: truth vertex " + std::to_string(t) + " outside mesh a");
    int s = t;
    if (has_symmetric && sym[static_cast<size_t>(t)] >= 0) s = sym[static_cast<size_t>(t)];
    items.push_back({a, t, s});
  }
  parallel_strided(items.size(), worker_threads(params.threads, items.size()), [&](size_t k) {
    Item& it = items[k];
    const std::vector<int> targets =
        has_symmetric ? std::vector<int>{it.t, it.s} : std::vector<int>{it.t};
    const std::vector<double> g = distances(it.a, targets);
    if (g.size() != targets.size()) throw Error("dense evaluation: the distance query returned the wrong count");
    it.g = std::isfinite(g[0]) ? g[0] : diameter;
    it.gs = has_symmetric ? (std::isfinite(g[1]) ? g[1] : diameter) : it.g;
  });
  ev.n_evaluated = static_cast<int>(items.size());
  const int nsteps = static_cast<int>(std::floor(params.cumulative_max / params.cumulative_step + 1e-9));
  if (ev.n_evaluated == 0) {
    for (int k = 0; k <= nsteps; ++k) ev.cumulative.emplace_back(k * params.cumulative_step, 0.0);
    return ev;
  }
  double sum_g = 0, sum_gs = 0;
  for (const Item& it : items) {
    sum_g += it.g;
    sum_gs += it.gs;
  }
  const double n = ev.n_evaluated;
  ev.C_truth = sum_g / (n * diameter);
  ev.C_symmetric = sum_gs / (n * diameter);
  const bool mirrored = has_symmetric && ev.C_symmetric < ev.C_truth;
  ev.orientation = mirrored ? "mirrored" : "direct";
  ev.C = std::min(ev.C_truth, ev.C_symmetric);
  ev.mean_error_sqrt_area = (mirrored ? sum_gs : sum_g) / n / std::sqrt(area);
  std::vector<double> err;  // errors of the chosen branch, fraction of d_g, ascending
  err.reserve(items.size());
  for (const Item& it : items) err.push_back((mirrored ? it.gs : it.g) / diameter);
  std::sort(err.begin(), err.end());
  ev.within = static_cast<double>(std::lower_bound(err.begin(), err.end(), params.within_threshold) - err.begin()) / n;
  for (int k = 0; k <= nsteps; ++k) {
    const double x = k * params.cumulative_step;
    ev.cumulative.emplace_back(x, static_cast<double>(std::upper_bound(err.begin(), err.end(), x) - err.begin()) / n);
  }
  return ev;
}

double dense_coverage(const std::vector<int>& image, int n_vertices_b, const std::vector<char>& kept_b) {
  if (n_vertices_b <= 0) return 0;
  if (!kept_b.empty() && static_cast<int>(kept_b.size()) != n_vertices_b)
    throw Error("dense coverage: the kept flags do not cover mesh b");
  std::vector<char> hit(static_cast<size_t>(n_vertices_b), 0);
  for (int b : image) {
    if (b == -1) continue;
    if (b < 0 || b >= n_vertices_b)
      throw Error("dense coverage: image vertex " + std::to_string(b) + " out of range");
    hit[static_cast<size_t>(b)] = 1;
  }
  if (kept_b.empty()) return static_cast<double>(std::count(hit.begin(), hit.end(), 1)) / n_vertices_b;
  int n_kept = 0, n_hit = 0;
  for (int v = 0; v < n_vertices_b; ++v)
    if (kept_b[static_cast<size_t>(v)]) ++n_kept, n_hit += hit[static_cast<size_t>(v)];
  return n_kept > 0 ? static_cast<double>(n_hit) / n_kept : 0;
}

std::pair<int, int> count_torn_edges(const Mesh& mesh_a, const std::vector<int>& image, const Mesh& mesh_b,
                                     const GeodesicSolver& solver_b, double threshold, int threads) {
  const int na = static_cast<int>(mesh_a.n_vertices());
  const int nb = static_cast<int>(mesh_b.n_vertices());
  if (static_cast<int>(image.size()) != na) throw Error("tearing: the map does not cover mesh a");
  if (solver_b.n_vertices() != nb) throw Error("tearing: geodesic solver and mesh b disagree");
  bool all_imaged = true;
  for (int b : image) {
    if (b == -1) {
      all_imaged = false;
      continue;
    }
    if (b < 0 || b >= nb) throw Error("tearing: image vertex " + std::to_string(b) + " out of range");
  }
  int n_edges = static_cast<int>(mesh_a.n_edges());
  if (!all_imaged) {
    n_edges = 0;
    for (auto e : mesh_a.edges()) {
      const auto h = mesh_a.halfedge_handle(e, 0);
      if (image[static_cast<size_t>(mesh_a.from_vertex_handle(h).idx())] >= 0 &&
          image[static_cast<size_t>(mesh_a.to_vertex_handle(h).idx())] >= 0)
        ++n_edges;
    }
  }
  const int nthreads = worker_threads(threads, static_cast<size_t>(std::max(na, 1)));
  std::vector<int> torn_of(static_cast<size_t>(nthreads), 0);
  // Per vertex u of a: the edges (u, v) with v > u; their images' distance from
  // image(u) by a propagation limited first to twice the longest straight
  // line (a lower bound of the geodesic), then to the threshold itself.
  run_threads(nthreads, [&](int t) {
    std::vector<double> dist(static_cast<size_t>(nb), threshold);
    std::vector<int> reached, pending;
    int torn = 0;
    for (int u = t; u < na; u += nthreads) {
      const int bu = image[static_cast<size_t>(u)];
      if (bu == -1) continue;
      const auto pu = mesh_b.point(Mesh::VertexHandle(bu));
      pending.clear();
      double far = 0;
      for (auto vh : mesh_a.vv_range(Mesh::VertexHandle(u))) {
        const int v = vh.idx();
        if (v <= u) continue;
        const int bv = image[static_cast<size_t>(v)];
        if (bv == bu || bv == -1) continue;
        const double straight = (mesh_b.point(Mesh::VertexHandle(bv)) - pu).norm();
        if (straight >= threshold) {
          ++torn;
          continue;
        }
        far = std::max(far, straight);
        pending.push_back(bv);
      }
      if (pending.empty()) continue;
      // A propagation stopped at `limit` writes exact distances (those of
      // the vertices it accepted, all nearer than about the limit) and leaves
      // the others at `threshold`: a target below the threshold is resolved.
      for (double limit : {std::min(threshold, 2 * far), threshold}) {
        solver_b.add_source(bu, dist, limit, &reached);
        std::vector<int> left;
        for (int w : pending)
          if (!(dist[static_cast<size_t>(w)] < threshold)) left.push_back(w);
        pending.swap(left);
        for (int w : reached) dist[static_cast<size_t>(w)] = threshold;
        reached.clear();
        if (pending.empty() || limit >= threshold) break;
      }
      torn += static_cast<int>(pending.size());
    }
    torn_of[static_cast<size_t>(t)] = torn;
  });
  int torn = 0;
  for (int c : torn_of) torn += c;
  return {torn, n_edges};
}

TruthIsometry truth_isometry(const GeodesicSolver& solver_a, const GeodesicSolver& solver_b,
                             const std::vector<int>& truth, const std::vector<int>& sources_b, double scale,
                             double diameter, int threads) {
  if (static_cast<int>(truth.size()) != solver_b.n_vertices())
    throw Error("truth isometry: the truth map has " + std::to_string(truth.size()) + " entries, mesh b " +
                std::to_string(solver_b.n_vertices()) + " vertices");
  if (!(diameter > 0) || !(scale > 0)) throw Error("truth isometry: the diameter and the scale must be > 0");
  std::vector<int> sources;
  for (int s : sources_b)
    if (truth.at(static_cast<size_t>(s)) >= 0) sources.push_back(s);
  struct Sums {
    long n = 0, n_far = 0;
    double abs = 0, rel = 0;
  };
  std::vector<Sums> per(sources.size());
  parallel_strided(sources.size(), worker_threads(threads, sources.size()), [&](size_t k) {
    const int s = sources[k];
    const std::vector<double> db = solver_b.distances({s});
    const std::vector<double> da = solver_a.distances({truth[static_cast<size_t>(s)]});
    Sums& sum = per[k];
    for (size_t v = 0; v < truth.size(); ++v) {
      const int t = truth[v];
      if (t < 0 || static_cast<int>(v) == s) continue;
      const double a = da.at(static_cast<size_t>(t)), b = scale * db[v];
      if (!std::isfinite(a) || !std::isfinite(b)) continue;  // unreachable (another component)
      const double d = std::abs(a - b);
      ++sum.n;
      sum.abs += d;
      if (a > 0.1 * diameter) {
        ++sum.n_far;
        sum.rel += d / a;
      }
    }
  });
  Sums all;
  for (const Sums& p : per) all.n += p.n, all.n_far += p.n_far, all.abs += p.abs, all.rel += p.rel;
  TruthIsometry out;
  out.n_sources = static_cast<int>(sources.size());
  out.n_pairs = all.n;
  out.mean_distortion = all.n > 0 ? all.abs / static_cast<double>(all.n) / diameter : 0;
  out.mean_relative = all.n_far > 0 ? all.rel / static_cast<double>(all.n_far) : 0;
  return out;
}

DenseEvaluation run_dense_evaluate(const DenseMap& map, const std::string& map_path, const Mesh& mesh_a,
                                   const Mesh* mesh_b, const std::vector<int>& truth,
                                   const std::vector<int>& sym, double diameter, GeodesicMethod geodesic,
                                   const DenseEvaluationParams& params) {
  const MeshInfo info_a = mesh_info(mesh_a);
  check_mesh(map.a, info_a, map_path);
  if (mesh_b) check_mesh(map.b, mesh_info(*mesh_b), map_path);
  if (static_cast<int>(map.a_to_b.size()) != info_a.n_vertices)
    throw Error(map_path + ": a_to_b has " + std::to_string(map.a_to_b.size()) + " entries, mesh a " +
                std::to_string(info_a.n_vertices) + " vertices");
  if (!truth.empty() && static_cast<int>(truth.size()) != map.b.n_vertices)
    throw Error("the truth map has " + std::to_string(truth.size()) + " entries, mesh b of " + map_path + " " +
                std::to_string(map.b.n_vertices) + " vertices");
  const std::vector<int> image = image_vertices(map.a_to_b, map.b.n_vertices, map_path);
  GeodesicParams gp;
  gp.method = geodesic;
  const GeodesicSolver solver(mesh_a, gp);
  const TargetDistances to_targets = [&](int s, const std::vector<int>& targets) {
    return distances_to_targets(solver, mesh_a, s, targets);
  };
  // The vertices with an image (all, but for pfc-dense's largest-component fallback).
  std::vector<char> kept_a, kept_b;
  if (std::count(image.begin(), image.end(), -1) > 0)
    for (int v : image) kept_a.push_back(v >= 0 ? 1 : 0);
  for (const SurfacePoint& p : map.b_to_a)
    if (!has_image(p)) {
      for (const SurfacePoint& q : map.b_to_a) kept_b.push_back(has_image(q) ? 1 : 0);
      break;
    }
  const DenseSubset subset = dense_subset(solver, mesh_a, params.all_up_to, params.samples, kept_a);
  DenseEvaluation ev =
      evaluate_dense_errors(image, truth, sym, subset, diameter, surface_area(mesh_a), to_targets, params);
  ev.coverage = dense_coverage(image, map.b.n_vertices, kept_b);
  ev.tear_threshold = params.tear_threshold;
  ev.n_edges = static_cast<int>(mesh_a.n_edges());
  if (mesh_b) {
    const GeodesicSolver solver_b(*mesh_b, gp);
    const auto torn = count_torn_edges(mesh_a, image, *mesh_b, solver_b, params.tear_threshold * diameter,
                                       params.threads);
    ev.has_tearing = true;
    ev.n_torn = torn.first;
    ev.n_edges = torn.second;
    ev.tearing = torn.second > 0 ? static_cast<double>(torn.first) / torn.second : 0;
    // The truth's isometry; no truth is the identity (one vertex order).
    std::vector<int> identity;
    if (truth.empty() && mesh_b->n_vertices() == mesh_a.n_vertices()) {
      identity.resize(mesh_b->n_vertices());
      for (size_t v = 0; v < identity.size(); ++v) identity[v] = static_cast<int>(v);
    }
    const std::vector<int>& t = truth.empty() ? identity : truth;
    if (!t.empty() && params.isometry_sources > 0) {
      SamplingParams sp;
      sp.count = std::min<int>(params.isometry_sources, static_cast<int>(mesh_b->n_vertices()));
      const std::vector<int> sources = farthest_point_samples(solver_b, *mesh_b, sp, kept_b).samples;
      ev.isometry = truth_isometry(solver, solver_b, t, sources,
                                   std::sqrt(surface_area(mesh_a) / surface_area(*mesh_b)), diameter, params.threads);
      ev.has_isometry = true;
    }
  }
  return ev;
}

std::string dense_evaluation_summary(const DenseEvaluation& ev) {
  char line[320];
  std::snprintf(line, sizeof(line),
                "dense: %d vertices (%s), C = %.4g (%s), within %.3g d_g: %.1f %%, coverage %.1f %%",
                ev.n_evaluated, ev.subset.method.c_str(), ev.C, ev.orientation.c_str(), ev.within_threshold,
                100 * ev.within, 100 * ev.coverage);
  std::string msg = line;
  if (ev.n_without_image > 0) msg += ", " + std::to_string(ev.n_without_image) + " without an image";
  if (ev.has_tearing) {
    std::snprintf(line, sizeof(line), ", tearing %.2f %%", 100 * ev.tearing);
    msg += line;
  }
  if (ev.has_isometry) {
    std::snprintf(line, sizeof(line), "; the truth itself changes distances by %.4g d_g (%.1f %%)",
                  ev.isometry.mean_distortion, 100 * ev.isometry.mean_relative);
    msg += line;
  }
  return msg;
}

}  // namespace pfc
