#include "geometry/curvature.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/parallel.h"
#include "geometry/normals.h"
#include "topology/union_find.h"

namespace pfc {

CurvatureMethod parse_curvature_method(const std::string& name) {
  if (name == "quadric") return CurvatureMethod::QuadricFit;
  if (name == "angle-defect") return CurvatureMethod::AngleDefect;
  throw Error("unknown curvature method '" + name + "' (use quadric or angle-defect)");
}

std::string to_string(CurvatureMethod method) {
  return method == CurvatureMethod::QuadricFit ? "quadric" : "angle-defect";
}

double surface_area(const Mesh& mesh) {
  double area = 0;
  for (auto fh : mesh.faces()) {
    auto it = mesh.cfv_iter(fh);
    const auto& p0 = mesh.point(*it);
    const auto& p1 = mesh.point(*++it);
    const auto& p2 = mesh.point(*++it);
    area += 0.5 * OpenMesh::cross(p1 - p0, p2 - p0).norm();
  }
  return area;
}

namespace {

Eigen::Vector3d to_eigen(const OpenMesh::Vec3d& p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

// Angle-defect curvature with a barycentric (one third) area.
void angle_defect(const Mesh& mesh, CurvatureResult& out) {
  const size_t nv = mesh.n_vertices();
  std::vector<double> angle_sum(nv, 0.0), area(nv, 0.0);
  for (auto fh : mesh.faces()) {
    Mesh::VertexHandle v[3];
    int k = 0;
    for (auto vh : mesh.fv_range(fh)) v[k++] = vh;
    Eigen::Vector3d p[3] = {to_eigen(mesh.point(v[0])), to_eigen(mesh.point(v[1])), to_eigen(mesh.point(v[2]))};
    double a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d e1 = p[(i + 1) % 3] - p[i], e2 = p[(i + 2) % 3] - p[i];
      double n1 = e1.norm(), n2 = e2.norm();
      double ang = (n1 > 0 && n2 > 0) ? std::acos(std::clamp(e1.dot(e2) / (n1 * n2), -1.0, 1.0)) : 0.0;
      angle_sum[v[i].idx()] += ang;
      area[v[i].idx()] += a / 3.0;
    }
  }
  out.gauss.assign(nv, 0.0);
  out.mean.assign(nv, 0.0);
  for (auto vh : mesh.vertices()) {
    const int i = vh.idx();
    if (mesh.is_isolated(vh) || area[i] <= 0) continue;
    const double full = mesh.is_boundary(vh) ? M_PI : 2 * M_PI;
    out.gauss[i] = (full - angle_sum[i]) / area[i];
  }
}

// The points a fit may use: the vertices themselves, or, on a mesh so dense
// that a ball would hold far more vertices than a fit needs, the centroids of
// connected clusters of vertices sharing a grid cell (so the work per vertex
// stays bounded and the whole pass linear in the vertex count).
struct FitGraph {
  std::vector<Eigen::Vector3d> pos;   // node positions
  std::vector<int> offset, adj;       // CSR adjacency between nodes
  std::vector<int> node_of_vertex;    // vertex -> node
  std::vector<double> weight;         // clustered: members per node (least-squares weight); area_weights: area per node
  bool clustered = false;
};

// A third of the incident faces' areas per vertex, in units of `unit` (the
// mean area per vertex: weights free of the mesh's scale) (#V).
std::vector<double> vertex_areas(const Mesh& mesh, double unit) {
  std::vector<double> area(mesh.n_vertices(), 0.0);
  for (auto fh : mesh.faces()) {
    auto it = mesh.cfv_iter(fh);
    const auto v0 = *it, v1 = *++it, v2 = *++it;
    const double a =
        0.5 * OpenMesh::cross(mesh.point(v1) - mesh.point(v0), mesh.point(v2) - mesh.point(v0)).norm() / (3.0 * unit);
    area[static_cast<size_t>(v0.idx())] += a;
    area[static_cast<size_t>(v1.idx())] += a;
    area[static_cast<size_t>(v2.idx())] += a;
  }
  return area;
}

FitGraph build_fit_graph(const Mesh& mesh, double radius, int max_ball_points, bool area_weights) {
  FitGraph g;
  const int nv = static_cast<int>(mesh.n_vertices());
  std::vector<Eigen::Vector3d> vpos(static_cast<size_t>(nv));
  for (int i = 0; i < nv; ++i) vpos[static_cast<size_t>(i)] = to_eigen(mesh.point(Mesh::VertexHandle(i)));
  // Expected vertices in a ball: pi r^2 / (area per vertex).
  const double area = surface_area(mesh);
  const double expected = nv > 0 && area > 0 ? M_PI * radius * radius * nv / area : 0;
  std::vector<std::pair<int, int>> edges;  // node pairs
  edges.reserve(mesh.n_edges());
  if (max_ball_points > 0 && expected > max_ball_points) {
    g.clustered = true;
    // Cell side so that a ball of radius sqrt(2) r (see compute_curvature)
    // holds about max_ball_points / 2 cells' worth of surface.
    const double cell = std::sqrt(2.0) * radius * std::sqrt(M_PI / (0.5 * max_ball_points));
    auto cell_of = [&](const Eigen::Vector3d& p) {
      return std::array<long long, 3>{static_cast<long long>(std::floor(p[0] / cell)),
                                      static_cast<long long>(std::floor(p[1] / cell)),
                                      static_cast<long long>(std::floor(p[2] / cell))};
    };
    std::vector<std::array<long long, 3>> vc(static_cast<size_t>(nv));
    for (int i = 0; i < nv; ++i) vc[static_cast<size_t>(i)] = cell_of(vpos[static_cast<size_t>(i)]);
    DisjointSets sets(nv);
    for (auto eh : mesh.edges()) {
      auto heh = mesh.halfedge_handle(eh, 0);
      int a = mesh.from_vertex_handle(heh).idx(), b = mesh.to_vertex_handle(heh).idx();
      if (vc[static_cast<size_t>(a)] != vc[static_cast<size_t>(b)]) continue;
      int ra = sets.find(a), rb = sets.find(b);
      if (ra != rb) sets.parent[static_cast<size_t>(std::max(ra, rb))] = std::min(ra, rb);
    }
    g.node_of_vertex.assign(static_cast<size_t>(nv), -1);
    std::vector<int> count;
    for (int i = 0; i < nv; ++i) {
      const int r = sets.find(i);
      if (g.node_of_vertex[static_cast<size_t>(r)] < 0) {
        g.node_of_vertex[static_cast<size_t>(r)] = static_cast<int>(g.pos.size());
        g.pos.push_back(Eigen::Vector3d::Zero());
        count.push_back(0);
      }
      const int node = g.node_of_vertex[static_cast<size_t>(r)];
      g.node_of_vertex[static_cast<size_t>(i)] = node;
      g.pos[static_cast<size_t>(node)] += vpos[static_cast<size_t>(i)];
      ++count[static_cast<size_t>(node)];
    }
    for (size_t k = 0; k < g.pos.size(); ++k) g.pos[k] /= count[k];
    g.weight.assign(count.begin(), count.end());  // a centroid stands for its members
    if (area_weights) {
      const std::vector<double> va = vertex_areas(mesh, area > 0 && nv > 0 ? area / nv : 1.0);
      std::fill(g.weight.begin(), g.weight.end(), 0.0);
      for (int i = 0; i < nv; ++i)
        g.weight[static_cast<size_t>(g.node_of_vertex[static_cast<size_t>(i)])] += va[static_cast<size_t>(i)];
    }
    for (auto eh : mesh.edges()) {
      auto heh = mesh.halfedge_handle(eh, 0);
      int a = g.node_of_vertex[static_cast<size_t>(mesh.from_vertex_handle(heh).idx())];
      int b = g.node_of_vertex[static_cast<size_t>(mesh.to_vertex_handle(heh).idx())];
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  } else {
    g.pos = std::move(vpos);
    g.node_of_vertex.resize(static_cast<size_t>(nv));
    std::iota(g.node_of_vertex.begin(), g.node_of_vertex.end(), 0);
    if (area_weights) g.weight = vertex_areas(mesh, area > 0 && nv > 0 ? area / nv : 1.0);
    for (auto eh : mesh.edges()) {
      auto heh = mesh.halfedge_handle(eh, 0);
      edges.emplace_back(mesh.from_vertex_handle(heh).idx(), mesh.to_vertex_handle(heh).idx());
    }
  }
  // CSR, neighbours of a node in the order OpenMesh would not guarantee anyway: by id.
  const size_t nn = g.pos.size();
  g.offset.assign(nn + 1, 0);
  for (const auto& e : edges) {
    ++g.offset[static_cast<size_t>(e.first) + 1];
    ++g.offset[static_cast<size_t>(e.second) + 1];
  }
  for (size_t k = 0; k < nn; ++k) g.offset[k + 1] += g.offset[k];
  g.adj.resize(static_cast<size_t>(g.offset[nn]));
  std::vector<int> fill(g.offset.begin(), g.offset.end() - 1);
  for (const auto& e : edges) {
    g.adj[static_cast<size_t>(fill[static_cast<size_t>(e.first)]++)] = e.second;
    g.adj[static_cast<size_t>(fill[static_cast<size_t>(e.second)]++)] = e.first;
  }
  for (size_t k = 0; k < nn; ++k) std::sort(g.adj.begin() + g.offset[k], g.adj.begin() + g.offset[k + 1]);
  return g;
}

// Nodes around the point c (node `start` holds it): those within `r` reached
// through edges whose endpoints are within `r`, grown by whole rings until at
// least `min_points` are found.
void gather_neighbourhood(const FitGraph& g, int start, const Eigen::Vector3d& c, double r, int min_points,
                          std::vector<int>& stamp, int tag, std::vector<int>& out, std::vector<int>& outside,
                          std::vector<int>& ring) {
  out.clear();
  outside.clear();
  const double r2 = r * r;
  out.push_back(start);
  stamp[static_cast<size_t>(start)] = tag;
  for (size_t qi = 0; qi < out.size(); ++qi) {
    const int u = out[qi];
    for (int k = g.offset[static_cast<size_t>(u)]; k < g.offset[static_cast<size_t>(u) + 1]; ++k) {
      const int w = g.adj[static_cast<size_t>(k)];
      if (stamp[static_cast<size_t>(w)] == tag) continue;
      stamp[static_cast<size_t>(w)] = tag;
      if ((g.pos[static_cast<size_t>(w)] - c).squaredNorm() <= r2) out.push_back(w);
      else outside.push_back(w);
    }
  }
  // Too few: add whole rings of what lies just outside.
  while (static_cast<int>(out.size()) < min_points && !outside.empty()) {
    ring.swap(outside);
    outside.clear();
    for (int w : ring) out.push_back(w);
    for (int w : ring)
      for (int k = g.offset[static_cast<size_t>(w)]; k < g.offset[static_cast<size_t>(w) + 1]; ++k) {
        const int u = g.adj[static_cast<size_t>(k)];
        if (stamp[static_cast<size_t>(u)] != tag) {
          stamp[static_cast<size_t>(u)] = tag;
          outside.push_back(u);
        }
      }
  }
}

// Upper triangle of A^T W A (`ata`, row-major with stride 16) and A^T W b
// (`atb`) for the N-column design matrix `rows` (#n by N, row-major),
// heights `z` (#n) and weights `w` (#n; nullptr = all 1), summed point by point.
template <int N>
void accumulate_normal_equations(const double* rows, const double* z, const double* w, int n, double* ata,
                                 double* atb) {
  double a[N][N] = {}, b[N] = {};
  for (int i = 0; i < n; ++i) {
    const double* row = rows + static_cast<size_t>(i) * N;
    const double wi = w ? w[i] : 1.0;
    for (int r = 0; r < N; ++r) {
      const double rv = row[r] * wi;
      for (int q = r; q < N; ++q) a[r][q] += rv * row[q];
      b[r] += rv * z[i];
    }
  }
  for (int r = 0; r < N; ++r) {
    atb[r] = b[r];
    for (int q = r; q < N; ++q) ata[r * 16 + q] = a[r][q];
  }
}

struct FitValues {
  double gauss = 0, mean = 0;
};

// The fit at point c with outward direction `up` (sum of face normals) over
// the points `pts`.
FitValues fit_quadric(const Eigen::Vector3d& c, const Eigen::Vector3d& up, const std::vector<Eigen::Vector3d>& pts,
                      const std::vector<double>& wts, int jet_degree, bool isotropic_quartic) {
  FitValues out;
  const int n = static_cast<int>(pts.size());
  if (n < 3) return out;
  // Points weigh `wts` (empty: all 1).
  const bool weighted = !wts.empty();
  auto w_of = [&](size_t i) { return weighted ? wts[i] : 1.0; };
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double w_sum = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    centroid += w_of(i) * pts[i];
    w_sum += w_of(i);
  }
  centroid /= w_sum;
  // Weighted covariance, entry (r, q) summed as (w d_r) d_q point by point.
  double cv[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (size_t i = 0; i < pts.size(); ++i) {
    const double d[3] = {pts[i][0] - centroid[0], pts[i][1] - centroid[1], pts[i][2] - centroid[2]};
    const double w = w_of(i);
    for (int r = 0; r < 3; ++r) {
      const double wr = w * d[r];
      for (int q = 0; q < 3; ++q) cv[r][q] += wr * d[q];
    }
  }
  Eigen::Matrix3d cov;
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) cov(r, q) = cv[r][q];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d normal = eig.eigenvectors().col(0);
  // Orient the frame with the (consistently oriented) face normals.
  if (up.dot(normal) < 0) normal = -normal;
  Eigen::Vector3d t1 = eig.eigenvectors().col(2);
  t1 = (t1 - t1.dot(normal) * normal).normalized();
  Eigen::Vector3d t2 = normal.cross(t1);

  // Monomials x^i y^j, i + j <= degree, in graded order: 1, x, y, x², xy, y², ...
  const int degree = std::clamp(jet_degree, 2, 4);
  const int n_poly = (degree + 1) * (degree + 2) / 2;
  const bool quartic = isotropic_quartic && degree < 4;  // extra column (x² + y²)²
  const int n_coef = n_poly + (quartic ? 1 : 0);
  if (n < n_coef) return out;
  // Normal equations accumulated row by row (at most 16 unknowns).
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 16, 16>;
  using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 16, 1>;
  double scale2 = 0;
  for (const auto& p : pts) scale2 = std::max(scale2, (p - c).squaredNorm());
  const double s = scale2 > 0 ? std::sqrt(scale2) : 1.0;  // coordinates scaled to ~1 for conditioning
  // The design matrix, one row of monomials per point, and the heights.
  thread_local std::vector<double> rows, heights;
  rows.resize(static_cast<size_t>(n) * static_cast<size_t>(n_coef));
  heights.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d d = (pts[static_cast<size_t>(i)] - c) / s;
    const double x = d.dot(t1), y = d.dot(t2), z = d.dot(normal);
    double* row = rows.data() + static_cast<size_t>(i) * static_cast<size_t>(n_coef);
    int col = 0;
    double xp[5] = {1, x, x * x, x * x * x, x * x * x * x};
    double yp[5] = {1, y, y * y, y * y * y, y * y * y * y};
    for (int total = 0; total <= degree; ++total)
      for (int j = 0; j <= total; ++j) row[col++] = xp[total - j] * yp[j];
    if (quartic) row[col++] = (x * x + y * y) * (x * x + y * y);
    heights[static_cast<size_t>(i)] = z;
  }
  double ata[16 * 16], atb[16];
  const double* w_ptr = weighted ? wts.data() : nullptr;
  switch (n_coef) {  // each size unrolled: the same sums in the same order
    case 6: accumulate_normal_equations<6>(rows.data(), heights.data(), w_ptr, n, ata, atb); break;
    case 7: accumulate_normal_equations<7>(rows.data(), heights.data(), w_ptr, n, ata, atb); break;
    case 10: accumulate_normal_equations<10>(rows.data(), heights.data(), w_ptr, n, ata, atb); break;
    case 11: accumulate_normal_equations<11>(rows.data(), heights.data(), w_ptr, n, ata, atb); break;
    default: accumulate_normal_equations<15>(rows.data(), heights.data(), w_ptr, n, ata, atb); break;  // degree 4
  }
  Small AtA(n_coef, n_coef);
  SmallVec Atb(n_coef);
  for (int r = 0; r < n_coef; ++r) {
    Atb(r) = atb[r];
    for (int q = r; q < n_coef; ++q) AtA(r, q) = AtA(q, r) = ata[r * 16 + q];
  }
  AtA.diagonal().array() += 1e-10 * std::max(1.0, AtA.diagonal().maxCoeff());
  SmallVec coef = AtA.ldlt().solve(Atb);
  if (!coef.allFinite()) return out;
  // Columns: 0:1 1:x 2:y 3:x² 4:xy 5:y². Back to mesh units: z = s h(x/s, y/s),
  // so second derivatives scale by 1/s and first derivatives stay.
  const double hx = coef(1), hy = coef(2);
  const double hxx = 2 * coef(3) / s, hxy = coef(4) / s, hyy = 2 * coef(5) / s;
  const double w = 1 + hx * hx + hy * hy;
  out.gauss = (hxx * hyy - hxy * hxy) / (w * w);
  out.mean = ((1 + hy * hy) * hxx - 2 * hx * hy * hxy + (1 + hx * hx) * hyy) / (2 * std::pow(w, 1.5));
  if (!std::isfinite(out.gauss) || !std::isfinite(out.mean)) out = FitValues{};
  return out;
}

}  // namespace

