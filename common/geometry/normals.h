#pragma once
// Area-weighted vertex normals. A face f with vertices p0 p1 p2 (its winding,
// from the face's halfedge on) contributes c_f = (p1 - p0) x (p2 - p0), that is
// 2 x area x unit normal (mesh units^2), to each of its three vertices; a
// vertex's normal is the sum of its faces' c_f, made unit length or not.
//
// Floating-point sums depend on their order, so there are two: over all faces
// in id order (face_normal_sums, vertex_normals), and around one vertex in
// OpenMesh's circulator order (face_normal_sum). The two can differ in the
// last bits; each caller keeps the one it was built on.
#include <vector>

#include "core/mesh.h"

namespace pfc {

// #V sums of the incident faces' c_f, accumulated over faces 0..#F-1; zero at
// isolated vertices; not normalised (length = 2 x area of the faces around).
std::vector<OpenMesh::Vec3d> face_normal_sums(const Mesh& mesh);

// face_normal_sums() divided by their lengths: #V unit vectors, zero where the sum is zero.
std::vector<OpenMesh::Vec3d> vertex_normals(const Mesh& mesh);

// The sum of c_f over the faces around `v`, in the order of mesh.vf_range(v); not normalised.
OpenMesh::Vec3d face_normal_sum(const Mesh& mesh, Mesh::VertexHandle v);

}  // namespace pfc
