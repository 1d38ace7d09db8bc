#include "io/mesh_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <string_view>
#include <cmath>
#include <cstdint>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <numeric>
#include <set>
#include <sstream>
#include <unordered_map>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Utils/Property.hh>

#include "io/atomic_file.h"
#include "core/error.h"

namespace pfc {
namespace {

using Tri = Triangle;  // core/mesh.h

// Sends a stream to `sink` for its lifetime.
class StreamSilencer {
 public:
  StreamSilencer(std::ostream& stream, std::ostream& sink) : stream_(stream), old_(stream.rdbuf(sink.rdbuf())) {}
  ~StreamSilencer() { stream_.rdbuf(old_); }
  StreamSilencer(const StreamSilencer&) = delete;
  StreamSilencer& operator=(const StreamSilencer&) = delete;

 private:
  std::ostream& stream_;
  std::streambuf* old_;
};

// Collects the faces OpenMesh's readers deliver instead of adding them, so
// they can be oriented before the mesh is built. Vertices (and PLY custom
// vertex properties) go straight into the mesh, keeping the file's ids.
class SoupImporter : public OpenMesh::IO::ImporterT<Mesh> {
 public:
  explicit SoupImporter(Mesh& mesh) : OpenMesh::IO::ImporterT<Mesh>(mesh), target_(mesh) {}

  OpenMesh::FaceHandle add_face(const VHandles& idx) override {
    ++n_polygons_;
    const int nv = static_cast<int>(target_.n_vertices());
    for (auto vh : idx) {
      if (!vh.is_valid() || vh.idx() >= nv) {
        if (error_.empty())
          error_ = "face " + std::to_string(n_polygons_ - 1) + " refers to vertex " +
                   std::to_string(vh.idx()) + " but the file has " + std::to_string(nv) +
                   " vertices";
        return OpenMesh::FaceHandle();
      }
    }
    if (idx.size() < 3) {
      ++n_short_;
      return OpenMesh::FaceHandle();
    }
    for (size_t k = 1; k + 1 < idx.size(); ++k)  // fan triangulation of polygons
      soup_.push_back({idx[0].idx(), idx[k].idx(), idx[k + 1].idx()});
    return OpenMesh::FaceHandle();
  }

  std::vector<Tri> soup_;
  std::string error_;
  int n_polygons_ = 0;
  int n_short_ = 0;

