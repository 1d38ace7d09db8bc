#include "io/envelope.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "io/atomic_file.h"
#include "core/error.h"
#include "io/json_text.h"

namespace pfc {
namespace {

// FNV-1a, 64 bit.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void add(T v) {
    add(&v, sizeof(v));
  }
};

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// "[json.exception.parse_error.101] parse error at ..." -> "parse error at ..."
std::string strip_json_prefix(const std::string& what) {
  if (!what.empty() && what[0] == '[') {
    size_t close = what.find("] ");
    if (close != std::string::npos) return what.substr(close + 2);
  }
  return what;
}

int parse_major(const json& v) {
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    char* end = nullptr;
    long major = std::strtol(s.c_str(), &end, 10);
    if (end != s.c_str() && (*end == '.' || *end == 0) && major >= 0) return static_cast<int>(major);
  } else if (v.is_number_integer()) {
    return v.get<int>();
  }
  return -1;
}

// Pretty JSON for people reading intermediate files: objects one key per
// line, arrays of scalars (and arrays of such arrays' rows) on one line.
void dump_pretty(const json& v, int depth, std::string& out) {
  auto indent = [&](int d) { out.append(static_cast<size_t>(d) * 2, ' '); };
  auto is_flat = [](const json& a) {
    for (const auto& x : a)
      if (x.is_structured()) return false;
    return true;
  };
  if (v.is_object()) {
    if (v.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    size_t i = 0;
    for (auto it = v.begin(); it != v.end(); ++it, ++i) {
      indent(depth + 1);
      append_json_compact(json(it.key()), out);
      out += ": ";
      dump_pretty(it.value(), depth + 1, out);
      out += i + 1 < v.size() ? ",\n" : "\n";
    }
    indent(depth);
    out += "}";
  } else if (v.is_array()) {
    if (is_flat(v)) {
      append_json_compact(v, out);
      return;
    }
    out += "[\n";
    for (size_t i = 0; i < v.size(); ++i) {
      indent(depth + 1);
      dump_pretty(v[i], depth + 1, out);
      out += i + 1 < v.size() ? ",\n" : "\n";
    }
    indent(depth);
    out += "]";
  } else {
    append_json_compact(v, out);
  }
}

}  // namespace

MeshInfo mesh_info(const Mesh& mesh) {
  MeshInfo info;
  info.n_vertices = static_cast<int>(mesh.n_vertices());
  info.n_faces = static_cast<int>(mesh.n_faces());
  Fnv fnv;
  fnv.add(static_cast<std::int64_t>(info.n_vertices));
  fnv.add(static_cast<std::int64_t>(info.n_faces));
  // Positions rounded to float32: PLY files between stages store float32.
  for (auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    for (int k = 0; k < 3; ++k) fnv.add(static_cast<float>(p[k]));
  }
  for (auto fh : mesh.faces()) {
    for (auto vh : mesh.fv_range(fh)) fnv.add(static_cast<std::int32_t>(vh.idx()));
  }
  info.fingerprint = hex16(fnv.h);
  return info;
}

json to_json(const MeshInfo& info) {
  return json{{"n_vertices", info.n_vertices},
              {"n_faces", info.n_faces},
              {"fingerprint", info.fingerprint}};
}

json make_envelope(const std::string& format, int major, const Producer& producer,
                   const MeshInfo* mesh) {
  json doc = json::object();
  doc["format"] = format;
  doc["format_version"] = std::to_string(major) + ".0";
  doc["producer"] = json{{"tool", producer.tool},
                         {"version", PFC_VERSION},
                         {"argv", producer.argv},
                         {"params", producer.params}};
  if (mesh) doc["mesh"] = to_json(*mesh);
  return doc;
}

json read_document(const std::string& path, const std::string& format, int major) {
  const std::string name = file_name(path);
  const std::string bytes = read_file(path);
  if (bytes.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error(name + " is empty (expected a " + format + " JSON file)");
  json doc;
  try {
    doc = parse_json_text(bytes);
  } catch (const Error& e) {
    throw Error("cannot parse " + name + " as JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string())
    throw Error(name + " is not a pfc file (no \"format\" key); expected " + format);
  const std::string got = doc["format"].get<std::string>();
  if (got != format)
    throw Error(name + " is a " + got + " file, expected " + format);
  const int got_major = doc.contains("format_version") ? parse_major(doc["format_version"]) : -1;
  if (got_major < 0) throw Error(name + " has no valid \"format_version\"");
  if (got_major != major)
    throw Error(name + " has " + format + " version " + doc["format_version"].dump() +
                ", this tool reads major version " + std::to_string(major));
  return doc;
}

void check_mesh(const json& doc, const MeshInfo& mesh, const std::string& path) {
  const std::string name = file_name(path);
  if (!doc.contains("mesh") || !doc["mesh"].is_object())
    throw Error(name + " has no \"mesh\" block to check against the mesh");
  const json& m = doc["mesh"];
  std::string fp = m.contains("fingerprint") && m["fingerprint"].is_string()
                       ? m["fingerprint"].get<std::string>()
                       : std::string();
  int nv = m.contains("n_vertices") && m["n_vertices"].is_number_integer() ? m["n_vertices"].get<int>() : -1;
  int nf = m.contains("n_faces") && m["n_faces"].is_number_integer() ? m["n_faces"].get<int>() : -1;
  if (fp != mesh.fingerprint || nv != mesh.n_vertices || nf != mesh.n_faces) {
    throw Error(name + " was made for another mesh (" + std::to_string(nv) + " vertices, " +
                std::to_string(nf) + " faces, fingerprint " + fp + "; this mesh: " +
                std::to_string(mesh.n_vertices) + " vertices, " + std::to_string(mesh.n_faces) +
                " faces, fingerprint " + mesh.fingerprint + ")");
  }
}

void check_mesh(const MeshInfo& recorded, const MeshInfo& mesh, const std::string& path) {
  check_mesh(json{{"mesh", to_json(recorded)}}, mesh, path);
}

void write_document(const std::string& path, const json& doc) {
  std::string bytes;
  try {
    dump_pretty(doc, 0, bytes);
  } catch (const json::exception& e) {
    throw Error("cannot encode output: " + strip_json_prefix(e.what()));
  }
  bytes += '\n';
  write_file_atomic(path, bytes);
}

const json& require(const json& obj, const std::string& key, const std::string& path) {
  if (!obj.is_object() || !obj.contains(key)) throw Error(file_name(path) + " lacks the key \"" + key + "\"");
  return obj[key];
}

MeshInfo mesh_info_from_json(const json& m, const std::string& path) {
  if (!m.is_object()) refuse(path, "mesh block is not an object");
  MeshInfo info;
  info.n_vertices = integer_of(require(m, "n_vertices", path), "n_vertices", path);
  info.n_faces = integer_of(require(m, "n_faces", path), "n_faces", path);
  if (info.n_vertices < 0 || info.n_faces < 0) refuse(path, "negative mesh counts");
  const json& fp = require(m, "fingerprint", path);
  if (!fp.is_string()) refuse(path, "\"fingerprint\" is not a string");
  info.fingerprint = fp.get<std::string>();
  return info;
}

void refuse(const std::string& path, const std::string& what) { throw Error(file_name(path) + ": " + what); }

double number_of(const json& v, const std::string& key, const std::string& path) {
  if (!v.is_number()) refuse(path, "\"" + key + "\" is not a number");
  return v.get<double>();
}

int integer_of(const json& v, const std::string& key, const std::string& path) {
  if (!v.is_number_integer()) refuse(path, "\"" + key + "\" is not an integer");
  return v.get<int>();
}

}  // namespace pfc
