// GCC 12 warns falsely inside OpenMesh's add_vertex (the point property is
// default-constructed, then set); the warning's location is in libstdc++'s
// allocator, so it can only be silenced before the headers are read.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "core/mesh.h"

#include "core/error.h"

namespace pfc {

std::vector<Mesh::Point> mesh_points(const Mesh& mesh) {
  std::vector<Mesh::Point> p;
  p.reserve(mesh.n_vertices());
  for (auto vh : mesh.all_vertices()) p.push_back(mesh.point(vh));
  return p;
}

std::vector<Triangle> mesh_triangles(const Mesh& mesh, const std::string& what) {
  std::vector<Triangle> tris;
  tris.reserve(mesh.n_faces());
  for (auto fh : mesh.faces()) {
    Triangle t{};
    int k = 0;
    for (auto vh : mesh.fv_range(fh)) {
      if (k < 3) t[k] = vh.idx();
      ++k;
    }
    if (k != 3)
      throw Error((what.empty() ? std::string() : what + ": ") + "face " + std::to_string(fh.idx()) +
                  " is not a triangle");
    tris.push_back(t);
  }
  return tris;
}

int add_triangles(Mesh& mesh, const std::vector<Triangle>& triangles) {
  for (size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& t = triangles[f];
    if (!mesh.add_face(Mesh::VertexHandle(t[0]), Mesh::VertexHandle(t[1]), Mesh::VertexHandle(t[2])).is_valid())
      return static_cast<int>(f);
  }
  return -1;
}

Mesh mesh_from_triangles(const std::vector<Mesh::Point>& points, const std::vector<Triangle>& triangles,
                         const std::string& what) {
  Mesh mesh;
  mesh.reserve(points.size(), triangles.size() * 3 / 2 + points.size() / 2 + 16, triangles.size());  // E <= 3F/2 + boundary/2
  for (const Mesh::Point& p : points) mesh.add_vertex(p);
  const int bad = add_triangles(mesh, triangles);
  if (bad >= 0) {
    const Triangle& t = triangles[static_cast<size_t>(bad)];
    throw Error(what + ": internal error: face (" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
                std::to_string(t[2]) + ") makes the mesh non-manifold");
  }
  return mesh;
}

}  // namespace pfc
