// Feature points of two poses of one TOSCA animal land on the same places.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <string>

#include "io/mesh_io.h"
#include "eval/repeatability.h"

#include "test_support.h"

using pfc_test::data_available;

TEST_CASE("repeatability: >= 80% of pose-0 features reappear within 5% of d_g in every pose", "[features][slow]") {
  const std::string dir = pfc_test::data_path("tosca/");
  struct Class {
    const char* name;
    std::vector<int> poses;
  };
  const Class classes[] = {{"cat", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}},
                           {"centaur", {1, 2, 3, 4, 5}},
                           {"horse", {5, 6, 7, 10, 14, 15, 17}}};
  const pfc::CurvatureParams cp;
  const pfc::PersistenceParams pp;
  for (const auto& c : classes) {
    if (!data_available(dir + c.name + "0.off")) return;
    const pfc::Mesh m0 = pfc::read_mesh(dir + c.name + "0.off");
    const auto f0 = pfc::detect_features(m0, cp, pp);
    const pfc::GeodesicSolver solver(m0);
    const double dg = pfc::estimate_diameter(solver);
    std::vector<std::vector<double>> dist;
    for (const auto& f : f0) dist.push_back(solver.distances({f.vertex}));
    CHECK(f0.size() >= 15);
    for (int k : c.poses) {
      const pfc::Mesh mk = pfc::read_mesh(dir + c.name + std::to_string(k) + ".off");
      const auto r = pfc::feature_repeatability(f0, dist, pfc::detect_features(mk, cp, pp), 0.05 * dg);
      INFO(c.name << k << ": " << r.n_found << " of " << r.n_features);
      CHECK(r.fraction() >= 0.8);
    }
  }
}
