#pragma once
// The mesh type every pfc algorithm works on, and its plain-array form.
#include <array>
#include <string>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace pfc {

struct MeshTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;   // positions in mesh units, double precision
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};

// A triangle mesh; vertex ids are 0-based and equal those of the file it was read from.
using Mesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

// A face as three 0-based vertex ids in its winding (counter-clockwise seen from outside).
using Triangle = std::array<int, 3>;

// The positions of all vertices (#V, by vertex id; mesh units).
std::vector<Mesh::Point> mesh_points(const Mesh& mesh);

// The faces (#F, by face id, deleted faces skipped), each from its halfedge
// on. Throws Error "<what>: face f is not a triangle" ("face f ..." when
// `what` is empty).
std::vector<Triangle> mesh_triangles(const Mesh& mesh, const std::string& what = "");

// Adds `triangles` to `mesh`, whose vertices are there already, in order.
// Returns the index of the first triangle OpenMesh refuses (it would make the
// mesh non-manifold; nothing after it is added), or -1 when all are added.
int add_triangles(Mesh& mesh, const std::vector<Triangle>& triangles);

// The mesh of `points` and `triangles`. Throws Error "<what>: internal error:
// face (a, b, c) makes the mesh non-manifold" if a triangle cannot be added.
Mesh mesh_from_triangles(const std::vector<Mesh::Point>& points, const std::vector<Triangle>& triangles,
                         const std::string& what);

}  // namespace pfc
