#pragma once
// Per-vertex Gaussian curvature.
//
// QuadricFit (the paper's choice, after Cazals & Pouget): for each vertex, the
// points of the surface within a Euclidean ball of radius r around it,
// reached through the mesh (so a paw touching the body does not leak in); a
// local frame whose z axis is the normal of their least-squares plane; a
// least-squares fit of a polynomial height z(x, y) (degree 4 by default: the
// quadric part is what the curvature reads, the higher terms absorb the bias a
// pure quadric has on a ball of finite size); and the curvature of that
// surface at the vertex, K = (z_xx z_yy - z_xy²) / (1 + z_x² + z_y²)². The radius
// is a fraction of sqrt(surface area), so the neighbourhood covers the same
// piece of surface wherever and however finely the mesh is sampled.
//
// AngleDefect: (2π - Σ angles) / (area / 3), for comparison.
#include <string>
#include <vector>

#include "core/mesh.h"

namespace pfc {

enum class CurvatureMethod { QuadricFit, AngleDefect };

// "quadric" or "angle-defect"; throws pfc::Error otherwise.
CurvatureMethod parse_curvature_method(const std::string& name);
std::string to_string(CurvatureMethod method);

struct CurvatureParams {
  CurvatureMethod method = CurvatureMethod::QuadricFit;  // estimator
  double radius = 0.02;   // neighbourhood radius, fraction of sqrt(total surface area) (scale-free)
  int min_points = 24;    // fewer points in the ball: grow by rings of neighbours until reached
  int degree = 2;         // degree of the fitted polynomial (2..4); curvature from its order-2 part
  bool isotropic_quartic = true;  // add the term (x² + y²)² (removes a ball's bias on spheres)
  // A mesh so dense that a ball would hold more than this many vertices is
  // fitted through cluster centroids (connected vertices sharing a grid cell,
  // about half this many per ball), keeping the pass linear; 0 = never.
  int max_ball_points = 240;
  // Each point of a fit weighs the surface area it stands for (a third of its
  // faces' areas; a centroid: the sum over its members) times a taper
  // (1 - d²/R²)² over the ball, R = sqrt(2) r (as wide, in mean squared
  // distance, as the uniform ball of radius r), so the fit approximates the
  // same integral over the surface however the ball is sampled. false: every
  // vertex weighs 1 inside the ball of radius r (the paper's fit).
  bool area_weights = true;
  int threads = 0;  // worker threads; 0 = all cores (the result does not depend on it)
};

struct CurvatureResult {
  std::vector<double> gauss;  // #V Gaussian curvature, 1 / mesh units²
  std::vector<double> mean;   // #V mean curvature, 1 / mesh units (QuadricFit; 0 for AngleDefect)
  double radius_mesh_units = 0;  // the neighbourhood radius actually used
  double area = 0;               // total surface area, mesh units²
  bool clustered = false;        // fitted through cluster centroids (see max_ball_points)
};

// Isolated vertices get K = 0. Never NaN.
CurvatureResult compute_curvature(const Mesh& mesh, const CurvatureParams& params = {});

// Total surface area (mesh units²).
double surface_area(const Mesh& mesh);

// pfc-curvature's entry point: compute_curvature (the scheme of core/stage.h).
CurvatureResult run_curvature(const Mesh& mesh, const CurvatureParams& params);

}  // namespace pfc
