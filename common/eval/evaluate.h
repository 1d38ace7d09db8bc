#pragma once
// The correspondence error C of the paper (section 4, equation (1)) and the
// counts of its Figure 1, as pure functions of distance fields on S (so they
// are testable without a mesh), plus the geodesic-diameter estimate and the
// vertex-map files of the ground truth.
//
// For the pairs (c_i on S, c̃_i on S̃), i = 1..n:
//   c'_i  = truth[c̃_i]   (the ground-truth partner on S of c̃_i; identity if no map)
//   c''_i = sym[c'_i]     (its left/right mirror on S; = c'_i if sym has -1 there)
//   C = min(sum_i g(c_i, c'_i), sum_i g(c_i, c''_i)) / (n * d_g)
// with g measured on S (mesh units) and d_g the geodesic diameter of S. Without
// a symmetric map, C = sum_i g(c_i, c'_i) / (n * d_g). A pair is "correct" if
// g(c_i, c'_i) < threshold * d_g, else "symmetric" if g(c_i, c''_i) <
// threshold * d_g, else "mismatch". Pairs whose c̃_i has no ground truth
// (truth = -1) are "no_truth": left out of n, C and the counts. An
// unreachable distance (another component) counts as d_g. With n = 0, C = 0.
#include <functional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "geometry/geodesic.h"
#include "io/matches.h"
#include "io/vertex_map.h"  // read_vertex_map (the ground-truth files)

namespace pfc {

// Geodesic distances on S from `source` (0-based vertex id): #V(S) values,
// mesh units, +inf where unreachable.
using DistanceField = std::function<std::vector<double>(int source)>;

// Geodesic distances on S from `source` to each of `targets` (0-based vertex
// ids): one value per target, mesh units, +inf where unreachable; throws
// pfc::Error on an id out of range. Must equal DistanceField(source)[target]
// for C to be the same (pfc::distances_to_targets is such a function).
using TargetDistances = std::function<std::vector<double>(int source, const std::vector<int>& targets)>;

// The estimate of d_g by repeated farthest-point sweeps.
struct DiameterEstimate {
  double diameter = 0;  // mesh units: the largest finite distance met (a lower bound of d_g)
  int end_a = -1;       // 0-based vertices realizing it
  int end_b = -1;
  int sweeps = 0;       // distance fields computed
};

struct DiameterParams {
  int start = 0;        // 0-based vertex of the first sweep
  int max_sweeps = 10;  // most distance fields computed
};

// Sweep from `start`, jump to the farthest (finite) vertex, sweep again, ...,
// until the eccentricity stops increasing or max_sweeps is reached; the result
// is the largest eccentricity found (exact on trees/paths, typically within a
// few percent of the true diameter on surfaces; never above it).
DiameterEstimate estimate_geodesic_diameter(const DistanceField& field,
                                            const DiameterParams& params = {});

enum class PairClass { Correct, Symmetric, Mismatch, NoTruth };
std::string to_string(PairClass cls);  // "correct" | "symmetric" | "mismatch" | "no_truth"

// One evaluated pair.
struct PairEvaluation {
  int vertex_a = -1;   // c_i, 0-based vertex of S
  int vertex_b = -1;   // c̃_i, 0-based vertex of S̃
  int truth = -1;      // c'_i, 0-based vertex of S (-1: none)
  int symmetric = -1;  // c''_i, 0-based vertex of S (-1: no symmetric map or no truth)
  double g_truth = 0;      // g(c_i, c'_i), mesh units (0 if no truth)
  double g_symmetric = 0;  // g(c_i, c''_i), mesh units (0 if none)
  PairClass cls = PairClass::NoTruth;
};

struct EvaluationParams {
  double threshold = 0.05;  // "close" = geodesic distance < threshold * d_g (paper: 0.05)
  int threads = 0;          // threads for the distance fields; 0 = all cores (same result)
};

struct Evaluation {
  double C = 0;                  // correspondence error, fraction of d_g
  double C_truth = 0;            // sum g(c, c') / (n d_g)
  double C_symmetric = 0;        // sum g(c, c'') / (n d_g) (= C_truth without a symmetric map)
  bool has_symmetric = false;    // a symmetric map was given
  int n_correspondences = 0;     // n: evaluated pairs (with ground truth)
  int n_correct = 0;
  int n_symmetric = 0;
  int n_mismatch = 0;
  int n_no_truth = 0;            // pairs left out for lack of ground truth
  double geodesic_diameter = 0;  // d_g, mesh units
  std::vector<PairEvaluation> pairs;  // one per input pair, same order
};

// Evaluates `pairs` ((c_i, c̃_i) 0-based vertex ids on S and S̃). `truth`:
// #V(S̃) entries (vertex of S or -1), empty = identity; `sym`: #V(S) entries
// (vertex of S or -1), empty = no symmetric map; `diameter` d_g > 0, mesh
// units; `field` gives distances on S. Throws pfc::Error on out-of-range ids.
Evaluation evaluate_correspondences(const std::vector<std::pair<int, int>>& pairs,
                                    const std::vector<int>& truth, const std::vector<int>& sym,
                                    double diameter, const DistanceField& field,
                                    const EvaluationParams& params = {});

// The same with the distances to the targets only (g(c_i, c'_i) and
// g(c_i, c''_i) from one query per pair).
Evaluation evaluate_correspondences(const std::vector<std::pair<int, int>>& pairs,
                                    const std::vector<int>& truth, const std::vector<int>& sym,
                                    double diameter, const TargetDistances& distances,
                                    const EvaluationParams& params = {});

// The same with d_g estimated at once: estimate_geodesic_diameter(field,
// diameter_params) runs on one of params.threads threads while the others
// measure the pairs (neither depends on the other; the result does not depend
// on the thread count). `estimate` receives the d_g estimate; throws
// pfc::Error when it is not > 0.
Evaluation evaluate_correspondences(const std::vector<std::pair<int, int>>& pairs,
                                    const std::vector<int>& truth, const std::vector<int>& sym,
                                    const DistanceField& field, const DiameterParams& diameter_params,
                                    const TargetDistances& distances, const EvaluationParams& params,
                                    DiameterEstimate& estimate);

// ---- pfc-evaluate ------------------------------------------------------------
struct EvaluateParams : EvaluationParams {
  GeodesicMethod geodesic = GeodesicMethod::FastMarching;  // distance method on S
  double diameter = 0;  // d_g, mesh units; 0 = estimate it by farthest-point sweeps
  int diameter_sweeps = DiameterParams{}.max_sweeps;  // most sweeps of that estimate
  std::string truth;    // the ground-truth file (echoed; empty = identity)
  std::string sym;      // the symmetric map file (echoed; empty = none)
};

struct EvaluateResult {
  Evaluation evaluation;
  double threshold = 0;         // the threshold used, fraction of d_g
  bool diameter_given = false;  // d_g was params.diameter, else:
  int diameter_start = 0;       // the first sweep's vertex (the lowest of the largest component by area)
  DiameterEstimate estimate;    // the sweeps' result
};

// pfc-evaluate: the pairs of `matches` as vertex pairs, evaluated on `mesh_a`
// (S, the matches' mesh a) against `truth` and `sym` (vertex maps, empty =
// identity / none), with d_g given or estimated.
EvaluateResult run_evaluate(const Matches& matches, const Mesh& mesh_a, const std::vector<int>& truth,
                            const std::vector<int>& sym, const EvaluateParams& params);

// The one-line summary: "n correspondences, C = ... (... correct, ...), d_g = ...".
std::string evaluation_summary(const Evaluation& evaluation);

}  // namespace pfc