 private:
  Mesh& target_;
};

std::string sniff_extension(const std::string& bytes) {
  auto starts = [&](const char* s) { return bytes.compare(0, std::strlen(s), s) == 0; };
  size_t first = bytes.find_first_not_of(" \t\r\n");
  std::string head = first == std::string::npos ? std::string() : bytes.substr(first, 8);
  if (starts("ply")) return "ply";
  if (head.rfind("OFF", 0) == 0 || head.rfind("COFF", 0) == 0 || head.rfind("NOFF", 0) == 0 ||
      head.rfind("CNOFF", 0) == 0 || head.rfind("STOFF", 0) == 0)
    return "off";
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (84ull + 50ull * n == bytes.size()) return "stl";
  }
  if (head.rfind("solid", 0) == 0) return "stl";
  return "obj";
}

std::string extension_of(const std::string& path) {
  size_t dot = path.find_last_of('.');
  size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Items (pairs of ints) grouped by a vertex id in [0, nv), in their order within a group
// (a counting sort: linear, and far lighter than one global sort).
struct Buckets {
  std::vector<int> first;  // nv + 1 offsets
  std::vector<std::pair<int, int>> items;
  template <class Each>
  void build(int nv, size_t n_items, Each each) {
    first.assign(static_cast<size_t>(nv) + 1, 0);
    each([&](int group, int, int) { ++first[static_cast<size_t>(group) + 1]; });
    for (int v = 0; v < nv; ++v) first[v + 1] += first[v];
    items.resize(n_items);
    std::vector<int> fill(first.begin(), first.end() - 1);
    each([&](int group, int a, int b) { items[static_cast<size_t>(fill[group]++)] = {a, b}; });
  }
};

// Does face t traverse the edge a->b in that direction?
bool has_directed_edge(const Tri& t, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

// Drops degenerate faces and duplicates (the first of equal faces is kept),
// counting them in report.n_dropped_faces: faces grouped by their smallest
// vertex, compared within the group.
void drop_bad_faces(int nv, std::vector<Tri>& tris, MeshReadReport& report, Buckets& buckets) {
  std::vector<char> drop(tris.size(), 0);
  size_t n_items = 0;
  for (size_t f = 0; f < tris.size(); ++f) {
    const Tri& t = tris[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) drop[f] = 1;
    else ++n_items;
  }
  buckets.build(nv, n_items, [&](auto&& put) {
    for (size_t f = 0; f < tris.size(); ++f) {
      if (drop[f]) continue;
      Tri t = tris[f];
      std::sort(t.begin(), t.end());
      put(t[0], static_cast<int>(f), 0);
    }
  });
  std::vector<std::pair<std::uint64_t, int>> group;  // (other two vertices, face)
  for (int v = 0; v < nv; ++v) {
    const int b = buckets.first[v], e = buckets.first[v + 1];
    if (e - b < 2) continue;
    group.clear();
    for (int i = b; i < e; ++i) {
      const int f = buckets.items[static_cast<size_t>(i)].first;
      Tri t = tris[static_cast<size_t>(f)];
      std::sort(t.begin(), t.end());
      group.emplace_back((static_cast<std::uint64_t>(t[1]) << 32) | static_cast<std::uint32_t>(t[2]), f);
    }
    std::sort(group.begin(), group.end());
    for (size_t i = 1; i < group.size(); ++i)
      if (group[i].first == group[i - 1].first) drop[static_cast<size_t>(group[i].second)] = 1;
  }
  std::vector<Tri> kept;
  kept.reserve(n_items);
  for (size_t f = 0; f < tris.size(); ++f) {
    if (drop[f]) ++report.n_dropped_faces;
    else kept.push_back(tris[f]);
  }
  tris.swap(kept);
}

// Across each face side (f, k) = edge tris[f][k] -> tris[f][k+1]: the other
// face on that edge, or -1 (#F x 3, at 3f + k). Sides grouped by their smaller
// vertex, matched by the larger one within the group (groups are in
// increasing order, so the non-manifold edge reported is the one with the
// smallest key). Throws on an edge of more than two faces.
std::vector<int> faces_across(int nv, const std::vector<Tri>& tris, Buckets& buckets, const std::string& name) {
  const int nf = static_cast<int>(tris.size());
  std::vector<int> across(static_cast<size_t>(nf) * 3, -1);
  buckets.build(nv, across.size(), [&](auto&& put) {
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = tris[f][k], b = tris[f][(k + 1) % 3];
        put(std::min(a, b), std::max(a, b), 3 * f + k);
      }
  });
  for (int lo = 0; lo < nv; ++lo) {
    auto* b = buckets.items.data() + buckets.first[lo];
    auto* e = buckets.items.data() + buckets.first[lo + 1];
    std::sort(b, e);
    for (auto* i = b; i < e;) {
      auto* j = i + 1;
      while (j < e && j->first == i->first) ++j;
      if (j - i > 2) {
        throw Error(name + " has a non-manifold edge (vertices " + std::to_string(lo) + " and " +
                    std::to_string(i->first) + " are shared by more than two faces); pfc needs a manifold surface");
      }
      if (j - i == 2) {
        across[static_cast<size_t>(i->second)] = (i + 1)->second / 3;
        across[static_cast<size_t>((i + 1)->second)] = i->second / 3;
      }
      i = j;
    }
  }
  return across;
}

// Flips face f (sides 0 and 2 trade places).
void flip_face(std::vector<Tri>& tris, std::vector<int>& across, int f) {
  std::swap(tris[f][1], tris[f][2]);
  std::swap(across[static_cast<size_t>(3 * f)], across[static_cast<size_t>(3 * f + 2)]);
}

// Six times the signed volume enclosed by faces `members` (mesh units^3).
double six_times_volume(const Mesh& mesh, const std::vector<Tri>& tris, const std::vector<int>& members) {
  double vol = 0;
  for (int f : members) {
    const auto& p0 = mesh.point(Mesh::VertexHandle(tris[f][0]));
    const auto& p1 = mesh.point(Mesh::VertexHandle(tris[f][1]));
    const auto& p2 = mesh.point(Mesh::VertexHandle(tris[f][2]));
    vol += OpenMesh::dot(p0, OpenMesh::cross(p1, p2));
  }
  return vol;
}

// Breadth-first over the faces of each component from its lowest face: a
// neighbour must traverse the shared edge in the opposite direction, and is
// flipped when it does not; then the component is flipped whole if its signed
// volume is negative. Counts flips and components in `report`, and clears
// report.orientable when a component cannot be made consistent.
void orient_components(const Mesh& mesh, std::vector<Tri>& tris, std::vector<int>& across, MeshReadReport& report) {
  const int nf = static_cast<int>(tris.size());
  std::vector<int> component(nf, -1);
  std::vector<int> queue;
  queue.reserve(nf);
  int n_comp = 0;
  for (int seed = 0; seed < nf; ++seed) {
    if (component[seed] >= 0) continue;
    const int c = n_comp++;
    component[seed] = c;
    queue.clear();
    queue.push_back(seed);
    std::vector<int> members;
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const int f = queue[qi];
      members.push_back(f);
      for (int k = 0; k < 3; ++k) {
        int a = tris[f][k], b = tris[f][(k + 1) % 3];
        const int g = across[static_cast<size_t>(3 * f + k)];
        if (g < 0) continue;
        if (component[g] < 0) {
          component[g] = c;
          if (has_directed_edge(tris[g], a, b)) {
            flip_face(tris, across, g);
            ++report.n_flipped_faces;
          }
          queue.push_back(g);
        } else if (has_directed_edge(tris[g], a, b)) {
          report.orientable = false;
        }
      }
    }
    // Outward orientation: positive signed volume.
    if (six_times_volume(mesh, tris, members) < 0)
      for (int f : members) flip_face(tris, across, f);
  }
  report.n_components = n_comp;
}

// Drops degenerate and duplicate triangles, then flips faces so that each
// component is consistently oriented, and outward where it encloses volume.
void clean_and_orient(const Mesh& mesh, std::vector<Tri>& tris, MeshReadReport& report,
                      const std::string& name) {
  const int nv = static_cast<int>(mesh.n_vertices());
  Buckets buckets;
  drop_bad_faces(nv, tris, report, buckets);
  std::vector<int> across = faces_across(nv, tris, buckets, name);
  orient_components(mesh, tris, across, report);
  if (!report.orientable)
    throw Error(name + " is not orientable (a component is Möbius-like); pfc needs an orientable surface");
}

// Copies float/double vertex properties that a PLY reader created.
void collect_fields(const Mesh& mesh, std::map<std::string, std::vector<double>>& fields) {
  const size_t nv = mesh.n_vertices();
  for (auto it = mesh.vprops_begin(); it != mesh.vprops_end(); ++it) {
    const OpenMesh::BaseProperty* bp = *it;
    if (!bp) continue;
    const std::string& pname = bp->name();
    if (pname.empty() || pname[0] == '<' || pname.rfind("v:", 0) == 0) continue;
    std::vector<double> values(nv);
    if (auto pf = dynamic_cast<const OpenMesh::PropertyT<float>*>(bp)) {
      if (pf->n_elements() < nv) continue;
      for (size_t i = 0; i < nv; ++i) values[i] = (*pf)[i];
    } else if (auto pd = dynamic_cast<const OpenMesh::PropertyT<double>*>(bp)) {
      if (pd->n_elements() < nv) continue;
      for (size_t i = 0; i < nv; ++i) values[i] = (*pd)[i];
    } else {
      continue;
    }
    fields[pname] = std::move(values);
  }
}


// ---- Checks OpenMesh's readers do not make ---------------------------------
// OpenMesh trusts the counts of OFF and PLY headers (a huge or negative count
// crashes it, a PLY header without end_header hangs it) and reads a short or
// garbled ASCII body as uninitialised numbers. These checks run first and
// throw one-line errors naming the file and the line.

struct Lines {
  const std::string& s;
  size_t pos = 0;
  int line_no = 0;
  explicit Lines(const std::string& bytes) : s(bytes) {}
  // The next line (without "\r\n"), false at the end.
  bool next(std::string& line) {
    if (pos >= s.size()) return false;
    size_t end = s.find('\n', pos);
    if (end == std::string::npos) end = s.size();
    line = s.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end + 1;
    ++line_no;
    return true;
  }
  // The next line with a token, comments ('#' to the end) removed.
  bool next_content(std::vector<std::string>& tokens) {
    std::string line;
    while (next(line)) {
      size_t hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream ls(line);
      tokens.clear();
      for (std::string t; ls >> t;) tokens.push_back(t);
      if (!tokens.empty()) return true;
    }
    return false;
  }
};

[[noreturn]] void bad_line(const std::string& name, int line_no, const std::string& what) {
  throw Error(name + " line " + std::to_string(line_no) + ": " + what);
}

bool parse_long(std::string_view t, long long& v) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parse_real(std::string_view t, double& v) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec == std::errc::result_out_of_range) {  // tiny (denormal) or huge: strtod's reading
    v = std::strtod(std::string(t).c_str(), nullptr);
    return true;
  }
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
}

