#pragma once
// The mesh type every pfc algorithm works on.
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

}  // namespace pfc
