// pfc-evaluate: the correspondence error C (paper eq. (1)) of a pfc.matches
// file against a ground truth, with the counts correct / symmetric /
// mismatch of the paper's Figure 1. Geodesics on S (mesh a) only.
// Output: pfc.evaluation; one summary line on stderr.
#include "core/stage.h"
#include "eval/evaluate.h"
#include "io/evaluation.h"
#include "io/matches.h"
#include "io/mesh_io.h"
#include "io/vertex_map.h"

int main(int argc, char** argv) {
  pfc::Stage stage("evaluate",
                   "Correspondence error C = min(sum g(c, c'), sum g(c, c'')) / (n d_g) of the pairs\n"
                   "(c on S, c~ on S~): c' = ground-truth partner on S of c~, c'' = its mirror (--sym),\n"
                   "g geodesic on S, d_g = geodesic diameter of S (farthest-point sweeps). A pair is\n"
                   "correct if g(c, c') < threshold d_g, else symmetric if g(c, c'') < threshold d_g,\n"
                   "else a mismatch. Output: pfc.evaluation JSON; one summary line on stderr.",
                   argc, argv);
  std::string input = "-", output = "-", mesh_path, method = "fmm";
  pfc::EvaluateParams params;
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
    const pfc::EvaluateResult r = pfc::run_evaluate(m, mesh, truth, sym, params);
    pfc::write_evaluation(output, r, m, info, stage.producer(params));
    stage.log(pfc::evaluation_summary(r.evaluation));
    for (const pfc::json& w : m.warnings) stage.log("warning: " + w["message"].get<std::string>());
  });
}