void check_coordinates(const std::vector<std::string>& tok, size_t first, const std::string& name,
                       int line_no, long long vertex) {
  if (tok.size() < first + 3)
    bad_line(name, line_no, "vertex " + std::to_string(vertex) + " has fewer than 3 coordinates (truncated?)");
  for (size_t k = first; k < first + 3; ++k) {
    double x;
    if (!parse_real(tok[k], x))
      bad_line(name, line_no, "vertex " + std::to_string(vertex) + ": '" + tok[k] + "' is not a number");
    if (!std::isfinite(x))
      bad_line(name, line_no, "vertex " + std::to_string(vertex) + " has a non-finite coordinate");
  }
}

// A text OFF file read and validated in one pass: the vertices' first three
// coordinates and the faces (fan-triangulated), or an error naming the line.
// Extra values on a line (colours, normals) are ignored.
struct OffData {
  std::vector<OpenMesh::Vec3d> points;
  std::vector<Tri> tris;
  int n_short = 0;
};

// Whitespace-separated tokens of one line at a time, comments removed,
// without copying the bytes.
struct FastLines {
  const std::string& s;
  size_t pos = 0;
  int line_no = 0;
  std::vector<std::string_view> tok;
  explicit FastLines(const std::string& bytes) : s(bytes) {}
  bool next_content() {
    const char* base = s.data();
    const size_t n = s.size();
    while (pos < n) {
      size_t end = s.find('\n', pos);
      if (end == std::string::npos) end = n;
      ++line_no;
      tok.clear();
      size_t i = pos;
      pos = end + 1;
      while (i < end) {
        char c = base[i];
        if (c == '#') break;
        if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
          ++i;
          continue;
        }
        size_t j = i;
        while (j < end && base[j] != ' ' && base[j] != '\t' && base[j] != '\r' && base[j] != '#' &&
               base[j] != '\v' && base[j] != '\f')
          ++j;
        tok.emplace_back(base + i, j - i);
        i = j;
      }
      if (!tok.empty()) return true;
    }
    return false;
  }
};

