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

// Issue 19: the same surface meshed twice (tosca/<class>0.off at full
// resolution, tosca_5k/<class>0.off remeshed to ~5k vertices on its own)
// must give the same feature points: at least 60 % of the features of one
// meshing have one of the same type on the other within 2 % of d_g (the
// remeshed vertices lie on the full-resolution surface, so the nearest full
// vertex locates a 5k feature to a fraction of a full edge). Measured with the
// area-weighted fit: cat 94 / 90 %, centaur 66 / 78 %, horse 72 / 80 % (full
// -> 5k / 5k -> full). The fit with every vertex weighing 1 (kappa 0.3) gave
// 81 / 88 %, 43 / 62 % and 55 / 78 %: its neighbourhood, grown by rings on the
// 5k mesh, covers about twice the surface there.
TEST_CASE("repeatability: features reappear across two meshings of one surface", "[features][slow]") {
  const std::string full = pfc_test::data_path("tosca/"), remeshed = pfc_test::data_path("tosca_5k/");
  const pfc::CurvatureParams cp;
  const pfc::PersistenceParams pp;
  for (const char* name : {"cat", "centaur", "horse"}) {
    const std::string a = full + name + "0.off", b = remeshed + name + "0.off";
    if (!data_available(a) || !data_available(b)) return;
    const pfc::Mesh mf = pfc::read_mesh(a), m5 = pfc::read_mesh(b);
    const auto ff = pfc::detect_features(mf, cp, pp);
    auto f5 = pfc::detect_features(m5, cp, pp);
    // Each 5k feature as a feature at its nearest full-resolution vertex.
    for (auto& f : f5) {
      const auto p = m5.point(pfc::Mesh::VertexHandle(f.vertex));
      double best = 1e300;
      for (auto vh : mf.vertices()) {
        const double d = (mf.point(vh) - p).sqrnorm();
        if (d < best) best = d, f.vertex = vh.idx();
      }
    }
    const pfc::GeodesicSolver solver(mf);
    const double dg = pfc::estimate_diameter(solver);
    std::vector<std::vector<double>> df, d5;
    for (const auto& f : ff) df.push_back(solver.distances({f.vertex}));
    for (const auto& f : f5) d5.push_back(solver.distances({f.vertex}));
    const auto full_to_5k = pfc::feature_repeatability(ff, df, f5, 0.02 * dg);
    const auto r5k_to_full = pfc::feature_repeatability(f5, d5, ff, 0.02 * dg);
    INFO(name << ": full -> 5k " << full_to_5k.n_found << " of " << full_to_5k.n_features << ", 5k -> full "
              << r5k_to_full.n_found << " of " << r5k_to_full.n_features);
    CHECK(full_to_5k.fraction() >= 0.6);
    CHECK(r5k_to_full.fraction() >= 0.6);
    CHECK(ff.size() >= 50);
    CHECK(f5.size() >= 50);
  }
}
