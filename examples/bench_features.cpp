// Feature repeatability on TOSCA: for every class, the features of pose 0 and
// of each other pose k (same vertex ids), and the fraction of pose-0 features
// with a feature of pose k (same type) within 5% of pose 0's geodesic
// diameter, measured on pose 0. Prints one row per pose and a summary.
//
//   pfc-bench-features [--data DIR] [--radius R] [--kappa K] [--classes cat,horse]
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <sstream>

#include <CLI/CLI.hpp>

#include "geometry/curvature.h"
#include "geometry/geodesic.h"
#include "io/mesh_io.h"
#include "topology/critical.h"
#include "topology/persistence.h"
#include "eval/repeatability.h"

namespace {

bool g_sqrt = false;

std::vector<pfc::PersistentFeature> features_of(const pfc::Mesh& mesh, const pfc::CurvatureParams& cp,
                                                const pfc::PersistenceParams& pp) {
  if (!g_sqrt) return pfc::detect_features(mesh, cp, pp);
  auto k = pfc::compute_curvature(mesh, cp).gauss;
  for (double& x : k) x = x < 0 ? -std::sqrt(-x) : std::sqrt(x);
  auto pers = pfc::compute_persistence(pfc::process_lower_stars(mesh, k));
  return pfc::select_features(pers, pfc::field_scale(k, pp), pp);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Feature repeatability across the poses of TOSCA classes", "pfc-bench-features");
  std::string data = PFC_DATA_DIR_DEFAULT;
  std::string classes = "cat,centaur,horse";
  pfc::CurvatureParams cp;
  pfc::PersistenceParams pp;
  double within = 0.05;
  app.add_option("--data", data, "TOSCA directory")->capture_default_str();
  app.add_option("--classes", classes, "comma-separated classes")->capture_default_str();
  app.add_option("--radius", cp.radius, "curvature radius (fraction of sqrt(area))")->capture_default_str();
  app.add_option("--degree", cp.degree, "curvature polynomial degree")->capture_default_str();
  app.add_option("--kappa", pp.kappa, "persistence threshold")->capture_default_str();
  app.add_option("--within", within, "match radius, fraction of geodesic diameter")->capture_default_str();
  app.add_flag("--sqrt", g_sqrt, "persistence of sign(K) sqrt|K|");
  int max_poses = 100;
  app.add_option("--max-poses", max_poses, "at most this many poses per class besides pose 0");
  CLI11_PARSE(app, argc, argv);
  const std::map<std::string, std::vector<int>> poses = {
      {"cat", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
      {"centaur", {0, 1, 2, 3, 4, 5}},
      {"horse", {0, 5, 6, 7, 10, 14, 15, 17}}};
  std::stringstream ss(classes);
  std::string cls;
  double total_hit = 0, total_n = 0;
  std::printf("%-10s %5s %5s %5s %8s\n", "pose", "|X0|", "|Xk|", "hit", "fraction");
  while (std::getline(ss, cls, ',')) {
    auto it = poses.find(cls);
    if (it == poses.end()) continue;
    pfc::Mesh m0 = pfc::read_mesh(data + "/" + cls + "0.off");
    auto f0 = features_of(m0, cp, pp);
    pfc::GeodesicSolver solver(m0);
    const double dg = pfc::estimate_diameter(solver);
    std::vector<std::vector<double>> dist;
    for (const auto& f : f0) dist.push_back(solver.distances({f.vertex}));
    double cls_hit = 0, cls_n = 0;
    int n_done = 0;
    for (int k : it->second) {
      if (k == 0) continue;
      if (n_done++ >= max_poses) break;
      pfc::Mesh mk = pfc::read_mesh(data + "/" + cls + std::to_string(k) + ".off");
      auto fk = features_of(mk, cp, pp);
      const int hit = pfc::feature_repeatability(f0, dist, fk, within * dg).n_found;
      std::printf("%-10s %5zu %5zu %5d %8.3f\n", (cls + std::to_string(k)).c_str(), f0.size(), fk.size(), hit,
                  f0.empty() ? 0.0 : double(hit) / f0.size());
      cls_hit += hit;
      cls_n += f0.size();
    }
    std::printf("%-10s fraction %.3f (d_g %.1f)\n", cls.c_str(), cls_n ? cls_hit / cls_n : 0.0, dg);
    total_hit += cls_hit;
    total_n += cls_n;
  }
  std::printf("all        fraction %.3f\n", total_n ? total_hit / total_n : 0.0);
}