// Text OFF: false if the file is binary OFF (left to OpenMesh), else fills
// `out`; throws pfc::Error on anything malformed.
bool parse_off(const std::string& bytes, const std::string& name, OffData& out) {
  FastLines in(bytes);
  if (!in.next_content()) throw Error(name + " is empty");
  std::string kw(in.tok[0]);
  if (kw.size() < 3 || kw.compare(kw.size() - 3, 3, "OFF") != 0)
    bad_line(name, in.line_no, "no OFF header (found '" + kw.substr(0, 20) + "')");
  if (kw.find('4') != std::string::npos || kw.find('n') != std::string::npos)
    bad_line(name, in.line_no, "'" + kw.substr(0, 20) + "': 4D and nD OFF are not surfaces pfc reads");
  // [ST][C][N]OFF: texture coordinates, colours, normals; nothing else.
  if (kw.find_first_not_of("STCN") != kw.size() - 3)
    bad_line(name, in.line_no, "no OFF header (found '" + kw.substr(0, 20) + "')");
  if (in.tok.size() > 1 && in.tok[1] == "BINARY") {
    // Binary OFF is OpenMesh's to read, but it reserves by counts it reads
    // from the bytes after the header line without checking that there are
    // any ("OFF\rBINARY" alone: a 50 GB reserve, found by fuzzing).
    const size_t nl = bytes.find('\n', bytes.find("BINARY"));
    if (nl == std::string::npos || bytes.size() - (nl + 1) < 12)
      bad_line(name, in.line_no, "binary OFF without its vertex, face and edge counts (truncated?)");
    return false;
  }
  std::vector<std::string_view> counts(in.tok.begin() + 1, in.tok.end());
  if (counts.empty()) {
    if (!in.next_content()) throw Error(name + " is truncated: no vertex and face counts after the OFF header");
    counts = in.tok;
  }
  long long nv = -1, nf = -1;
  if (counts.size() < 2 || !parse_long(counts[0], nv) || !parse_long(counts[1], nf))
    bad_line(name, in.line_no, "expected the vertex and face counts, found '" + std::string(counts[0]) + "'");
  if (nv < 0 || nf < 0) bad_line(name, in.line_no, "negative vertex or face count");
  // Every vertex takes at least 6 bytes ("0 0 0\n"), every face 8 ("3 0 1 2\n").
  if (nv > static_cast<long long>(bytes.size()) / 6 || nf > static_cast<long long>(bytes.size()) / 8)
    bad_line(name, in.line_no, "the header announces " + std::to_string(nv) + " vertices and " +
                                   std::to_string(nf) + " faces, more than the file can hold (truncated?)");
  out.points.resize(static_cast<size_t>(nv));
  for (long long i = 0; i < nv; ++i) {
    if (!in.next_content())
      throw Error(name + " is truncated: " + std::to_string(nv) + " vertices announced, " +
                  std::to_string(i) + " found");
    if (in.tok.size() < 3)
      bad_line(name, in.line_no, "vertex " + std::to_string(i) + " has fewer than 3 coordinates (truncated?)");
    for (int k = 0; k < 3; ++k) {
      double x;
      if (!parse_real(in.tok[k], x))
        bad_line(name, in.line_no, "vertex " + std::to_string(i) + ": '" + std::string(in.tok[k]) + "' is not a number");
      if (!std::isfinite(x))
        bad_line(name, in.line_no, "vertex " + std::to_string(i) + " has a non-finite coordinate");
      out.points[static_cast<size_t>(i)][k] = x;
    }
  }
  out.tris.reserve(static_cast<size_t>(nf));
  std::vector<int> ids;
  for (long long f = 0; f < nf; ++f) {
    if (!in.next_content())
      throw Error(name + " is truncated: " + std::to_string(nf) + " faces announced, " +
                  std::to_string(f) + " found");
    long long k = -1;
    if (!parse_long(in.tok[0], k) || k < 0)
      bad_line(name, in.line_no, "face " + std::to_string(f) + ": '" + std::string(in.tok[0]) + "' is not a vertex count");
    if (k < 3)
      bad_line(name, in.line_no, "face " + std::to_string(f) + " has " + std::to_string(k) + " vertices (at least 3)");
    if (k > static_cast<long long>(in.tok.size()) - 1)  // (not k + 1: a huge k would overflow)
      bad_line(name, in.line_no, "face " + std::to_string(f) + " lists fewer than " + std::to_string(k) +
                                     " vertices (truncated?)");
    ids.clear();
    for (long long j = 1; j <= k; ++j) {
      long long v = -1;
      if (!parse_long(in.tok[static_cast<size_t>(j)], v))
        bad_line(name, in.line_no, "face " + std::to_string(f) + ": '" + std::string(in.tok[static_cast<size_t>(j)]) +
                                       "' is not a vertex id");
      if (v < 0 || v >= nv)
        bad_line(name, in.line_no, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                                       " but the file has " + std::to_string(nv) + " vertices");
      ids.push_back(static_cast<int>(v));
    }
    for (size_t j = 1; j + 1 < ids.size(); ++j) out.tris.push_back({ids[0], ids[j], ids[j + 1]});
  }
  return true;
}

