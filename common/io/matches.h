#pragma once
// The data the matching stages share, and their files:
//  - reading and writing `pfc.descriptors` (from pfc-features, one per mesh);
//  - reading and writing `pfc.matches` (Σ1 from pfc-assign, Σ2 from
//    pfc-kernel, Σ3 from pfc-complete: one format, a "stage" field).
//
// A pfc.matches file is self-describing: besides the pairs it embeds, for both
// meshes, the feature list, the scale s and the geodesic distances between the
// feature points, so pfc-kernel and pfc-complete read nothing else. Both
// meshes' fingerprints are in a "meshes" block {a: MeshInfo, b: MeshInfo}
// (the envelope's standard "mesh" block describes one mesh and is omitted).
// FORMATS.md-style description: see the comment above write_matches().
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/components.h"
#include "io/envelope.h"
#include "io/params.h"
#include "io/persistence.h"
#include "matching/features.h"

namespace pfc {

// A feature point is a minimum or a maximum of the curvature field.
enum class FeatureType { Min, Max };
std::string to_string(FeatureType type);    // "min" | "max"
FeatureType parse_feature_type(const std::string& name);  // throws pfc::Error

// One feature point x of X (or X̃).
struct Feature {
  int vertex = -1;                      // 0-based vertex id in the fingerprinted mesh
  FeatureType type = FeatureType::Min;  // minimum or maximum
  double value = 0;                     // field value at the vertex
  double persistence = 0;               // persistence (field units)
};

// What the matching needs of one mesh.
struct FeatureSide {
  MeshInfo mesh;                      // the mesh the vertex ids refer to
  std::vector<Feature> features;      // X: |X| feature points
  double scale = 1;                   // s, mesh units (f = 1/(1 + g/s))
  Eigen::MatrixXd geodesics;          // |X| x |X| geodesic distances, mesh units (inf: unreachable)
  Eigen::MatrixXd bearings;           // |X| x |X| radians (see matching/features.h; inf: undefined); 0 x 0 if absent
  // Observers (matching/features.h): |X| x m distances from each feature to each
  // observer (mesh units, inf: unreachable) and bearings at the observers
  // towards each feature (inf: undefined); 0 x 0 if absent.
  Eigen::MatrixXd observer_distances;
  Eigen::MatrixXd observer_bearings;
  std::string source;                 // the file it was read from (informative)
};

// A pfc.descriptors document: a side plus the sorted feature vectors.
struct Descriptors {
  FeatureSide side;
  std::vector<std::vector<double>> vectors;  // |X| vectors of R values f(x, y_j), non-decreasing
  std::optional<ComponentSummary> components;  // "mesh_components": what of the mesh was used (none: not recorded)
};

// Reads a pfc.descriptors file (path or "-"). The payload keys used:
// "features" [{vertex, type, value, persistence}], "scale", "vectors"
// (|X| x R), "geodesics" (|X| x |X|; null = unreachable) and the optional
// "geodesics_unit": "mesh" (default) or "scale" (divided by s; converted here
// to mesh units) and "mesh_components" (io/components.h). Throws pfc::Error on
// inconsistent shapes.
Descriptors read_descriptors(const std::string& path);

// Writes a pfc.descriptors file (atomically; "-" = stdout): the envelope with
// `mesh`, "features" = `features.entries` unchanged or, when
// result.n_ignored_features > 0, those result.feature_index keeps, "mesh_components" (result.components, with "n_features_ignored" and
// "n_samples_ignored"), "scale",
// "scale_definition": "sqrt_surface_area", "vectors", "geodesics",
// "bearings", "observer_distances" and "observer_bearings" (when there are
// observers; kUnreachable = null), "geodesics_unit": "mesh" and "samples"
// (`samples.samples`, or result.samples when result.n_ignored_samples > 0);
// adds to producer.params "scale": "sqrt_surface_area"
// and "proxy": {"n_vertices", "n_faces", "from"} | null.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FeaturesParams, geodesic, observers, proxy_vertices)
void write_descriptors(const std::string& path, const FeaturePoints& features,
                       const SampleResult& samples, const FeaturesResult& result,
                       const MeshInfo& mesh, Producer producer);

// A correspondence (x, x̃): indices into the two feature lists.
struct FeaturePair {
  int a = -1;  // 0-based index into X (mesh a, S)
  int b = -1;  // 0-based index into X̃ (mesh b, S̃)
};

// Where a pair of a pfc.matches file comes from.
// Dense: paired through the dense map by pfc-pair (dense/pair.h).
enum class PairOrigin { Assignment, Completion, Alternative, Dense };

// One correspondence of Σ1/Σ2/Σ3 with what the stages know about it.
struct MatchPair {
  FeaturePair pair;
  double cost = 0;   // Ψ of the pair: for Assignment pairs the Ψ of the sorted
                     // feature vectors; for Completion pairs the Ψ of the
                     // vectors w.r.t. Σ2
  PairOrigin origin = PairOrigin::Assignment;
  double score = -1;  // kernel: principal-eigenvector entry (>= 0), -1 if not computed
};

// The content of a pfc.matches file.
struct Matches {
  std::string stage;   // "sigma1" | "sigma2" | "sigma3"
  FeatureSide a;       // S
  FeatureSide b;       // S̃
  std::vector<MatchPair> pairs;     // the correspondences, in the set's order
  std::vector<MatchPair> rejected;  // sigma2: the Σ1 pairs the kernel dropped (else empty)
  std::vector<MatchPair> alternatives;  // sigma1: other low-Ψ pairs the kernel may choose instead (matching/assign.h)
  // sigma2: other kernels the kernel stage found (distinct, largest first),
  // among which pfc-complete may choose the best verified one (empty: none).
  std::vector<std::vector<MatchPair>> proposals;
  json history = json::object();    // params of the stages that made it: {"assign": {...}, "kernel": {...}, ...}
  // Why the result may not be trusted, or what of the meshes it ignored:
  // objects {"code", "mesh": "a"|"b", "severity": "note"|"untrusted",
  // "message", ...} made by pfc-assign (matching/assign.h) and carried
  // unchanged by every later stage (they read and write Matches). Written
  // only when not empty.
  json warnings = json::array();
  json summary = json::object();    // what the last stage found (counts, eigenvalue, ...), informative
};

// Writes a pfc.matches document (format "pfc.matches", version 1.0):
//   { envelope (no "mesh" block) ...,
//     "meshes": {"a": MeshInfo, "b": MeshInfo},
//     "stage": "sigma1",
//     "n_pairs": 23,
//     "pairs": [{"a": 0, "b": 3, "vertex_a": 123, "vertex_b": 456,
//                "type_a": "max", "type_b": "max", "cost": 0.0123,
//                "origin": "assignment" | "completion" | "alternative" | "dense", "score": 0.21 (sigma2/3 only)}],
//     "rejected": [...same shape..., sigma2 only],
//     "proposals": [[...pairs of the same shape...], ...] (sigma2, when the kernel made some),
//     "unmatched": {"a": [feature indices], "b": [...]},
//     "history": {"assign": params, "kernel": params, "complete": params},
//     "warnings": [{"code", "mesh", "severity", "message", ...}] (only when there are any),
//     "summary": {...what the producing stage found, informative...},
//     "sides": {"a": {"source": "A.desc.json", "scale": s,
//                     "features": [{"vertex", "type", "value", "persistence"}],
//                     "geodesics": |X| x |X| mesh units (null: unreachable)},
//               "b": {...}} }
json matches_to_json(const Matches& matches, const Producer& producer);
void write_matches(const std::string& path, const Matches& matches, const Producer& producer);

// Reads a pfc.matches file; refuses another format/major version, indices out
// of range, a feature used by two pairs, "warnings" that is not an array of
// objects with a string "message" and (if `stage` is not empty) a different stage.
// "history" and "summary" are read when they are objects (else left empty).
Matches read_matches(const std::string& path, const std::string& stage = "");

}  // namespace pfc
