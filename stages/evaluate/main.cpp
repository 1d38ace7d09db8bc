// pfc-evaluate: the correspondence error C (paper eq. (1)) of a pfc.matches
// file against a ground truth, with the counts correct / symmetric /
// mismatch of the paper's Figure 1. Geodesics on S (mesh a) only.
// Output: pfc.evaluation; one summary line on stderr.
#include <cstdio>

#include "eval/evaluate.h"
#include "geometry/geodesic.h"
#include "io/matches.h"
#include "io/mesh_io.h"
#include "core/stage.h"
#include "geometry/target_distances.h"

int main(int argc, char** argv) {
  pfc::Stage stage("evaluate",
                   "Correspondence error C = min(sum g(c, c'), sum g(c, c'')) / (n d_g) of the pairs\n"
                   "(c on S, c~ on S~): c' = ground-truth partner on S of c~, c'' = its mirror (--sym),\n"
                   "g geodesic on S, d_g = geodesic diameter of S (farthest-point sweeps). A pair is\n"
                   "correct if g(c, c') < threshold d_g, else symmetric if g(c, c'') < threshold d_g,\n"
                   "else a mismatch. Output: pfc.evaluation JSON; one summary line on stderr.",
                   argc, argv);
  std::string input = "-", output = "-", mesh_path, truth_path, sym_path, method = "fmm";
  pfc::EvaluationParams params;
  pfc::DiameterParams dparams;
  double diameter = 0;
  stage.add_input(input, "pfc.matches (sigma3 from pfc-complete; sigma1/sigma2 accepted too)");
  stage.add_output(output, "pfc.evaluation");
  stage.app().add_option("--mesh-a", mesh_path, "mesh S (mesh a of the matches; fingerprint checked)")
      ->required()->type_name("FILE");
  stage.app().add_option("--truth", truth_path,
                         "ground truth: text, one 0-based vertex of S per line, line i for vertex i\n"
                         "of S~, -1 = none ('#' lines skipped); default: identity (same vertex order)")
      ->type_name("FILE");
  stage.app().add_option("--sym", sym_path,
                         "symmetric map of S: text, line i = 0-based mirror partner of vertex i\n"
                         "(-1 = itself); default: none (no symmetric branch)")
      ->type_name("FILE");
  stage.app().add_option("--threshold", params.threshold,
                         "REAL > 0: 'close' = geodesic distance < threshold * d_g")
      ->capture_default_str()->check(CLI::PositiveNumber);
  stage.app().add_option("--threads", params.threads,
                         "INT >= 0: threads for the distance fields, 0 = all cores (same result)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  stage.app().add_option("--diameter", diameter,
                         "REAL > 0, mesh units: use this d_g instead of estimating it")
      ->check(CLI::PositiveNumber);
  stage.app().add_option("--diameter-sweeps", dparams.max_sweeps,
                         "INT >= 1: most farthest-point sweeps for the d_g estimate")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  stage.app().add_option("--geodesic", method, "geodesic method on S: fmm | dijkstra")
      ->capture_default_str()->check(CLI::IsMember({"fmm", "dijkstra"}));
  return stage.run([&] {
    pfc::GeodesicParams gparams;
    gparams.method = pfc::parse_geodesic_method(method);
    const pfc::Matches m = pfc::read_matches(input);
    const pfc::Mesh mesh = pfc::read_mesh(mesh_path);
    const pfc::MeshInfo info = pfc::mesh_info(mesh);
    pfc::check_mesh(pfc::json{{"mesh", pfc::to_json(m.a.mesh)}}, info, input);
    const std::vector<int> truth =
        truth_path.empty() ? std::vector<int>()
                           : pfc::read_vertex_map(truth_path, m.b.mesh.n_vertices, info.n_vertices);
    const std::vector<int> sym =
        sym_path.empty() ? std::vector<int>()
                         : pfc::read_vertex_map(sym_path, info.n_vertices, info.n_vertices);

    const pfc::GeodesicSolver solver(mesh, gparams);
    const pfc::DistanceField field = [&](int s) { return solver.distances({s}); };
    const pfc::TargetDistances to_targets = [&](int s, const std::vector<int>& targets) {
      return pfc::distances_to_targets(solver, mesh, s, targets);
    };
    std::vector<std::pair<int, int>> vpairs;
    for (const pfc::MatchPair& p : m.pairs)
      vpairs.emplace_back(m.a.features[p.pair.a].vertex, m.b.features[p.pair.b].vertex);
    pfc::json dj;
    pfc::Evaluation ev;
    if (diameter > 0) {
      dj = pfc::json{{"method", "given"}};
      ev = pfc::evaluate_correspondences(vpairs, truth, sym, diameter, to_targets, params);
    } else {
      for (auto vh : mesh.vertices())
        if (!mesh.is_isolated(vh)) {
          dparams.start = vh.idx();
          break;
        }
      pfc::DiameterEstimate est;
      ev = pfc::evaluate_correspondences(vpairs, truth, sym, field, dparams, to_targets, params, est);
      dj = pfc::json{{"method", "farthest_point_sweeps"}, {"start", dparams.start},
                     {"sweeps", est.sweeps}, {"end_a", est.end_a}, {"end_b", est.end_b}};
    }

    const pfc::json pj{{"threshold", params.threshold},
                       {"geodesic", pfc::to_string(gparams.method)},
                       {"diameter_sweeps", dparams.max_sweeps},
                       {"truth", truth_path.empty() ? std::string("identity") : truth_path},
                       {"sym", sym_path.empty() ? std::string("none") : sym_path}};
    pfc::json doc = pfc::make_envelope("pfc.evaluation", 1, stage.producer(pj), &info);
    doc["meshes"] = pfc::json{{"a", pfc::to_json(m.a.mesh)}, {"b", pfc::to_json(m.b.mesh)}};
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
    doc["diameter_estimate"] = dj;
    doc["threshold"] = params.threshold;
    pfc::json pairs = pfc::json::array();
    for (size_t i = 0; i < ev.pairs.size(); ++i) {
      const pfc::PairEvaluation& pe = ev.pairs[i];
      pairs.push_back(pfc::json{{"a", m.pairs[i].pair.a},
                                {"b", m.pairs[i].pair.b},
                                {"vertex_a", pe.vertex_a},
                                {"vertex_b", pe.vertex_b},
                                {"truth", pe.truth},
                                {"symmetric", pe.symmetric},
                                {"g_truth", pe.g_truth},
                                {"g_symmetric", pe.g_symmetric},
                                {"class", pfc::to_string(pe.cls)}});
    }
    doc["pairs"] = pairs;
    pfc::write_document(output, doc);
    char line[256];
    std::snprintf(line, sizeof(line),
                  "%d correspondences, C = %.4g (%d correct, %d symmetric, %d mismatch), d_g = %.4g",
                  ev.n_correspondences, ev.C, ev.n_correct, ev.n_symmetric, ev.n_mismatch,
                  ev.geodesic_diameter);
    std::string msg = line;
    if (ev.n_no_truth > 0) msg += ", " + std::to_string(ev.n_no_truth) + " without ground truth";
    stage.log(msg);
  });
}
