// pfc-evaluate: the correspondence error C (paper eq. (1)) of a pfc.matches
// file against a ground truth, with the counts correct / symmetric /
// mismatch of the paper's Figure 1. Geodesics on S (mesh a) only.
// With --map (a pfc.map from pfc-dense) also the dense map's error on every
// vertex of S (or a fixed subset), its coverage and, with --mesh-b, tearing.
// Output: pfc.evaluation; one summary line (two with --map) on stderr.
#include "core/stage.h"
#include "eval/dense_evaluate.h"
#include "eval/evaluate.h"
#include "io/evaluation.h"
#include "io/map.h"
#include "io/matches.h"
#include "io/mesh_io.h"
#include "io/vertex_map.h"

int main(int argc, char** argv) {
  pfc::Stage stage("evaluate",
                   "Correspondence error C = min(sum g(c, c'), sum g(c, c'')) / (n d_g) of the pairs\n"
                   "(c on S, c~ on S~): c' = ground-truth partner on S of c~, c'' = its mirror (--sym),\n"
                   "g geodesic on S, d_g = geodesic diameter of S (farthest-point sweeps). A pair is\n"
                   "correct if g(c, c') < threshold d_g, else symmetric if g(c, c'') < threshold d_g,\n"
                   "else a mismatch. With --map, the dense map too: for each vertex a of S, g = geodesic\n"
                   "on S from a to the truth of its image (and through --sym), dense C = min(mean g,\n"
                   "mean g') / d_g, within 0.05 d_g, the cumulative curve, coverage of S~ and (with\n"
                   "--mesh-b) tearing. Output: pfc.evaluation JSON; summary lines on stderr.",
                   argc, argv);
  std::string input = "-", output = "-", mesh_path, method = "fmm", map_path, mesh_b_path;
  pfc::EvaluateParams params;
  pfc::DenseEvaluationParams dense;
  stage.add_input(input, "pfc.matches (sigma3 from pfc-complete; sigma1/sigma2 accepted too)");
  stage.add_output(output, "pfc.evaluation");
  stage.app().add_option("--mesh-a", mesh_path, "mesh S (mesh a of the matches; fingerprint checked)")
      ->required()->type_name("FILE");
  stage.app().add_option("--truth", params.truth,
                         "ground truth: text, one 0-based vertex of S per line, line i for vertex i\n"
                         "of S~, -1 = none ('#' lines skipped); default: identity (same vertex order)")
      ->type_name("FILE");
  stage.app().add_option("--sym", params.sym,
                         "symmetric map of S: text, line i = 0-based mirror partner of vertex i\n"
                         "(-1 = itself); default: none (no symmetric branch)")
      ->type_name("FILE");
  stage.app().add_option("--threshold", params.threshold,
                         "REAL > 0: 'close' = geodesic distance < threshold * d_g")
      ->capture_default_str()->check(CLI::PositiveNumber);
  stage.app().add_option("--threads", params.threads,
                         "INT >= 0: threads for the distance fields, 0 = all cores (same result)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  stage.app().add_option("--diameter", params.diameter,
                         "REAL > 0, mesh units: use this d_g instead of estimating it")
      ->check(CLI::PositiveNumber);
  stage.app().add_option("--diameter-sweeps", params.diameter_sweeps,
                         "INT >= 1: most farthest-point sweeps for the d_g estimate")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  stage.app().add_option("--geodesic", method, "geodesic method on S: fmm | dijkstra")
      ->capture_default_str()->check(CLI::IsMember({"fmm", "dijkstra"}));
  CLI::Option* map_opt = stage.app().add_option("--map", map_path,
                         "pfc.map (pfc-dense): also evaluate the dense map (the \"dense\" block)")
      ->type_name("FILE");
  stage.app().add_option("--mesh-b", mesh_b_path,
                         "mesh S~ (mesh b of the map; fingerprint checked): with --map, measure\n"
                         "tearing (share of S's edges whose images are >= --tear-threshold d_g apart on S~)")
      ->type_name("FILE")->needs(map_opt);
  stage.app().add_option("--dense-all-up-to", dense.all_up_to,
                         "INT >= 0: with --map, evaluate every vertex of S when #V(S) <= this")
      ->capture_default_str()->check(CLI::Range(0, 1 << 30));
  stage.app().add_option("--dense-samples", dense.samples,
                         "INT >= 0: else this many geodesic farthest-point samples of S (0 = every vertex)")
      ->capture_default_str()->check(CLI::Range(0, 1 << 30));
  stage.app().add_option("--tear-threshold", dense.tear_threshold,
                         "REAL > 0, fraction of d_g: an edge tears when its images are this far apart")
      ->capture_default_str()->check(CLI::PositiveNumber);
  stage.app().add_option("--isometry-sources", dense.isometry_sources,
                         "INT >= 0: with --map and --mesh-b, how isometric the truth itself is, from this many "
                         "farthest-point samples of S~ (the change of geodesic distances; 0 = not measured)")
      ->capture_default_str()->check(CLI::Range(0, 1 << 20));
  return stage.run([&] {
    params.geodesic = pfc::parse_geodesic_method(method);
    const pfc::Matches m = pfc::read_matches(input);
    const pfc::Mesh mesh = pfc::read_mesh(mesh_path);
    const pfc::MeshInfo info = pfc::mesh_info(mesh);
    pfc::check_mesh(m.a.mesh, info, input);
    const std::vector<int> truth = params.truth.empty() ? std::vector<int>()
        : pfc::read_vertex_map(params.truth, m.b.mesh.n_vertices, info.n_vertices);
    const std::vector<int> sym = params.sym.empty() ? std::vector<int>()
        : pfc::read_vertex_map(params.sym, info.n_vertices, info.n_vertices);
    pfc::DenseMap map;
    pfc::Mesh mesh_b;
    if (!map_path.empty()) {
      map = pfc::read_map(map_path);
      pfc::check_mesh(map.a, info, map_path);
      pfc::check_mesh(map.b, m.b.mesh, map_path);
      if (!mesh_b_path.empty()) {
        mesh_b = pfc::read_mesh(mesh_b_path);
        pfc::check_mesh(map.b, pfc::mesh_info(mesh_b), map_path);
      }
    }
    const pfc::EvaluateResult r = pfc::run_evaluate(m, mesh, truth, sym, params);
    pfc::json producer_params = params;
    pfc::json dense_block;
    if (!map_path.empty()) {
      dense.threads = params.threads;
      const pfc::DenseEvaluation d =
          pfc::run_dense_evaluate(map, map_path, mesh, mesh_b_path.empty() ? nullptr : &mesh_b, truth, sym,
                                  r.evaluation.geodesic_diameter, params.geodesic, dense);
      dense_block = pfc::dense_evaluation_json(d, dense, map.orientation);
      producer_params["map"] = map_path;
      producer_params["mesh_b"] = mesh_b_path.empty() ? std::string("none") : mesh_b_path;
      producer_params["dense"] = dense;
      pfc::write_evaluation(output, r, m, info, stage.producer(producer_params), &dense_block);
      stage.log(pfc::evaluation_summary(r.evaluation));
      stage.log(pfc::dense_evaluation_summary(d));
      return;
    }
    pfc::write_evaluation(output, r, m, info, stage.producer(producer_params));
    stage.log(pfc::evaluation_summary(r.evaluation));
    for (const pfc::json& w : m.warnings) stage.log("warning: " + w["message"].get<std::string>());
  });
}
