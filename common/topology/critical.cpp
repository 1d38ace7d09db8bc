#include "topology/critical.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

#include "io/envelope.h"
#include "core/error.h"
#include "topology/union_find.h"

namespace pfc {

namespace {


// Builds a CSR incidence (vertex -> cells) from per-cell vertex lists.
template <size_t N>
void build_incidence(int n_vertices, const std::vector<std::array<int, N>>& cells,
                     std::vector<int>& offsets, std::vector<int>& items) {
  offsets.assign(static_cast<size_t>(n_vertices) + 1, 0);
  for (const auto& c : cells)
    for (int v : c) ++offsets[v + 1];
  for (int v = 0; v < n_vertices; ++v) offsets[v + 1] += offsets[v];
  items.assign(static_cast<size_t>(offsets[n_vertices]), -1);
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (int i = 0; i < static_cast<int>(cells.size()); ++i)
    for (int v : cells[i]) items[fill[v]++] = i;
}

}  // namespace

CellComplex build_complex(int n_vertices, const std::vector<std::array<int, 3>>& triangles) {
  if (n_vertices < 0) throw Error("build_complex: negative vertex count");
  CellComplex c;
  c.n_vertices = n_vertices;
  c.triangles = triangles;
  const int n_tri = static_cast<int>(triangles.size());

  // Reject bad indices and degenerate triangles (the first by triangle order).
  for (int t = 0; t < n_tri; ++t) {
    std::array<int, 3> s = triangles[t];
    for (int v : s)
      if (v < 0 || v >= n_vertices)
        throw Error("triangle " + std::to_string(t) + " has an invalid vertex id " +
                    std::to_string(v));
    std::sort(s.begin(), s.end());
    if (s[0] == s[1] || s[1] == s[2])
      throw Error("triangle " + std::to_string(t) + " is degenerate (repeated vertex)");
  }

  // The sides of the triangles grouped by edge (lo, hi) in increasing order
  // of lo * #V + hi, then of triangle id: a counting sort by lo (filled in
  // triangle order) and an insertion sort by hi within each (small) group.
  struct Side {
    int hi;
    int tri;
    int slot;
  };
  std::vector<int> start(static_cast<size_t>(n_vertices) + 1, 0);
  for (const auto& tr : triangles)
    for (int k = 0; k < 3; ++k) ++start[std::min(tr[k], tr[(k + 1) % 3]) + 1];
  for (int v = 0; v < n_vertices; ++v) start[v + 1] += start[v];
  std::vector<Side> sides(static_cast<size_t>(n_tri) * 3);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int t = 0; t < n_tri; ++t)
      for (int k = 0; k < 3; ++k) {
        const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
        sides[fill[std::min(a, b)]++] = {std::max(a, b), t, k};
      }
  }
  for (int v = 0; v < n_vertices; ++v)
    for (int i = start[v] + 1; i < start[v + 1]; ++i) {
      const Side x = sides[i];
      int j = i;
      for (; j > start[v] && sides[j - 1].hi > x.hi; --j) sides[j] = sides[j - 1];
      sides[j] = x;
    }
  // Two triangles on the same three vertices share all their edges: they
  // meet in one edge's group with the same third vertex. Refused before any
  // non-manifold edge, as by a sort of the vertex sets.
  auto third = [&](const Side& x) { return triangles[x.tri][(x.slot + 2) % 3]; };
  int first_non_manifold = -1, non_manifold_count = 0, lo_of_first = -1;
  for (int v = 0; v < n_vertices; ++v)
    for (int i = start[v]; i < start[v + 1];) {
      int j = i;
      while (j < start[v + 1] && sides[j].hi == sides[i].hi) ++j;
      for (int x = i; x < j; ++x)
        for (int y = x + 1; y < j; ++y)
          if (third(sides[x]) == third(sides[y]))
            throw Error("the mesh has two triangles on the same three vertices");
      if (j - i > 2 && first_non_manifold < 0) {
        first_non_manifold = i;
        non_manifold_count = j - i;
        lo_of_first = v;
      }
      i = j;
    }
  if (first_non_manifold >= 0)
    throw Error("non-manifold edge (" + std::to_string(lo_of_first) + ", " +
                std::to_string(sides[first_non_manifold].hi) + ") has " +
                std::to_string(non_manifold_count) + " triangles");

  c.triangle_edges.assign(static_cast<size_t>(n_tri), {{-1, -1, -1}});
  c.edges.reserve(static_cast<size_t>(n_tri) * 3 / 2 + 1);
  c.edge_triangles.reserve(c.edges.capacity());
  for (int v = 0; v < n_vertices; ++v)
    for (int i = start[v]; i < start[v + 1];) {
      int j = i;
      while (j < start[v + 1] && sides[j].hi == sides[i].hi) ++j;
      const int e = c.n_edges();
      c.edges.push_back({{v, sides[i].hi}});
      c.edge_triangles.push_back({{sides[i].tri, j - i == 2 ? sides[i + 1].tri : -1}});
      for (int k = i; k < j; ++k) c.triangle_edges[sides[k].tri][sides[k].slot] = e;
      i = j;
    }
  build_incidence(n_vertices, c.edges, c.vertex_edge_offsets, c.vertex_edges);
  build_incidence(n_vertices, c.triangles, c.vertex_triangle_offsets, c.vertex_triangles);
  return c;
}

