#include "io/map.h"

#include <cmath>

#include "core/error.h"

namespace pfc {
namespace {

json direction_to_json(const std::vector<SurfacePoint>& points) {
  json vertex = json::array(), face = json::array(), bary = json::array();
  for (const SurfacePoint& p : points) {
    vertex.push_back(p.vertex);
    face.push_back(p.face);
    bary.push_back(json::array({p.bary[0], p.bary[1], p.bary[2]}));
  }
  return json{{"vertex", vertex}, {"face", face}, {"barycentric", bary}};
}

// One direction: `n` points on the target mesh `target`.
std::vector<SurfacePoint> direction_from_json(const json& d, const std::string& key, int n,
                                              const MeshInfo& target, const std::string& path) {
  if (!d.is_object()) refuse(path, "\"" + key + "\" is not an object");
  const json& vertex = require(d, "vertex", path);
  const json& face = require(d, "face", path);
  const json& bary = require(d, "barycentric", path);
  const size_t un = static_cast<size_t>(n);
  if (!vertex.is_array() || vertex.size() != un || !face.is_array() || face.size() != un ||
      !bary.is_array() || bary.size() != un)
    refuse(path, "\"" + key + "\" must hold " + std::to_string(n) +
           " entries in \"vertex\", \"face\" and \"barycentric\" (one per vertex of the source mesh)");
  std::vector<SurfacePoint> points(un);
  for (size_t i = 0; i < un; ++i) {
    SurfacePoint& p = points[i];
    const std::string at = key + "[" + std::to_string(i) + "]";
    p.vertex = integer_of(vertex[i], key + ".vertex", path);
    p.face = integer_of(face[i], key + ".face", path);
    const json& b = bary[i];
    if (p.vertex == -1 || p.face == -1) {  // no image: only as the triple -1, -1, [0, 0, 0]
      if (p.vertex != -1 || p.face != -1 || b != json::array({0, 0, 0}))
        refuse(path, at + ": a point without an image must be vertex -1, face -1, barycentric [0, 0, 0]");
      p.bary = {0, 0, 0};
      continue;
    }
    if (p.vertex < 0 || p.vertex >= target.n_vertices)
      refuse(path, at + ": vertex " + std::to_string(p.vertex) + " out of range [0, " +
             std::to_string(target.n_vertices) + ")");
    if (p.face < 0 || p.face >= target.n_faces)
      refuse(path, at + ": face " + std::to_string(p.face) + " out of range [0, " + std::to_string(target.n_faces) +
             ")");
    if (!b.is_array() || b.size() != 3) refuse(path, at + ": \"barycentric\" must be [u, v, w]");
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      if (!b[k].is_number()) refuse(path, at + ": barycentric coordinate is not a number");
      p.bary[k] = b[k].get<double>();
      if (!std::isfinite(p.bary[k])) refuse(path, at + ": barycentric coordinate is not finite");
      sum += p.bary[k];
    }
    if (std::abs(sum - 1) > 1e-6)
      refuse(path, at + ": barycentric coordinates sum to " + std::to_string(sum) + ", not 1");
  }
  return points;
}

}  // namespace

json map_to_json(const DenseMap& map, const Producer& producer) {
  json doc = make_envelope("pfc.map", 1, producer, nullptr);
  doc["meshes"] = json{{"a", to_json(map.a)}, {"b", to_json(map.b)}};
  doc["orientation"] = map.orientation;
  doc["method"] = map.method;
  doc["a_to_b"] = direction_to_json(map.a_to_b);
  doc["b_to_a"] = direction_to_json(map.b_to_a);
  if (!map.warnings.empty()) doc["warnings"] = map.warnings;
  return doc;
}

void write_map(const std::string& path, const DenseMap& map, const Producer& producer) {
  if (map.orientation != "direct" && map.orientation != "mirrored")
    throw Error("pfc.map: orientation must be \"direct\" or \"mirrored\", not \"" + map.orientation + "\"");
  if (map.a_to_b.size() != static_cast<size_t>(map.a.n_vertices) ||
      map.b_to_a.size() != static_cast<size_t>(map.b.n_vertices))
    throw Error("pfc.map: a map direction does not hold one point per vertex");
  write_document(path, map_to_json(map, producer));
}

DenseMap read_map(const std::string& path) {
  const json doc = read_document(path, "pfc.map", 1);
  DenseMap map;
  const json& meshes = require(doc, "meshes", path);
  map.a = mesh_info_from_json(require(meshes, "a", path), path);
  map.b = mesh_info_from_json(require(meshes, "b", path), path);
  const json& o = require(doc, "orientation", path);
  if (!o.is_string()) refuse(path, "\"orientation\" is not a string");
  map.orientation = o.get<std::string>();
  if (map.orientation != "direct" && map.orientation != "mirrored")
    refuse(path, "unknown \"orientation\" \"" + map.orientation + "\" (expected direct or mirrored)");
  if (doc.contains("method")) map.method = doc["method"];
  map.a_to_b = direction_from_json(require(doc, "a_to_b", path), "a_to_b", map.a.n_vertices, map.b, path);
  map.b_to_a = direction_from_json(require(doc, "b_to_a", path), "b_to_a", map.b.n_vertices, map.a, path);
  if (doc.contains("warnings")) {
    if (!doc["warnings"].is_array()) refuse(path, "\"warnings\" is not an array");
    map.warnings = doc["warnings"];
  }
  return map;
}

}  // namespace pfc
