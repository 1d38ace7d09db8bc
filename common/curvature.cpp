#include "curvature.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include <Eigen/Dense>

#include "error.h"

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

// Points of the surface around vertex v: those within `r` reached through
// edges whose endpoints are within `r`, grown by whole rings until at least
// `min_points` are found.
void gather_neighbourhood(const Mesh& mesh, Mesh::VertexHandle v, double r, int min_points,
                          std::vector<int>& stamp, int tag, std::vector<Mesh::VertexHandle>& out) {
  out.clear();
  const Eigen::Vector3d c = to_eigen(mesh.point(v));
  const double r2 = r * r;
  out.push_back(v);
  stamp[v.idx()] = tag;
  std::vector<Mesh::VertexHandle> outside;  // reached but beyond r: the next ring if needed
  for (size_t qi = 0; qi < out.size(); ++qi) {
    for (auto w : mesh.vv_range(out[qi])) {
      if (stamp[w.idx()] == tag) continue;
      stamp[w.idx()] = tag;
      if ((to_eigen(mesh.point(w)) - c).squaredNorm() <= r2) out.push_back(w);
      else outside.push_back(w);
    }
  }
  // Too few: add whole rings of what lies just outside.
  while (static_cast<int>(out.size()) < min_points && !outside.empty()) {
    std::vector<Mesh::VertexHandle> ring;
    ring.swap(outside);
    for (auto w : ring) out.push_back(w);
    for (auto w : ring)
      for (auto u : mesh.vv_range(w))
        if (stamp[u.idx()] != tag) {
          stamp[u.idx()] = tag;
          outside.push_back(u);
        }
  }
}

struct FitValues {
  double gauss = 0, mean = 0;
};

FitValues fit_quadric(const Mesh& mesh, Mesh::VertexHandle v, const std::vector<Mesh::VertexHandle>& nbh,
                      int jet_degree, bool isotropic_quartic) {
  FitValues out;
  const int n = static_cast<int>(nbh.size());
  if (n < 3) return out;
  const Eigen::Vector3d c = to_eigen(mesh.point(v));
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (auto w : nbh) centroid += to_eigen(mesh.point(w));
  centroid /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (auto w : nbh) {
    Eigen::Vector3d d = to_eigen(mesh.point(w)) - centroid;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d normal = eig.eigenvectors().col(0);
  // Orient the frame with the (consistently oriented) face normals.
  Eigen::Vector3d face_normal = Eigen::Vector3d::Zero();
  for (auto fh : mesh.vf_range(v)) {
    auto it = mesh.cfv_iter(fh);
    Eigen::Vector3d p0 = to_eigen(mesh.point(*it));
    Eigen::Vector3d p1 = to_eigen(mesh.point(*++it));
    Eigen::Vector3d p2 = to_eigen(mesh.point(*++it));
    face_normal += (p1 - p0).cross(p2 - p0);
  }
  if (face_normal.dot(normal) < 0) normal = -normal;
  Eigen::Vector3d t1 = eig.eigenvectors().col(2);
  t1 = (t1 - t1.dot(normal) * normal).normalized();
  Eigen::Vector3d t2 = normal.cross(t1);

  // Monomials x^i y^j, i + j <= degree, in graded order: 1, x, y, x², xy, y², ...
  const int degree = std::clamp(jet_degree, 2, 4);
  const int n_poly = (degree + 1) * (degree + 2) / 2;
  const bool quartic = isotropic_quartic && degree < 4;  // extra column (x² + y²)²
  const int n_coef = n_poly + (quartic ? 1 : 0);
  if (n < n_coef) return out;
  Eigen::MatrixXd A(n, n_coef);
  Eigen::VectorXd b(n);
  double scale2 = 0;
  for (int i = 0; i < n; ++i) scale2 = std::max(scale2, (to_eigen(mesh.point(nbh[i])) - c).squaredNorm());
  const double s = scale2 > 0 ? std::sqrt(scale2) : 1.0;  // coordinates scaled to ~1 for conditioning
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d d = (to_eigen(mesh.point(nbh[i])) - c) / s;
    double x = d.dot(t1), y = d.dot(t2), z = d.dot(normal);
    int col = 0;
    for (int total = 0; total <= degree; ++total)
      for (int j = 0; j <= total; ++j) A(i, col++) = std::pow(x, total - j) * std::pow(y, j);
    if (quartic) A(i, col++) = (x * x + y * y) * (x * x + y * y);
    b(i) = z;
  }
  Eigen::MatrixXd AtA = A.transpose() * A;
  Eigen::VectorXd Atb = A.transpose() * b;
  AtA.diagonal().array() += 1e-10 * std::max(1.0, AtA.diagonal().maxCoeff());
  Eigen::VectorXd coef = AtA.ldlt().solve(Atb);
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
  const int n_threads = std::max(1, std::min(2, static_cast<int>(std::thread::hardware_concurrency())));
  auto work = [&](int t) {
    std::vector<int> stamp(nv, -1);
    std::vector<Mesh::VertexHandle> nbh;
    for (size_t i = static_cast<size_t>(t); i < nv; i += static_cast<size_t>(n_threads)) {
      Mesh::VertexHandle v(static_cast<int>(i));
      if (mesh.is_isolated(v)) continue;
      gather_neighbourhood(mesh, v, out.radius_mesh_units, params.min_points, stamp, static_cast<int>(i), nbh);
      FitValues fv = fit_quadric(mesh, v, nbh, params.degree, params.isotropic_quartic);
      out.gauss[i] = fv.gauss;
      out.mean[i] = fv.mean;
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < n_threads; ++t) threads.emplace_back(work, t);
  work(0);
  for (auto& th : threads) th.join();
  return out;
}

}  // namespace pfc
