// Benchmark of the geodesic solvers (prints figures; not a test).
//   pfc-bench-geodesic [DATA_DIR]
// Accuracy of every method on cat0, centaur0, horse0 against the exact
// reference distances, and speed on cat0.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include "geodesic.h"
#include "mesh.h"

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
    pfc::Mesh mesh;
    if (!OpenMesh::IO::read_mesh(mesh, data + "/tosca/" + name + ".off")) {
      std::fprintf(stderr, "cannot read %s\n", name.c_str());
      return 1;
    }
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
      std::printf("%-9s %-9s mean %.4f%%  p95 %.4f%%  max %.4f%%  build %.1f ms  field %.2f ms\n",
                  name.c_str(), pfc::to_string(method).c_str(), 100 * mean,
                  100 * errs[errs.size() * 95 / 100], 100 * errs.back(), 1e3 * t_build,
                  1e3 * t_field / 5);
    }
  }
  return 0;
}
