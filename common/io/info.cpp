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

// pfc.map: per direction the number of points, the coverage (share of the
// target's vertices that are the nearest vertex of some image), the count of
// vertices without an image (vertex -1, when there are any) and the method's
// summary, instead of the raw arrays.
void describe_map(const json& doc, std::ostringstream& os) {
  os << "orientation: " << doc.value("orientation", json("?")).dump() << "\n";
  if (doc.contains("method") && doc["method"].is_object()) {
    const json& m = doc["method"];
    os << "method:";
    for (auto it = m.begin(); it != m.end(); ++it)
      if (!it.value().is_structured()) os << " " << it.key() << "=" << it.value().dump();
    os << "\n";
    for (auto it = m.begin(); it != m.end(); ++it)
      if (it.value().is_structured()) summarize(it.value(), it.key(), 1, os);
  }
  const json meshes = doc.value("meshes", json::object());
  for (const char* dir : {"a_to_b", "b_to_a"}) {
    if (!doc.contains(dir) || !doc[dir].is_object() || !doc[dir].contains("vertex")) continue;
    const json& v = doc[dir]["vertex"];
    const std::string target = std::string(dir) == "a_to_b" ? "b" : "a";
    long n_target = meshes.contains(target) ? meshes[target].value("n_vertices", 0L) : 0L;
    std::vector<char> hit(static_cast<size_t>(std::max(0L, n_target)), 0);
    long n_hit = 0, n_none = 0;
    for (const auto& x : v)
      if (x.is_number_integer()) {
        long id = x.get<long>();
        if (id == -1) ++n_none;
        if (id >= 0 && id < n_target && !hit[static_cast<size_t>(id)]) hit[static_cast<size_t>(id)] = 1, ++n_hit;
      }
    os << dir << ": " << v.size() << " points, coverage " << std::setprecision(4)
       << (n_target > 0 ? static_cast<double>(n_hit) / static_cast<double>(n_target) : 0.0) << " (" << n_hit
       << " of " << n_target << " vertices of " << target << " are an image)";
    if (n_none > 0) os << ", " << n_none << " vertices without an image";
    os << "\n";
  }
}

