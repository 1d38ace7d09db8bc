#include "dense/functional_map.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <Eigen/Dense>
#include <nanoflann.hpp>

#include "core/error.h"
#include "core/parallel.h"
#include "dense/assignment.h"

namespace pfc {

Eigen::MatrixXd fit_functional_map(const Eigen::MatrixXd& coef_a, const Eigen::MatrixXd& coef_b,
                                   const Eigen::VectorXd& lambda_a, const Eigen::VectorXd& lambda_b, double mu,
                                   double* residual) {
  const int k = static_cast<int>(coef_a.rows());
  if (coef_b.rows() != k || coef_a.cols() != coef_b.cols() || lambda_a.size() < k || lambda_b.size() < k)
    throw Error("functional map: inconsistent shapes");
  // The energy separates by rows of C: row i solves
  //   (B B^T + mu diag_j (lambda_a_i - lambda_b_j)^2) c_i = B a_i^T.
  const Eigen::MatrixXd bbt = coef_b * coef_b.transpose();
  const Eigen::MatrixXd bat = coef_b * coef_a.transpose();  // k x k: column i = B a_i^T
  Eigen::MatrixXd c(k, k);
  for (int i = 0; i < k; ++i) {
    Eigen::MatrixXd m = bbt;
    for (int j = 0; j < k; ++j) {
      const double dl = lambda_a[i] - lambda_b[j];
      m(j, j) += mu * dl * dl + 1e-12;
    }
    c.row(i) = m.ldlt().solve(bat.col(i)).transpose();
  }
  if (residual) {
    const double norm = coef_a.norm();
    *residual = norm > 0 ? (c * coef_b - coef_a).norm() / norm : 0;
  }
  return c;
}

// ---- RowIndex -------------------------------------------------------------

struct RowIndex::Impl {
  // nanoflann's dataset interface over a row-major copy.
  struct Rows {
    std::vector<double> data;  // n x d, row-major
    int d = 0;
    size_t kdtree_get_point_count() const { return d > 0 ? data.size() / static_cast<size_t>(d) : 0; }
    double kdtree_get_pt(size_t i, size_t k) const { return data[i * static_cast<size_t>(d) + k]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Rows>, Rows, -1, int>;
  Rows rows;
  std::unique_ptr<Tree> tree;
};

RowIndex::RowIndex(const Eigen::MatrixXd& points, int dims) : impl_(new Impl) {
  if (dims < 1 || dims > points.cols() || points.rows() < 1) throw Error("row index: bad shape");
  Impl::Rows& r = impl_->rows;
  r.d = dims;
  r.data.resize(static_cast<size_t>(points.rows()) * static_cast<size_t>(dims));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    for (int k = 0; k < dims; ++k) r.data[static_cast<size_t>(i) * static_cast<size_t>(dims) + static_cast<size_t>(k)] = points(i, k);
  impl_->tree.reset(new Impl::Tree(dims, r, nanoflann::KDTreeSingleIndexAdaptorParams(16)));
}

RowIndex::~RowIndex() = default;
RowIndex::RowIndex(RowIndex&&) noexcept = default;

int RowIndex::dims() const { return impl_->rows.d; }

int RowIndex::nearest(const double* query, double* dist2) const {
  int index = 0;
  double d2 = 0;
  nanoflann::KNNResultSet<double, int> result(1);
  result.init(&index, &d2);
  impl_->tree->findNeighbors(result, query, nanoflann::SearchParams());
  if (dist2) *dist2 = d2;
  return index;
}

// ---- Nearest rows ------------------------------------------------------------

std::vector<int> nearest_rows(const Eigen::MatrixXd& queries, const Eigen::MatrixXd& points,
                              std::vector<double>* dist2) {
  if (queries.cols() != points.cols() || points.rows() < 1) throw Error("nearest rows: bad shape");
  const Eigen::Index n = queries.rows(), block = 256;
  const Eigen::MatrixXd pt = points.transpose();                // d x m
  const Eigen::RowVectorXd pn = points.rowwise().squaredNorm().transpose();  // 1 x m
  std::vector<int> out(static_cast<size_t>(n));
  if (dist2) dist2->assign(static_cast<size_t>(n), 0);
  for (Eigen::Index r0 = 0; r0 < n; r0 += block) {
    const Eigen::Index rows = std::min(block, n - r0);
    Eigen::MatrixXd d = -2 * queries.middleRows(r0, rows) * pt;  // rows x m
    d.rowwise() += pn;
    for (Eigen::Index i = 0; i < rows; ++i) {
      Eigen::Index at = 0;
      const double best = d.row(i).minCoeff(&at);
      out[static_cast<size_t>(r0 + i)] = static_cast<int>(at);
      if (dist2) (*dist2)[static_cast<size_t>(r0 + i)] = std::max(0.0, best + queries.row(r0 + i).squaredNorm());
    }
  }
  return out;
}

std::vector<int> area_capacity(const Eigen::VectorXd& target_area, const Eigen::VectorXd& source_area) {
  const double unit = source_area.sum() / std::max<Eigen::Index>(1, source_area.size());
  const double scale = target_area.sum() > 0 && unit > 0 ? source_area.sum() / target_area.sum() / unit : 1;
  std::vector<int> out(static_cast<size_t>(target_area.size()));
  for (Eigen::Index j = 0; j < target_area.size(); ++j)
    out[static_cast<size_t>(j)] = std::max(1, static_cast<int>(std::lround(target_area[j] * scale)));
  return out;
}

// ---- ZoomOut --------------------------------------------------------------

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// Rows of a row-major matrix, or of its first columns, in place.
using RowsF = Eigen::Ref<const RowMatrixF, 0, Eigen::OuterStride<>>;

// The distance ZoomOut's searches minimise between vertex i of A and vertex v of B:
//   |q1(i) - e1(v)|^2 + |q2(i) - e2(v)|^2 + guide_weight |ga(i) - gb(v)|^2
// (q2, e2 may have no columns; no guide term when guide_weight is 0).
template <class Rows>
struct SearchDistance {
  const Rows &q1, &e1, &q2, &e2, &ga, &gb;
  double guide_weight;
  int rows() const { return static_cast<int>(q1.rows()); }
  // The squared distance, or a value above `bound` once the sum passes it.
  double operator()(int i, int v, double bound = std::numeric_limits<double>::infinity()) const {
    double d = (q1.row(i) - e1.row(v)).squaredNorm();
    if (d > bound) return d;
    if (q2.cols() > 0) {
      d += (q2.row(i) - e2.row(v)).squaredNorm();
      if (d > bound) return d;
    }
    if (guide_weight > 0) d += guide_weight * (ga.row(i) - gb.row(v)).squaredNorm();
    return d;
  }
};

// One search of ZoomOut: every vertex i of A to the vertex v of B minimising
// dist2(i, v), from the best of i's image and its neighbours' images,
// descending over B's edges. A sum stops as soon as it exceeds the best so
// far (the result is the full search's). Returns the sum of the squared
// distances reached.
template <class Rows>
double nearest_step(const SearchDistance<Rows>& dist2, const std::vector<std::vector<int>>& neighbours_a,
                    const std::vector<std::vector<int>>& neighbours_b, const std::vector<int>& image,
                    std::vector<int>& next) {
  const int na = dist2.rows();
  next.resize(static_cast<size_t>(na));
  double energy = 0;
  for (int i = 0; i < na; ++i) {
    int best = image[static_cast<size_t>(i)];
    double best_d = dist2(i, best);
    for (int j : neighbours_a[static_cast<size_t>(i)]) {
      const int v = image[static_cast<size_t>(j)];
      if (v == best) continue;
      const double d = dist2(i, v, best_d);
      if (d < best_d || (d == best_d && v < best)) best_d = d, best = v;
    }
    for (bool moved = true; moved;) {
      moved = false;
      for (int w : neighbours_b[static_cast<size_t>(best)]) {
        const double d = dist2(i, w, best_d);
        if (d < best_d) best_d = d, best = w, moved = true;
      }
    }
    next[static_cast<size_t>(i)] = best;
    energy += best_d;
  }
  return energy;
}

// The map `next` of a search (nearest_step) made one-to-one by area: each
// vertex i of A takes one of next[i] and its neighbours on B, vertex j of B
// at most capacity[j] of them (its area in units of A's mean vertex area,
// area_capacity), the assignment of least total dist2 by a sparse auction
// (dense/assignment.h); a vertex whose candidates are all full keeps next[i]
// (its fallback costs as much as its farthest candidate). The auction's precision is a tenth of the mean
// distance to next[i]: measured on the 22 tosca_5k pairs, a thousandth gives
// the same maps (dense C 0.0120 against 0.0118) at 7 times the bids.
template <class Rows>
void spread_one_to_one(const SearchDistance<Rows>& dist2, const std::vector<std::vector<int>>& neighbours_b,
                       const std::vector<int>& capacity, std::vector<int>& next) {
  const int na = dist2.rows();
  SparseCosts costs;
  std::vector<double> fallback(static_cast<size_t>(na));
  double mean_best = 0;
  for (int i = 0; i < na; ++i) {
    const int v0 = next[static_cast<size_t>(i)];
    const double d0 = dist2(i, v0);
    double worst = d0;
    costs.col.push_back(v0);
    costs.cost.push_back(d0);
    for (int w : neighbours_b[static_cast<size_t>(v0)]) {
      const double d = dist2(i, w);
      costs.col.push_back(w);
      costs.cost.push_back(d);
      worst = std::max(worst, d);
    }
    costs.start.push_back(static_cast<int>(costs.col.size()));
    fallback[static_cast<size_t>(i)] = worst;
    mean_best += d0;
  }
  mean_best /= std::max(1, na);
  const SparseAssignment sa = solve_sparse_assignment(costs, static_cast<int>(neighbours_b.size()), fallback,
                                                      std::max(1e-12, 0.1 * mean_best), capacity);
  for (int i = 0; i < na; ++i)
    if (sa.row_to_col[static_cast<size_t>(i)] >= 0) next[static_cast<size_t>(i)] = sa.row_to_col[static_cast<size_t>(i)];
}

// C at size k from a pointwise map: Phi_a[:, :k]^T M_a Phi_b[image, :k].
Eigen::MatrixXd map_to_c(const Eigen::MatrixXd& phi_a, const Eigen::VectorXd& mass_a, const Eigen::MatrixXd& phi_b,
                         const std::vector<int>& image, int k) {
  const Eigen::Index na = phi_a.rows();
  Eigen::MatrixXd pulled(na, k);
  for (Eigen::Index i = 0; i < na; ++i) pulled.row(i) = phi_b.row(image[static_cast<size_t>(i)]).leftCols(k);
  return phi_a.leftCols(k).transpose() * mass_a.asDiagonal() * pulled;
}

// The functional map of a pointwise map at size k, C = (M Phi_src)[:, :k]^T
// Phi_dst[image, :k] (single precision), kept up to date from one call to
// the next: the rows of the vertices whose image changed are subtracted and
// added again, and the rows and columns of a larger k are appended. That is
// 2 m k^2 for m changed images instead of 2 n k^2, once ZoomOut settles (at
// large k a step moves a small share of the images); from more than half
// changed it recomputes.
class Projection {
 public:
  Projection(const Eigen::MatrixXf& mphi_src, const Eigen::MatrixXf& phi_dst) : mphi_src_(mphi_src), phi_dst_(phi_dst) {}

