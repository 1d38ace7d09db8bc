// Feature vectors and feature-to-feature geodesic distances.
#include "matching/features.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/parallel.h"
#include "geometry/normals.h"
#include "geometry/proxy.h"

namespace pfc {

double descriptor_scale(const Mesh& mesh) {
  double area = 0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_begin(f);
    const auto a = mesh.point(*it), b = mesh.point(*++it), c = mesh.point(*++it);
    area += 0.5 * ((b - a) % (c - a)).norm();
  }
  return std::sqrt(area);
}

namespace {

// An orthonormal tangent frame at a vertex: n = outward (area-weighted)
// normal, t1 = the first outgoing edge projected on the tangent plane.
struct TangentFrame {
  OpenMesh::Vec3d n{0, 0, 0}, t1{0, 0, 0}, t2{0, 0, 0};
  bool valid = false;
};

TangentFrame tangent_frame(const Mesh& mesh, int v) {
  TangentFrame f;
  Mesh::VertexHandle vh(v);
  f.n = face_normal_sum(mesh, vh);
  if (f.n.norm() <= 0) return f;
  f.n.normalize();
  for (auto heh : mesh.voh_range(vh)) {
    OpenMesh::Vec3d e = mesh.point(mesh.to_vertex_handle(heh)) - mesh.point(vh);
    e -= OpenMesh::dot(e, f.n) * f.n;
    if (e.norm() > 0) {
      f.t1 = e.normalized();
      f.t2 = OpenMesh::cross(f.n, f.t1);
      f.valid = true;
      return f;
    }
  }
  return f;
}

// The faces around a vertex with what the gradient of a field over each
// needs that does not depend on the field (computed once per vertex, then
// used for every field: the same numbers as computing them each time).
struct RingFace {
  int w[3];
  OpenMesh::Vec3d e1, e2;
  double a11, a12, a22, det, area;
  bool degenerate;
};

std::vector<RingFace> ring_faces(const Mesh& mesh, int v) {
  std::vector<RingFace> out;
  for (auto fh : mesh.vf_range(Mesh::VertexHandle(v))) {
    RingFace rf;
    Mesh::VertexHandle w[3];
    int k = 0;
    for (auto u : mesh.fv_range(fh)) w[k++] = u;
    for (int i = 0; i < 3; ++i) rf.w[i] = w[i].idx();
    rf.e1 = mesh.point(w[1]) - mesh.point(w[0]);
    rf.e2 = mesh.point(w[2]) - mesh.point(w[0]);
    rf.a11 = OpenMesh::dot(rf.e1, rf.e1);
    rf.a12 = OpenMesh::dot(rf.e1, rf.e2);
    rf.a22 = OpenMesh::dot(rf.e2, rf.e2);
    rf.det = rf.a11 * rf.a22 - rf.a12 * rf.a12;
    rf.degenerate = !(rf.det > 1e-20 * rf.a11 * rf.a22);
    rf.area = 0.5 * std::sqrt(rf.det);
    out.push_back(rf);
  }
  return out;
}

// The angle in `frame` of minus the gradient at a vertex (its one-ring faces
// `ring`) of the distance field `d` (the direction of the geodesic towards
// the field's source), from the area-weighted mean of the per-face gradients
// of the linear interpolant.
double bearing(const std::vector<RingFace>& ring, const TangentFrame& frame, const std::vector<double>& d) {
  if (!frame.valid) return kUnreachable;
  OpenMesh::Vec3d grad(0, 0, 0);
  for (const RingFace& rf : ring) {
    const double d0 = d[rf.w[0]], d1 = d[rf.w[1]], d2 = d[rf.w[2]];
    if (d0 == kUnreachable || d1 == kUnreachable || d2 == kUnreachable) return kUnreachable;
    if (d0 == 0 || d1 == 0 || d2 == 0) return kUnreachable;  // the source is in the one-ring
    if (rf.degenerate) continue;  // degenerate face
    const double r1 = d1 - d0, r2 = d2 - d0;
    const double x = (rf.a22 * r1 - rf.a12 * r2) / rf.det, y = (rf.a11 * r2 - rf.a12 * r1) / rf.det;
    grad += rf.area * (x * rf.e1 + y * rf.e2);
  }
  const OpenMesh::Vec3d dir = -grad;
  const double u = OpenMesh::dot(dir, frame.t1), w2 = OpenMesh::dot(dir, frame.t2);
  if (!(u * u + w2 * w2 > 0)) return kUnreachable;
  return std::atan2(w2, u);
}

}  // namespace