CellComplex build_complex(const Mesh& mesh) {
  return build_complex(static_cast<int>(mesh.n_vertices()), mesh_triangles(mesh));
}

std::vector<int> vertex_ranks(const std::vector<double>& field) {
  const int n = static_cast<int>(field.size());
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return field[a] != field[b] ? field[a] < field[b] : a < b;
  });
  std::vector<int> rank(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) rank[order[i]] = i;
  return rank;
}

namespace {

// A cell of one lower star: an edge (v, u) or a triangle (v, u, w), u, w lower.
struct LocalCell {
  int k1 = 0;          // highest rank below v's (edge: rank of u; triangle: max rank)
  int k2 = -1;         // next rank (triangle: min rank; edge: -1, so an edge precedes
                       // the triangles it is a prefix of)
  int id = -1;         // edge or triangle id in the complex
  bool triangle = false;
  bool done = false;   // paired or critical
  std::array<int, 2> faces{{-1, -1}};  // triangles: local indices of their two edges in the star
};

bool local_less(const LocalCell& a, const LocalCell& b) {
  return a.k1 != b.k1 ? a.k1 < b.k1 : a.k2 < b.k2;
}

// Pops the local cell with the smallest key among those not done; -1 if none.
int pop_min(std::vector<int>& queue, const std::vector<LocalCell>& cells) {
  int best = -1;
  size_t best_pos = 0;
  for (size_t i = 0; i < queue.size();) {
    if (cells[queue[i]].done) {
      queue[i] = queue.back();
      queue.pop_back();
      continue;
    }
    if (best < 0 || local_less(cells[queue[i]], cells[best])) {
      best = queue[i];
      best_pos = i;
    }
    ++i;
  }
  if (best >= 0) {
    queue[best_pos] = queue.back();
    queue.pop_back();
  }
  return best;
}

int unpaired_faces(const LocalCell& t, const std::vector<LocalCell>& cells) {
  return (cells[t.faces[0]].done ? 0 : 1) + (cells[t.faces[1]].done ? 0 : 1);
}

// Appends the critical cell (dim, id) of a MorseResult, its dim + 1 vertices
// `verts` ordered by decreasing rank.
void add_critical(MorseResult& r, const std::vector<int>& rank, const std::vector<double>& field, int dim, int id,
                  std::array<int, 3> verts) {
  CriticalCell c;
  c.dim = dim;
  c.id = id;
  std::sort(verts.begin(), verts.begin() + dim + 1, [&](int a, int b) { return rank[a] > rank[b]; });
  c.cell = verts;
  c.vertex = verts[0];
  c.value = field[c.vertex];
  r.critical.push_back(c);
}

// The lower star of one vertex v and the queues that pair its cells; the
// buffers are reused from vertex to vertex.
struct LowerStar {
  std::vector<LocalCell> cells;  // the lower edges [0, n_edges), then the lower triangles
  int n_edges = 0;
  std::vector<int> pq_zero, pq_one;  // local cell indices: no / one unpaired face
};

// Collects the lower star of v: its edges to lower neighbours, then its
// triangles whose two other vertices are lower, each with its two local edges.
void collect_lower_star(const CellComplex& complex, const std::vector<int>& rank, int v, LowerStar& star) {
  std::vector<LocalCell>& cells = star.cells;
  cells.clear();
  for (int i = complex.vertex_edge_offsets[v]; i < complex.vertex_edge_offsets[v + 1]; ++i) {
    const int e = complex.vertex_edges[i];
    const int u = complex.edges[e][0] == v ? complex.edges[e][1] : complex.edges[e][0];
    if (rank[u] < rank[v]) {
      LocalCell c;
      c.k1 = rank[u];
      c.id = e;
      cells.push_back(c);
    }
  }
  const int n_local_edges = star.n_edges = static_cast<int>(cells.size());
  if (n_local_edges == 0) return;  // no lower triangle either
  auto local_edge = [&](int e) {
    for (int i = 0; i < n_local_edges; ++i)
      if (cells[i].id == e) return i;
    return -1;
  };
  for (int i = complex.vertex_triangle_offsets[v]; i < complex.vertex_triangle_offsets[v + 1]; ++i) {
    const int t = complex.vertex_triangles[i];
    int lower = 0, ra = -1, rb = -1;
    for (int w : complex.triangles[t]) {
      if (w == v) continue;
      if (rank[w] < rank[v]) ++lower;
      (ra < 0 ? ra : rb) = rank[w];
    }
    if (lower != 2) continue;
    LocalCell c;
    c.k1 = std::max(ra, rb);
    c.k2 = std::min(ra, rb);
    c.id = t;
    c.triangle = true;
    int k = 0;
    for (int e : complex.triangle_edges[t]) {
      const auto& ev = complex.edges[e];
      if (ev[0] == v || ev[1] == v) c.faces[k++] = local_edge(e);
    }
    cells.push_back(c);
  }
}

// Queues the triangles of the star with local edge `edge` as a face, not
// done, with one unpaired face.
void push_cofaces(LowerStar& star, int edge) {
  const std::vector<LocalCell>& cells = star.cells;
  for (int i = star.n_edges; i < static_cast<int>(cells.size()); ++i)
    if (!cells[i].done && (cells[i].faces[0] == edge || cells[i].faces[1] == edge) &&
        unpaired_faces(cells[i], cells) == 1)
      star.pq_one.push_back(i);
}

// ProcessLowerStars on the (non-empty) lower star of v: v pairs with its
// lowest edge; then, lowest first, a triangle with one unpaired face pairs
// with it, and a cell with none is critical.
void pair_lower_star(const CellComplex& complex, const std::vector<int>& rank, const std::vector<double>& field,
                     int v, LowerStar& star, MorseResult& r) {
  std::vector<LocalCell>& cells = star.cells;
  // delta: the lowest edge; pair it with v.
  int delta = 0;
  for (int i = 1; i < star.n_edges; ++i)
    if (local_less(cells[i], cells[delta])) delta = i;
  cells[delta].done = true;
  r.vertex_edge[v] = cells[delta].id;
  r.edge_vertex[cells[delta].id] = v;
  star.pq_zero.clear();
  star.pq_one.clear();
  for (int i = 0; i < star.n_edges; ++i)
    if (i != delta) star.pq_zero.push_back(i);
  push_cofaces(star, delta);

  while (true) {
    int alpha;
    while ((alpha = pop_min(star.pq_one, cells)) >= 0) {
      LocalCell& a = cells[alpha];
      if (unpaired_faces(a, cells) == 0) {
        star.pq_zero.push_back(alpha);
        continue;
      }
      const int f = cells[a.faces[0]].done ? a.faces[1] : a.faces[0];
      a.done = true;
      cells[f].done = true;
      r.edge_triangle[cells[f].id] = a.id;
      r.triangle_edge[a.id] = cells[f].id;
      push_cofaces(star, f);  // a triangle has no cofaces in a 2-complex
    }
    const int gamma = pop_min(star.pq_zero, cells);
    if (gamma < 0) break;
    LocalCell& g = cells[gamma];
    g.done = true;
    if (g.triangle) {
      add_critical(r, rank, field, 2, g.id, complex.triangles[g.id]);
    } else {
      add_critical(r, rank, field, 1, g.id, {{complex.edges[g.id][0], complex.edges[g.id][1], -1}});
      push_cofaces(star, gamma);
    }
  }
}

// Sorts the critical cells in increasing key order, indexes them
// (critical_index) and counts them by type.
void sort_critical_cells(MorseResult& r, const std::vector<int>& rank, int nv, int ne, int nt) {
  auto rank_or = [&](int w) { return w < 0 ? -1 : rank[w]; };
  std::sort(r.critical.begin(), r.critical.end(), [&](const CriticalCell& a, const CriticalCell& b) {
    for (int k = 0; k < 3; ++k) {
      const int ra = rank_or(a.cell[k]), rb = rank_or(b.cell[k]);
      if (ra != rb) return ra < rb;
    }
    return false;
  });
  r.critical_index.assign(static_cast<size_t>(nv + ne + nt), -1);
  const int base[3] = {0, nv, nv + ne};
  for (int i = 0; i < static_cast<int>(r.critical.size()); ++i) {
    const CriticalCell& c = r.critical[i];
    r.critical_index[base[c.dim] + c.id] = i;
    (c.dim == 0 ? r.n_minima : c.dim == 1 ? r.n_saddles : r.n_maxima)++;
  }
}

// Follows the gradient paths of every saddle: down to the minima its two
// ends reach, up to the maxima its two sides reach (-1 = the boundary).
void trace_gradient_paths(const CellComplex& complex, MorseResult& r) {
  const int nv = complex.n_vertices, nt = complex.n_triangles();
  const int triangle_base = nv + complex.n_edges();  // of triangles in critical_index
  // down: vertex -> critical index of the minimum its path reaches.
  std::vector<int> vertex_min(static_cast<size_t>(nv), -2), stack;
  for (int v0 = 0; v0 < nv; ++v0) {
    int v = v0;
    stack.clear();
    while (vertex_min[v] == -2) {
      if (r.vertex_edge[v] < 0) {
        vertex_min[v] = r.critical_index[v];
        break;
      }
      stack.push_back(v);
      const auto& ev = complex.edges[r.vertex_edge[v]];
      v = ev[0] == v ? ev[1] : ev[0];
    }
    for (int w : stack) vertex_min[w] = vertex_min[v];
  }
  // up: triangle -> critical index of the maximum its path reaches, -1 = boundary.
  std::vector<int> triangle_max(static_cast<size_t>(nt), -2);
  for (int t0 = 0; t0 < nt; ++t0) {
    int t = t0, result = -2;
    stack.clear();
    while (true) {
      if (triangle_max[t] != -2) {
        result = triangle_max[t];
        break;
      }
      if (r.triangle_edge[t] < 0) {
        result = triangle_max[t] = r.critical_index[triangle_base + t];
        break;
      }
      stack.push_back(t);
      const auto& et = complex.edge_triangles[r.triangle_edge[t]];
      const int next = et[0] == t ? et[1] : et[0];
      if (next < 0) {
        result = -1;
        break;
      }
      t = next;
    }
    for (int s : stack) triangle_max[s] = result;
  }
  for (CriticalCell& c : r.critical) {
    if (c.dim != 1) continue;
    const auto& ev = complex.edges[c.id];
    c.down = {{vertex_min[ev[0]], vertex_min[ev[1]]}};
    for (int k = 0; k < 2; ++k) {
      const int t = complex.edge_triangles[c.id][k];
      c.up[k] = t < 0 ? -1 : triangle_max[t];
    }
  }
}

// The connected components, numbered by their lowest vertex id, with their
// lowest and highest vertices; a component with a boundary edge is not closed.
void find_components(const CellComplex& complex, const std::vector<int>& rank, const std::vector<double>& field,
                     MorseResult& r) {
  const int nv = complex.n_vertices, ne = complex.n_edges();
  DisjointSets sets(nv);
  for (const auto& ev : complex.edges) {
    const int a = sets.find(ev[0]), b = sets.find(ev[1]);
    if (a != b) sets.parent[std::max(a, b)] = std::min(a, b);
  }
  r.component.assign(static_cast<size_t>(nv), -1);
  std::vector<int> root_component(static_cast<size_t>(nv), -1);
  for (int v = 0; v < nv; ++v) {
    const int root = sets.find(v);
    if (root_component[root] < 0) {
      root_component[root] = static_cast<int>(r.components.size());
      ComponentExtent ce;
      ce.min_vertex = ce.max_vertex = v;
      r.components.push_back(ce);
    }
    const int ci = r.component[v] = root_component[root];
    ComponentExtent& ce = r.components[ci];
    if (rank[v] < rank[ce.min_vertex]) ce.min_vertex = v;
    if (rank[v] > rank[ce.max_vertex]) ce.max_vertex = v;
  }
  for (ComponentExtent& ce : r.components) {
    ce.min_value = field[ce.min_vertex];
    ce.max_value = field[ce.max_vertex];
  }
  for (int e = 0; e < ne; ++e)
    if (complex.is_boundary_edge(e)) r.components[r.component[complex.edges[e][0]]].closed = false;
}

}  // namespace

