// Benchmark of the geodesic solvers (prints figures; not a test).
//   pfc-bench-geodesic [DATA_DIR]     (default: <source>/../shared/data)
// Accuracy of every method on cat0, centaur0, horse0 against the exact
// reference distances (vertices farther than 10% of the largest distance),
// then speed on cat0: one full single-source field on one thread and on all
// cores, 800-point farthest-point sampling, and the work of pfc-features.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <thread>

#include "matching/features.h"
#include "geometry/geodesic.h"
#include "core/mesh.h"
#include "io/mesh_io.h"
#include "geometry/sample.h"

namespace {

// ../shared/data next to the source tree (this file is <root>/examples/bench_geodesic.cpp).
std::string default_data_dir() {
  std::string f = __FILE__;
  const auto cut = f.rfind("/examples/");
  return (cut == std::string::npos ? std::string(".") : f.substr(0, cut)) + "/../shared/data";
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : default_data_dir();
  const int sources[5] = {0, 1000, 5000, 10000, 15000};
  for (const std::string name : {"cat0", "centaur0", "horse0"}) {
    const pfc::Mesh mesh = pfc::read_mesh(data + "/tosca/" + name + ".off");
    std::ifstream in(data + "/reference/" + name + ".exact_geodesic.txt");
    std::vector<std::vector<double>> ref(5);
    double x[5];
    while (in >> x[0] >> x[1] >> x[2] >> x[3] >> x[4])
      for (int k = 0; k < 5; ++k) ref[k].push_back(x[k]);
    for (auto method : {pfc::GeodesicMethod::FastMarching, pfc::GeodesicMethod::Dijkstra}) {
      pfc::GeodesicParams params;
      params.method = method;
      auto t0 = std::chrono::steady_clock::now();
      pfc::GeodesicSolver solver(mesh, params);
      const double t_build = seconds_since(t0);
      std::vector<double> errs;
      double t_field = 0;
      for (int k = 0; k < 5; ++k) {
        t0 = std::chrono::steady_clock::now();
        auto d = solver.distances({sources[k]});
        t_field += seconds_since(t0);
        const double dmax = *std::max_element(ref[k].begin(), ref[k].end());
        for (size_t i = 0; i < ref[k].size(); ++i)
          if (ref[k][i] > 0.1 * dmax) errs.push_back(std::abs(d[i] - ref[k][i]) / ref[k][i]);
      }
      double mean = 0;
      for (double e : errs) mean += e;
      mean /= errs.size();
      std::sort(errs.begin(), errs.end());
      std::printf("accuracy %-9s %-9s mean %.4f%%  p95 %.4f%%  max %.4f%%  build %.1f ms  field %.2f ms\n",
                  name.c_str(), pfc::to_string(method).c_str(), 100 * mean,
                  100 * errs[errs.size() * 95 / 100], 100 * errs.back(), 1e3 * t_build,
                  1e3 * t_field / 5);
    }
  }

  // Speed on cat0.
  auto t0 = std::chrono::steady_clock::now();
  const pfc::Mesh cat = pfc::read_mesh(data + "/tosca/cat0.off");
  std::printf("\ncat0: %zu vertices; read %.0f ms\n", cat.n_vertices(), 1e3 * seconds_since(t0));
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (auto method : {pfc::GeodesicMethod::FastMarching, pfc::GeodesicMethod::Dijkstra}) {
    t0 = std::chrono::steady_clock::now();
    const pfc::GeodesicSolver solver(cat, {method});
    const double t_build = seconds_since(t0);
    const int n_fields = 40;
    (void)solver.distances({0});  // warm-up (per-thread scratch)
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n_fields; ++k) (void)solver.distances({(k * 697) % solver.n_vertices()});
    const double t_one = seconds_since(t0) / n_fields;
    // All cores: `cores` threads each computing n_fields fields; time per field.
    t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < cores; ++t)
      pool.emplace_back([&, t] {
        for (int k = 0; k < n_fields; ++k)
          (void)solver.distances({(k * 697 + t * 13) % solver.n_vertices()});
      });
    for (auto& th : pool) th.join();
    const double t_all = seconds_since(t0) / (n_fields * cores);
    t0 = std::chrono::steady_clock::now();
    const pfc::Sampling s = pfc::farthest_point_samples(solver, cat, {800});
    const double t_fps = seconds_since(t0);
    std::printf("speed %-9s build %.0f ms | field %.2f ms (1 thread), %.2f ms/field (%d threads) |"
                " 800 samples %.0f ms (covering radius %.3f)\n",
                pfc::to_string(method).c_str(), 1e3 * t_build, 1e3 * t_one, 1e3 * t_all, cores,
                1e3 * t_fps, s.covering_radius);
    // The work of pfc-features (mesh already read): solver + descriptors of
    // 100 feature points against the 800 samples.
    std::vector<int> features;
    for (int k = 0; k < 100; ++k) features.push_back((k * 2789) % solver.n_vertices());
    for (int threads : {1, cores}) {
      t0 = std::chrono::steady_clock::now();
      const pfc::GeodesicSolver fresh(cat, {method});
      const auto d = pfc::compute_descriptors(fresh, cat, features, s.samples, {threads});
      std::printf("      %-9s features: solver + 100 features x 800 samples, %d thread(s): %.0f ms\n",
                  pfc::to_string(method).c_str(), threads, 1e3 * seconds_since(t0));
    }
  }
  return 0;
}