// pfc.evaluation with a "dense" block: its figures on one line and the
// cumulative curve every 0.05 d_g, before the generic listing.
void describe_dense_evaluation(const json& d, std::ostringstream& os) {
  auto num = [&](const char* key) {
    std::ostringstream v;
    v << std::setprecision(4);
    if (d.contains(key) && d[key].is_number()) v << d[key].get<double>(); else v << "?";
    return v.str();
  };
  os << "dense: C = " << num("C") << " (" << d.value("orientation", std::string("?")) << ", C_truth "
     << num("C_truth");
  if (d.contains("C_symmetric")) os << ", C_symmetric " << num("C_symmetric");
  os << "), mean error / sqrt(area) = " << num("mean_error_sqrt_area") << ", within 0.05 d_g "
     << num("within_0.05") << ", coverage " << num("coverage");
  if (d.contains("tearing") && d["tearing"].is_object() && d["tearing"].contains("share") &&
      d["tearing"]["share"].is_number())
    os << ", tearing " << std::setprecision(4) << d["tearing"]["share"].get<double>();
  if (d.contains("truth_isometry") && d["truth_isometry"].is_object() &&
      d["truth_isometry"].contains("mean_distortion") && d["truth_isometry"]["mean_distortion"].is_number()) {
    const json& t = d["truth_isometry"];
    os << ", the truth changes distances by " << std::setprecision(4) << t["mean_distortion"].get<double>() << " d_g";
    if (t.contains("mean_relative") && t["mean_relative"].is_number())
      os << " (" << std::setprecision(3) << 100 * t["mean_relative"].get<double>() << " %)";
  }
  os << "; " << d.value("n_evaluated", 0) << " vertices evaluated";
  if (d.contains("subset") && d["subset"].is_object())
    os << " (" << d["subset"].value("method", std::string("?")) << ")";
  os << "\n";
  if (d.contains("cumulative") && d["cumulative"].is_array()) {
    os << "dense cumulative (threshold d_g: share):";
    for (const auto& c : d["cumulative"])
      if (c.is_array() && c.size() == 2 && c[0].is_number() && c[1].is_number()) {
        const double x = c[0].get<double>();
        if (std::fabs(x * 20 - std::round(x * 20)) < 1e-9)
          os << " " << std::setprecision(3) << x << ": " << std::setprecision(3) << c[1].get<double>();
      }
    os << "\n";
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
    if (doc.contains("summary") && doc["summary"].is_object() && doc["summary"].contains("orientation")) {
      // The orientation record of a Σ3 (matching/orientation_result.h), in one line.
      const json& o = doc["summary"]["orientation"];
      const json& tv = o.value("triple_votes", json::object());
      const json& ov = o.value("observer_views", json::object());
      auto bad = [&](const char* k) {
        const json& v = ov.value(k, json::object());
        return std::to_string(v.value("bad", 0)) + "/" + std::to_string(v.value("bad", 0) + v.value("good", 0));
      };
      os << "orientation: " << o.value("kept", std::string("?")) << " kept, margin " << o.value("margin", 0.0)
         << " (triple votes " << tv.value("agree", 0) << " agree / " << tv.value("disagree", 0)
         << " disagree; bad observer views direct " << bad("direct") << ", mirrored " << bad("mirrored") << "); "
         << (o.value("mixed", false) ? "mixed: " + std::to_string(o.value("dropped", json::array()).size()) +
                                           " pair(s) inconsistent with it dropped"
                                     : std::string("not mixed"))
         << "\n";
    }
    if (doc.contains("summary") && doc["summary"].is_object() && doc["summary"].contains("map_pairs") &&
        doc["summary"]["map_pairs"].is_object()) {
      // What pfc-pair added (dense/pair.h).
      const json& mp = doc["summary"]["map_pairs"];
      os << "pairs read off the dense map: " << mp.value("n_added", 0) << " added to Σ3's " << mp.value("n_sigma3", 0)
         << " (radius " << mp.value("radius", 0.0) << " sqrt(area), origin \"dense\")";
      if (mp.value("n_dropped", 0) > 0)
        os << "; " << mp.value("n_dropped", 0) << " of Σ3's left out (the map contradicted them and was made without them)";
      if (mp.value("n_replaced", 0) > 0)
        os << "; " << mp.value("n_replaced", 0)
           << " of Σ3's replaced by the map's pair of one of their points (the map did not confirm them)";
      if (mp.value("n_withheld", 0) > 0 || (mp.contains("withheld_because") && mp["withheld_because"].is_array() &&
                                             !mp["withheld_because"].empty())) {
        os << "; " << mp.value("n_withheld", 0) << " withheld (the map disagrees with Σ3 as a whole:";
        if (mp.contains("withheld_because") && mp["withheld_because"].is_array())
          for (const json& c : mp["withheld_because"])
            if (c.is_string()) os << " " << c.get<std::string>();
        os << ")";
      }
      if (mp.value("n_reversed", 0) > 0 || mp.value("n_sigma3_reversed", 0) > 0)
        os << "; where the map turns over: " << mp.value("n_reversed", 0) << " left out, "
           << mp.value("n_sigma3_reversed", 0) << " of Σ3's";
      os << "\n";
    }
  } else {
    os << "JSON document (not a pfc file: no \"format\" key)\n";
  }
  const bool is_map = doc.is_object() && doc.value("format", json("")) == "pfc.map";
  if (is_map) describe_map(doc, os);
  if (doc.is_object() && doc.value("format", json("")) == "pfc.evaluation" && doc.contains("dense") &&
      doc["dense"].is_object())
    describe_dense_evaluation(doc["dense"], os);
  if (doc.is_object()) {
    for (auto it = doc.begin(); it != doc.end(); ++it) {
      const std::string& k = it.key();
      if (k == "format" || k == "format_version" || k == "producer" || k == "mesh") continue;
      if (is_map && (k == "a_to_b" || k == "b_to_a" || k == "method" || k == "orientation")) continue;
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
