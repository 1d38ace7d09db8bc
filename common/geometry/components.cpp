// Connected components of the faces, their areas, and the largest one.
#include "geometry/components.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace pfc {

namespace {

// The area of face f (mesh units^2), its vertices taken from its halfedge on
// (the order every pfc area sum uses, so the sums agree bit for bit).
double face_area(const Mesh& mesh, Mesh::FaceHandle f) {
  auto it = mesh.cfv_begin(f);
  const auto a = mesh.point(*it), b = mesh.point(*++it), c = mesh.point(*++it);
  return 0.5 * ((b - a) % (c - a)).norm();
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g %%", 100.0 * share);
  return buf;
}

}  // namespace

MeshComponents mesh_components(const Mesh& mesh) {
  const int nv = static_cast<int>(mesh.n_vertices());
  std::vector<int> parent(static_cast<size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(static_cast<size_t>(nv), 0);
  for (auto f : mesh.faces()) {
    int first = -1;
    for (auto v : mesh.fv_range(f)) {
      used[v.idx()] = 1;
      if (first < 0) {
        first = v.idx();
        continue;
      }
      const int a = find_root(parent, first), b = find_root(parent, v.idx());
      if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the lowest id
    }
  }
  // Components numbered by their lowest vertex first, then sorted by area.
  std::vector<int> raw(static_cast<size_t>(nv), -1), root_id(static_cast<size_t>(nv), -1);
  std::vector<int> lowest, count;
  MeshComponents out;
  for (int v = 0; v < nv; ++v) {
    if (!used[v]) {
      ++out.n_stray_vertices;
      continue;
    }
    const int r = find_root(parent, v);
    if (root_id[r] < 0) {
      root_id[r] = static_cast<int>(lowest.size());
      lowest.push_back(v);
      count.push_back(0);
    }
    raw[v] = root_id[r];
    ++count[raw[v]];
  }
  const int nc = static_cast<int>(lowest.size());
  std::vector<double> area(static_cast<size_t>(nc), 0.0);
  std::vector<int> faces(static_cast<size_t>(nc), 0);
  for (auto f : mesh.faces()) {
    const double a = face_area(mesh, f);
    const int c = raw[mesh.cfv_begin(f)->idx()];
    area[c] += a;
    ++faces[c];
    out.total_area += a;
  }
  std::vector<int> order(static_cast<size_t>(nc));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return area[x] > area[y]; });
  std::vector<int> rank(static_cast<size_t>(nc));
  for (int k = 0; k < nc; ++k) {
    rank[order[k]] = k;
    out.area.push_back(area[order[k]]);
    out.lowest_vertex.push_back(lowest[order[k]]);
    out.n_vertices.push_back(count[order[k]]);
    out.n_faces.push_back(faces[order[k]]);
  }
  out.component.assign(static_cast<size_t>(nv), -1);
  for (int v = 0; v < nv; ++v)
    if (raw[v] >= 0) out.component[v] = rank[raw[v]];
  return out;
}

ComponentRestriction restrict_to_largest_component(const Mesh& mesh) {
  ComponentRestriction r;
  r.components = mesh_components(mesh);
  const MeshComponents& mc = r.components;
  const int nv = static_cast<int>(mesh.n_vertices());
  r.kept.assign(static_cast<size_t>(nv), 0);
  for (int v = 0; v < nv; ++v) r.kept[v] = mc.component[v] == 0 ? 1 : 0;
  ComponentSummary& s = r.summary;
  s.n_components = mc.n_components();
  s.n_kept = mc.n_components() > 0 ? 1 : 0;
  s.n_vertices = nv;
  s.n_stray_vertices = mc.n_stray_vertices;
  if (s.n_kept > 0) {
    s.kept_lowest_vertex = mc.lowest_vertex[0];
    s.n_vertices_kept = mc.n_vertices[0];
    s.area_kept = mc.area[0];
    s.area_share_kept = mc.total_area > 0 ? mc.area[0] / mc.total_area : 1.0;
    if (mc.n_components() > 1 && mc.area[0] > 0) s.largest_ignored_ratio = mc.area[1] / mc.area[0];
  }
  return r;
}

double kept_area(const Mesh& mesh, const std::vector<char>& kept) {
  double area = 0;
  for (auto f : mesh.faces()) {
    bool all = true;
    for (auto v : mesh.fv_range(f)) all = all && kept[v.idx()];
    if (all) area += face_area(mesh, f);
  }
  return area;
}

std::string component_summary_line(const ComponentSummary& s) {
  if (!s.restricts()) return "";
  const int ignored = s.n_components - s.n_kept;
  std::string line =
      "the mesh has " + std::to_string(s.n_components) + (s.n_components == 1 ? " component" : " components");
  if (s.n_stray_vertices > 0)
    line += " and " + std::to_string(s.n_stray_vertices) +
            (s.n_stray_vertices == 1 ? " vertex" : " vertices") + " without faces";
  if (s.n_kept == 0) return line + ": no face to use";
  line += ": using the largest component (" + std::to_string(s.n_vertices_kept) + " vertices, " +
          percent(s.area_share_kept) + " of the area)";
  if (ignored > 0)
    line += ", ignoring " + std::to_string(ignored) + (ignored == 1 ? " other component (" : " other components (") +
            percent(1.0 - s.area_share_kept) + " of the area; the largest has " + percent(s.largest_ignored_ratio) +
            " of the kept one's area)";
  if (s.n_stray_vertices > 0) line += (ignored > 0 ? " and the " : ", ignoring the ") + std::string("stray vertices");
  return line;
}

}  // namespace pfc