DescriptorResult compute_descriptors(const GeodesicSolver& solver, const Mesh& mesh,
                                const std::vector<int>& features, const std::vector<int>& samples,
                                const DescriptorParams& params) {
  const int n = solver.n_vertices();
  if (n != static_cast<int>(mesh.n_vertices()))
    throw Error("geodesic solver and mesh disagree on the number of vertices");
  for (int v : features)
    if (v < 0 || v >= n) throw Error("feature vertex " + std::to_string(v) + " out of range [0, " + std::to_string(n) + ")");
  for (int v : samples)
    if (v < 0 || v >= n) throw Error("sample vertex " + std::to_string(v) + " out of range [0, " + std::to_string(n) + ")");
  DescriptorResult out;
  out.scale = params.scale > 0 ? params.scale : descriptor_scale(mesh);
  if (!(out.scale > 0)) throw Error("mesh has zero surface area");
  const int nx = static_cast<int>(features.size());
  const int r = static_cast<int>(samples.size());
  out.vectors.assign(nx, std::vector<double>(r));
  std::vector<std::vector<double>> raw(nx, std::vector<double>(nx));  // raw[i][j] = field i at x_j
  out.bearings.assign(nx, std::vector<double>(nx, kUnreachable));
  std::vector<TangentFrame> frames(nx);
  std::vector<std::vector<RingFace>> rings(nx);
  for (int i = 0; i < nx; ++i) {
    frames[i] = tangent_frame(mesh, features[i]);
    rings[i] = ring_faces(mesh, features[i]);
  }
  const int m = std::max(0, std::min(params.observers, r));
  std::vector<TangentFrame> observer_frames(m);
  std::vector<std::vector<RingFace>> observer_rings(m);
  for (int k = 0; k < m; ++k) {
    observer_frames[k] = tangent_frame(mesh, samples[k]);
    observer_rings[k] = ring_faces(mesh, samples[k]);
  }
  out.observer_distances.assign(nx, std::vector<double>(m, kUnreachable));
  out.observer_bearings.assign(nx, std::vector<double>(m, kUnreachable));

  // Each field is read at few vertices (samples, features, the one-rings of
  // the features and observers): the fields give just those, `query` in
  // slots, and the rings hold slots instead of vertex ids.
  std::vector<int> query, slot(static_cast<size_t>(n), -1);
  auto slot_of = [&](int v) {
    if (slot[v] < 0) {
      slot[v] = static_cast<int>(query.size());
      query.push_back(v);
    }
    return slot[v];
  };
  std::vector<int> sample_slot(r), feature_slot(nx);
  for (int k = 0; k < r; ++k) sample_slot[k] = slot_of(samples[k]);
  for (int j = 0; j < nx; ++j) feature_slot[j] = slot_of(features[j]);
  for (auto* ring_set : {&rings, &observer_rings})
    for (auto& ring : *ring_set)
      for (RingFace& rf : ring)
        for (int& w : rf.w) w = slot_of(w);

  auto row = [&](int i) {
    thread_local std::vector<double> d;
    solver.distances_at({features[i]}, query, d);
    auto& f = out.vectors[i];
    for (int k = 0; k < r; ++k) {
      const double g = d[sample_slot[k]];
      f[k] = g == kUnreachable ? 0.0 : 1.0 / (1.0 + g / out.scale);
    }
    std::sort(f.begin(), f.end());
    for (int j = 0; j < nx; ++j) raw[i][j] = d[feature_slot[j]];
    // Row i writes column i of the bearings: distinct cells per thread.
    for (int j = 0; j < nx; ++j)
      if (j != i) out.bearings[j][i] = bearing(rings[j], frames[j], d);
    for (int k = 0; k < m; ++k) {
      out.observer_distances[i][k] = d[sample_slot[k]];
      if (samples[k] != features[i])
        out.observer_bearings[i][k] = bearing(observer_rings[k], observer_frames[k], d);
    }
  };

  // Row i is computed by the same deterministic code whatever thread runs it.
  parallel_strided(static_cast<size_t>(nx), worker_threads(params.threads, static_cast<size_t>(nx)),
                   [&](size_t i) { row(static_cast<int>(i)); });

  out.geodesics.assign(nx, std::vector<double>(nx, 0.0));
  for (int i = 0; i < nx; ++i)
    for (int j = i + 1; j < nx; ++j) {
      const double a = raw[i][j], b = raw[j][i];
      const double g = (a == kUnreachable || b == kUnreachable) ? kUnreachable : 0.5 * (a + b);
      out.geodesics[i][j] = out.geodesics[j][i] = g;
    }
  return out;
}