void check_obj(const std::string& bytes, const std::string& name) {
  Lines in(bytes);
  std::vector<std::string> tok;
  long long nv = 0;
  while (in.next_content(tok)) {
    if (tok[0] == "v") {
      check_coordinates(tok, 1, name, in.line_no, nv);
      ++nv;
    } else if (tok[0] == "f") {
      if (tok.size() < 4) bad_line(name, in.line_no, "a face with fewer than 3 vertices (truncated?)");
      for (size_t j = 1; j < tok.size(); ++j) {
        long long v = 0;
        if (!parse_long(tok[j].substr(0, tok[j].find('/')), v) || v == 0)
          bad_line(name, in.line_no, "'" + tok[j] + "' is not a vertex index (1-based, or negative relative)");
        if (v > nv || -v > nv)
          bad_line(name, in.line_no, "face refers to vertex " + std::to_string(v) + " but only " +
                                         std::to_string(nv) + " vertices precede it");
      }
    }
  }
}

// Where the line "end_header" starts, or npos: a whole line, not a substring.
size_t find_end_header(const std::string& bytes) {
  for (size_t at = bytes.find("\nend_header"); at != std::string::npos; at = bytes.find("\nend_header", at + 1)) {
    const size_t after = at + 11;
    if (after == bytes.size() || bytes[after] == '\n' || bytes[after] == '\r' || bytes[after] == ' ')
      return at + 1;
  }
  return std::string::npos;
}

// A PLY header as check_ply reads it.
struct PlyElement {
  std::string name;
  long long count;
  std::vector<bool> lists;  // per property: a list?
};
struct PlyHeader {
  bool ascii = false, have_format = false;
  std::vector<std::string> vertex_props;  // the vertex element's property names
  std::vector<PlyElement> layout;         // the elements in file order
  long long total = 0;                    // elements of all kinds
};

// The header up to `end` (the offset of its end_header line), strictly
// checked line by line: OpenMesh hangs or misreads on several malformed
// headers (found by fuzzing).
PlyHeader read_ply_header(const std::string& bytes, size_t end, const std::string& name) {
  Lines in(bytes);
  std::vector<std::string> tok;
  PlyHeader h;
  bool have_element = false;
  std::string element;  // the element whose properties follow
  bool& ascii = h.ascii;
  bool& have_format = h.have_format;
  std::vector<std::string>& vertex_props = h.vertex_props;
  std::vector<PlyElement>& layout = h.layout;
  long long& total = h.total;
  auto identifier = [](const std::string& t) {
    return !t.empty() && std::all_of(t.begin(), t.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; });
  };
  while (in.pos <= end && in.next_content(tok)) {
    static const char* const keywords[] = {"ply", "format", "comment", "element", "property", "obj_info",
                                           "end_header"};
    if (std::find(std::begin(keywords), std::end(keywords), tok[0]) == std::end(keywords))
      bad_line(name, in.line_no, "unknown PLY header keyword '" + tok[0].substr(0, 20) + "'");
    if (tok[0] == "format") {  // OpenMesh hangs on some malformed headers (found by fuzzing): be strict
      if (tok.size() != 3 || (tok[1] != "ascii" && tok[1] != "binary_little_endian" && tok[1] != "binary_big_endian") ||
          tok[2] != "1.0")
        bad_line(name, in.line_no, "malformed format line (expected 'format ascii|binary_little_endian|binary_big_endian 1.0')");
      ascii = tok[1] == "ascii";
      have_format = true;
    }
    if (tok[0] == "element" && (tok.size() != 3 || !identifier(tok[1])))
      bad_line(name, in.line_no, "malformed element line (expected 'element NAME COUNT')");
    if (tok[0] == "element") {
      element = tok[1];
      layout.push_back({tok[1], 0, {}});
    }
    if (tok[0] == "property" && !layout.empty()) layout.back().lists.push_back(tok.size() > 1 && tok[1] == "list");
    if (tok[0] == "property" && tok.size() > 2 && !identifier(tok.back()))
      bad_line(name, in.line_no, "malformed property name");
    if (tok[0] == "property" && element == "vertex") {
      if (tok.size() > 1 && tok[1] == "list") bad_line(name, in.line_no, "a list property on vertices");
      vertex_props.push_back(tok.back());
    }
    if (tok[0] == "property") {  // OpenMesh misreads unknown types (a 2 GB allocation, found by fuzzing)
      static const char* const types[] = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                                          "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32",
                                          "float64"};
      auto known = [&](const std::string& t) {
        return std::find(std::begin(types), std::end(types), t) != std::end(types);
      };
      const bool list = tok.size() > 1 && tok[1] == "list";
      const bool ok = list ? tok.size() == 5 && known(tok[2]) && known(tok[3]) : tok.size() == 3 && known(tok[1]);
      if (!ok) bad_line(name, in.line_no, "malformed property line (expected 'property TYPE NAME' or 'property list TYPE TYPE NAME')");
    }
    if (tok[0] == "property" && !have_element)  // OpenMesh's PLY reader crashes on it
      bad_line(name, in.line_no, "a property before any element");
    if (tok[0] == "element") {
      have_element = true;
      long long n = -1;
      if (tok.size() < 3 || !parse_long(tok[2], n) || n < 0)
        bad_line(name, in.line_no, "bad element count");
      // Every element takes at least one byte (binary) or one line (ASCII).
      if (n > static_cast<long long>(bytes.size()))
        bad_line(name, in.line_no, "the header announces " + std::to_string(n) + " " + tok[1] +
                                       " elements, more than the file can hold (truncated?)");
      total += n;
      layout.back().count = n;
    }
  }
  return h;
}

