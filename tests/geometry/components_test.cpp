// Tests of common/geometry/components: components of messy meshes and the
// part of them pfc keeps.
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "geometry/components.h"
#include "geometry/curvature.h"
#include "synthetic/shape.h"
#include "stages/messy_mesh.h"

namespace {

using pfc::Mesh;

double area_of(const Mesh& mesh) { return pfc::surface_area(mesh); }

}  // namespace

TEST_CASE("components: a surface plus 30 islands and 1000 stray vertices keeps the surface") {
  const Mesh surface = pfc::make_creature(0, 3);
  for (bool first : {false, true}) {
    pfc_test::MessyParams mp;
    mp.debris_first = first;
    const Mesh messy = pfc_test::add_debris(surface, mp);
    const int offset = pfc_test::surface_offset(mp);
    const int ns = static_cast<int>(surface.n_vertices());
    pfc_test::MessyParams all_first = mp;
    all_first.debris_first = true;  // then the offset counts every added vertex: 513 of islands + 1000
    REQUIRE(messy.n_vertices() == surface.n_vertices() + 1513);
    REQUIRE(pfc_test::surface_offset(all_first) == 1513);
    const pfc::ComponentRestriction r = pfc::restrict_to_largest_component(messy);
    const pfc::MeshComponents& mc = r.components;
    CHECK(mc.n_components() == 31);
    CHECK(mc.n_stray_vertices == 1000);
    CHECK(mc.lowest_vertex[0] == offset);
    CHECK(mc.n_vertices[0] == ns);
    CHECK(mc.n_faces[0] == static_cast<int>(surface.n_faces()));
    CHECK(mc.area[0] == Approx(area_of(surface)).epsilon(1e-12));
    CHECK(mc.total_area == Approx(area_of(messy)).epsilon(1e-12));
    for (int k = 1; k < mc.n_components(); ++k) CHECK(mc.area[k] <= mc.area[k - 1]);
    // Exactly the surface's vertices are kept, whatever the layout.
    int kept = 0;
    for (int v = 0; v < static_cast<int>(messy.n_vertices()); ++v) {
      const bool on_surface = v >= offset && v < offset + ns;
      CHECK((r.kept[v] != 0) == on_surface);
      kept += r.kept[v];
      if (mc.component[v] < 0) CHECK(messy.is_isolated(Mesh::VertexHandle(v)));
    }
    CHECK(kept == ns);
    const pfc::ComponentSummary& s = r.summary;
    CHECK(s.restricts());
    CHECK(s.n_components == 31);
    CHECK(s.n_kept == 1);
    CHECK(s.kept_lowest_vertex == offset);
    CHECK(s.n_vertices_kept == ns);
    CHECK(s.area_share_kept > 0.9);
    CHECK(s.area_share_kept < 1.0);
    CHECK(s.largest_ignored_ratio > 0);
    CHECK(s.largest_ignored_ratio < 0.05);  // debris: far below kLargeComponentRatio
    CHECK(pfc::kept_area(messy, r.kept) == Approx(area_of(surface)).epsilon(1e-12));
    const std::string line = pfc::component_summary_line(s);
    CHECK(line.find("31 components and 1000 vertices without faces") != std::string::npos);
    CHECK(line.find("ignoring 30 other components") != std::string::npos);
  }
}

TEST_CASE("components: a clean mesh keeps everything and says nothing") {
  const Mesh surface = pfc::make_creature(0, 3);
  const pfc::ComponentRestriction r = pfc::restrict_to_largest_component(surface);
  CHECK_FALSE(r.summary.restricts());
  CHECK(r.summary.area_share_kept == 1.0);
  CHECK(r.summary.largest_ignored_ratio == 0.0);
  CHECK(pfc::component_summary_line(r.summary).empty());
  // The kept area is the sum over all faces, bit for bit (pfc-features' s stays the same).
  CHECK(pfc::kept_area(surface, r.kept) == r.components.total_area);
}

TEST_CASE("components: two bodies are both large; the larger is kept, ties by lowest vertex") {
  const Mesh surface = pfc::make_creature(0, 3);
  const int ns = static_cast<int>(surface.n_vertices());
  {
    const pfc::ComponentRestriction r = pfc::restrict_to_largest_component(pfc_test::two_bodies(surface));
    CHECK(r.summary.n_components == 2);
    CHECK(r.summary.kept_lowest_vertex == 0);  // a tie: the lower ids
    CHECK(r.summary.largest_ignored_ratio == Approx(1.0));
    CHECK(r.summary.largest_ignored_ratio >= pfc::kLargeComponentRatio);
    CHECK(r.summary.area_share_kept == Approx(0.5));
  }
  {
    // The second body 1.2 times larger: it is kept.
    const pfc::ComponentRestriction r = pfc::restrict_to_largest_component(pfc_test::two_bodies(surface, 1.2));
    CHECK(r.summary.kept_lowest_vertex == ns);
    CHECK(r.summary.largest_ignored_ratio == Approx(1 / 1.44).epsilon(1e-9));
  }
}

TEST_CASE("components: a mesh of stray vertices only keeps nothing") {
  Mesh mesh;
  for (int k = 0; k < 5; ++k) mesh.add_vertex(Mesh::Point(k, 0, 0));
  const pfc::ComponentRestriction r = pfc::restrict_to_largest_component(mesh);
  CHECK(r.summary.n_components == 0);
  CHECK(r.summary.n_kept == 0);
  CHECK(r.summary.n_stray_vertices == 5);
  CHECK(r.summary.restricts());
  for (char k : r.kept) CHECK(k == 0);
  CHECK(pfc::component_summary_line(r.summary).find("no face") != std::string::npos);
}