FeaturesResult run_features(const Mesh& mesh, const std::vector<int>& input_features,
                            const SampleResult& input_samples, const FeaturesParams& params) {
  GeodesicParams gp;
  gp.method = params.geodesic;
  FeaturesResult out;
  const ComponentRestriction restriction = restrict_to_largest_component(mesh);
  out.components = restriction.summary;
  const int nv = static_cast<int>(mesh.n_vertices());
  auto kept = [&](int v) { return v >= 0 && v < nv && restriction.kept[v]; };
  std::vector<int> features;
  for (int i = 0; i < static_cast<int>(input_features.size()); ++i)
    if (kept(input_features[i]) || input_features[i] < 0 || input_features[i] >= nv) {  // bad ids: refused below
      out.feature_index.push_back(i);
      features.push_back(input_features[i]);
    }
  out.n_ignored_features = static_cast<int>(input_features.size() - features.size());
  SampleResult kept_samples;
  const bool restrict_samples = restriction.summary.restricts();
  if (restrict_samples) {
    kept_samples = input_samples;
    kept_samples.samples.clear();
    for (int v : input_samples.samples)
      if (kept(v) || v < 0 || v >= nv) kept_samples.samples.push_back(v);
    out.n_ignored_samples = static_cast<int>(input_samples.samples.size() - kept_samples.samples.size());
    if (kept_samples.samples.empty())
      throw Error(input_samples.source + ": no sample lies on the mesh's largest component");
  }
  const SampleResult& samples = restrict_samples ? kept_samples : input_samples;
  out.samples = samples.samples;
  // s = sqrt(area of the kept component); the same sum as descriptor_scale when all is kept.
  const double scale = restrict_samples ? std::sqrt(kept_area(mesh, restriction.kept)) : descriptor_scale(mesh);
  if (params.proxy_vertices > 0 && static_cast<int>(mesh.n_vertices()) > params.proxy_vertices) {
    // The proxy pfc-sample made and recorded, or one built here.
    out.proxy_from = samples.has_proxy ? "samples" : "built";
    const GeodesicProxy proxy = [&] {
      if (!samples.has_proxy) return make_geodesic_proxy(mesh, std::max(4, params.proxy_vertices));
      try {
        return proxy_from_parts(mesh, samples.proxy_vertices, samples.proxy_faces);
      } catch (const Error& e) {
        throw Error(samples.source + ": " + e.what());
      }
    }();
    auto represent = [&](std::vector<int> ids) {
      for (int& v : ids) v = proxy.represent[v];
      return ids;
    };
    DescriptorParams dp = params;
    dp.scale = scale;
    const GeodesicSolver solver(proxy.mesh, gp);
    out.descriptors = compute_descriptors(solver, proxy.mesh, represent(features), represent(samples.samples), dp);
    out.proxy_n_vertices = static_cast<int>(proxy.mesh.n_vertices());
    out.proxy_n_faces = static_cast<int>(proxy.mesh.n_faces());
  } else {
    DescriptorParams dp = params;
    if (restrict_samples && !(params.scale > 0)) dp.scale = scale;
    const GeodesicSolver solver(mesh, gp);
    out.descriptors = compute_descriptors(solver, mesh, features, samples.samples, dp);
  }
  return out;
}

}  // namespace pfc