// An ASCII body: as many lines as the header announces, one element a line
// with exactly its properties, list lengths and face vertex ids in range
// (OpenMesh's reader runs away on misaligned lines and on empty lists).
void check_ply_ascii_body(const std::string& bytes, size_t end, const PlyHeader& h, const std::string& name) {
  const std::vector<PlyElement>& layout = h.layout;
  const long long total = h.total;
  std::vector<std::string> tok;
  size_t body = bytes.find('\n', end);
  long long lines = 0;
  if (body != std::string::npos) {
    Lines rest(bytes);
    rest.pos = body + 1;
    while (rest.next_content(tok)) ++lines;
  }
  if (lines < total)
    throw Error(name + " is truncated: the header announces " + std::to_string(total) +
                " elements, the body has " + std::to_string(lines) + " lines");
  // ASCII body: one element per line with exactly its properties (OpenMesh's
  // reader runs away on misaligned lines and on empty lists; found by fuzzing).
  if (body == std::string::npos) return;
  Lines rest(bytes);
  rest.pos = body + 1;
  rest.line_no = static_cast<decltype(rest.line_no)>(std::count(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(body + 1), '\n'));
  long long n_vertices = 0;
  for (const auto& e : layout)
    if (e.name == "vertex") n_vertices = e.count;
  for (const auto& e : layout) {
    for (long long i = 0; i < e.count; ++i) {
      if (!rest.next_content(tok)) throw Error(name + " is truncated in its " + e.name + " elements");
      size_t t = 0;
      for (bool list : e.lists) {
        if (t >= tok.size()) bad_line(name, rest.line_no, e.name + " " + std::to_string(i) + " has too few values");
        if (!list) {
          ++t;
          continue;
        }
        long long k = -1;
        if (!parse_long(tok[t], k) || k < 0)
          bad_line(name, rest.line_no, e.name + " " + std::to_string(i) + ": '" + tok[t] + "' is not a list length");
        if (e.name == "face" && k < 3)
          bad_line(name, rest.line_no, "face " + std::to_string(i) + " has " + std::to_string(k) + " vertices (at least 3)");
        if (t + 1 + static_cast<size_t>(k) > tok.size())
          bad_line(name, rest.line_no, e.name + " " + std::to_string(i) + " has too few values");
        if (e.name == "face")
          for (long long j = 1; j <= k; ++j) {
            long long v = -1;
            if (!parse_long(tok[t + j], v) || v < 0 || v >= n_vertices)
              bad_line(name, rest.line_no, "face " + std::to_string(i) + " refers to vertex '" + tok[t + j] +
                                               "' but the file has " + std::to_string(n_vertices) + " vertices");
          }
        t += 1 + static_cast<size_t>(k);
      }
      if (t != tok.size())
        bad_line(name, rest.line_no, e.name + " " + std::to_string(i) + " has " + std::to_string(tok.size()) +
                                         " values, its properties take " + std::to_string(t));
    }
  }
}

void check_ply(const std::string& bytes, const std::string& name) {
  const size_t end = find_end_header(bytes);
  if (end == std::string::npos) throw Error(name + " is truncated or not PLY: no end_header line");
  const PlyHeader h = read_ply_header(bytes, end, name);
  const bool have_format = h.have_format;
  const std::vector<std::string>& vertex_props = h.vertex_props;
  if (!have_format) throw Error(name + " has no PLY format line");
  for (const char* c : {"x", "y", "z"})
    if (std::find(vertex_props.begin(), vertex_props.end(), c) == vertex_props.end())
      throw Error(name + ": the PLY vertex element has no property '" + c + "'");
  if (h.ascii) check_ply_ascii_body(bytes, end, h, name);
}

void check_stl(const std::string& bytes, const std::string& name, bool binary) {
  if (binary) {
    if (bytes.size() < 84) throw Error(name + " is truncated: a binary STL needs an 84-byte header");
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (84ull + 50ull * n != bytes.size())
      throw Error(name + " is truncated or malformed: its header announces " + std::to_string(n) +
                  " triangles (" + std::to_string(84ull + 50ull * n) + " bytes), the file has " +
                  std::to_string(bytes.size()) + " bytes");
    return;
  }
  size_t facets = 0, endfacets = 0;
  for (size_t p = bytes.find("facet"); p != std::string::npos; p = bytes.find("facet", p + 5)) {
    if (p >= 3 && bytes.compare(p - 3, 3, "end") == 0)
      ++endfacets;
    else
      ++facets;
  }
  if (facets != endfacets || bytes.find("endsolid") == std::string::npos)
    throw Error(name + " is truncated: an ASCII STL must close every facet and end with endsolid");
}

}  // namespace

