#include "io/evaluation.h"

namespace pfc {

void to_json(json& j, const EvaluateParams& p) {
  j = json{{"threshold", p.threshold},
           {"geodesic", p.geodesic},
           {"diameter_sweeps", p.diameter_sweeps},
           {"truth", p.truth.empty() ? std::string("identity") : p.truth},
           {"sym", p.sym.empty() ? std::string("none") : p.sym}};
}

void write_evaluation(const std::string& path, const EvaluateResult& r, const Matches& m,
                      const MeshInfo& mesh, const Producer& producer) {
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
  write_document(path, doc);
}

json read_evaluation(const std::string& path) { return read_document(path, "pfc.evaluation", 1); }

}  // namespace pfc
