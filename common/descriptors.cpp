// Feature vectors and feature-to-feature geodesic distances.
#include "descriptors.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <thread>

#include "error.h"

namespace pfc {

double descriptor_scale(const Mesh& mesh) {
  double area = 0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_begin(f);
    const auto a = mesh.point(*it), b = mesh.point(*++it), c = mesh.point(*++it);
    area += 0.5 * ((b - a) % (c - a)).norm();
  }
  return std::sqrt(area);
}

DescriptorResult compute_descriptors(const GeodesicSolver& solver, const Mesh& mesh,
                                const std::vector<int>& features, const std::vector<int>& samples,
                                const DescriptorParams& params) {
  const int n = solver.n_vertices();
  if (n != static_cast<int>(mesh.n_vertices()))
    throw Error("geodesic solver and mesh disagree on the number of vertices");
  for (int v : features)
    if (v < 0 || v >= n) throw Error("feature vertex " + std::to_string(v) + " out of range [0, " + std::to_string(n) + ")");
  for (int v : samples)
    if (v < 0 || v >= n) throw Error("sample vertex " + std::to_string(v) + " out of range [0, " + std::to_string(n) + ")");
  DescriptorResult out;
  out.scale = descriptor_scale(mesh);
  if (!(out.scale > 0)) throw Error("mesh has zero surface area");
  const int nx = static_cast<int>(features.size());
  const int r = static_cast<int>(samples.size());
  out.vectors.assign(nx, std::vector<double>(r));
  std::vector<std::vector<double>> raw(nx, std::vector<double>(nx));  // raw[i][j] = field i at x_j

  auto row = [&](int i) {
    const auto d = solver.distances({features[i]});
    auto& f = out.vectors[i];
    for (int k = 0; k < r; ++k) {
      const double g = d[samples[k]];
      f[k] = g == kUnreachable ? 0.0 : 1.0 / (1.0 + g / out.scale);
    }
    std::sort(f.begin(), f.end());
    for (int j = 0; j < nx; ++j) raw[i][j] = d[features[j]];
  };

  int threads = params.threads > 0 ? params.threads
                                   : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, nx));
  if (threads == 1) {
    for (int i = 0; i < nx; ++i) row(i);
  } else {
    // Rows i = t, t + threads, ... on thread t: each row is computed by the
    // same deterministic code whatever thread runs it.
    std::vector<std::exception_ptr> errors(threads);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        try {
          for (int i = t; i < nx; i += threads) row(i);
        } catch (...) {
          errors[t] = std::current_exception();
        }
      });
    }
    for (auto& th : pool) th.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  out.geodesics.assign(nx, std::vector<double>(nx, 0.0));
  for (int i = 0; i < nx; ++i)
    for (int j = i + 1; j < nx; ++j) {
      const double a = raw[i][j], b = raw[j][i];
      const double g = (a == kUnreachable || b == kUnreachable) ? kUnreachable : 0.5 * (a + b);
      out.geodesics[i][j] = out.geodesics[j][i] = g;
    }
  return out;
}

}  // namespace pfc
