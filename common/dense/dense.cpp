#include "dense/dense.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/parallel.h"
#include "dense/assignment.h"
#include "dense/functional_map.h"
#include "dense/laplacian.h"
#include "dense/pair.h"
#include "geometry/components.h"
#include "geometry/curvature.h"
#include "geometry/geodesic.h"
#include "geometry/proxy.h"

namespace pfc {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Faces around each vertex (#V lists of face ids).
std::vector<std::vector<int>> vertex_faces(int n_vertices, const std::vector<Triangle>& tris) {
  std::vector<std::vector<int>> vf(static_cast<size_t>(n_vertices));
  for (size_t f = 0; f < tris.size(); ++f)
    for (int v : tris[f]) vf[static_cast<size_t>(v)].push_back(static_cast<int>(f));
  return vf;
}

// Neighbours of each vertex (#V lists of vertex ids) from the triangles.
std::vector<std::vector<int>> vertex_neighbours(int n_vertices, const std::vector<Triangle>& tris) {
  std::vector<std::vector<int>> nb(static_cast<size_t>(n_vertices));
  for (const Triangle& t : tris)
    for (int k = 0; k < 3; ++k) {
      nb[static_cast<size_t>(t[k])].push_back(t[(k + 1) % 3]);
      nb[static_cast<size_t>(t[k])].push_back(t[(k + 2) % 3]);
    }
  for (auto& l : nb) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  return nb;
}

// `count` Euclidean farthest points of `p` (deterministic, from vertex 0), increasing ids; all when fewer.
std::vector<int> farthest_points(const std::vector<Mesh::Point>& p, int count) {
  const int n = static_cast<int>(p.size());
  std::vector<int> out;
  if (count >= n) {
    for (int i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  std::vector<double> d(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  int next = 0;
  for (int s = 0; s < count; ++s) {
    out.push_back(next);
    const Mesh::Point c = p[static_cast<size_t>(next)];
    double best = -1;
    for (int i = 0; i < n; ++i) {
      double& di = d[static_cast<size_t>(i)];
      di = std::min(di, (p[static_cast<size_t>(i)] - c).sqrnorm());
      if (di > best) best = di, next = i;
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Wave kernel signatures (Aubry et al. 2011) of a basis at `n` log-energies
// spread evenly over [e_lo, e_hi]: column j = sum_i phi_i^2 g_ij / sum_i g_ij,
// g_ij = exp(-(e_j - log lambda_i)^2 / (2 sigma^2)), sigma = 7 x the energy
// step; the constant eigenfunction (lambda ~ 0) is left out. #V x n.
Eigen::MatrixXd wave_kernel_signatures(const Eigenbasis& basis, int n, double e_lo, double e_hi) {
  const Eigen::Index k = basis.vectors.cols();
  const double step = (e_hi - e_lo) / std::max(1, n);
  const double sigma = 7 * step;
  Eigen::MatrixXd g(k, n);
  for (Eigen::Index i = 0; i < k; ++i)
    for (int j = 0; j < n; ++j) {
      const double lam = basis.values[i];
      const double e = e_lo + step * (j + 0.5);
      g(i, j) = (i == 0 || !(lam > 0)) ? 0 : std::exp(-std::pow(e - std::log(lam), 2) / (2 * sigma * sigma));
    }
  for (int j = 0; j < n; ++j) {
    const double sum = g.col(j).sum();
    if (sum > 0) g.col(j) /= sum;
  }
  return basis.vectors.cwiseAbs2() * g;
}

// A feature point not in Σ3 (fine vertex id, its type): a landmark the map may add.
struct Candidate {
  int vertex = -1;
  FeatureType type = FeatureType::Min;
};

// One mesh as the method sees it.
struct Side {
  const Mesh* fine = nullptr;
  std::vector<Mesh::Point> fine_points;
  std::vector<Triangle> fine_tris;
  bool proxied = false;
  GeodesicProxy proxy;                  // when proxied
  std::vector<Mesh::Point> points;      // coarse vertex positions (#Vc)
  std::vector<Triangle> tris;           // coarse faces
  std::vector<std::vector<int>> faces_of;      // coarse: faces around each vertex
  std::vector<std::vector<int>> neighbours;    // coarse: vertex neighbours
  std::vector<int> lift_face;                  // #V(fine): coarse face holding the fine vertex (proxied)
  std::vector<std::array<double, 3>> lift_bary;  // #V(fine): its barycentrics there
  std::unique_ptr<RowIndex> fine_index;        // proxied: the fine vertices' positions (nearest in space)
  std::vector<std::vector<int>> fine_faces_of;  // proxied: fine faces around each fine vertex
  double sqrt_area = 1;
  Eigenbasis basis;                     // on the coarse mesh scaled to unit area
  Eigen::MatrixXd coef;                 // k_start x D: landmark functions' coefficients
  Eigen::MatrixXd functions;            // #Vc x D: the landmark functions
  std::vector<int> targets;             // coarse ids the initial map may reach (farthest points)
  std::unique_ptr<GeodesicSolver> solver;  // on the coarse mesh
  std::vector<int> landmarks;           // fine ids of the landmarks of `functions`, in their order
  double fine_sqrt_area = 1;            // sqrt of the fine mesh's area
};

const Mesh& coarse_mesh(const Side& s) { return s.proxied ? s.proxy.mesh : *s.fine; }
int coarse_id_of_fine(const Side& s, int v) { return s.proxied ? s.proxy.represent[static_cast<size_t>(v)] : v; }

void set_landmarks(Side& s, const std::vector<int>& landmarks_fine, const DenseParams& params);

void prepare(Side& s, const std::vector<int>& landmarks_fine, const DenseParams& params) {
  const Mesh& mesh = *s.fine;
  s.fine_points = mesh_points(mesh);
  s.fine_tris = mesh_triangles(mesh, "dense");
  s.proxied = static_cast<int>(mesh.n_vertices()) > params.coarse_vertices;
  if (s.proxied) {
    // One proxy at a time: proxy_from_parts points std::cerr at a local
    // buffer while it adds faces, which two threads at once would leave dangling.
    static std::mutex proxy_mutex;
    const std::lock_guard<std::mutex> lock(proxy_mutex);
    s.proxy = make_geodesic_proxy(mesh, params.coarse_vertices);
  }
  const Mesh& c = coarse_mesh(s);
  s.points = mesh_points(c);
  s.tris = mesh_triangles(c, "dense proxy");
  const int nc = static_cast<int>(s.points.size());
  s.faces_of = vertex_faces(nc, s.tris);
  s.neighbours = vertex_neighbours(nc, s.tris);
  if (s.proxied) {
    // Each fine vertex on the nearest point of the coarse faces around its representative.
    const size_t nf = s.fine_points.size();
    s.lift_face.assign(nf, -1);
    s.lift_bary.assign(nf, {1, 0, 0});
    for (size_t v = 0; v < nf; ++v) {
      const int r = s.proxy.represent[v];
      double best = std::numeric_limits<double>::infinity();
      for (int f : s.faces_of[static_cast<size_t>(r)]) {
        const Triangle& t = s.tris[static_cast<size_t>(f)];
        const TrianglePoint tp = closest_on_triangle(s.fine_points[v].data(), s.points[t[0]].data(),
                                                     s.points[t[1]].data(), s.points[t[2]].data(), 3);
        if (tp.dist2 < best) best = tp.dist2, s.lift_face[v] = f, s.lift_bary[v] = tp.bary;
      }
      if (s.lift_face[v] < 0) throw Error("dense: proxy vertex " + std::to_string(r) + " has no face");
    }
    // For the images lifted onto this mesh (pointwise_embedded), built once.
    Eigen::MatrixXd pts(static_cast<Eigen::Index>(nf), 3);
    for (size_t i = 0; i < nf; ++i)
      for (int j = 0; j < 3; ++j) pts(static_cast<Eigen::Index>(i), j) = s.fine_points[i][j];
    s.fine_index = std::make_unique<RowIndex>(pts, 3);
    s.fine_faces_of = vertex_faces(static_cast<int>(nf), s.fine_tris);
  }
  s.sqrt_area = std::sqrt(surface_area(c));
  s.fine_sqrt_area = s.proxied ? std::sqrt(surface_area(mesh)) : s.sqrt_area;
  if (!(s.sqrt_area > 0)) throw Error("dense: a mesh has no area");
  EigenbasisParams ep;
  ep.k = params.k_end;
  s.basis = laplacian_eigenbasis(cotangent_laplacian(c, 1 / s.sqrt_area), ep);
  s.targets = farthest_points(s.points, params.init_targets);
  set_landmarks(s, landmarks_fine, params);
}

// The landmark functions of `landmarks_fine` (fine vertex ids) on the coarse
// mesh, and their coefficients in the first k_start eigenfunctions.
void set_landmarks(Side& s, const std::vector<int>& landmarks_fine, const DenseParams& params) {
  const Mesh& c = coarse_mesh(s);
  const int nc = static_cast<int>(s.points.size());
  if (!s.solver) s.solver = std::make_unique<GeodesicSolver>(c);
  const GeodesicSolver& solver = *s.solver;
  const Eigen::Index n_scales = static_cast<Eigen::Index>(params.scales.size());
  // The functions of the landmarks already there are kept (augmentation appends).
  size_t kept = 0;
  while (kept < s.landmarks.size() && kept < landmarks_fine.size() && s.landmarks[kept] == landmarks_fine[kept]) ++kept;
  Eigen::MatrixXd f(nc, static_cast<Eigen::Index>(landmarks_fine.size()) * n_scales);
  if (kept > 0) f.leftCols(static_cast<Eigen::Index>(kept) * n_scales) = s.functions.leftCols(static_cast<Eigen::Index>(kept) * n_scales);
  for (size_t l = kept; l < landmarks_fine.size(); ++l) {
    const std::vector<double> d = solver.distances({coarse_id_of_fine(s, landmarks_fine[l])});
    for (Eigen::Index k = 0; k < n_scales; ++k) {
      const double scale = params.scales[static_cast<size_t>(k)] * s.sqrt_area;
      for (int i = 0; i < nc; ++i)
        f(i, static_cast<Eigen::Index>(l) * n_scales + k) = 1 / (1 + d[static_cast<size_t>(i)] / scale);
    }
  }
  s.coef = s.basis.vectors.leftCols(params.k_start).transpose() * s.basis.mass.asDiagonal() * f;
  s.functions = std::move(f);
  s.landmarks = landmarks_fine;
}

// What one direction of the map found.
struct Direction {
  double fit_residual = 0;
  ZoomOutResult zoom;
  std::vector<SurfacePoint> points;  // #V(fine source)
};

// The map src -> dst for every fine vertex of src in an embedding of both
// coarse meshes (q: #Vc(src) x k, e: #Vc(dst) x k, corresponding rows near),
// searched from the coarse map `coarse_image` (#Vc(src) ids of dst).
// In single precision, as ZoomOut's search (the sums of squares in float
// over at most a few hundred coordinates). A proxied src's fine vertices
// are combinations of their coarse face's three rows of q, so they are
// placed face by face from dot products: each of the target's rows the
// search meets is multiplied with the three once per face, and a fine
// vertex then costs a few operations per distance instead of 2k + guide
// (the same search and the same result up to rounding; 1.78M vertices on
// 6,000 coarse ones share their face with about 150 others).
std::vector<SurfacePoint> pointwise_embedded(const Side& src, const Side& dst, const RowMatrixF& q, const RowMatrixF& e,
                                             const std::vector<int>& coarse_image, int threads,
                                             const std::vector<int>* only) {
  const int k = static_cast<int>(q.cols());
  // From the coarse target's vertex nearest in the embedding, by descent from
  // `best` over its edges (dist2(v): the squared distance to vertex v's row
  // of e), the nearest point of the faces around it (face_point(f)).
  auto search = [&](int best, auto&& dist2, auto&& face_point) {
    double best_d = dist2(best);
    for (bool moved = true; moved;) {
      moved = false;
      for (int w : dst.neighbours[static_cast<size_t>(best)]) {
        const double d = dist2(w);
        if (d < best_d) best_d = d, best = w, moved = true;
      }
    }
    int face = -1;
    std::array<double, 3> bary{1, 0, 0};
    double face_d = std::numeric_limits<double>::infinity();
    for (int f : dst.faces_of[static_cast<size_t>(best)]) {
      const TrianglePoint tp = face_point(f);
      if (tp.dist2 < face_d) face_d = tp.dist2, face = f, bary = tp.bary;
    }
    return std::make_pair(face, bary);
  };
  // The surface point of the (fine) target at barycentrics `bary` of coarse face `face`.
  auto surface_point = [&](int face, const std::array<double, 3>& bary) {
    const Triangle& t = dst.tris[static_cast<size_t>(face)];
    const Mesh::Point p = bary[0] * dst.points[t[0]] + bary[1] * dst.points[t[1]] + bary[2] * dst.points[t[2]];
    SurfacePoint sp;
    if (!dst.proxied) {
      sp.face = face;
      sp.bary = bary;
      double nearest = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 3; ++i) {
        const double d = (dst.points[t[i]] - p).sqrnorm();
        if (d < nearest) nearest = d, sp.vertex = t[i];
      }
    } else {
      // Lift to the full target: its vertex nearest to the point, and the nearest point of the faces around it.
      sp.vertex = dst.fine_index->nearest(p.data());
      double nearest = std::numeric_limits<double>::infinity();
      for (int f : dst.fine_faces_of[static_cast<size_t>(sp.vertex)]) {
        const Triangle& ft = dst.fine_tris[static_cast<size_t>(f)];
        const TrianglePoint tp = closest_on_triangle(p.data(), dst.fine_points[ft[0]].data(),
                                                     dst.fine_points[ft[1]].data(), dst.fine_points[ft[2]].data(), 3);
        if (tp.dist2 < nearest) nearest = tp.dist2, sp.face = f, sp.bary = tp.bary;
      }
    }
    return sp;
  };
  std::vector<SurfacePoint> out(src.fine_points.size());
  const size_t n = only ? only->size() : out.size();
  if (!src.proxied) {
    parallel_strided(n, threads, [&](size_t job) {
      const size_t v = only ? static_cast<size_t>((*only)[job]) : job;
      const float* x = q.row(static_cast<Eigen::Index>(v)).data();
      auto dist2 = [&](int w) {
        return static_cast<double>(
            (Eigen::Map<const Eigen::VectorXf>(x, k) - Eigen::Map<const Eigen::VectorXf>(e.row(w).data(), k))
                .squaredNorm());
      };
      auto face_point = [&](int f) {
        const Triangle& t = dst.tris[static_cast<size_t>(f)];
        return closest_on_triangle(x, e.row(t[0]).data(), e.row(t[1]).data(), e.row(t[2]).data(), k);
      };
      const auto [face, bary] = search(coarse_image[v], dist2, face_point);
      out[v] = surface_point(face, bary);
    });
    return out;
  }
  // Proxied src: the vertices to place, grouped by their coarse face.
  std::vector<int> order(n);
  for (size_t j = 0; j < n; ++j) order[j] = only ? (*only)[j] : static_cast<int>(j);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return src.lift_face[static_cast<size_t>(x)] < src.lift_face[static_cast<size_t>(y)];
  });
  std::vector<size_t> group_start;
  for (size_t j = 0; j < n; ++j)
    if (j == 0 || src.lift_face[static_cast<size_t>(order[j])] != src.lift_face[static_cast<size_t>(order[j - 1])])
      group_start.push_back(j);
  group_start.push_back(n);
  auto dot = [k](const float* x, const float* y) {
    double d = 0;
    for (int j = 0; j < k; ++j) d += static_cast<double>(x[j]) * static_cast<double>(y[j]);
    return d;
  };
  parallel_strided(group_start.size() - 1, threads, [&](size_t g) {
    const Triangle& t = src.tris[static_cast<size_t>(src.lift_face[static_cast<size_t>(order[group_start[g]])])];
    const float* corner[3] = {q.row(t[0]).data(), q.row(t[1]).data(), q.row(t[2]).data()};
    double gram[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) gram[i][j] = dot(corner[i], corner[j]);
    // Per target vertex met: its products with the three corners and with itself.
    std::unordered_map<int, std::array<double, 4>> with_corners;
    auto products = [&](int v) -> const std::array<double, 4>& {
      auto it = with_corners.find(v);
      if (it != with_corners.end()) return it->second;
      const float* y = e.row(v).data();
      return with_corners.emplace(v, std::array<double, 4>{dot(corner[0], y), dot(corner[1], y), dot(corner[2], y), dot(y, y)})
          .first->second;
    };
    std::unordered_map<long long, double> between;  // products of two target rows
    auto product = [&](int u, int v) {
      if (u == v) return products(u)[3];
      const long long key = static_cast<long long>(std::min(u, v)) * static_cast<long long>(e.rows()) + std::max(u, v);
      auto it = between.find(key);
      if (it != between.end()) return it->second;
      return between.emplace(key, dot(e.row(u).data(), e.row(v).data())).first->second;
    };
    for (size_t j = group_start[g]; j < group_start[g + 1]; ++j) {
      const size_t v = static_cast<size_t>(order[j]);
      const std::array<double, 3>& w = src.lift_bary[v];
      double xx = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) xx += w[static_cast<size_t>(a)] * w[static_cast<size_t>(b)] * gram[a][b];
      auto with_x = [&](int u) {
        const std::array<double, 4>& pr = products(u);
        return w[0] * pr[0] + w[1] * pr[1] + w[2] * pr[2];
      };
      auto dist2 = [&](int u) { return xx - 2 * with_x(u) + products(u)[3]; };
      auto face_point = [&](int f) {
        const Triangle& ft = dst.tris[static_cast<size_t>(f)];
        std::array<double, 3> qp{};
        std::array<std::array<double, 3>, 3> pp{};
        for (int a = 0; a < 3; ++a) {
          qp[static_cast<size_t>(a)] = with_x(ft[a]);
          for (int b = 0; b < 3; ++b) pp[static_cast<size_t>(a)][static_cast<size_t>(b)] = product(ft[a], ft[b]);
        }
        return closest_on_triangle(qp, pp, xx);
      };
      // Start from the best of the corners' images.
      int best = coarse_image[static_cast<size_t>(t[0])];
      double best_d = dist2(best);
      for (int i = 1; i < 3; ++i) {
        const int c = coarse_image[static_cast<size_t>(t[i])];
        const double d = dist2(c);
        if (d < best_d) best_d = d, best = c;
      }
      const auto [face, bary] = search(best, dist2, face_point);
      out[v] = surface_point(face, bary);
    }
  });
  return out;
}

// The same from ZoomOut's result (C: k_end x k_end, Phi_src C ~ Pi Phi_dst;
// the coarse pointwise map).
std::vector<SurfacePoint> pointwise(const Side& src, const Side& dst, const ZoomOutResult& zoom, int threads,
                                    const std::vector<int>* only = nullptr) {
  const Eigen::Index k = zoom.c.cols();
  const RowMatrixF q = (src.basis.vectors.leftCols(k) * zoom.c).cast<float>();  // #Vc(src) x k
  const RowMatrixF e = dst.basis.vectors.leftCols(k).cast<float>();            // #Vc(dst) x k
  return pointwise_embedded(src, dst, q, e, zoom.image, threads, only);
}

// A side's rows in the embedding a bijective ZoomOut (functional_map.h,
// zoomout_bijective) searched, with C_fwd its map to the other side: as the
// source, vertex i at [Phi(i) C_fwd, Phi(i), sqrt(w) f(i)]; as the target,
// j at [Phi(j), Phi(j) C_fwd, sqrt(w) f(j)] (f the landmark functions, w the
// guide weight per function; none when 0). The product Phi C_fwd is made
// once for both.
struct BijectiveRows {
  RowMatrixF as_source, as_target;
};

BijectiveRows bijective_rows(const Side& side, const ZoomOutResult& fwd, double guide_weight) {
  const Eigen::Index k = fwd.c.cols();
  const Eigen::Index nd = guide_weight > 0 ? side.functions.cols() : 0;
  const Eigen::Index n = side.basis.vectors.rows();
  BijectiveRows r;
  r.as_source.resize(n, 2 * k + nd);
  r.as_source.leftCols(k) = (side.basis.vectors.leftCols(k) * fwd.c).cast<float>();
  r.as_source.middleCols(k, k) = side.basis.vectors.leftCols(k).cast<float>();
  if (nd > 0) r.as_source.rightCols(nd) = (std::sqrt(guide_weight) * side.functions).cast<float>();
  r.as_target.resize(n, 2 * k + nd);
  r.as_target.leftCols(k) = r.as_source.middleCols(k, k);
  r.as_target.middleCols(k, k) = r.as_source.leftCols(k);
  if (nd > 0) r.as_target.rightCols(nd) = r.as_source.rightCols(nd);
  return r;
}

// Both directions of a bijective ZoomOut as surface points, each searched in
// the embedding ZoomOut searched: A's vertices at their rows as the source
// against B's rows as the target (bijective_rows), and back. The two sides'
// rows are made on two threads when `threads` > 1.
std::array<std::vector<SurfacePoint>, 2> pointwise_bijective(const Side& sa, const Side& sb,
                                                             const ZoomOutResult& ab, const ZoomOutResult& ba,
                                                             double guide_weight, int threads,
                                                             const std::vector<int>* only_a,
                                                             const std::vector<int>* only_b) {
  BijectiveRows ra, rb;
  run_threads(std::min(threads, 2), [&](int t) {
    if (threads <= 1 || t == 0) ra = bijective_rows(sa, ab, guide_weight);
    if (threads <= 1 || t == 1) rb = bijective_rows(sb, ba, guide_weight);
  });
  return {pointwise_embedded(sa, sb, ra.as_source, rb.as_target, ab.image, threads, only_a),
          pointwise_embedded(sb, sa, rb.as_source, ra.as_target, ba.image, threads, only_b)};
}

Mesh::Point image_point(const Side& dst, const SurfacePoint& sp) {
  return surface_position(dst.fine_points, dst.fine_tris, sp);
}

// The vertex ids of `map` (images on dst's fine mesh) made one-to-one by
// area: each image takes a corner of its face, corner j at most capacity[j]
// images (area_capacity of dst's fine vertex areas against the source's),
// the assignment of least total squared distance from the images (a sparse
// auction, dense/assignment.h). An image whose corners are all full keeps
// its nearest corner: its fallback costs as much as its farthest corner. The
// faces and barycentrics (the continuous map) are unchanged.
json one_to_one_vertices(const Side& dst, const std::vector<int>& capacity, std::vector<SurfacePoint>& map) {
  const int nd = static_cast<int>(dst.fine_points.size());
  SparseCosts costs;
  std::vector<double> fallback;
  double mean_nearest = 0;
  for (const SurfacePoint& sp : map) {
    const Mesh::Point p = image_point(dst, sp);
    double worst = 0, nearest = std::numeric_limits<double>::infinity();
    for (int c : dst.fine_tris[static_cast<size_t>(sp.face)]) {
      const double d = (dst.fine_points[static_cast<size_t>(c)] - p).sqrnorm();
      costs.col.push_back(c);
      costs.cost.push_back(d);
      worst = std::max(worst, d);
      nearest = std::min(nearest, d);
    }
    costs.start.push_back(static_cast<int>(costs.col.size()));
    fallback.push_back(worst);
    mean_nearest += nearest;
  }
  mean_nearest /= static_cast<double>(std::max<size_t>(1, map.size()));
  // The auction's precision: a tenth of the mean cost of the nearest corners.
  const double eps = std::max(0.1 * mean_nearest, 1e-12 * dst.fine_sqrt_area * dst.fine_sqrt_area);
  const SparseAssignment sa = solve_sparse_assignment(costs, nd, fallback, eps, capacity);
  int moved = 0;
  for (size_t v = 0; v < map.size(); ++v) {
    const int j = sa.row_to_col[v];
    if (j < 0 || j == map[v].vertex) continue;
    map[v].vertex = j;
    ++moved;
  }
  std::vector<char> hit(static_cast<size_t>(nd), 0);
  for (const SurfacePoint& sp : map) hit[static_cast<size_t>(sp.vertex)] = 1;
  int covered = 0;
  for (char h : hit) covered += h;
  return json{{"moved", moved}, {"kept_nearest", sa.n_fallback}, {"bids", sa.bids}, {"covered", covered}};
}

// The coarse vertex map `image` (to dst's coarse vertices) as surface points
// at a corner of a face around each image.
std::vector<SurfacePoint> corner_points(const Side& dst, const std::vector<int>& image) {
  std::vector<SurfacePoint> out(image.size());
  for (size_t i = 0; i < image.size(); ++i) {
    const int v = image[i];
    if (v < 0 || dst.faces_of[static_cast<size_t>(v)].empty()) continue;
    const int f = dst.faces_of[static_cast<size_t>(v)].front();
    const Triangle& t = dst.tris[static_cast<size_t>(f)];
    out[i].vertex = v;
    out[i].face = f;
    for (size_t k = 0; k < 3; ++k) out[i].bary[k] = t[k] == v ? 1 : 0;
  }
  return out;
}

// For each candidate of A the nearest candidate of B of its type to its
// image, and back: the pairs that choose each other, both within
// radius x sqrt(area) of the image (indices into cand_a, cand_b;
// dense/pair.h, the rule pfc-pair uses on the final map). With
// orientation_radius > 0 and the coarse vertex maps, the pairs around which
// they turn against their own orientation are left out, as pfc-pair does.
std::vector<std::pair<int, int>> mutual_feature_pairs(const Side& sa, const Side& sb,
                                                      const std::vector<SurfacePoint>& a_to_b,
                                                      const std::vector<SurfacePoint>& b_to_a,
                                                      const std::vector<Candidate>& cand_a,
                                                      const std::vector<Candidate>& cand_b, double radius,
                                                      const std::vector<int>* coarse_ab = nullptr,
                                                      const std::vector<int>* coarse_ba = nullptr,
                                                      double orientation_radius = 0) {
  auto points = [](const Side& own, const Side& other, const std::vector<SurfacePoint>& map,
                   const std::vector<Candidate>& cand) {
    std::vector<PairingPoint> out(cand.size());
    for (size_t i = 0; i < cand.size(); ++i) {
      out[i].at = own.fine_points[static_cast<size_t>(cand[i].vertex)];
      out[i].type = cand[i].type;
      out[i].has_image = true;
      out[i].image = image_point(other, map[static_cast<size_t>(cand[i].vertex)]);
    }
    return out;
  };
  std::vector<std::pair<int, int>> pairs = mutual_nearest_features(
      points(sa, sb, a_to_b, cand_a), points(sb, sa, b_to_a, cand_b), radius * sa.fine_sqrt_area,
      radius * sb.fine_sqrt_area);
  if (orientation_radius <= 0 || !coarse_ab || !coarse_ba || pairs.empty()) return pairs;
  const std::vector<SurfacePoint> ab = corner_points(sb, *coarse_ab), ba = corner_points(sa, *coarse_ba);
  const bool direct = turns_direct(direct_share(sa.points, sa.tris, ab, sb.points, sb.tris),
                                   direct_share(sb.points, sb.tris, ba, sa.points, sa.tris));
  std::vector<int> ca, cb;
  for (const auto& [i, j] : pairs) {
    ca.push_back(coarse_id_of_fine(sa, cand_a[static_cast<size_t>(i)].vertex));
    cb.push_back(coarse_id_of_fine(sb, cand_b[static_cast<size_t>(j)].vertex));
  }
  const std::vector<double> share_a = local_direct_share(sa.points, sa.tris, ab, sb.points, sb.tris, ca,
                                                         orientation_radius * sa.sqrt_area);
  const std::vector<double> share_b = local_direct_share(sb.points, sb.tris, ba, sa.points, sa.tris, cb,
                                                         orientation_radius * sb.sqrt_area);
  std::vector<std::pair<int, int>> kept;
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (!turns_against(share_a[k], direct) && !turns_against(share_b[k], direct)) kept.push_back(pairs[k]);
  }
  return kept;
}

json direction_json(const Direction& d) {
  json steps = json::array();
  for (const ZoomOutStep& s : d.zoom.steps) steps.push_back(json{{"k", s.k}, {"energy", s.energy}});
  return json{{"init_residual", d.fit_residual},
              {"zoomout", steps},
              {"residual", d.zoom.steps.empty() ? 0.0 : d.zoom.steps.back().energy}};
}

json side_json(const Side& s) {
  json ev = json::array();
  for (int i = 0; i < std::min<int>(6, static_cast<int>(s.basis.values.size())); ++i) ev.push_back(s.basis.values[i]);
  return json{{"n_vertices", static_cast<int>(s.points.size())},
              {"n_faces", static_cast<int>(s.tris.size())},
              {"proxy", s.proxied},
              {"eigensolver_restarts", s.basis.iterations},
              {"eigenpairs_recovered", s.basis.recovered},
              {"eigenvalues_unit_area", ev},
              {"lambda_k_end", s.basis.values[s.basis.values.size() - 1]}};
}

void check_params(const DenseParams& p) {
  if (p.min_pairs < 1) throw Error("dense: --min-pairs must be >= 1");
  if (p.k_start < 2 || p.k_end < p.k_start || p.k_step < 1)
    throw Error("dense: need 2 <= --k-start <= --k-end and --k-step >= 1");
  if (p.coarse_vertices < p.k_end + 2) throw Error("dense: --coarse-vertices must exceed --k-end + 1");
  if (p.init != "fit" && p.init != "functions") throw Error("dense: --init must be fit or functions");
  if (p.scales.empty()) throw Error("dense: no landmark function scales");
  for (double s : p.scales)
    if (!(s > 0)) throw Error("dense: landmark function scales must be > 0");
  if (p.init_targets < 1) throw Error("dense: --init-targets must be >= 1");
  if (!(p.guide >= 0)) throw Error("dense: --guide must be >= 0");
  if (!(p.contradiction_radius >= 0)) throw Error("dense: --contradiction-radius must be >= 0");
  if (!(p.commutativity >= 0)) throw Error("dense: --commutativity must be >= 0");
  if (p.augment_rounds < 0) throw Error("dense: --augment-rounds must be >= 0");
  if (!(p.augment_radius > 0)) throw Error("dense: --augment-radius must be > 0");
  if (p.descriptors < 0) throw Error("dense: --descriptors must be >= 0");
  if (!(p.descriptor_weight >= 0)) throw Error("dense: --descriptor-weight must be >= 0");
}

}  // namespace

json to_json(const DenseParams& p) {
  return json{{"min_pairs", p.min_pairs}, {"coarse_vertices", p.coarse_vertices}, {"k_start", p.k_start},
              {"k_end", p.k_end},         {"k_step", p.k_step},                   {"init", p.init}, {"init_targets", p.init_targets}, {"guide", p.guide}, {"reject", p.reject}, {"contradiction_radius", p.contradiction_radius},
              {"scales", p.scales},       {"commutativity", p.commutativity},
              {"descriptors", p.descriptors}, {"descriptor_weight", p.descriptor_weight},
              {"augment_rounds", p.augment_rounds}, {"augment_radius", p.augment_radius},
              {"augment_orientation_radius", p.augment_orientation_radius},
              {"augment_k_end", p.augment_k_end}, {"bijective", p.bijective},
              {"zoomout_one_to_one", p.zoomout_one_to_one}, {"one_to_one", p.one_to_one}};
}

namespace {

// The map between two single-component meshes from Σ3's pairs (pairs_a[l],
// pairs_b[l]; open_a / open_b: the features not in Σ3): fills a_to_b,
// b_to_a, orientation, method. With contradiction_radius > 0,
// method.contradicted_pairs says which pairs (indices l) the map
// contradicted and whether it was made again without them.
void map_meshes(const std::vector<Candidate>& pairs_a, const std::vector<Candidate>& pairs_b,
                std::vector<Candidate> open_a, std::vector<Candidate> open_b, const Mesh& a, const Mesh& b,
                const DenseParams& params, DenseMap& out, DenseTimings* timings) {
  // Wall seconds since the previous lap, added to its phase (for -v).
  auto last = std::chrono::steady_clock::now();
  auto lap = [&](const char* phase) {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last).count();
    last = now;
    if (!timings) return;
    for (auto& [name, total] : *timings)
      if (name == phase) return void(total += s);
    timings->emplace_back(phase, s);
  };
  const int threads = worker_threads(params.threads, 2);
  const size_t n_sigma3 = pairs_a.size();
  std::vector<int> sigma3_a, sigma3_b;  // the Σ3 pairs' vertices
  for (size_t l = 0; l < n_sigma3; ++l) sigma3_a.push_back(pairs_a[l].vertex), sigma3_b.push_back(pairs_b[l].vertex);
  Side sa, sb;
  sa.fine = &a;
  sb.fine = &b;
  run_threads(threads, [&](int t) {
    if (threads == 1 || t == 0) prepare(sa, sigma3_a, params);
    if (threads == 1 || t == 1) prepare(sb, sigma3_b, params);
  });
  lap("bases and landmark functions");
  // The map from the landmarks land_a / land_b (fine vertex ids) and the
  // candidates cand_a / cand_b, on the sides' bases, whose landmark functions
  // are those of land_a / land_b.
  auto grow = [&](std::vector<int> land_a, std::vector<int> land_b, std::vector<Candidate> cand_a,
                  std::vector<Candidate> cand_b) {
    // Eigenvalues in units of lambda_k_start of A (both meshes at unit area).
    const double unit = std::max(1e-12, sa.basis.values[params.k_start - 1]);
    const Eigen::VectorXd la = sa.basis.values.head(params.k_start) / unit;
    const Eigen::VectorXd lb = sb.basis.values.head(params.k_start) / unit;
    // Descriptors: wave kernel signatures at energies both spectra cover, each
    // scaled to the mean M-norm of A's landmark functions times the weight.
    Eigen::MatrixXd desc_a, desc_b;  // k_start x n coefficients
    if (params.descriptors > 0) {
      const Eigen::Index kk = sa.basis.values.size();
      const double e_lo = std::log(std::max({sa.basis.values[1], sb.basis.values[1], 1e-12}));
      const double e_hi = std::log(std::max(std::min(sa.basis.values[kk - 1], sb.basis.values[kk - 1]), 2e-12));
      double norm = 0;
      for (Eigen::Index j = 0; j < sa.functions.cols(); ++j)
        norm += std::sqrt(sa.functions.col(j).cwiseAbs2().dot(sa.basis.mass));
      norm = (sa.functions.cols() > 0 ? norm / static_cast<double>(sa.functions.cols()) : 1) * params.descriptor_weight;
      for (Side* side : {&sa, &sb}) {
        Eigen::MatrixXd w = wave_kernel_signatures(side->basis, params.descriptors, e_lo, e_hi);
        for (Eigen::Index j = 0; j < w.cols(); ++j) {
          const double n = std::sqrt(w.col(j).cwiseAbs2().dot(side->basis.mass));
          if (n > 0) w.col(j) *= norm / n;
        }
        (side == &sa ? desc_a : desc_b) =
            side->basis.vectors.leftCols(params.k_start).transpose() * side->basis.mass.asDiagonal() * w;
      }
    }
    auto with_descriptors = [](const Eigen::MatrixXd& coef, const Eigen::MatrixXd& desc) {
      if (desc.cols() == 0) return coef;
      Eigen::MatrixXd all(coef.rows(), coef.cols() + desc.cols());
      all << coef, desc;
      return all;
    };
    Eigen::MatrixXd fit_a, fit_b;  // the fitted functions' coefficients (map_again sets them)
    double mu = 0;
    Direction ab, ba;
    // With augmentation the landmark functions guide ZoomOut's search only once
    // landmarks were added (Σ3 alone may cover one part of the shape).
    double guide = params.augment_rounds > 0 ? 0 : params.guide;
    // ZoomOut goes to k_end for the final map only; the maps of the rounds
    // before it (they only pair features) stop at augment_k_end.
    ZoomOutParams zp{params.k_start, params.k_end, params.k_step, params.zoomout_one_to_one};
    const int k_mid = std::max(params.k_start, std::min(params.k_end, params.augment_k_end));
    auto direction = [&](const Side& src, const Side& dst, const Eigen::VectorXd& ls, const Eigen::VectorXd& ld,
                         Direction& d) {
      // The initial map reaches dst's farthest-point targets only (the first
      // ZoomOut step's local search moves each image to its nearest vertex).
      std::vector<int> image0;
      std::vector<double> d2;
      const Eigen::Index nt = static_cast<Eigen::Index>(dst.targets.size());
      if (params.init == "fit") {
        const bool forward = &src == &sa;
        const Eigen::MatrixXd c0 =
            fit_functional_map(forward ? fit_a : fit_b, forward ? fit_b : fit_a, ls, ld, mu, nullptr);
        Eigen::MatrixXd t(nt, params.k_start);
        for (Eigen::Index i = 0; i < nt; ++i)
          t.row(i) = dst.basis.vectors.row(dst.targets[static_cast<size_t>(i)]).leftCols(params.k_start);
        image0 = nearest_rows(src.basis.vectors.leftCols(params.k_start) * c0, t, &d2);
      } else {
        Eigen::MatrixXd t(nt, dst.functions.cols());
        for (Eigen::Index i = 0; i < nt; ++i) t.row(i) = dst.functions.row(dst.targets[static_cast<size_t>(i)]);
        image0 = nearest_rows(src.functions, t, &d2);
      }
      for (int& v : image0) v = dst.targets[static_cast<size_t>(v)];
      double sum = 0;
      for (double x : d2) sum += x;
      d.fit_residual = sum / std::max<size_t>(1, d2.size());
      if (params.bijective) {
        d.zoom.image = std::move(image0);  // ZoomOut of both directions together follows
        return;
      }
      d.zoom = zoomout(src.basis.vectors, src.basis.mass, dst.basis.vectors, src.neighbours, dst.neighbours, image0, zp,
                       &src.functions, &dst.functions, guide / std::max<Eigen::Index>(1, src.functions.cols()));
    };
    // Both directions again from the current landmark functions.
    auto map_again = [&](int k_end) {
      zp.k_end = k_end;
      fit_a = with_descriptors(sa.coef, desc_a);
      fit_b = with_descriptors(sb.coef, desc_b);
      mu = params.commutativity * fit_a.squaredNorm() / params.k_start;
      run_threads(threads, [&](int t) {
        if (threads == 1 || t == 0) direction(sa, sb, la, lb, ab);
        if (threads == 1 || t == 1) direction(sb, sa, lb, la, ba);
      });
      if (params.bijective) {
        const ZoomOutSide za{&sa.basis.vectors, &sa.basis.mass, &sa.neighbours, &sa.functions};
        const ZoomOutSide zb{&sb.basis.vectors, &sb.basis.mass, &sb.neighbours, &sb.functions};
        std::array<ZoomOutResult, 2> both = zoomout_bijective(
            za, zb, ab.zoom.image, ba.zoom.image, zp, guide / std::max<Eigen::Index>(1, sa.functions.cols()), threads);
        ab.zoom = std::move(both[0]);
        ba.zoom = std::move(both[1]);
      }
      lap(k_end == params.k_end ? "the final map: fit and ZoomOut" : "the maps that pair features: fit and ZoomOut");
    };
    map_again(params.augment_rounds > 0 ? k_mid : params.k_end);
    // The pairs the map contradicts (either direction sends one point farther
    // than reject sqrt(area) from its partner) are dropped and the map made again.
    std::vector<int> dropped;
    if (params.reject > 0) {
      std::vector<int> kept;
      for (size_t l = 0; l < land_a.size(); ++l) {
        const int ca = coarse_id_of_fine(sa, land_a[l]), cb = coarse_id_of_fine(sb, land_b[l]);
        const double dab = (sb.points[static_cast<size_t>(ab.zoom.image[static_cast<size_t>(ca)])] - sb.points[static_cast<size_t>(cb)]).norm() / sb.sqrt_area;
        const double dba = (sa.points[static_cast<size_t>(ba.zoom.image[static_cast<size_t>(cb)])] - sa.points[static_cast<size_t>(ca)]).norm() / sa.sqrt_area;
        (std::max(dab, dba) > params.reject ? dropped : kept).push_back(static_cast<int>(l));
      }
      if (!dropped.empty() && static_cast<int>(kept.size()) >= params.min_pairs) {
        const int n_scales = static_cast<int>(params.scales.size());
        for (Side* side : {&sa, &sb}) {
          Eigen::MatrixXd coef(side->coef.rows(), static_cast<Eigen::Index>(kept.size()) * n_scales);
          Eigen::MatrixXd fun(side->functions.rows(), coef.cols());
          for (size_t j = 0; j < kept.size(); ++j)
            for (int k = 0; k < n_scales; ++k) {
              coef.col(static_cast<Eigen::Index>(j) * n_scales + k) = side->coef.col(kept[j] * n_scales + k);
              fun.col(static_cast<Eigen::Index>(j) * n_scales + k) = side->functions.col(kept[j] * n_scales + k);
            }
          side->coef = std::move(coef);
          side->functions = std::move(fun);
        }
        std::vector<int> kept_a, kept_b;
        for (int l : kept) kept_a.push_back(land_a[static_cast<size_t>(l)]), kept_b.push_back(land_b[static_cast<size_t>(l)]);
        land_a.swap(kept_a);
        land_b.swap(kept_b);
        sa.landmarks = land_a;
        sb.landmarks = land_b;
        map_again(zp.k_end);
      } else {
        dropped.clear();
      }
    }
    const int vertex_threads = worker_threads(params.threads, a.n_vertices() + b.n_vertices());
    // Every vertex's image once the map is final; before, only the candidates'.
    bool mapped_all = false;
    auto map_points = [&](bool all) {
      std::vector<int> va, vb;
      for (const Candidate& c : cand_a) va.push_back(c.vertex);
      for (const Candidate& c : cand_b) vb.push_back(c.vertex);
      if (params.bijective) {
        const double w = guide / std::max<Eigen::Index>(1, sa.functions.cols());
        std::array<std::vector<SurfacePoint>, 2> both =
            pointwise_bijective(sa, sb, ab.zoom, ba.zoom, w, vertex_threads, all ? nullptr : &va, all ? nullptr : &vb);
        out.a_to_b = std::move(both[0]);
        out.b_to_a = std::move(both[1]);
      } else {
        out.a_to_b = pointwise(sa, sb, ab.zoom, vertex_threads, all ? nullptr : &va);
        out.b_to_a = pointwise(sb, sa, ba.zoom, vertex_threads, all ? nullptr : &vb);
      }
      mapped_all = all;
      lap(all ? "the final map: surface points" : "the maps that pair features: the features' images");
    };
    map_points(params.augment_rounds == 0);
    // Rounds of landmarks added from the features the map pairs mutually.
    json rounds = json::array();
    for (int round = 0; round < params.augment_rounds; ++round) {
      const std::vector<std::pair<int, int>> added =
          mutual_feature_pairs(sa, sb, out.a_to_b, out.b_to_a, cand_a, cand_b, params.augment_radius,
                               &ab.zoom.image, &ba.zoom.image, params.augment_orientation_radius);
      lap("the maps that pair features: the features' images");
      json pairs = json::array();
      for (const auto& [i, j] : added) pairs.push_back(json::array({cand_a[static_cast<size_t>(i)].vertex, cand_b[static_cast<size_t>(j)].vertex}));
      rounds.push_back(json{{"added", pairs}});
      if (added.empty()) break;
      std::vector<char> used_a(cand_a.size(), 0), used_b(cand_b.size(), 0);
      for (const auto& [i, j] : added) {
        land_a.push_back(cand_a[static_cast<size_t>(i)].vertex);
        land_b.push_back(cand_b[static_cast<size_t>(j)].vertex);
        used_a[static_cast<size_t>(i)] = used_b[static_cast<size_t>(j)] = 1;
      }
      auto keep = [](std::vector<Candidate>& c, const std::vector<char>& used) {
        std::vector<Candidate> rest;
        for (size_t i = 0; i < c.size(); ++i)
          if (!used[i]) rest.push_back(c[i]);
        c.swap(rest);
      };
      keep(cand_a, used_a);
      keep(cand_b, used_b);
      run_threads(threads, [&](int t) {
        if (threads == 1 || t == 0) set_landmarks(sa, land_a, params);
        if (threads == 1 || t == 1) set_landmarks(sb, land_b, params);
      });
      lap("landmark functions of the added pairs");
      guide = params.guide;
      map_again(round + 1 == params.augment_rounds ? params.k_end : k_mid);
      map_points(round + 1 == params.augment_rounds);
    }
    if (zp.k_end != params.k_end) {  // the rounds ended early: the final map
      map_again(params.k_end);
      mapped_all = false;
    }
    if (!mapped_all) map_points(true);
    json one_to_one = nullptr;
    if (params.one_to_one) {
      const Eigen::VectorXd area_a = lumped_mass(sa.fine_points, sa.fine_tris),
                            area_b = lumped_mass(sb.fine_points, sb.fine_tris);
      one_to_one = json{{"a_to_b", one_to_one_vertices(sb, area_capacity(area_b, area_a), out.a_to_b)},
                        {"b_to_a", one_to_one_vertices(sa, area_capacity(area_a, area_b), out.b_to_a)}};
      lap("one-to-one vertex ids");
    }
    const double share_ab = direct_share(sa.fine_points, sa.fine_tris, out.a_to_b, sb.fine_points, sb.fine_tris);
    const double share_ba = direct_share(sb.fine_points, sb.fine_tris, out.b_to_a, sa.fine_points, sa.fine_tris);
    out.orientation = turns_direct(share_ab, share_ba) ? "direct" : "mirrored";
    out.method = json{{"name", "functional map + zoomout"},
                      {"n_landmarks", n_sigma3},
                      {"n_landmarks_final", land_a.size()},
                      {"dropped_pairs", dropped},
                      {"augment_rounds", rounds},
                      {"n_functions", static_cast<int>(sa.coef.cols())},
                      {"n_descriptors", static_cast<int>(desc_a.cols())},
                      {"params", to_json(params)},
                      {"coarse", json{{"a", side_json(sa)}, {"b", side_json(sb)}}},
                      {"a_to_b", direction_json(ab)},
                      {"b_to_a", direction_json(ba)},
                      {"direct_share", json{{"a_to_b", share_ab}, {"b_to_a", share_ba}}},
                      {"one_to_one", one_to_one}};
  };
  grow(sigma3_a, sigma3_b, open_a, open_b);
  if (!(params.contradiction_radius > 0)) return;
  // Σ3's pairs the finished map contradicts on both meshes: it turns against
  // its own orientation around them (a part sent to the other side's part,
  // turned over, follows from them), or it carries each point farther than
  // the radius from its partner, both ways. The map is made again without
  // them, and they become candidates like any unmatched feature.
  // (docs/DESIGN.md, "Σ3's pairs the map contradicts".)
  const bool direct = out.orientation == "direct";
  const double ra = params.contradiction_radius * sa.fine_sqrt_area, rb = params.contradiction_radius * sb.fine_sqrt_area;
  const std::vector<double> share_a =
      local_direct_share(sa.fine_points, sa.fine_tris, out.a_to_b, sb.fine_points, sb.fine_tris, sigma3_a, ra);
  const std::vector<double> share_b =
      local_direct_share(sb.fine_points, sb.fine_tris, out.b_to_a, sa.fine_points, sa.fine_tris, sigma3_b, rb);
  json contradicted = json::array();
  std::vector<int> kept_a, kept_b;
  for (size_t l = 0; l < n_sigma3; ++l) {
    const int va = sigma3_a[l], vb = sigma3_b[l];
    // How far the map carries each point from its partner, x sqrt(area) of the partner's mesh.
    const double dist_a = (image_point(sb, out.a_to_b[static_cast<size_t>(va)]) - sb.fine_points[static_cast<size_t>(vb)]).norm() /
                          sb.fine_sqrt_area;
    const double dist_b = (image_point(sa, out.b_to_a[static_cast<size_t>(vb)]) - sa.fine_points[static_cast<size_t>(va)]).norm() /
                          sa.fine_sqrt_area;
    const bool turns = turns_against(share_a[l], direct) && turns_against(share_b[l], direct);
    const bool far = dist_a > params.contradiction_radius && dist_b > params.contradiction_radius;
    if (turns || far) {
      contradicted.push_back(json{{"pair", l},
                                  {"why", turns && far ? "turned, far" : turns ? "turned" : "far"},
                                  {"direct_share_a", share_a[l]},
                                  {"direct_share_b", share_b[l]},
                                  {"distance_a", dist_a},
                                  {"distance_b", dist_b}});
      open_a.push_back(pairs_a[l]);
      open_b.push_back(pairs_b[l]);
    } else {
      kept_a.push_back(va);
      kept_b.push_back(vb);
    }
  }
  json record{{"radius", params.contradiction_radius},
              {"pairs", contradicted},
              {"first_orientation", out.orientation},
              {"first_direct_share", out.method["direct_share"]}};
  bool remap = !contradicted.empty() && static_cast<int>(kept_a.size()) >= params.min_pairs;
  if (remap) {
    // The first map, kept aside (grow sets all four again).
    DenseMap first;
    first.a_to_b = std::move(out.a_to_b);
    first.b_to_a = std::move(out.b_to_a);
    first.orientation = out.orientation;
    first.method = std::move(out.method);
    run_threads(threads, [&](int t) {
      if (threads == 1 || t == 0) set_landmarks(sa, kept_a, params);
      if (threads == 1 || t == 1) set_landmarks(sb, kept_b, params);
    });
    lap("landmark functions of the added pairs");
    grow(kept_a, kept_b, open_a, open_b);
    // The map made again must turn as the first did, in both directions (each
    // direct share on the same side of a half): dropping pairs the map
    // contradicted is to remove contradictions, not to turn the map over or
    // leave it undecided. Otherwise the first map stays, with all of Σ3.
    const json& share = out.method["direct_share"];
    const double ab = share["a_to_b"].get<double>(), ba = share["b_to_a"].get<double>();
    if (direct ? !(ab > 0.5 && ba > 0.5) : !(ab < 0.5 && ba < 0.5)) {
      record["remade"] = json{{"orientation", out.orientation}, {"direct_share", share}};
      out.a_to_b = std::move(first.a_to_b);
      out.b_to_a = std::move(first.b_to_a);
      out.orientation = first.orientation;
      out.method = std::move(first.method);
      remap = false;
    }
  }
  record["dropped"] = remap;
  out.method["contradicted_pairs"] = record;
}

// The kept vertices of a mesh as a mesh of their own, renumbered in the
// input's order, with its faces (those of the kept vertices) in the input's order.
struct Submesh {
  Mesh mesh;
  std::vector<int> vertex_of;  // #V(sub): the input's vertex id of each vertex
  std::vector<int> face_of;    // #F(sub): the input's face id of each face
  std::vector<int> sub_of;     // #V(input): the vertex's id in the submesh, -1 = not kept
};

Submesh make_submesh(const Mesh& mesh, const std::vector<char>& kept, const std::string& what) {
  Submesh s;
  const std::vector<Mesh::Point> p = mesh_points(mesh);
  s.sub_of.assign(p.size(), -1);
  std::vector<Mesh::Point> points;
  for (size_t v = 0; v < p.size(); ++v)
    if (kept[v]) {
      s.sub_of[v] = static_cast<int>(points.size());
      s.vertex_of.push_back(static_cast<int>(v));
      points.push_back(p[v]);
    }
  const std::vector<Triangle> tris = mesh_triangles(mesh, what);
  std::vector<Triangle> sub_tris;
  for (size_t f = 0; f < tris.size(); ++f) {
    const Triangle& t = tris[f];
    if (!kept[static_cast<size_t>(t[0])] || !kept[static_cast<size_t>(t[1])] || !kept[static_cast<size_t>(t[2])]) continue;
    sub_tris.push_back({s.sub_of[static_cast<size_t>(t[0])], s.sub_of[static_cast<size_t>(t[1])],
                        s.sub_of[static_cast<size_t>(t[2])]});
    s.face_of.push_back(static_cast<int>(f));
  }
  s.mesh = mesh_from_triangles(points, sub_tris, what);
  return s;
}

// `points` (#V(sub source), on the target's submesh) as points of the input
// meshes: #V(source) entries, "no image" (-1, -1, [0, 0, 0]) outside the kept part.
std::vector<SurfacePoint> lift_direction(const std::vector<SurfacePoint>& points, const Submesh& src,
                                         const Submesh& dst) {
  std::vector<SurfacePoint> out(src.sub_of.size());
  for (size_t i = 0; i < points.size(); ++i) {
    SurfacePoint sp = points[i];
    sp.vertex = dst.vertex_of[static_cast<size_t>(sp.vertex)];
    sp.face = dst.face_of[static_cast<size_t>(sp.face)];
    out[static_cast<size_t>(src.vertex_of[i])] = sp;
  }
  return out;
}

json components_json(const ComponentSummary& s, int n_without_image) {
  return json{{"n_components", s.n_components},
              {"n_stray_vertices", s.n_stray_vertices},
              {"kept_lowest_vertex", s.kept_lowest_vertex},
              {"n_vertices_kept", s.n_vertices_kept},
              {"n_without_image", n_without_image},
              {"area_share_kept", s.area_share_kept},
              {"largest_ignored_ratio", s.largest_ignored_ratio}};
}

// The parameters for meshes of these sizes: a basis of at most #V - 2
// eigenfunctions (the eigensolver's limit) on the smaller mesh, so k_end is
// lowered on a mesh of fewer than k_end + 2 vertices (method.params says
// so); fewer than k_start + 2 is refused. A mesh above coarse_vertices is
// computed on a proxy of coarse_vertices > k_end + 1 vertices.
DenseParams fit_to_size(const Mesh& a, const Mesh& b, const DenseParams& params) {
  DenseParams p = params;
  for (const auto& [mesh, side] : {std::pair<const Mesh*, const char*>{&a, "a"}, {&b, "b"}}) {
    const int n = std::min(static_cast<int>(mesh->n_vertices()), params.coarse_vertices);
    if (n < params.k_start + 2)
      throw Error(std::string("dense: mesh ") + side + " has " + std::to_string(mesh->n_vertices()) +
                  " vertices in its largest component, fewer than --k-start + 2");
    p.k_end = std::min(p.k_end, n - 2);
  }
  p.augment_k_end = std::min(p.augment_k_end, p.k_end);
  return p;
}

}  // namespace

namespace {

// The warnings of a finished map: Σ3's, and whether the map turns the other
// way than Σ3 was kept (pfc-complete's orientation record). Σ3 is the map's
// only source, so such a map has parts exchanged or mirrored.
void add_map_warnings(const Matches& m, DenseMap& out) {
  out.warnings = m.warnings;
  const json* rec = m.summary.is_object() && m.summary.contains("orientation") ? &m.summary["orientation"] : nullptr;
  const bool recorded = rec && rec->is_object() && rec->contains("kept") && (*rec)["kept"].is_string();
  const std::string kept = recorded ? (*rec)["kept"].get<std::string>() : std::string();
  // The map contradicted half of Σ3 or more and was made without them: it
  // outvoted Σ3 by area (a map turns as most of the surface does), and the
  // two disagree on most of Σ3. The orientation record then describes
  // mostly the pairs the map left out, not those it was made from, so a
  // map that turns otherwise is not flagged for it (map_orientation_differs
  // below); the record's orientation is given here instead.
  const json* turned = out.method.contains("contradicted_pairs") ? &out.method["contradicted_pairs"] : nullptr;
  bool dropped_most = false;
  if (turned && (*turned)["dropped"].get<bool>()) {
    const size_t n = (*turned)["pairs"].size(), of = out.method["n_landmarks"].get<size_t>();
    dropped_most = 2 * n >= of;
    if (dropped_most)
      out.warnings.push_back(json{{"code", "map_dropped_most"},
                                  {"severity", "untrusted"},
                                  {"n_sigma3", of},
                                  {"n_dropped", n},
                                  {"orientation_record", recorded ? json(kept) : json(nullptr)},
                                  {"map_orientation", out.orientation},
                                  {"message", "the dense map contradicted " + std::to_string(n) + " of Σ3's " +
                                                  std::to_string(of) + " pairs and was made without them: the map "
                                                  "and Σ3 disagree on most of it, either may not be trusted"}});
  }
  if (recorded && !dropped_most && kept != out.orientation)
    out.warnings.push_back(json{{"code", "map_orientation_differs"},
                                {"severity", "untrusted"},
                                {"kept", kept},
                                {"map_orientation", out.orientation},
                                {"message", "the dense map turns " + out.orientation + " as a whole while Σ3 was kept " +
                                                kept + ": parts of the map are exchanged or mirrored, it may not "
                                                "be trusted"}});
}

// method.contradicted_pairs.pairs as Σ3's pairs: map_meshes numbered them in the
// list it was given, whose l-th pair is Σ3's pair sigma3_index[l]; each
// becomes {"pair": its index in Σ3, "a", "b": its features, the shares}.
void name_contradicted_pairs(const Matches& m, const std::vector<int>& sigma3_index, json& method) {
  if (!method.contains("contradicted_pairs")) return;
  for (json& t : method["contradicted_pairs"]["pairs"]) {
    const int k = sigma3_index.at(t["pair"].get<size_t>());
    const MatchPair& p = m.pairs.at(static_cast<size_t>(k));
    t["pair"] = k;
    t["a"] = p.pair.a;
    t["b"] = p.pair.b;
  }
}

}  // namespace

DenseMap run_dense(const Matches& m, const Mesh& a, const Mesh& b, const DenseParams& params, DenseTimings* timings) {
  check_params(params);
  Eigen::initParallel();  // Eigen's matrix products set up static state on first use: before the threads do
  DenseMap out;
  out.a = mesh_info(a);
  out.b = mesh_info(b);
  for (int side = 0; side < 2; ++side) {
    const MeshInfo& rec = side == 0 ? m.a.mesh : m.b.mesh;
    const MeshInfo& got = side == 0 ? out.a : out.b;
    if (rec.fingerprint != got.fingerprint || rec.n_vertices != got.n_vertices || rec.n_faces != got.n_faces)
      throw Error(std::string("dense: the correspondences were not made on this mesh ") + (side == 0 ? "a" : "b") +
                  " (recorded: " + std::to_string(rec.n_vertices) + " vertices, fingerprint " + rec.fingerprint +
                  "; given: " + std::to_string(got.n_vertices) + " vertices, fingerprint " + got.fingerprint + ")");
  }
  if (static_cast<int>(m.pairs.size()) < params.min_pairs)
    throw Error("dense: " + std::to_string(m.pairs.size()) + " correspondences, the dense map needs at least " +
                std::to_string(params.min_pairs) + " (--min-pairs)");
  std::vector<Candidate> land_a, land_b;  // Σ3's pairs' points
  std::vector<char> in_a(m.a.features.size(), 0), in_b(m.b.features.size(), 0);
  for (const MatchPair& p : m.pairs) {
    const Feature& fa = m.a.features.at(static_cast<size_t>(p.pair.a));
    const Feature& fb = m.b.features.at(static_cast<size_t>(p.pair.b));
    land_a.push_back({fa.vertex, fa.type});
    land_b.push_back({fb.vertex, fb.type});
    in_a[static_cast<size_t>(p.pair.a)] = in_b[static_cast<size_t>(p.pair.b)] = 1;
  }
  std::vector<Candidate> cand_a, cand_b;
  for (size_t i = 0; i < m.a.features.size(); ++i)
    if (!in_a[i]) cand_a.push_back({m.a.features[i].vertex, m.a.features[i].type});
  for (size_t i = 0; i < m.b.features.size(); ++i)
    if (!in_b[i]) cand_b.push_back({m.b.features[i].vertex, m.b.features[i].type});
  const ComponentRestriction ra = restrict_to_largest_component(a), rb = restrict_to_largest_component(b);
  if (!ra.summary.restricts() && !rb.summary.restricts()) {
    map_meshes(land_a, land_b, cand_a, cand_b, a, b, fit_to_size(a, b, params), out, timings);
    std::vector<int> all(m.pairs.size());
    for (size_t l = 0; l < all.size(); ++l) all[l] = static_cast<int>(l);
    name_contradicted_pairs(m, all, out.method);
    add_map_warnings(m, out);
    return out;
  }
  // Several components or stray vertices: the map of the largest components,
  // every other vertex without an image.
  for (const auto* r : {&ra, &rb})
    if (r->summary.n_kept == 0) throw Error(std::string("dense: mesh ") + (r == &ra ? "a" : "b") + " has no faces");
  const Submesh sa = make_submesh(a, ra.kept, "dense: mesh a"), sb = make_submesh(b, rb.kept, "dense: mesh b");
  const DenseParams fitted = fit_to_size(sa.mesh, sb.mesh, params);
  std::vector<Candidate> sub_a, sub_b;
  std::vector<int> outside, inside;  // Σ3 pair indices
  for (size_t l = 0; l < land_a.size(); ++l) {
    const int va = sa.sub_of.at(static_cast<size_t>(land_a[l].vertex));
    const int vb = sb.sub_of.at(static_cast<size_t>(land_b[l].vertex));
    (va < 0 || vb < 0 ? outside : inside).push_back(static_cast<int>(l));
    if (va < 0 || vb < 0) continue;
    sub_a.push_back({va, land_a[l].type});
    sub_b.push_back({vb, land_b[l].type});
  }
  if (static_cast<int>(sub_a.size()) < params.min_pairs)
    throw Error("dense: " + std::to_string(sub_a.size()) + " correspondences on the largest components (" +
                std::to_string(outside.size()) + " outside), the dense map needs at least " +
                std::to_string(params.min_pairs) + " (--min-pairs)");
  auto sub_candidates = [](const std::vector<Candidate>& c, const Submesh& s) {
    std::vector<Candidate> kept;
    for (const Candidate& x : c)
      if (s.sub_of.at(static_cast<size_t>(x.vertex)) >= 0) kept.push_back({s.sub_of[static_cast<size_t>(x.vertex)], x.type});
    return kept;
  };
  DenseMap sub;
  map_meshes(sub_a, sub_b, sub_candidates(cand_a, sa), sub_candidates(cand_b, sb), sa.mesh, sb.mesh, fitted, sub,
             timings);
  out.orientation = sub.orientation;
  out.method = sub.method;
  name_contradicted_pairs(m, inside, out.method);
  out.a_to_b = lift_direction(sub.a_to_b, sa, sb);
  out.b_to_a = lift_direction(sub.b_to_a, sb, sa);
  const int without_a = static_cast<int>(a.n_vertices() - sa.mesh.n_vertices());
  const int without_b = static_cast<int>(b.n_vertices() - sb.mesh.n_vertices());
  out.method["components"] = json{{"a", components_json(ra.summary, without_a)},
                                  {"b", components_json(rb.summary, without_b)},
                                  {"pairs_outside", outside}};
  add_map_warnings(m, out);
  return out;
}

}  // namespace pfc
