#pragma once
// The minimum-cost assignment (Hungarian algorithm, Kuhn–Munkres with
// potentials, O(n^2 m) for n <= m) and, built on it, the initial
// correspondences Σ1 of the paper (section 3.2): the dissimilarity Ψ of every
// feature vector of S against every one of S̃, then the assignment.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/matches.h"

namespace pfc {

// A cost that forbids an entry of an assignment problem.
constexpr double kForbidden = std::numeric_limits<double>::infinity();

// The result of an assignment problem on an n_rows x n_cols cost matrix.
struct Assignment {
  std::vector<int> row_to_col;  // n_rows entries: 0-based column of each row, -1 if unassigned
  std::vector<int> col_to_row;  // n_cols entries: 0-based row of each column, -1 if unassigned
  double cost = 0;              // sum of the costs of the assigned entries
};

// Minimum-cost assignment of the rectangular `cost` (n_rows x n_cols, finite
// entries or kForbidden): every row of the smaller side is assigned to a
// distinct row/column of the other. Forbidden entries are replaced internally by
// a cost larger than any sum of finite ones, so the result first minimizes the
// number of forbidden entries used, then the total finite cost; rows/columns
// that could only take a forbidden entry are reported unassigned (-1).
// Deterministic. Throws pfc::Error on NaN or -inf entries.
Assignment solve_assignment(const Eigen::MatrixXd& cost);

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
// allowed type, minus the pairs of `assigned`; by increasing Ψ, then a, b.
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
