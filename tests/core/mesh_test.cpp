#include "core/mesh.h"

#include <catch2/catch.hpp>

#include "core/error.h"
#include "synthetic/shape.h"

using namespace pfc;

TEST_CASE("mesh: points and triangles rebuild the same mesh") {
  const Mesh mesh = make_torus(2.0, 0.5, 12, 8);
  const std::vector<Mesh::Point> pts = mesh_points(mesh);
  const std::vector<Triangle> tris = mesh_triangles(mesh);
  REQUIRE(pts.size() == mesh.n_vertices());
  REQUIRE(tris.size() == mesh.n_faces());
  const Mesh back = mesh_from_triangles(pts, tris, "test");
  REQUIRE(back.n_vertices() == mesh.n_vertices());
  REQUIRE(back.n_edges() == mesh.n_edges());
  CHECK(mesh_triangles(back) == tris);  // same faces, same winding, same first vertex
  CHECK(mesh_points(back) == pts);
}

TEST_CASE("mesh: a triangle that would make the mesh non-manifold is refused with its index") {
  const std::vector<Mesh::Point> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  // Three faces on edge 0-1 (the third has it in the same direction as the first).
  const std::vector<Triangle> tris = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  Mesh mesh;
  for (const auto& p : pts) mesh.add_vertex(p);
  CHECK(add_triangles(mesh, {tris[0], tris[1]}) == -1);
  Mesh again;
  for (const auto& p : pts) again.add_vertex(p);
  CHECK(add_triangles(again, tris) == 2);
  CHECK(again.n_faces() == 2);
  CHECK_THROWS_WITH(mesh_from_triangles(pts, tris, "degrade"),
                    "degrade: internal error: face (0, 1, 4) makes the mesh non-manifold");
}