CurvatureResult compute_curvature(const Mesh& mesh, const CurvatureParams& params) {
  if (!(params.radius > 0)) throw Error("curvature radius must be > 0");
  CurvatureResult out;
  out.area = surface_area(mesh);
  if (params.method == CurvatureMethod::AngleDefect) {
    angle_defect(mesh, out);
    return out;
  }
  const size_t nv = mesh.n_vertices();
  out.radius_mesh_units = params.radius * std::sqrt(out.area);
  out.gauss.assign(nv, 0.0);
  out.mean.assign(nv, 0.0);
  const FitGraph graph = build_fit_graph(mesh, out.radius_mesh_units, params.max_ball_points, params.area_weights);
  // Clustered or area-weighted: a tapered ball of radius sqrt(2) r, as wide
  // (mean squared distance) as the uniform ball of radius r.
  const bool tapered = graph.clustered || params.area_weights;
  const double gather_radius = tapered ? std::sqrt(2.0) * out.radius_mesh_units : out.radius_mesh_units;
  out.clustered = graph.clustered;
  const std::vector<OpenMesh::Vec3d> up = face_normal_sums(mesh);  // #V area-weighted, not normalised
  const int n_threads = worker_threads(params.threads, nv);
  run_threads(n_threads, [&](int t) {
    std::vector<int> stamp(graph.pos.size(), -1), nodes, outside, ring;
    std::vector<Eigen::Vector3d> pts;
    std::vector<double> wts;
    for (size_t i = static_cast<size_t>(t); i < nv; i += static_cast<size_t>(n_threads)) {
      Mesh::VertexHandle v(static_cast<int>(i));
      if (mesh.is_isolated(v)) continue;
      const Eigen::Vector3d c = to_eigen(mesh.point(v));
      gather_neighbourhood(graph, graph.node_of_vertex[i], c, gather_radius, params.min_points, stamp,
                           static_cast<int>(i), nodes, outside, ring);
      pts.clear();
      wts.clear();
      if (graph.clustered && !params.area_weights) {
        pts.push_back(c);
        wts.push_back(1.0);
      }
      double r2 = gather_radius * gather_radius;
      if (params.area_weights)  // grown by rings: taper over what was gathered
        for (int k : nodes) r2 = std::max(r2, 1.1 * (graph.pos[static_cast<size_t>(k)] - c).squaredNorm());
      for (int k : nodes) {
        const Eigen::Vector3d& q = graph.pos[static_cast<size_t>(k)];
        pts.push_back(q);
        if (tapered) {
          // A centroid's weight: its member count, tapered to 0 at the ball's
          // edge so the fit, and the field, change smoothly from vertex to
          // vertex (a hard cut-off makes steps where a centroid enters the
          // ball, and the steps make spurious extrema).
          const double taper = std::max(0.0, 1.0 - (q - c).squaredNorm() / r2);
          wts.push_back(graph.weight[static_cast<size_t>(k)] * std::max(1e-3, taper * taper));
        }
      }
      FitValues fv = fit_quadric(c, to_eigen(up[i]), pts, wts, params.degree, params.isotropic_quartic);
      out.gauss[i] = fv.gauss;
      out.mean[i] = fv.mean;
    }
  });
  return out;
}

CurvatureResult run_curvature(const Mesh& mesh, const CurvatureParams& params) {
  return compute_curvature(mesh, params);
}

}  // namespace pfc
