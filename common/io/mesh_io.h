#pragma once
// Reading and writing meshes: OFF, OBJ, PLY, STL through OpenMesh, from a
// path or "-" (stdin, format sniffed). Faces are oriented consistently
// before the mesh is built, so vertex ids and topology are those of the file
// (OpenMesh alone would cut the surface open at "complex edges").
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.h"

namespace pfc {

// What reading changed or found, for logs.
struct MeshReadReport {
  int n_flipped_faces = 0;       // faces whose winding was reversed to agree with neighbours
  int n_dropped_faces = 0;       // faces with a repeated vertex, or duplicates of another face
  int n_unused_vertices = 0;     // vertices no face uses (kept, isolated)
  int n_components = 0;          // connected components of the face graph
  bool orientable = true;        // false: some component is non-orientable (Möbius-like)
};

// A mesh and the per-vertex fields stored with it (PLY custom properties; empty for other formats).
struct MeshFile {
  Mesh mesh;
  std::map<std::string, std::vector<double>> fields;  // name -> #V values
  MeshReadReport report;
};

// Reads a mesh; throws pfc::Error with one-line messages on unreadable,
// malformed, empty, non-manifold or non-finite input.
MeshFile read_mesh_file(const std::string& path);
Mesh read_mesh(const std::string& path);
// The same from bytes already read; `path` names the source in messages and
// gives the format by its extension ("-": sniffed from the content).
MeshFile parse_mesh(const std::string& bytes, const std::string& path);
// The format parse_mesh reads `bytes` from `path` in: "off" | "obj" | "ply" |
// "stl" (by the extension, else sniffed from the content).
std::string mesh_format(const std::string& bytes, const std::string& path);
// The format write_mesh writes to `path` in (by the extension; "-" or none:
// "off"). Throws pfc::Error on another extension.
std::string written_mesh_format(const std::string& path);

// The field `name` of `file` (#V values); throws pfc::Error naming `path` if absent.
const std::vector<double>& require_field(const MeshFile& file, const std::string& name,
                                         const std::string& path);

// Writes the mesh as PLY (binary unless `ascii`) with each field as a float
// vertex property, plus `quality` = the field named `quality_field` (if not
// empty) so MeshLab colours by it. Atomic (OUT.tmp, rename); "-" = stdout.
void write_mesh_ply(const std::string& path, const Mesh& mesh,
                    const std::vector<std::pair<std::string, std::vector<double>>>& fields,
                    const std::string& quality_field, bool ascii);

// Writes a plain mesh; the format follows the extension (.off .obj .ply .stl). Atomic.
void write_mesh(const std::string& path, const Mesh& mesh);

}  // namespace pfc
