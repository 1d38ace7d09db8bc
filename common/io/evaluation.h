#pragma once
// pfc.evaluation files (from pfc-evaluate, read by pfc-render --evaluation):
//   { envelope (mesh = S) ..., "meshes": {"a": MeshInfo, "b": MeshInfo},
//     "matches_stage": "sigma3", "C", "C_truth", "C_symmetric" (with --sym),
//     "n_correspondences", "n_correct", "n_symmetric", "n_mismatch", "n_no_truth",
//     "geodesic_diameter": mesh units, "threshold",
//     "diameter_estimate": {"method": "given"} | {"method": "farthest_point_sweeps",
//                           "start", "sweeps", "end_a", "end_b"},
//     "warnings": [...] (the matches' warnings, io/matches.h, when there are any),
//     "pairs": [{"a", "b" (feature indices), "vertex_a", "vertex_b", "truth",
//                "symmetric", "g_truth", "g_symmetric", "class"}] }
//     "dense": {...} (with --map; see below) }
// producer.params: {"threshold", "geodesic", "diameter_sweeps",
//                   "truth": FILE | "identity", "sym": FILE | "none"
//                   (with --map also "map": FILE, "mesh_b": FILE | "none",
//                    "dense": DenseEvaluationParams)}.
//
// The "dense" block (eval/dense_evaluate.h), d_g the top-level geodesic_diameter:
//   {"C", "C_truth", "C_symmetric" (with --sym), "orientation": "direct" | "mirrored",
//    "mean_error_sqrt_area", "area_a": mesh units^2, "n_evaluated", "n_no_truth",
//    "within_0.05" (key named after within_threshold), "within_threshold",
//    "coverage", "cumulative": [[threshold (fraction of d_g), share], ...],
//    "subset": {"method": "all" | "farthest_point_samples", "n_vertices", "all_up_to", "samples"},
//    "tearing": {"share", "n_torn", "n_edges", "threshold"} (with --mesh-b),
//    "map_orientation": the map's own "orientation"}
#include <string>

#include "eval/dense_evaluate.h"
#include "eval/evaluate.h"
#include "io/envelope.h"
#include "io/matches.h"
#include "io/params.h"

namespace pfc {

void to_json(json& j, const EvaluateParams& params);
void to_json(json& j, const DenseEvaluationParams& params);

// The "dense" block of `evaluation` (`params`: the subset rule used, echoed;
// `map_orientation`: the map's own orientation).
json dense_evaluation_json(const DenseEvaluation& evaluation, const DenseEvaluationParams& params,
                           const std::string& map_orientation);
// The key of the "within" share: "within_" + the threshold ("within_0.05").
std::string within_key(double threshold);

// Writes the evaluation of `matches` on mesh a (`mesh`), atomically ("-" =
// stdout), with `dense` (dense_evaluation_json) as its "dense" block unless null.
void write_evaluation(const std::string& path, const EvaluateResult& result, const Matches& matches,
                      const MeshInfo& mesh, const Producer& producer, const json* dense = nullptr);

// Reads a pfc.evaluation file (envelope and version checked).
json read_evaluation(const std::string& path);

}  // namespace pfc
