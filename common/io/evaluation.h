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
// producer.params: {"threshold", "geodesic", "diameter_sweeps",
//                   "truth": FILE | "identity", "sym": FILE | "none"}.
#include <string>

#include "eval/evaluate.h"
#include "io/envelope.h"
#include "io/matches.h"
#include "io/params.h"

namespace pfc {

void to_json(json& j, const EvaluateParams& params);

// Writes the evaluation of `matches` on mesh a (`mesh`), atomically ("-" = stdout).
void write_evaluation(const std::string& path, const EvaluateResult& result, const Matches& matches,
                      const MeshInfo& mesh, const Producer& producer);

// Reads a pfc.evaluation file (envelope and version checked).
json read_evaluation(const std::string& path);

}  // namespace pfc