MorseResult process_lower_stars(const CellComplex& complex, const std::vector<double>& field) {
  const int nv = complex.n_vertices, ne = complex.n_edges(), nt = complex.n_triangles();
  if (static_cast<int>(field.size()) != nv)
    throw Error("the field has " + std::to_string(field.size()) + " values for " +
                std::to_string(nv) + " vertices");
  for (int v = 0; v < nv; ++v)
    if (!std::isfinite(field[v]))
      throw Error("the field is not finite at vertex " + std::to_string(v));

  const std::vector<int> rank = vertex_ranks(field);
  MorseResult r;
  r.vertex_edge.assign(static_cast<size_t>(nv), -1);
  r.edge_vertex.assign(static_cast<size_t>(ne), -1);
  r.edge_triangle.assign(static_cast<size_t>(ne), -1);
  r.triangle_edge.assign(static_cast<size_t>(nt), -1);
  LowerStar star;
  for (int v = 0; v < nv; ++v) {
    collect_lower_star(complex, rank, v, star);
    if (star.n_edges == 0) add_critical(r, rank, field, 0, v, {{v, -1, -1}});  // a minimum
    else pair_lower_star(complex, rank, field, v, star, r);
  }
  sort_critical_cells(r, rank, nv, ne, nt);
  trace_gradient_paths(complex, r);
  find_components(complex, rank, field, r);
  return r;
}

