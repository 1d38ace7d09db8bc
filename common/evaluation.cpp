#include "evaluation.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "error.h"
#include "parallel.h"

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

Evaluation evaluate_correspondences(const std::vector<std::pair<int, int>>& pairs,
                                    const std::vector<int>& truth, const std::vector<int>& sym,
                                    double diameter, const DistanceField& field,
                                    const EvaluationParams& params) {
  if (!(diameter > 0) || !std::isfinite(diameter))
    throw Error("evaluation: the geodesic diameter must be finite and > 0");
  Evaluation ev;
  ev.geodesic_diameter = diameter;
  ev.has_symmetric = !sym.empty();
  const double close = params.threshold * diameter;
  // First the ground truth of every pair, then the distance fields (one per
  // evaluated pair, on params.threads threads: each field is the same
  // whichever thread computes it), then the classification in pair order.
  std::vector<PairEvaluation> pes(pairs.size());
  std::vector<size_t> todo;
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
    if (ev.has_symmetric) {
      if (pe.truth >= static_cast<int>(sym.size()))
        throw Error("evaluation: vertex " + std::to_string(pe.truth) + " outside the symmetric map");
      pe.symmetric = sym[pe.truth] >= 0 ? sym[pe.truth] : pe.truth;
    }
    todo.push_back(i);
  }
  std::vector<std::string> errors(todo.size());
  auto measure = [&](size_t k) {
    PairEvaluation& pe = pes[todo[k]];
    const std::vector<double> d = field(pe.vertex_a);
    const int nv = static_cast<int>(d.size());
    if (pe.vertex_a < 0 || pe.vertex_a >= nv || pe.truth >= nv) {
      errors[k] = "evaluation: vertex id out of range of mesh a (" + std::to_string(nv) + " vertices)";
      return;
    }
    if (ev.has_symmetric && pe.symmetric >= nv) {
      errors[k] = "evaluation: symmetric map entry out of range";
      return;
    }
    auto dist = [&](int v) { return std::isfinite(d[v]) ? d[v] : diameter; };
    pe.g_truth = dist(pe.truth);
    pe.g_symmetric = ev.has_symmetric ? dist(pe.symmetric) : pe.g_truth;
  };
  parallel_strided(todo.size(), worker_threads(params.threads, todo.size()), measure);
  for (const auto& e : errors)
    if (!e.empty()) throw Error(e);
  double sum_truth = 0, sum_sym = 0;
  for (PairEvaluation& pe : pes) {
    if (pe.truth < 0) {
      ++ev.n_no_truth;
      ev.pairs.push_back(pe);
      continue;
    }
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

std::vector<int> read_vertex_map(const std::string& path, int n_entries, int n_targets) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open '" + path + "'");
  std::vector<int> map;
  map.reserve(n_entries > 0 ? n_entries : 0);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    long long v = 0;
    std::string rest;
    if (!(ls >> v) || (ls >> rest))
      throw Error("'" + path + "' line " + std::to_string(line_no) +
                  ": expected one integer vertex index");
    if (v < -1 || v >= n_targets)
      throw Error("'" + path + "' line " + std::to_string(line_no) + ": vertex index " +
                  std::to_string(v) + " outside [-1, " + std::to_string(n_targets) + ")");
    map.push_back(static_cast<int>(v));
  }
  if (static_cast<int>(map.size()) != n_entries)
    throw Error("'" + path + "' has " + std::to_string(map.size()) + " entries, expected " +
                std::to_string(n_entries) + " (one per vertex)");
  return map;
}

}  // namespace pfc
