#pragma once
// The initial correspondences Σ1 of the paper (section 3.2), pfc-assign:
// the dissimilarity Ψ of every feature vector of S against every one of S̃,
// then the minimum-cost assignment (matching/hungarian.h), plus the
// alternatives the kernel may choose instead.
//
// The stage's entry point is run_assign; the pieces are below it.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/matches.h"
#include "matching/hungarian.h"

namespace pfc {

// Ψ of two feature vectors of equal length R: the normalized L1 distance
// sum_j |a_j - b_j| / R (the mean absolute difference; for entries in (0, 1]
// it lies in [0, 1)). Throws pfc::Error on different lengths or R = 0.
double dissimilarity(const std::vector<double>& a, const std::vector<double>& b);

// The |a| x |b| matrix of Ψ(a_i, b_j).
Eigen::MatrixXd dissimilarity_matrix(const std::vector<std::vector<double>>& a,
                                     const std::vector<std::vector<double>>& b);

// What Ψ of a pair compares.
enum class Dissimilarity {
  Vectors,  // "vectors": the paper's Ψ, mean |f_j - f~_j| over the R sorted entries
  Area      // "area": the geodesic area functions of both points up to a radius
};
// "vectors" | "area"; throws pfc::Error on another name.
Dissimilarity parse_dissimilarity(const std::string& name);
std::string to_string(Dissimilarity d);
std::vector<std::string> dissimilarity_names();

struct AssignParams {
  bool allow_mixed_types = false;  // let a minimum match a maximum (else such entries are forbidden)
  int alternatives = 10;           // also list each feature's this many lowest-Ψ partners (both ways)
  Dissimilarity dissimilarity = Dissimilarity::Area;
  double area_radius = 0.2;        // Area: r0 as a fraction of the larger of the two scales s
  int area_steps = 64;             // Area: radii r0 k / steps, k = 1..steps
};

// pfc-assign: Σ1 between the features of `a` and `b` (assign_features) and
// its alternatives (alternative_pairs), as a pfc.matches document of stage
// "sigma1" with both sides, history {"assign": to_json(params)}, a summary
// (n_features_a, n_features_b, n_pairs, total_cost = sum of Ψ) and the
// warnings of component_warnings (Matches::warnings, carried by pfc-kernel and
// pfc-complete into correspondences.json).
Matches run_assign(const Descriptors& a, const Descriptors& b, const AssignParams& params = {});

// The warnings of a match from its sides' component records (io/components.h;
// a side without one gives none), "a" first, then "b":
//  - {"code": "components_ignored", "severity": "note"}: the side's mesh has
//    islands or vertices without faces that were ignored (the largest component is matched);
//  - {"code": "large_component_ignored", "severity": "untrusted"}: an ignored
//    component has at least kLargeComponentRatio of the kept one's area (two
//    bodies, a body in pieces): the parts matched on a and b may not be the
//    same, so the result may not be trusted;
//  - {"code": "no_surface", "severity": "untrusted"}: the side's mesh has no face.
// Each with "mesh": "a"|"b", "message" (one sentence) and the numbers it rests
// on ("n_components", "n_stray_vertices", "area_share_kept",
// "largest_ignored_ratio", and "threshold" for large_component_ignored).
json component_warnings(const std::optional<ComponentSummary>& a, const std::optional<ComponentSummary>& b);

// The warnings of `warnings` (Matches::warnings) whose severity is "untrusted".
int count_untrusted(const json& warnings);

// The parameters as echoed in the output: allow_mixed_types, dissimilarity
// (its name), area_radius, area_steps, alternatives.
json to_json(const AssignParams& params);

// The types of a side's features, |X| entries.
std::vector<FeatureType> feature_types(const FeatureSide& side);

// `cost` with kForbidden wherever the type of the row's feature
// (`row_types`, one per row) differs from the column's (`col_types`).
Eigen::MatrixXd forbid_mixed_types(Eigen::MatrixXd cost, const std::vector<FeatureType>& row_types,
                                   const std::vector<FeatureType>& col_types);

// The geodesic area function of a feature point, from its sorted feature
// vector f (R entries, f = 1/(1 + g/s)): A(r) = s^2 |{samples y: g(x, y) <= r}| / R,
// the surface area within geodesic distance r when the R samples cover the
// surface evenly (farthest-point samples do), at r = r0 k / steps, k = 1..steps.
// Mesh units (area), so a partial surface's points keep the values of the
// whole one as far as the cut is farther than r.
std::vector<double> area_function(const std::vector<double>& f, double s, double r0, int steps);

// The |a| x |b| matrix of Ψ under `params` (Vectors: dissimilarity_matrix of
// the vectors; Area: mean |A(r_k) - A~(r_k)| / (pi r0^2)).
Eigen::MatrixXd psi_matrix(const Descriptors& a, const Descriptors& b, const AssignParams& params);

// Alternatives to the assignment for the kernel to choose from: for every
// feature of either side its `params.alternatives` lowest-Ψ partners of an
// allowed type (best_partners of matching/hungarian.h: fewer only when fewer
// are allowed), minus the pairs of `assigned`; by increasing Ψ, then a, b.
// Geodesic feature vectors cannot tell a left paw from a right one, so the
// assignment picks one of the two by chance; the kernel, given both, keeps
// the one consistent with the rest (distances and orientation).
std::vector<MatchPair> alternative_pairs(const Descriptors& a, const Descriptors& b,
                                         const std::vector<MatchPair>& assigned,
                                         const AssignParams& params = {});

// Σ1: the minimum-Ψ assignment between the features of `a` and `b`
// (|X| x R and |X̃| x R vectors). Pairs in increasing order of the index into X;
// each pair's cost is its Ψ. With types forbidden to mix, min(|X|, |X̃|) pairs
// are not guaranteed: a feature left only with partners of the other type is
// left out.
std::vector<MatchPair> assign_features(const Descriptors& a, const Descriptors& b,
                                       const AssignParams& params = {});

}  // namespace pfc
