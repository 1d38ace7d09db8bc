#pragma once
// The error of a dense map (every vertex of S sent to a vertex of S~) against
// a ground truth, in the measures papers quote, plus its coverage and how
// often it tears.
//
// For each evaluated vertex a of S with ground truth (image(a) = the vertex of
// S~ it is sent to, t = truth[image(a)] >= 0, the vertex of S it should be):
//   g(a)  = geodesic on S between a and t            (the direct branch)
//   g'(a) = geodesic on S between a and sym[t]       (the mirrored branch; sym[t] = t where -1)
//   C_truth = mean g / d_g, C_symmetric = mean g' / d_g (= C_truth without a symmetric map),
//   C = min(C_truth, C_symmetric); orientation = "direct" if C_truth <= C_symmetric, else "mirrored".
// The chosen branch's errors e(a) (g or g') give mean_error_sqrt_area = mean e
// / sqrt(area of S), within = share with e < within_threshold d_g and the
// cumulative curve (share with e <= x d_g for x = 0, step, ..., cumulative_max).
// An unreachable distance (another component) counts as d_g, as in the sparse C.
// coverage = share of S~'s vertices that are the image of some vertex of S
// (all of S's vertices, evaluated or not). tearing = share of S's edges whose
// endpoints' images lie >= tear_threshold d_g apart, geodesically on S~.
// A map of meshes with several components (pfc-dense's fallback) leaves the
// vertices outside the largest component without an image (vertex -1): the
// vertices of S without one are not evaluated (n_without_image counts those of
// the subset), coverage counts only S~'s vertices that have an image themselves
// (the kept part), and tearing only the edges of S whose two ends have one.
//
// How isometric the ground truth itself is (with S~ and a truth): an
// intrinsic map can only place a point where distances put it, so where the
// truth stretches the surface the best map is off by about the stretch.
// From a few farthest-point samples s of S~ with truth, every vertex v of S~
// with truth: the change |d_S(truth s, truth v) - r d_S~(s, v)| of the
// geodesic distance (r = sqrt(area S / area S~): a uniform scale is not a
// distortion). `mean_distortion` is its mean / d_g (the unit of C),
// `mean_relative` its mean relative to d_S over the pairs farther apart
// than a tenth of d_g.
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.h"
#include "eval/evaluate.h"
#include "geometry/geodesic.h"
#include "io/map.h"

