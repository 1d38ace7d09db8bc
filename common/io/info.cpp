#include "io/info.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "io/atomic_file.h"
#include "geometry/curvature.h"
#include "io/envelope.h"
#include "core/error.h"
#include "io/json_text.h"
#include "io/mesh_io.h"
#include "synthetic/shape.h"

namespace pfc {
namespace {

bool looks_like_json(const std::string& bytes) {
  size_t i = bytes.find_first_not_of(" \t\r\n");
  return i != std::string::npos && (bytes[i] == '{' || bytes[i] == '[');
}

void summarize(const json& v, const std::string& key, int depth, std::ostringstream& os) {
  std::string pad(static_cast<size_t>(depth) * 2, ' ');
  if (v.is_array()) {
    os << pad << key << ": array of " << v.size();
    if (!v.empty() && v[0].is_array()) os << " x " << v[0].size();
    if (!v.empty() && v[0].is_object()) {
      os << " objects {";
      bool first = true;
      for (auto it = v[0].begin(); it != v[0].end(); ++it) {
        os << (first ? "" : ", ") << it.key();
        first = false;
      }
      os << "}";
      if (v.size() <= 12) {
        os << "\n";
        for (const auto& x : v) os << pad << "  " << x.dump() << "\n";
        return;
      }
    } else if (!v.empty() && !v[0].is_structured() && v.size() <= 12) {
      os << " " << v.dump();
    }
    os << "\n";
  } else if (v.is_object()) {
    os << pad << key << ":\n";
    for (auto it = v.begin(); it != v.end(); ++it) summarize(it.value(), it.key(), depth + 1, os);
  } else {
    os << pad << key << ": " << v.dump() << "\n";
  }
}

std::string describe_json(const std::string& path, const std::string& bytes) {
  json doc;
  try {
    doc = parse_json_text(bytes);
  } catch (const Error& e) {
    throw Error("cannot parse '" + path + "' as JSON: " + e.what());
  }
  std::ostringstream os;
  if (doc.is_object() && doc.contains("format")) {
    os << "format: " << doc["format"].dump() << " version " << doc.value("format_version", json("?")).dump()
       << "\n";
    if (doc.contains("producer")) {
      const json& p = doc["producer"];
      os << "producer: " << p.value("tool", std::string("?")) << " " << p.value("version", std::string("?"))
         << "\n";
      if (p.contains("argv")) {
        os << "command:";
        for (const auto& a : p["argv"]) os << " " << (a.is_string() ? a.get<std::string>() : a.dump());
        os << "\n";
      }
      if (p.contains("params")) os << "params: " << p["params"].dump() << "\n";
    }
    if (doc.contains("mesh")) os << "mesh: " << doc["mesh"].dump() << "\n";
    // Warnings first, where a reader sees them (pfc.matches, pfc.evaluation: io/matches.h).
    if (doc.contains("warnings") && doc["warnings"].is_array())
      for (const json& w : doc["warnings"])
        if (w.is_object() && w.contains("message") && w["message"].is_string())
          os << "warning (" << w.value("severity", std::string("note")) << "): " << w["message"].get<std::string>()
             << "\n";
  } else {
    os << "JSON document (not a pfc file: no \"format\" key)\n";
  }
  if (doc.is_object()) {
    for (auto it = doc.begin(); it != doc.end(); ++it) {
      const std::string& k = it.key();
      if (k == "format" || k == "format_version" || k == "producer" || k == "mesh") continue;
      summarize(it.value(), k, 0, os);
    }
  }
  return os.str();
}

std::string describe_mesh(const std::string& path, const std::string& bytes) {
  MeshFile file = parse_mesh(bytes, path);
  const Mesh& mesh = file.mesh;
  std::ostringstream os;
  os << std::setprecision(6);
  MeshInfo info = mesh_info(mesh);
  int n_boundary_loops = 0;
  std::set<int> seen;
  for (auto heh : mesh.halfedges()) {
    if (!mesh.is_boundary(heh) || seen.count(heh.idx())) continue;
    ++n_boundary_loops;
    auto h = heh;
    do {
      seen.insert(h.idx());
      h = mesh.next_halfedge_handle(h);
    } while (h != heh);
  }
  const long V = static_cast<long>(mesh.n_vertices()), E = static_cast<long>(mesh.n_edges()),
             F = static_cast<long>(mesh.n_faces());
  OpenMesh::Vec3d lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (auto vh : mesh.vertices()) {
    lo.minimize(mesh.point(vh));
    hi.maximize(mesh.point(vh));
  }
  os << "mesh: " << V << " vertices, " << E << " edges, " << F << " faces\n";
  os << "fingerprint: " << info.fingerprint << "\n";
  os << "components: " << file.report.n_components << ", boundary loops: " << n_boundary_loops
     << ", unused vertices: " << file.report.n_unused_vertices << "\n";
  os << "Euler characteristic V - E + F: " << (V - E + F) << "\n";
  os << "bounding box: [" << lo[0] << ", " << lo[1] << ", " << lo[2] << "] - [" << hi[0] << ", " << hi[1]
     << ", " << hi[2] << "], diagonal " << (hi - lo).norm() << "\n";
  os << "surface area: " << surface_area(mesh) << ", mean edge length: " << mean_edge_length(mesh) << "\n";
  os << "reading: " << file.report.n_flipped_faces << " faces re-oriented, " << file.report.n_dropped_faces
     << " degenerate or duplicate faces dropped\n";
  for (const auto& kv : file.fields) {
    std::vector<double> v = kv.second;
    std::sort(v.begin(), v.end());
    double mean = 0;
    for (double x : v) mean += x;
    mean /= std::max<size_t>(1, v.size());
    auto q = [&](double t) { return v[static_cast<size_t>(t * (v.size() - 1))]; };
    os << "field " << kv.first << ": min " << v.front() << ", 1% " << q(0.01) << ", median " << q(0.5)
       << ", 99% " << q(0.99) << ", max " << v.back() << ", mean " << mean << "\n";
  }
  return os.str();
}

}  // namespace

std::string describe_file(const std::string& path) {
  const std::string bytes = read_file(path);
  if (looks_like_json(bytes)) return describe_json(path, bytes);
  return describe_mesh(path, bytes);
}

}  // namespace pfc
