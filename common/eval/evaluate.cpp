#include "eval/evaluate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/parallel.h"
#include "geometry/components.h"
#include "geometry/target_distances.h"

namespace pfc {

DiameterEstimate estimate_geodesic_diameter(const DistanceField& field,
                                            const DiameterParams& params) {
  DiameterEstimate est;
  int from = params.start;
  for (int s = 0; s < params.max_sweeps; ++s) {
    const std::vector<double> d = field(from);
    ++est.sweeps;
    if (from < 0 || from >= static_cast<int>(d.size()))
      throw Error("geodesic diameter: start vertex out of range");
    int far = from;
    for (int v = 0; v < static_cast<int>(d.size()); ++v)
      if (std::isfinite(d[v]) && d[v] > d[far]) far = v;
    if (d[far] <= est.diameter) break;  // no longer increasing
    est.diameter = d[far];
    est.end_a = from;
    est.end_b = far;
    from = far;
  }
  return est;
}

std::string to_string(PairClass cls) {
  switch (cls) {
    case PairClass::Correct: return "correct";
    case PairClass::Symmetric: return "symmetric";
    case PairClass::Mismatch: return "mismatch";
    case PairClass::NoTruth: break;
  }
  return "no_truth";
}

namespace {

// The pairs with their ground truth (vertex ids; g not measured yet) and the
// indices of those with ground truth, in pair order.
std::vector<PairEvaluation> prepare_pairs(const std::vector<std::pair<int, int>>& pairs,
                                          const std::vector<int>& truth, const std::vector<int>& sym,
                                          std::vector<size_t>& todo) {
  const bool has_symmetric = !sym.empty();
  std::vector<PairEvaluation> pes(pairs.size());
  todo.clear();
  for (size_t i = 0; i < pairs.size(); ++i) {
    PairEvaluation& pe = pes[i];
    pe.vertex_a = pairs[i].first;
    pe.vertex_b = pairs[i].second;
    const int vb = pe.vertex_b;
    if (!truth.empty()) {
      if (vb < 0 || vb >= static_cast<int>(truth.size()))
        throw Error("evaluation: vertex " + std::to_string(vb) + " of mesh b outside the truth map");
      pe.truth = truth[vb];
    } else {
      pe.truth = vb;
    }
    if (pe.truth < 0) continue;  // no ground truth: left out
    if (has_symmetric) {
      if (pe.truth >= static_cast<int>(sym.size()))
        throw Error("evaluation: vertex " + std::to_string(pe.truth) + " outside the symmetric map");
      pe.symmetric = sym[pe.truth] >= 0 ? sym[pe.truth] : pe.truth;
    }
    todo.push_back(i);
  }
  return pes;
}

// g(c, c') and g(c, c'') of one pair with ground truth (+inf where unreachable).
void measure_pair(PairEvaluation& pe, bool has_symmetric, const TargetDistances& distances) {
  const std::vector<int> targets =
      has_symmetric ? std::vector<int>{pe.truth, pe.symmetric} : std::vector<int>{pe.truth};
  const std::vector<double> g = distances(pe.vertex_a, targets);
  if (g.size() != targets.size()) throw Error("evaluation: the distance query returned the wrong count");
  pe.g_truth = g[0];
  pe.g_symmetric = has_symmetric ? g[1] : g[0];
}

// The classes, counts and C of measured pairs; an unreachable g counts as d_g.
Evaluation classify(std::vector<PairEvaluation> pes, bool has_symmetric, double diameter,
                    const EvaluationParams& params) {
  if (!(diameter > 0) || !std::isfinite(diameter))
    throw Error("evaluation: the geodesic diameter must be finite and > 0");
  Evaluation ev;
  ev.geodesic_diameter = diameter;
  ev.has_symmetric = has_symmetric;
  const double close = params.threshold * diameter;
  double sum_truth = 0, sum_sym = 0;
  for (PairEvaluation& pe : pes) {
    if (pe.truth < 0) {
      ++ev.n_no_truth;
      ev.pairs.push_back(pe);
      continue;
    }
    if (!std::isfinite(pe.g_truth)) pe.g_truth = diameter;
    if (!std::isfinite(pe.g_symmetric)) pe.g_symmetric = diameter;
    if (pe.g_truth < close) {
      pe.cls = PairClass::Correct;
      ++ev.n_correct;
    } else if (ev.has_symmetric && pe.g_symmetric < close) {
      pe.cls = PairClass::Symmetric;
      ++ev.n_symmetric;
    } else {
      pe.cls = PairClass::Mismatch;
      ++ev.n_mismatch;
    }
    if (!ev.has_symmetric) pe.g_symmetric = 0;
    sum_truth += pe.g_truth;
    sum_sym += ev.has_symmetric ? pe.g_symmetric : pe.g_truth;
    ++ev.n_correspondences;
    ev.pairs.push_back(pe);
  }
  if (ev.n_correspondences > 0) {
    const double denom = ev.n_correspondences * diameter;
    ev.C_truth = sum_truth / denom;
    ev.C_symmetric = sum_sym / denom;
    ev.C = std::min(ev.C_truth, ev.C_symmetric);
  }
  return ev;
}

}  // namespace

Evaluation evaluate_correspondences(const std::vector<std::pair<int, int>>& pairs,
                                    const std::vector<int>& truth, const std::vector<int>& sym,
                                    double diameter, const TargetDistances& distances,
                                    const EvaluationParams& params) {
  if (!(diameter > 0) || !std::isfinite(diameter))
    throw Error("evaluation: the geodesic diameter must be finite and > 0");
  std::vector<size_t> todo;
  std::vector<PairEvaluation> pes = prepare_pairs(pairs, truth, sym, todo);
  const bool has_symmetric = !sym.empty();
  parallel_strided(todo.size(), worker_threads(params.threads, todo.size()),
                   [&](size_t k) { measure_pair(pes[todo[k]], has_symmetric, distances); });
  return classify(std::move(pes), has_symmetric, diameter, params);
}

Evaluation evaluate_correspondences(const std::vector<std::pair<int, int>>& pairs,
                                    const std::vector<int>& truth, const std::vector<int>& sym,
                                    double diameter, const DistanceField& field,
                                    const EvaluationParams& params) {
  const TargetDistances distances = [&](int source, const std::vector<int>& targets) {
    const std::vector<double> d = field(source);
    const int nv = static_cast<int>(d.size());
    if (source < 0 || source >= nv)
      throw Error("evaluation: vertex id out of range of mesh a (" + std::to_string(nv) + " vertices)");
    std::vector<double> out;
    for (int t : targets) {
      if (t < 0 || t >= nv)
        throw Error("evaluation: vertex id out of range of mesh a (" + std::to_string(nv) + " vertices)");
      out.push_back(d[t]);
    }
    return out;
  };
  return evaluate_correspondences(pairs, truth, sym, diameter, distances, params);
}

Evaluation evaluate_correspondences(const std::vector<std::pair<int, int>>& pairs,
                                    const std::vector<int>& truth, const std::vector<int>& sym,
                                    const DistanceField& field, const DiameterParams& diameter_params,
                                    const TargetDistances& distances, const EvaluationParams& params,
                                    DiameterEstimate& estimate) {
  std::vector<size_t> todo;
  std::vector<PairEvaluation> pes = prepare_pairs(pairs, truth, sym, todo);
  const bool has_symmetric = !sym.empty();
  // Task 0, the sweeps (the longest), first; then the pairs.
  parallel_strided(todo.size() + 1, worker_threads(params.threads, todo.size() + 1), [&](size_t k) {
    if (k == 0) {
      estimate = estimate_geodesic_diameter(field, diameter_params);
    } else {
      measure_pair(pes[todo[k - 1]], has_symmetric, distances);
    }
  });
  if (!(estimate.diameter > 0)) throw Error("cannot estimate the geodesic diameter; give --diameter");
  return classify(std::move(pes), has_symmetric, estimate.diameter, params);
}

EvaluateResult run_evaluate(const Matches& matches, const Mesh& mesh_a, const std::vector<int>& truth,
                            const std::vector<int>& sym, const EvaluateParams& params) {
  GeodesicParams gparams;
  gparams.method = params.geodesic;
  const GeodesicSolver solver(mesh_a, gparams);
  const DistanceField field = [&](int s) { return solver.distances({s}); };
  const TargetDistances to_targets = [&](int s, const std::vector<int>& targets) {
    return distances_to_targets(solver, mesh_a, s, targets);
  };
  std::vector<std::pair<int, int>> vpairs;
  for (const MatchPair& p : matches.pairs)
    vpairs.emplace_back(matches.a.features[p.pair.a].vertex, matches.b.features[p.pair.b].vertex);
  EvaluateResult out;
  out.threshold = params.threshold;
  if (params.diameter > 0) {
    out.diameter_given = true;
    out.evaluation = evaluate_correspondences(vpairs, truth, sym, params.diameter, to_targets, params);
  } else {
    DiameterParams dparams;
    dparams.max_sweeps = params.diameter_sweeps;
    // On the largest component by area (the one the stages matched): its
    // lowest vertex (on a one-component mesh, the first vertex with a face).
    const MeshComponents components = mesh_components(mesh_a);
    if (components.n_components() > 0) dparams.start = components.lowest_vertex[0];
    out.diameter_start = dparams.start;
    out.evaluation =
        evaluate_correspondences(vpairs, truth, sym, field, dparams, to_targets, params, out.estimate);
  }
  return out;
}

std::string evaluation_summary(const Evaluation& ev) {
  char line[256];
  std::snprintf(line, sizeof(line),
                "%d correspondences, C = %.4g (%d correct, %d symmetric, %d mismatch), d_g = %.4g",
                ev.n_correspondences, ev.C, ev.n_correct, ev.n_symmetric, ev.n_mismatch,
                ev.geodesic_diameter);
  std::string msg = line;
  if (ev.n_no_truth > 0) msg += ", " + std::to_string(ev.n_no_truth) + " without ground truth";
  return msg;
}

}  // namespace pfc