MorseResult process_lower_stars(const Mesh& mesh, const std::vector<double>& field) {
  return process_lower_stars(build_complex(mesh), field);
}

namespace {

const char* type_name(int dim) { return dim == 0 ? "min" : dim == 1 ? "saddle" : "max"; }

[[noreturn]] void bad_key(const std::string& path, const std::string& what) {
  throw Error(file_name(path) + ": bad pfc.critical data: " + what);
}

int get_int(const json& obj, const char* key, const std::string& path, int lo, int hi) {
  if (!obj.is_object() || !obj.contains(key) || !obj[key].is_number_integer())
    bad_key(path, std::string("\"") + key + "\" is missing or not an integer");
  const auto v = obj[key].get<long long>();
  if (v < lo || v > hi) bad_key(path, std::string("\"") + key + "\" out of range");
  return static_cast<int>(v);
}

double get_number(const json& obj, const char* key, const std::string& path) {
  if (!obj.is_object() || !obj.contains(key) || !obj[key].is_number())
    bad_key(path, std::string("\"") + key + "\" is missing or not a number");
  return obj[key].get<double>();
}

}  // namespace

void add_critical_payload(json& doc, const CellComplex& complex, const MorseResult& morse,
                          const std::vector<double>& field, const std::string& field_name,
                          const Mesh& mesh) {
  doc["field"] = json{{"name", field_name}, {"values", field}};
  doc["counts"] = json{{"vertices", complex.n_vertices},
                       {"edges", complex.n_edges()},
                       {"triangles", complex.n_triangles()},
                       {"euler_characteristic", complex.euler_characteristic()},
                       {"minima", morse.n_minima},
                       {"saddles", morse.n_saddles},
                       {"maxima", morse.n_maxima}};
  json comps = json::array();
  for (const ComponentExtent& c : morse.components)
    comps.push_back(json{{"min_vertex", c.min_vertex},
                         {"min_value", c.min_value},
                         {"max_vertex", c.max_vertex},
                         {"max_value", c.max_value},
                         {"closed", c.closed}});
  doc["components"] = comps;
  json cells = json::array();
  for (const CriticalCell& c : morse.critical) {
    const auto p = mesh.point(Mesh::VertexHandle(c.vertex));
    json j{{"type", type_name(c.dim)},
           {"dim", c.dim},
           {"vertex", c.vertex},
           {"cell", std::vector<int>(c.cell.begin(), c.cell.begin() + c.dim + 1)},
           {"value", c.value},
           {"position", {p[0], p[1], p[2]}},
           {"component", morse.component[c.vertex]}};
    if (c.dim == 1) {
      j["down"] = {c.down[0], c.down[1]};
      json up = json::array();
      for (int u : c.up) up.push_back(u < 0 ? json(nullptr) : json(u));
      j["up"] = up;
    }
    cells.push_back(j);
  }
  doc["critical"] = cells;
}

