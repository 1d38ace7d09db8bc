#include "io/evaluation.h"

#include <cstdio>

namespace pfc {

void to_json(json& j, const EvaluateParams& p) {
  j = json{{"threshold", p.threshold},
           {"geodesic", p.geodesic},
           {"diameter_sweeps", p.diameter_sweeps},
           {"truth", p.truth.empty() ? std::string("identity") : p.truth},
           {"sym", p.sym.empty() ? std::string("none") : p.sym}};
}

void to_json(json& j, const DenseEvaluationParams& p) {
  j = json{{"within_threshold", p.within_threshold}, {"cumulative_max", p.cumulative_max},
           {"cumulative_step", p.cumulative_step}, {"tear_threshold", p.tear_threshold},
           {"all_up_to", p.all_up_to}, {"samples", p.samples}};
}

std::string within_key(double threshold) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "within_%g", threshold);
  return buf;
}

json dense_evaluation_json(const DenseEvaluation& ev, const DenseEvaluationParams& params,
                           const std::string& map_orientation) {
  json d;
  d["C"] = ev.C;
  d["C_truth"] = ev.C_truth;
  if (ev.has_symmetric) d["C_symmetric"] = ev.C_symmetric;
  d["orientation"] = ev.orientation;
  d["map_orientation"] = map_orientation;
  d["mean_error_sqrt_area"] = ev.mean_error_sqrt_area;
  d["area_a"] = ev.area;
  d["n_evaluated"] = ev.n_evaluated;
  d["n_no_truth"] = ev.n_no_truth;
  if (ev.n_without_image > 0) d["n_without_image"] = ev.n_without_image;
  d[within_key(ev.within_threshold)] = ev.within;
  d["within_threshold"] = ev.within_threshold;
  d["coverage"] = ev.coverage;
  json cum = json::array();
  for (const auto& c : ev.cumulative) cum.push_back(json::array({c.first, c.second}));
  d["cumulative"] = cum;
  d["subset"] = json{{"method", ev.subset.method},
                     {"n_vertices", ev.subset.vertices.size()},
                     {"all_up_to", params.all_up_to},
                     {"samples", params.samples}};
  if (ev.has_tearing)
    d["tearing"] = json{{"share", ev.tearing}, {"n_torn", ev.n_torn}, {"n_edges", ev.n_edges},
                        {"threshold", ev.tear_threshold}};
  if (ev.has_isometry)
    d["truth_isometry"] = json{{"mean_distortion", ev.isometry.mean_distortion},
                               {"mean_relative", ev.isometry.mean_relative},
                               {"n_sources", ev.isometry.n_sources},
                               {"n_pairs", ev.isometry.n_pairs}};
  return d;
}

void write_evaluation(const std::string& path, const EvaluateResult& r, const Matches& m,
                      const MeshInfo& mesh, const Producer& producer, const json* dense) {
  const Evaluation& ev = r.evaluation;
  json doc = make_envelope("pfc.evaluation", 1, producer, &mesh);
  doc["meshes"] = json{{"a", to_json(m.a.mesh)}, {"b", to_json(m.b.mesh)}};
  doc["matches_stage"] = m.stage;
  doc["C"] = ev.C;
  doc["C_truth"] = ev.C_truth;
  if (ev.has_symmetric) doc["C_symmetric"] = ev.C_symmetric;
  doc["n_correspondences"] = ev.n_correspondences;
  doc["n_correct"] = ev.n_correct;
  doc["n_symmetric"] = ev.n_symmetric;
  doc["n_mismatch"] = ev.n_mismatch;
  doc["n_no_truth"] = ev.n_no_truth;
  doc["geodesic_diameter"] = ev.geodesic_diameter;
  doc["diameter_estimate"] =
      r.diameter_given ? json{{"method", "given"}}
                       : json{{"method", "farthest_point_sweeps"}, {"start", r.diameter_start},
                              {"sweeps", r.estimate.sweeps}, {"end_a", r.estimate.end_a},
                              {"end_b", r.estimate.end_b}};
  doc["threshold"] = r.threshold;
  if (!m.warnings.empty()) doc["warnings"] = m.warnings;  // the matches' own, unchanged
  json pairs = json::array();
  for (size_t i = 0; i < ev.pairs.size(); ++i) {
    const PairEvaluation& pe = ev.pairs[i];
    pairs.push_back(json{{"a", m.pairs[i].pair.a},
                         {"b", m.pairs[i].pair.b},
                         {"vertex_a", pe.vertex_a},
                         {"vertex_b", pe.vertex_b},
                         {"truth", pe.truth},
                         {"symmetric", pe.symmetric},
                         {"g_truth", pe.g_truth},
                         {"g_symmetric", pe.g_symmetric},
                         {"class", to_string(pe.cls)}});
  }
  doc["pairs"] = pairs;
  if (dense) doc["dense"] = *dense;
  write_document(path, doc);
}

json read_evaluation(const std::string& path) { return read_document(path, "pfc.evaluation", 1); }

}  // namespace pfc
