#pragma once
// The JSON envelope shared by every intermediate pfc file, and the one place
// that reads, checks and writes such files.
//
//   { "format": "pfc.features", "format_version": "1.0",
//     "producer": { "tool": "pfc-persistence", "version": "0.1.0",
//                   "argv": [...], "params": {...} },
//     "mesh": { "n_vertices": 27894, "n_faces": 55712, "fingerprint": "…" },
//     ...payload... }
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/mesh.h"

namespace pfc {

using json = nlohmann::json;

// What identifies a mesh: counts and a hash of positions (rounded to float32,
// the precision of PLY files between stages) and faces.
struct MeshInfo {
  int n_vertices = 0;
  int n_faces = 0;
  std::string fingerprint;  // 16 hex digits
};
MeshInfo mesh_info(const Mesh& mesh);
json to_json(const MeshInfo& info);
// A mesh block read back (to_json's inverse), refused (pfc::Error, naming
// the file at `path`) when a key is missing or of the wrong type.
MeshInfo mesh_info_from_json(const json& block, const std::string& path);

// Who wrote a file: tool name ("pfc-critical"), the command line, the parameters.
struct Producer {
  std::string tool;
  std::vector<std::string> argv;
  json params = json::object();
};

// A new document of `format` at major version `major` (minor 0), with the
// producer block and, when `mesh` is given, the mesh block.
json make_envelope(const std::string& format, int major, const Producer& producer,
                   const MeshInfo* mesh);

// Reads a pfc JSON document from a path or "-" (stdin). Refuses (pfc::Error)
// unreadable or malformed JSON, a different format, a newer major version.
// Unknown keys are ignored.
json read_document(const std::string& path, const std::string& format, int major);

// Refuses (pfc::Error) a document whose mesh block is not `mesh`.
void check_mesh(const json& doc, const MeshInfo& mesh, const std::string& path);
// The same for a mesh block already read (`recorded`, e.g. one side of a pfc.matches file).
void check_mesh(const MeshInfo& recorded, const MeshInfo& mesh, const std::string& path);

// Writes `doc` to a path (atomically: OUT.tmp then rename) or "-" (stdout).
void write_document(const std::string& path, const json& doc);

// Typed access with a clear error naming the file and the key.
const json& require(const json& obj, const std::string& key, const std::string& path);
// Refuses (pfc::Error) the file: "<file name>: <what>".
[[noreturn]] void refuse(const std::string& path, const std::string& what);
// `v` (the value of `key`) as a number / an integer, or refused naming the key.
double number_of(const json& v, const std::string& key, const std::string& path);
int integer_of(const json& v, const std::string& key, const std::string& path);

}  // namespace pfc