CriticalDocument critical_from_json(const json& doc, const std::string& path) {
  CriticalDocument out;
  const json& f = require(doc, "field", path);
  if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("values") ||
      !f["values"].is_array())
    bad_key(path, "\"field\" needs \"name\" and \"values\"");
  out.field_name = f["name"].get<std::string>();
  for (const json& v : f["values"]) {
    if (!v.is_number()) bad_key(path, "a field value is not a number");
    out.field.push_back(v.get<double>());
  }
  const int nv = static_cast<int>(out.field.size());
  const json& mesh_block = require(doc, "mesh", path);
  if (!mesh_block.is_object() || !mesh_block.contains("n_vertices") || mesh_block["n_vertices"] != nv)
    bad_key(path, "the field has " + std::to_string(nv) + " values, the mesh block another count");
  out.positions.assign(static_cast<size_t>(nv), {{0.0, 0.0, 0.0}});
  MorseResult& m = out.morse;
  m.component.assign(static_cast<size_t>(nv), -1);
  const json& comps = require(doc, "components", path);
  if (!comps.is_array()) bad_key(path, "\"components\" is not an array");
  for (const json& c : comps) {
    ComponentExtent ce;
    ce.min_vertex = get_int(c, "min_vertex", path, 0, nv - 1);
    ce.max_vertex = get_int(c, "max_vertex", path, 0, nv - 1);
    ce.min_value = get_number(c, "min_value", path);
    ce.max_value = get_number(c, "max_value", path);
    if (!c.contains("closed") || !c["closed"].is_boolean()) bad_key(path, "\"closed\" is missing");
    ce.closed = c["closed"].get<bool>();
    m.components.push_back(ce);
  }
  const json& cells = require(doc, "critical", path);
  if (!cells.is_array()) bad_key(path, "\"critical\" is not an array");
  const int n = static_cast<int>(cells.size()), nc = static_cast<int>(m.components.size());
  for (int i = 0; i < n; ++i) {
    const json& j = cells[i];
    CriticalCell c;
    c.id = i;
    c.dim = get_int(j, "dim", path, 0, 2);
    c.vertex = get_int(j, "vertex", path, 0, nv - 1);
    c.value = get_number(j, "value", path);
    if (c.value != out.field[c.vertex]) bad_key(path, "a critical value differs from the field");
    if (j.contains("cell") && j["cell"].is_array())
      for (int k = 0; k < std::min(3, static_cast<int>(j["cell"].size())); ++k)
        if (j["cell"][k].is_number_integer()) c.cell[k] = j["cell"][k].get<int>();
    const int comp = get_int(j, "component", path, 0, nc - 1);
    m.component[c.vertex] = comp;
    if (j.contains("position") && j["position"].is_array() && j["position"].size() == 3)
      for (int k = 0; k < 3; ++k)
        if (j["position"][k].is_number()) out.positions[c.vertex][k] = j["position"][k].get<double>();
    if (c.dim == 1) {
      const json& down = require(j, "down", path);
      const json& up = require(j, "up", path);
      if (!down.is_array() || down.size() != 2 || !up.is_array() || up.size() != 2)
        bad_key(path, "a saddle needs \"down\" and \"up\" of two entries");
      for (int k = 0; k < 2; ++k) {
        if (!down[k].is_number_integer()) bad_key(path, "a \"down\" entry is not an index");
        c.down[k] = down[k].get<int>();
        if (up[k].is_null()) {
          c.up[k] = -1;
        } else if (up[k].is_number_integer()) {
          c.up[k] = up[k].get<int>();
        } else {
          bad_key(path, "an \"up\" entry is neither an index nor null");
        }
      }
    }
    (c.dim == 0 ? m.n_minima : c.dim == 1 ? m.n_saddles : m.n_maxima)++;
    m.critical.push_back(c);
  }
  // Saddles must point at extrema of the right dimension.
  for (const CriticalCell& c : m.critical) {
    if (c.dim != 1) continue;
    for (int k = 0; k < 2; ++k) {
      if (c.down[k] < 0 || c.down[k] >= n || m.critical[c.down[k]].dim != 0)
        bad_key(path, "a saddle's \"down\" is not the index of a minimum");
      if (c.up[k] >= n || (c.up[k] >= 0 && m.critical[c.up[k]].dim != 2))
        bad_key(path, "a saddle's \"up\" is not the index of a maximum");
    }
  }
  return out;
}