namespace pfc {

struct DenseEvaluationParams {
  double within_threshold = 0.05;  // "within": error < this fraction of d_g
  double cumulative_max = 0.25;    // the cumulative curve's last threshold, fraction of d_g
  double cumulative_step = 0.01;   // its step, fraction of d_g (26 points by default)
  double tear_threshold = 0.05;    // an edge tears when its images are >= this fraction of d_g apart on S~
  int all_up_to = 10000;           // evaluate every vertex of S when #V(S) <= this (0: never), else
  int samples = 2000;              // this many geodesic farthest-point samples of S (geometry/sample.h;
                                   // 0 = every vertex, whatever #V(S))
  int threads = 0;                 // threads for the geodesics; 0 = all cores (same result)
  int isometry_sources = 16;       // farthest-point samples of S~ for the truth's isometry (0: not measured)
};

// The truth's isometry (above).
struct TruthIsometry {
  int n_sources = 0;          // samples of S~ used (with truth)
  long n_pairs = 0;           // (source, vertex) pairs measured
  double mean_distortion = 0;  // mean |d_S - r d_S~| / d_g
  double mean_relative = 0;    // mean |d_S - r d_S~| / d_S over pairs with d_S > d_g / 10
};

// The truth's isometry from `sources_b` (vertices of S~; those without truth
// skipped): solver_a on S, solver_b on S~, truth #V(S~) vertices of S or -1,
// scale r, diameter d_g of S. Unreachable distances are skipped.
TruthIsometry truth_isometry(const GeodesicSolver& solver_a, const GeodesicSolver& solver_b,
                             const std::vector<int>& truth, const std::vector<int>& sources_b, double scale,
                             double diameter, int threads);

// Which vertices of S were evaluated.
struct DenseSubset {
  std::string method = "all";  // "all" | "farthest_point_samples"
  std::vector<int> vertices;   // 0-based vertex ids of S, increasing
};

struct DenseEvaluation {
  double C = 0;                     // min(C_truth, C_symmetric), fraction of d_g
  double C_truth = 0;               // mean g / d_g
  double C_symmetric = 0;           // mean g' / d_g (= C_truth without a symmetric map)
  bool has_symmetric = false;       // a symmetric map was given
  std::string orientation = "direct";  // the branch chosen: "direct" | "mirrored"
  double mean_error_sqrt_area = 0;  // mean error of the chosen branch / sqrt(area of S)
  double area = 0;                  // area of S, mesh units^2
  double geodesic_diameter = 0;     // d_g of S, mesh units
  int n_evaluated = 0;              // vertices of the subset with ground truth
  int n_no_truth = 0;               // vertices of the subset whose image has no ground truth
  int n_without_image = 0;          // vertices of the subset without an image (vertex -1), not evaluated
  double within = 0;                // share of evaluated vertices with error < within_threshold d_g
  double within_threshold = 0.05;   // fraction of d_g
  double coverage = 0;              // share of S~'s vertices (those with an image) that are some vertex of S's image
  std::vector<std::pair<double, double>> cumulative;  // (threshold, fraction of d_g; share with error <= it)
  DenseSubset subset;
  bool has_tearing = false;         // S~ was given: tearing measured
  double tearing = 0;               // share of S's edges that tear
  double tear_threshold = 0.05;     // fraction of d_g
  int n_edges = 0;                  // edges of S (with tearing: those whose two ends have an image)
  int n_torn = 0;                   // of them torn
  bool has_isometry = false;        // S~ and a truth were given: the truth's isometry measured
  TruthIsometry isometry;
};

// The subset of S evaluated: every vertex when #V(S) <= all_up_to or samples
// <= 0 or #V(S) <= samples, else `samples` farthest-point samples (deterministic)
// of the components whose vertices are `keep` (#V flags, empty = all).
DenseSubset dense_subset(const GeodesicSolver& solver, const Mesh& mesh, int all_up_to, int samples,
                         const std::vector<char>& keep = {});

// The error part of the evaluation, as a pure function: `image` #V(S)
// vertices of S~ (0-based; -1 = no image, skipped), `truth` #V(S~) vertices of S or -1 (empty =
// identity), `sym` #V(S) vertices of S or -1 (empty = none), `vertices` the
// subset of S evaluated, `diameter` d_g > 0, `area` of S > 0, `distances` on S.
// Fills everything but coverage and tearing. Throws pfc::Error on ids out of range.
DenseEvaluation evaluate_dense_errors(const std::vector<int>& image, const std::vector<int>& truth,
                                      const std::vector<int>& sym, const DenseSubset& subset,
                                      double diameter, double area, const TargetDistances& distances,
                                      const DenseEvaluationParams& params = {});

// Share of the n_vertices_b vertices of S~ that are in `image` (-1 entries
// skipped; other ids out of range: pfc::Error). With `kept_b` (#V(S~) flags,
// empty = all) only the kept vertices count, in the numerator and the denominator.
double dense_coverage(const std::vector<int>& image, int n_vertices_b, const std::vector<char>& kept_b = {});

// Edges of `mesh_a` (S) whose endpoints' images (`image`, #V(S) vertices of
// `mesh_b`) are at least `threshold` (mesh units of S~) apart geodesically on
// mesh_b (`solver_b`): the count and the number of edges (those whose two
// ends have an image, i.e. not -1).
std::pair<int, int> count_torn_edges(const Mesh& mesh_a, const std::vector<int>& image, const Mesh& mesh_b,
                                     const GeodesicSolver& solver_b, double threshold, int threads);

// pfc-evaluate --map: `map` evaluated on `mesh_a` (its mesh a; fingerprint
// checked, and mesh_b's when given) with d_g `diameter`; tearing only with
// `mesh_b`. `map_path` names the file in errors.
DenseEvaluation run_dense_evaluate(const DenseMap& map, const std::string& map_path, const Mesh& mesh_a,
                                   const Mesh* mesh_b, const std::vector<int>& truth,
                                   const std::vector<int>& sym, double diameter, GeodesicMethod geodesic,
                                   const DenseEvaluationParams& params);

// "dense: n vertices, C = ... (direct), within 0.05: ..., coverage ...".
std::string dense_evaluation_summary(const DenseEvaluation& evaluation);

}  // namespace pfc
