#include "geometry/normals.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "synthetic/shape.h"

using namespace pfc;

TEST_CASE("normals: an icosphere's unit normals point outward along the radius") {
  const Mesh mesh = make_icosphere(2.0, 3);
  const std::vector<OpenMesh::Vec3d> n = vertex_normals(mesh);
  REQUIRE(n.size() == mesh.n_vertices());
  for (auto vh : mesh.vertices()) {
    const OpenMesh::Vec3d radial = mesh.point(vh).normalized();
    CHECK(n[vh.idx()].norm() == Approx(1.0));
    CHECK(OpenMesh::dot(n[vh.idx()], radial) > 0.999);
  }
}

TEST_CASE("normals: the sums are twice the area around each vertex, in either order") {
  const Mesh mesh = make_torus(2.0, 0.5, 24, 12);
  const std::vector<OpenMesh::Vec3d> sums = face_normal_sums(mesh);
  double total = 0, area = 0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const auto a = mesh.point(*it), b = mesh.point(*++it), c = mesh.point(*++it);
    area += 0.5 * OpenMesh::cross(b - a, c - a).norm();
  }
  for (auto vh : mesh.vertices()) {
    const OpenMesh::Vec3d one = face_normal_sum(mesh, vh);
    for (int k = 0; k < 3; ++k) CHECK(one[k] == Approx(sums[vh.idx()][k]).margin(1e-12));
    double ring = 0;  // twice the area of the faces around
    for (auto f : mesh.vf_range(vh)) {
      auto it = mesh.cfv_iter(f);
      const auto a = mesh.point(*it), b = mesh.point(*++it), c = mesh.point(*++it);
      ring += OpenMesh::cross(b - a, c - a).norm();
    }
    CHECK(sums[vh.idx()].norm() <= ring * (1 + 1e-12));  // equal only where the faces are coplanar
    CHECK(sums[vh.idx()].norm() > 0.9 * ring);
    total += ring;
  }
  CHECK(total == Approx(6 * area));  // each face counted at its three vertices
}

TEST_CASE("normals: an isolated vertex has a zero normal") {
  Mesh mesh = make_icosphere(1.0, 1);
  const auto lone = mesh.add_vertex(Mesh::Point(5, 5, 5));
  CHECK(vertex_normals(mesh)[lone.idx()] == OpenMesh::Vec3d(0, 0, 0));
  CHECK(face_normal_sums(mesh)[lone.idx()] == OpenMesh::Vec3d(0, 0, 0));
  CHECK(face_normal_sum(mesh, lone) == OpenMesh::Vec3d(0, 0, 0));
}