int restrict_critical_cells(MorseResult& morse, const std::vector<char>& kept) {
  const int n = static_cast<int>(morse.critical.size());
  std::vector<int> new_index(static_cast<size_t>(n), -1);
  std::vector<CriticalCell> cells;
  for (int i = 0; i < n; ++i) {
    const int v = morse.critical[i].vertex;
    if (v >= 0 && v < static_cast<int>(kept.size()) && kept[v]) {
      new_index[i] = static_cast<int>(cells.size());
      cells.push_back(morse.critical[i]);
    }
  }
  const int dropped = n - static_cast<int>(cells.size());
  if (dropped == 0) return 0;
  auto renumber = [&](int i) {
    if (i < 0) return i;  // the boundary
    if (new_index[i] < 0) throw Error("restrict_critical_cells: a kept saddle's gradient path ends on a dropped cell");
    return new_index[i];
  };
  morse.n_minima = morse.n_saddles = morse.n_maxima = 0;
  for (CriticalCell& c : cells) {
    if (c.dim == 1)
      for (int k = 0; k < 2; ++k) {
        c.down[k] = renumber(c.down[k]);
        c.up[k] = renumber(c.up[k]);
      }
    (c.dim == 0 ? morse.n_minima : c.dim == 1 ? morse.n_saddles : morse.n_maxima)++;
  }
  for (int& ci : morse.critical_index)
    if (ci >= 0) ci = new_index[ci];
  morse.critical = std::move(cells);
  return dropped;
}

CriticalResult run_critical(const Mesh& mesh, const std::vector<double>& field) {
  CriticalResult out;
  out.complex = build_complex(mesh);
  out.morse = process_lower_stars(out.complex, field);
  const ComponentRestriction keep = restrict_to_largest_component(mesh);
  out.components = keep.summary;
  if (keep.summary.restricts()) out.n_ignored_cells = restrict_critical_cells(out.morse, keep.kept);
  return out;
}

}  // namespace pfc
