#include "geometry/normals.h"

namespace pfc {

namespace {

// c_f of face f: (p1 - p0) x (p2 - p0), p0 p1 p2 from the face's halfedge on.
inline OpenMesh::Vec3d face_cross(const Mesh& mesh, Mesh::FaceHandle f, int (&v)[3]) {
  auto h = mesh.halfedge_handle(f);
  v[0] = mesh.to_vertex_handle(h).idx();
  h = mesh.next_halfedge_handle(h);
  v[1] = mesh.to_vertex_handle(h).idx();
  h = mesh.next_halfedge_handle(h);
  v[2] = mesh.to_vertex_handle(h).idx();
  const OpenMesh::Vec3d* p = mesh.points();
  return OpenMesh::cross(p[v[1]] - p[v[0]], p[v[2]] - p[v[0]]);
}

}  // namespace

std::vector<OpenMesh::Vec3d> face_normal_sums(const Mesh& mesh) {
  std::vector<OpenMesh::Vec3d> sum(mesh.n_vertices(), OpenMesh::Vec3d(0, 0, 0));
  for (auto f : mesh.faces()) {
    int v[3];
    const OpenMesh::Vec3d c = face_cross(mesh, f, v);
    sum[static_cast<size_t>(v[0])] += c;
    sum[static_cast<size_t>(v[1])] += c;
    sum[static_cast<size_t>(v[2])] += c;
  }
  return sum;
}

std::vector<OpenMesh::Vec3d> vertex_normals(const Mesh& mesh) {
  std::vector<OpenMesh::Vec3d> n = face_normal_sums(mesh);
  for (OpenMesh::Vec3d& x : n) {
    const double len = x.norm();
    if (len > 0) x /= len;
  }
  return n;
}

OpenMesh::Vec3d face_normal_sum(const Mesh& mesh, Mesh::VertexHandle v) {
  OpenMesh::Vec3d sum(0, 0, 0);
  for (auto f : mesh.vf_range(v)) {
    int ids[3];
    sum += face_cross(mesh, f, ids);
  }
  return sum;
}

}  // namespace pfc