MeshFile read_mesh_file(const std::string& path) { return parse_mesh(read_file(path), path); }

std::string mesh_format(const std::string& bytes, const std::string& path) {
  const std::string ext = path == "-" ? std::string() : extension_of(path);
  if (ext == "off" || ext == "obj" || ext == "ply" || ext == "stl") return ext;
  return sniff_extension(bytes);
}

std::string written_mesh_format(const std::string& path) {
  std::string ext = extension_of(path);
  if (path == "-" || ext.empty()) ext = "off";
  if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
    throw Error("cannot write '" + path + "': unknown mesh format '." + ext + "' (use .off .obj .ply .stl)");
  return ext;
}

MeshFile parse_mesh(const std::string& bytes, const std::string& path) {
  const std::string name = file_name(path);
  if (bytes.find_first_not_of(" \t\r\n") == std::string::npos) throw Error(name + " is empty");
  const std::string ext = mesh_format(bytes, path);

  MeshFile out;
  Mesh raw;  // vertices and their properties, as the file has them
  SoupImporter importer(raw);
  OpenMesh::IO::Options opt;
  opt += OpenMesh::IO::Options::Custom;
  const bool stl_binary = ext == "stl" && (bytes.rfind("solid", 0) != 0 ||
                                           (bytes.find("endfacet") == std::string::npos &&
                                            bytes.size() >= 84 && sniff_extension(bytes) == "stl" &&
                                            bytes.size() % 50 == 34));
  if (stl_binary) opt += OpenMesh::IO::Options::Binary;
  if (ext == "ply") {  // the header is text whatever the body
    const size_t header_end = std::min(bytes.size(), find_end_header(bytes));
    for (size_t i = 0; i < header_end; ++i) {
      const unsigned char c = static_cast<unsigned char>(bytes[i]);
      if (c < 0x20 && c != '\n' && c != '\r' && c != '\t')
        throw Error(name + " has a control character (byte " + std::to_string(c) + ") in its PLY header at offset " +
                    std::to_string(i));
    }
  }
  if (ext == "off" || ext == "obj") {
    // Text formats: stray control characters make OpenMesh's readers see other
    // numbers than pfc's checks (an 8 GB reserve, found by fuzzing).
    if (bytes.find("BINARY") == std::string::npos)
      for (size_t i = 0; i < bytes.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(bytes[i]);
        if (c < 0x20 && c != '\n' && c != '\r' && c != '\t')
          throw Error(name + " has a control character (byte " + std::to_string(c) + ") at offset " +
                      std::to_string(i) + "; not a text mesh");
      }
  }
  OffData off;
  const bool native_off = ext == "off" && parse_off(bytes, name, off);
  if (ext == "obj") check_obj(bytes, name);
  if (ext == "ply") check_ply(bytes, name);
  if (ext == "stl") check_stl(bytes, name, stl_binary);
  if (ext == "ply" && bytes.find("format binary") != std::string::npos &&
      bytes.find("format binary") < find_end_header(bytes))
    opt += OpenMesh::IO::Options::Binary;
  if (native_off) {
    // Text OFF is read by pfc itself (parse_off validated it in the same pass).
    raw.reserve(off.points.size(), 0, 0);
    for (const auto& p : off.points) raw.add_vertex(p);
    importer.soup_ = std::move(off.tris);
    off = OffData{};
  } else {
    std::istringstream in(bytes);
    bool ok;
    {
      // OpenMesh's readers report to its own logger; keep stderr to one line.
      // The guard restores the streams even when a reader throws (else a later
      // message would go to a destroyed buffer: a crash found by fuzzing).
      std::ostringstream sink;
      StreamSilencer quiet_err(std::cerr, sink), quiet_log(std::clog, sink);
      try {
        ok = OpenMesh::IO::IOManager().read(in, ext, importer, opt);
      } catch (const std::bad_alloc&) {
        throw Error("cannot read " + name + ": its counts need more memory than there is (malformed?)");
      } catch (const std::exception& e) {
        throw Error("cannot read " + name + " as " + ext + ": " + e.what());
      }
    }
    if (!importer.error_.empty()) throw Error(name + ": " + importer.error_);
    if (!ok) throw Error("cannot read " + name + " as " + ext + ": malformed or truncated mesh file");
  }
  const int nv = static_cast<int>(raw.n_vertices());
  if (nv == 0) throw Error(name + " has no vertices");
  for (auto vh : raw.vertices()) {
    const auto& p = raw.point(vh);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw Error(name + ": vertex " + std::to_string(vh.idx()) + " has a non-finite coordinate");
  }
  std::vector<Tri> tris = std::move(importer.soup_);
  out.report.n_dropped_faces += importer.n_short_;
  clean_and_orient(raw, tris, out.report, name);
  if (tris.empty()) throw Error(name + " has no (non-degenerate) faces");

  collect_fields(raw, out.fields);
  for (auto& kv : out.fields)
    for (double v : kv.second)
      if (!std::isfinite(v))
        throw Error(name + ": vertex property '" + kv.first + "' has a non-finite value");

  Mesh& mesh = out.mesh;
  mesh.reserve(nv, tris.size() * 3 / 2 + static_cast<size_t>(nv) / 2 + 16, tris.size());  // E <= 3F/2 + boundary/2
  for (auto vh : raw.vertices()) mesh.add_vertex(raw.point(vh));
  {
    std::ostringstream sink;
    StreamSilencer quiet_err(std::cerr, sink);
    const int f = add_triangles(mesh, tris);
    if (f >= 0) {
      const Tri& t = tris[static_cast<size_t>(f)];
      throw Error(name + " has a non-manifold vertex (face " + std::to_string(f) + " with vertices " +
                  std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " + std::to_string(t[2]) +
                  " cannot be added); pfc needs a manifold surface");
    }
  }
  for (auto vh : mesh.vertices())
    if (mesh.is_isolated(vh)) ++out.report.n_unused_vertices;
  return out;
}