  const Eigen::MatrixXf& at(const std::vector<int>& image, int k) {
    const Eigen::Index n = mphi_src_.rows();
    std::vector<Eigen::Index> changed;
    if (k_ > 0)
      for (Eigen::Index i = 0; i < n; ++i)
        if (image[static_cast<size_t>(i)] != image_[static_cast<size_t>(i)]) changed.push_back(i);
    if (k_ == 0 || 2 * static_cast<Eigen::Index>(changed.size()) > n || k < k_) {
      c_ = mphi_src_.leftCols(k).transpose() * pulled(image, k);
    } else {
      if (!changed.empty()) {
        const Eigen::Index m = static_cast<Eigen::Index>(changed.size());
        Eigen::MatrixXf u(m, k_), delta(m, k_);
        for (Eigen::Index r = 0; r < m; ++r) {
          const size_t i = static_cast<size_t>(changed[static_cast<size_t>(r)]);
          u.row(r) = mphi_src_.row(static_cast<Eigen::Index>(i)).leftCols(k_);
          delta.row(r) = phi_dst_.row(image[i]).leftCols(k_) - phi_dst_.row(image_[i]).leftCols(k_);
        }
        c_.noalias() += u.transpose() * delta;
      }
      if (k > k_) {
        const Eigen::MatrixXf p = pulled(image, k);
        Eigen::MatrixXf c(k, k);
        c.topLeftCorner(k_, k_) = c_;
        c.topRightCorner(k_, k - k_).noalias() = mphi_src_.leftCols(k_).transpose() * p.rightCols(k - k_);
        c.bottomRows(k - k_).noalias() = mphi_src_.middleCols(k_, k - k_).transpose() * p;
        c_.swap(c);
      }
    }
    image_ = image;
    k_ = k;
    return c_;
  }

 private:
  Eigen::MatrixXf pulled(const std::vector<int>& image, int k) const {
    Eigen::MatrixXf p(mphi_src_.rows(), k);
    for (Eigen::Index i = 0; i < p.rows(); ++i) p.row(i) = phi_dst_.row(image[static_cast<size_t>(i)]).leftCols(k);
    return p;
  }
  const Eigen::MatrixXf& mphi_src_;
  const Eigen::MatrixXf& phi_dst_;
  Eigen::MatrixXf c_;
  std::vector<int> image_;
  int k_ = 0;
};

RowMatrix guide_rows(const Eigen::MatrixXd* g, bool guided) { return guided ? RowMatrix(*g) : RowMatrix(); }

void check_zoomout(const Eigen::MatrixXd& phi_a, const Eigen::VectorXd& mass_a, const Eigen::MatrixXd& phi_b,
                   const std::vector<std::vector<int>>& neighbours_a, const std::vector<std::vector<int>>& neighbours_b,
                   const std::vector<int>& image0, const ZoomOutParams& params, const Eigen::MatrixXd* guide_a,
                   const Eigen::MatrixXd* guide_b, bool guided) {
  if (guided && (guide_a->rows() != phi_a.rows() || guide_b->rows() != phi_b.rows() || guide_a->cols() != guide_b->cols()))
    throw Error("zoomout: inconsistent guide functions");
  const int na = static_cast<int>(phi_a.rows()), nb = static_cast<int>(phi_b.rows());
  if (params.k_start < 1 || params.k_end < params.k_start || params.step < 1 || phi_a.cols() < params.k_end ||
      phi_b.cols() < params.k_end || static_cast<int>(image0.size()) != na || mass_a.size() != na ||
      static_cast<int>(neighbours_a.size()) != na || static_cast<int>(neighbours_b.size()) != nb)
    throw Error("zoomout: inconsistent sizes");
}

}  // namespace

ZoomOutResult zoomout(const Eigen::MatrixXd& phi_a, const Eigen::VectorXd& mass_a, const Eigen::MatrixXd& phi_b,
                      const std::vector<std::vector<int>>& neighbours_a,
                      const std::vector<std::vector<int>>& neighbours_b, const std::vector<int>& image0,
                      const ZoomOutParams& params, const Eigen::MatrixXd* guide_a, const Eigen::MatrixXd* guide_b,
                      double guide_weight) {
  const bool guided = guide_weight > 0 && guide_a && guide_b;
  check_zoomout(phi_a, mass_a, phi_b, neighbours_a, neighbours_b, image0, params, guide_a, guide_b, guided);
  const RowMatrix ga = guide_rows(guide_a, guided), gb = guide_rows(guide_b, guided);
  const int na = static_cast<int>(phi_a.rows());
  ZoomOutResult out;
  out.image = image0;
  std::vector<int> next;
  for (int k = params.k_start;; k = std::min(params.k_end, k + params.step)) {
    out.c = map_to_c(phi_a, mass_a, phi_b, out.image, k);
    const RowMatrix q = phi_a.leftCols(k) * out.c;  // #V(A) x k
    const RowMatrix e = phi_b.leftCols(k);          // #V(B) x k
    const RowMatrix none;
    const SearchDistance<RowMatrix> dist2{q, e, none, none, ga, gb, guided ? guide_weight : 0};
    const double energy = nearest_step(dist2, neighbours_a, neighbours_b, out.image, next);
    out.image.swap(next);
    out.steps.push_back({k, energy / std::max(1, na)});
    if (k >= params.k_end) break;
  }
  return out;
}

std::array<ZoomOutResult, 2> zoomout_bijective(const ZoomOutSide& a, const ZoomOutSide& b,
                                               const std::vector<int>& image_ab0, const std::vector<int>& image_ba0,
                                               const ZoomOutParams& params, double guide_weight, int threads) {
  const bool guided = guide_weight > 0 && a.guide && b.guide;
  check_zoomout(*a.phi, *a.mass, *b.phi, *a.neighbours, *b.neighbours, image_ab0, params, a.guide, b.guide, guided);
  check_zoomout(*b.phi, *b.mass, *a.phi, *b.neighbours, *a.neighbours, image_ba0, params, b.guide, a.guide, guided);
  const RowMatrixF ga = guide_rows(a.guide, guided).cast<float>(), gb = guide_rows(b.guide, guided).cast<float>();
  const double w = guided ? guide_weight : 0;
  const int na = static_cast<int>(a.phi->rows()), nb = static_cast<int>(b.phi->rows());
  std::array<ZoomOutResult, 2> out;
  out[0].image = image_ab0;
  out[1].image = image_ba0;
  std::vector<int> next_ab, next_ba;
  const int nt = std::max(1, std::min(2, threads));
  // How many of the other mesh's vertices each vertex may receive (one-to-one by area).
  const std::vector<int> cap_b = params.one_to_one ? area_capacity(*b.mass, *a.mass) : std::vector<int>();
  const std::vector<int> cap_a = params.one_to_one ? area_capacity(*a.mass, *b.mass) : std::vector<int>();
  // In single precision throughout (half the arithmetic and memory traffic
  // of double; the maps are the same to a few vertices in thousands): the
  // bases, and M Phi for the projections.
  Eigen::MatrixXf phi_a, phi_b, mphi_a, mphi_b;
  run_threads(nt, [&](int t) {
    if (nt == 1 || t == 0) {
      phi_a = a.phi->leftCols(params.k_end).cast<float>();
      mphi_a = (a.mass->asDiagonal() * a.phi->leftCols(params.k_end)).cast<float>();
    }
    if (nt == 1 || t == 1) {
      phi_b = b.phi->leftCols(params.k_end).cast<float>();
      mphi_b = (b.mass->asDiagonal() * b.phi->leftCols(params.k_end)).cast<float>();
    }
  });
  // The bases' rows (row-major, all k_end columns) once: each step searches
  // their first k columns in place.
  RowMatrixF rows_a, rows_b;
  run_threads(nt, [&](int t) {
    if (nt == 1 || t == 0) rows_a = phi_a;
    if (nt == 1 || t == 1) rows_b = phi_b;
  });
  const RowsF all_ga(ga), all_gb(gb);
  Projection project_ab(mphi_a, phi_b), project_ba(mphi_b, phi_a);
  for (int k = params.k_start;; k = std::min(params.k_end, k + params.step)) {
    // A vertex i goes where Phi_a(i) C_ab meets Phi_b(j) and Phi_b(j) C_ba comes back to Phi_a(i).
    RowMatrixF pa, pb;  // Phi_a C_ab, Phi_b C_ba
    const RowsF fa(rows_a.leftCols(k)), fb(rows_b.leftCols(k));  // Phi_a[:, :k], Phi_b[:, :k]
    double energy[2] = {0, 0};
    run_threads(nt, [&](int t) {
      if (nt == 1 || t == 0) {
        const Eigen::MatrixXf& c = project_ab.at(out[0].image, k);
        out[0].c = c.cast<double>();
        pa = phi_a.leftCols(k) * c;
      }
      if (nt == 1 || t == 1) {
        const Eigen::MatrixXf& c = project_ba.at(out[1].image, k);
        out[1].c = c.cast<double>();
        pb = phi_b.leftCols(k) * c;
      }
    });
    const RowsF rpa(pa), rpb(pb);
    run_threads(nt, [&](int t) {
      if (nt == 1 || t == 0) {
        const SearchDistance<RowsF> dist2{rpa, fb, fa, rpb, all_ga, all_gb, w};
        energy[0] = nearest_step(dist2, *a.neighbours, *b.neighbours, out[0].image, next_ab);
        if (params.one_to_one) spread_one_to_one(dist2, *b.neighbours, cap_b, next_ab);
      }
      if (nt == 1 || t == 1) {
        const SearchDistance<RowsF> dist2{rpb, fa, fb, rpa, all_gb, all_ga, w};
        energy[1] = nearest_step(dist2, *b.neighbours, *a.neighbours, out[1].image, next_ba);
        if (params.one_to_one) spread_one_to_one(dist2, *a.neighbours, cap_a, next_ba);
      }
    });
    out[0].image.swap(next_ab);
    out[1].image.swap(next_ba);
    out[0].steps.push_back({k, energy[0] / std::max(1, na)});
    out[1].steps.push_back({k, energy[1] / std::max(1, nb)});
    if (k >= params.k_end) break;
  }
  return out;
}

// ---- Closest point on a triangle in R^d -------------------------------------

namespace {

// The barycentric coordinates of the point of a triangle nearest to q from
// the six dot products of Ericson, Real-Time Collision Detection 5.1.5:
// d1 = ab.ap, d2 = ac.ap, d3 = ab.bp, d4 = ac.bp, d5 = ab.cp, d6 = ac.cp
// (ab = p1 - p0, ap = q - p0, ...), in any dimension.
std::array<double, 3> nearest_bary(double d1, double d2, double d3, double d4, double d5, double d6) {
  const double va = d3 * d6 - d5 * d4, vb = d5 * d2 - d1 * d6, vc = d1 * d4 - d3 * d2;
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) return {1, 0, 0};  // degenerate triangle: its nearest corner
  const double v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

// In any precision of the points; the sums in double.
template <class T>
TrianglePoint closest_on_triangle_any(const T* q, const T* p0, const T* p1, const T* p2, int d) {
  double d1 = 0, d2 = 0, d3 = 0, d4 = 0, d5 = 0, d6 = 0;
  for (int k = 0; k < d; ++k) {
    const double x0 = p0[k], x1 = p1[k], x2 = p2[k], y = q[k];
    const double ab = x1 - x0, ac = x2 - x0;
    const double ap = y - x0, bp = y - x1, cp = y - x2;
    d1 += ab * ap;
    d2 += ac * ap;
    d3 += ab * bp;
    d4 += ac * bp;
    d5 += ab * cp;
    d6 += ac * cp;
  }
  TrianglePoint t;
  t.bary = nearest_bary(d1, d2, d3, d4, d5, d6);
  double dist2 = 0;
  for (int k = 0; k < d; ++k) {
    const double x = t.bary[0] * static_cast<double>(p0[k]) + t.bary[1] * static_cast<double>(p1[k]) +
                     t.bary[2] * static_cast<double>(p2[k]) - static_cast<double>(q[k]);
    dist2 += x * x;
  }
  t.dist2 = dist2;
  return t;
}

}  // namespace

TrianglePoint closest_on_triangle(const double* q, const double* p0, const double* p1, const double* p2, int d) {
  return closest_on_triangle_any(q, p0, p1, p2, d);
}

TrianglePoint closest_on_triangle(const float* q, const float* p0, const float* p1, const float* p2, int d) {
  return closest_on_triangle_any(q, p0, p1, p2, d);
}

TrianglePoint closest_on_triangle(const std::array<double, 3>& qp, const std::array<std::array<double, 3>, 3>& pp,
                                  double qq) {
  // ab.ap = (p1 - p0).(q - p0) = q.p1 - p0.p1 - q.p0 + p0.p0, and so on.
  const double d1 = qp[1] - pp[0][1] - qp[0] + pp[0][0];
  const double d2 = qp[2] - pp[0][2] - qp[0] + pp[0][0];
  const double d3 = qp[1] - pp[1][1] - qp[0] + pp[0][1];
  const double d4 = qp[2] - pp[1][2] - qp[0] + pp[0][1];
  const double d5 = qp[1] - pp[1][2] - qp[0] + pp[0][2];
  const double d6 = qp[2] - pp[2][2] - qp[0] + pp[0][2];
  TrianglePoint t;
  t.bary = nearest_bary(d1, d2, d3, d4, d5, d6);
  double d = qq;
  for (int k = 0; k < 3; ++k) {
    d -= 2 * t.bary[static_cast<size_t>(k)] * qp[static_cast<size_t>(k)];
    for (int l = 0; l < 3; ++l)
      d += t.bary[static_cast<size_t>(k)] * t.bary[static_cast<size_t>(l)] * pp[static_cast<size_t>(k)][static_cast<size_t>(l)];
  }
  t.dist2 = std::max(0.0, d);
  return t;
}

}  // namespace pfc