Mesh read_mesh(const std::string& path) { return read_mesh_file(path).mesh; }

const std::vector<double>& require_field(const MeshFile& file, const std::string& name,
                                         const std::string& path) {
  auto it = file.fields.find(name);
  if (it == file.fields.end()) {
    std::string have;
    for (const auto& kv : file.fields) have += (have.empty() ? "" : ", ") + kv.first;
    throw Error(file_name(path) + " has no vertex field '" +
                name + "' (fields: " + (have.empty() ? std::string("none") : have) + ")");
  }
  return it->second;
}

void write_mesh_ply(const std::string& path, const Mesh& mesh,
                    const std::vector<std::pair<std::string, std::vector<double>>>& fields,
                    const std::string& quality_field, bool ascii) {
  Mesh copy = mesh;  // properties are attached to a copy, the input stays untouched
  std::vector<OpenMesh::VPropHandleT<float>> handles;
  auto attach = [&](const std::string& pname, const std::vector<double>& values) {
    if (values.size() != copy.n_vertices())
      throw Error("internal error: field '" + pname + "' has " + std::to_string(values.size()) +
                  " values for " + std::to_string(copy.n_vertices()) + " vertices");
    OpenMesh::VPropHandleT<float> h;
    copy.add_property(h, pname);
    copy.property(h).set_persistent(true);
    for (auto vh : copy.vertices()) {
      double v = values[vh.idx()];
      if (!std::isfinite(v)) throw Error("internal error: non-finite value in field '" + pname + "'");
      copy.property(h, vh) = static_cast<float>(v);
    }
    handles.push_back(h);
  };
  for (const auto& f : fields) attach(f.first, f.second);
  if (!quality_field.empty()) {
    auto it = std::find_if(fields.begin(), fields.end(),
                           [&](const auto& f) { return f.first == quality_field; });
    if (it == fields.end()) throw Error("internal error: no field '" + quality_field + "' for quality");
    attach("quality", it->second);
  }
  OpenMesh::IO::Options opt;
  opt += OpenMesh::IO::Options::Custom;
  if (!ascii) opt += OpenMesh::IO::Options::Binary;
  std::ostringstream os;
  if (!OpenMesh::IO::write_mesh(copy, os, "ply", opt, 10))
    throw Error("cannot encode the mesh as PLY");
  write_file_atomic(path, os.str());
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  const std::string ext = written_mesh_format(path);
  // OFF is written here: OpenMesh's OFF writer goes through float32 at a fixed
  // precision (positions would not read back) and is 2-3x slower (docs/MEASURED.md).
  if (ext == "off") {
    std::string text = "OFF\n" + std::to_string(mesh.n_vertices()) + " " + std::to_string(mesh.n_faces()) + " 0\n";
    text.reserve(text.size() + mesh.n_vertices() * 40 + mesh.n_faces() * 24);
    char buf[32];
    for (auto vh : mesh.vertices()) {
      const auto& p = mesh.point(vh);
      for (int k = 0; k < 3; ++k) {
        auto r = std::to_chars(buf, buf + sizeof buf, p[k]);  // shortest text that reads back exactly
        text.append(buf, r.ptr);
        text += k < 2 ? ' ' : '\n';
      }
    }
    for (auto fh : mesh.faces()) {
      text += std::to_string(mesh.valence(fh));
      for (auto vh : mesh.fv_range(fh)) {
        text += ' ';
        auto r = std::to_chars(buf, buf + sizeof buf, vh.idx());
        text.append(buf, r.ptr);
      }
      text += '\n';
    }
    write_file_atomic(path, text);
    return;
  }
  OpenMesh::IO::Options opt;
  if (ext == "ply" || ext == "stl") opt += OpenMesh::IO::Options::Binary;
  std::ostringstream os;
  // OpenMesh's OBJ and STL writers announce themselves on omlog (stderr): a
  // stage's stderr carries only its own messages, so that log is off here.
  const bool log_was_on = omlog().is_enabled();
  omlog().disable();
  const bool encoded = OpenMesh::IO::write_mesh(mesh, os, ext, opt, 10);
  if (log_was_on) omlog().enable();
  if (!encoded) throw Error("cannot encode the mesh as " + ext);
  write_file_atomic(path, os.str());
}

}  // namespace pfc
