// pfc-dense: a dense map between the two meshes of a Σ3 file, every vertex of
// A sent to a point of B and back, grown from the feature correspondences
// (common/dense/dense.h). Output: pfc.map; --text: the plain vertex map.
#include <cstdio>
#include <string>

#include "core/stage.h"
#include "dense/dense.h"
#include "io/atomic_file.h"
#include "io/map.h"
#include "io/matches.h"
#include "io/mesh_io.h"

int main(int argc, char** argv) {
  pfc::Stage stage("dense",
                   "Dense map from Σ3: every vertex of A to a point of B (a vertex, face and\n"
                   "barycentric coordinates) and every vertex of B to A. Σ3 is the only source of\n"
                   "correspondence: landmark functions 1/(1 + g(x, p)/(s sqrt(area))) of the geodesic\n"
                   "distance from each Σ3 point fit a functional map in the Laplace-Beltrami bases of\n"
                   "both meshes (cotangent Laplacian, lumped mass, unit area), with the Laplacian\n"
                   "commutativity term; ZoomOut (spectral upsampling) refines it from --k-start to\n"
                   "--k-end eigenfunctions, both directions together, each map kept near the inverse\n"
                   "of the other (--bijective) and one-to-one among neighbours (--zoomout-one-to-one);\n"
                   "each vertex goes to the nearest point of the other mesh's spectral embedding,\n"
                   "its vertex id a corner of that face, one-to-one where possible (--one-to-one).\n"
                   "Meshes above --coarse-vertices vertices are computed on a coarse proxy and\n"
                   "lifted to the full mesh (nearest surface point). The orientation\n"
                   "(direct | mirrored) is the map's own, so it follows Σ3. A mesh of several\n"
                   "connected components or with vertices without faces is mapped on its largest\n"
                   "component by area; its other vertices get no image (-1). Refuses fewer than\n"
                   "--min-pairs pairs, meshes the matches were not made on. Output: pfc.map JSON\n"
                   "(FORMATS.md).",
                   argc, argv);
  std::string input = "-", output = "-", mesh_a, mesh_b, text;
  pfc::DenseParams params;
  stage.add_input(input, "pfc.matches (sigma3, from pfc-complete)");
  stage.add_output(output, "pfc.map");
  stage.app().add_option("--mesh-a", mesh_a, "mesh A (mesh a of the matches; fingerprint checked)")
      ->required()->type_name("FILE");
  stage.app().add_option("--mesh-b", mesh_b, "mesh B (mesh b of the matches; fingerprint checked)")
      ->required()->type_name("FILE");
  stage.app().add_option("--text", text,
                         "also write the vertex map A -> B as text: line i = 0-based vertex of B of the\n"
                         "image of vertex i of A (see --one-to-one), -1 when it has none")
      ->type_name("FILE");
  stage.app().add_option("--min-pairs", params.min_pairs, "INT >= 1: fewest Σ3 pairs accepted")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  stage.app().add_option("--coarse-vertices", params.coarse_vertices,
                         "INT: a mesh with more vertices is computed on a proxy of this many (> --k-end + 1)")
      ->capture_default_str()->check(CLI::Range(4, 100000000));
  stage.app().add_option("--k-start", params.k_start, "INT >= 2: eigenfunctions of the fitted functional map")
      ->capture_default_str()->check(CLI::Range(2, 10000));
  stage.app().add_option("--k-end", params.k_end, "INT >= --k-start: eigenfunctions after ZoomOut")
      ->capture_default_str()->check(CLI::Range(2, 10000));
  stage.app().add_option("--k-step", params.k_step, "INT >= 1: eigenfunctions added per ZoomOut iteration")
      ->capture_default_str()->check(CLI::Range(1, 10000));
  stage.app().add_option("--init", params.init,
                         "initial pointwise map: functions (nearest vector of landmark functions) | fit\n"
                         "(functional map fitted to them)")
      ->capture_default_str()->check(CLI::IsMember({"functions", "fit"}));
  stage.app().add_option("--scales", params.scales,
                         "REAL > 0 ...: landmark function scales s, fractions of sqrt(surface area)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  stage.app().add_option("--commutativity", params.commutativity,
                         "REAL >= 0: weight of the Laplacian commutativity term")
      ->capture_default_str()->check(CLI::Range(0.0, 1e12));
  stage.app()
      .add_option("--augment-rounds", params.augment_rounds,
                  "INT >= 0: rounds that add, as landmarks, the feature points not in Σ3 that the map\n"
                  "pairs mutually (nearest feature of its type to the image, both ways), then map again")
      ->capture_default_str();
  stage.app()
      .add_option("--augment-radius", params.augment_radius,
                  "REAL > 0: a feature farther than this x sqrt(area) from the image is not paired")
      ->capture_default_str();
  stage.app()
      .add_option("--augment-orientation-radius", params.augment_orientation_radius,
                  "REAL >= 0: pair features only where the map turns as it does as a whole on more than\n"
                  "half the area within this x sqrt(area) of both (0: no check)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  stage.app()
      .add_option("--augment-k-end", params.augment_k_end,
                  "INT >= 1: eigenfunctions ZoomOut ends at in the maps before the final one (at most --k-end)")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  stage.app().add_flag("--bijective,!--no-bijective", params.bijective,
                       "ZoomOut of both directions together, each map kept near the inverse of the other")
      ->capture_default_str();
  stage.app().add_flag("--zoomout-one-to-one,!--no-zoomout-one-to-one", params.zoomout_one_to_one,
                       "with --bijective: every ZoomOut step's maps made one-to-one locally (each\n"
                       "image or one of its neighbours, least total distance in the embedding)")
      ->capture_default_str();
  stage.app().add_flag("--one-to-one,!--no-one-to-one", params.one_to_one,
                       "vertex ids: a corner of each image's face, distinct corners for distinct images\n"
                       "where they allow (least total squared distance); else the nearest corner")
      ->capture_default_str();
  stage.app()
      .add_option("--descriptors", params.descriptors,
                  "INT >= 0: wave kernel signatures (energies) added to the fitted map's functions; 0 = none")
      ->capture_default_str();
  stage.app()
      .add_option("--descriptor-weight", params.descriptor_weight,
                  "REAL >= 0: their weight against the landmark functions (each scaled to their mean M-norm)")
      ->capture_default_str();
  stage.app().add_option("--init-targets", params.init_targets,
                         "INT >= 1: the initial map reaches this many farthest points of the target\n"
                         "(the first ZoomOut step moves each image to its nearest vertex)")
      ->capture_default_str()->check(CLI::Range(1, 100000000));
  stage.app().add_option("--reject", params.reject,
                         "REAL >= 0, fraction of sqrt(area): drop the pairs the first map sends farther\n"
                         "from their partner and map again (0 = off)")
      ->capture_default_str()->check(CLI::Range(0.0, 1e6));
  stage.app().add_option("--contradiction-radius", params.contradiction_radius,
                         "REAL >= 0, fraction of sqrt(area): drop the Σ3 pairs the map contradicts on both\n"
                         "meshes (it turns against its own orientation on more than half the area within\n"
                         "this distance of them, or carries each point farther than this from its partner)\n"
                         "and map again without them (0 = off)")
      ->capture_default_str()->check(CLI::Range(0.0, 1e6));
  stage.app().add_option("--guide", params.guide,
                         "REAL >= 0: weight of the landmark functions beside the spectral embedding in\n"
                         "ZoomOut's nearest-point search (mean squared difference per function); with\n"
                         "--augment-rounds > 0 only once feature pairs were added")
      ->capture_default_str()->check(CLI::Range(0.0, 1e12));
  stage.app().add_option("--threads", params.threads, "INT >= 0: threads, 0 = all cores (same result)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  return stage.run([&] {
    const pfc::Matches m = pfc::read_matches(input, "sigma3");
    const pfc::Mesh a = pfc::read_mesh(mesh_a);
    const pfc::Mesh b = pfc::read_mesh(mesh_b);
    pfc::check_mesh(m.a.mesh, pfc::mesh_info(a), input);
    pfc::check_mesh(m.b.mesh, pfc::mesh_info(b), input);
    pfc::DenseTimings seconds;
    const pfc::DenseMap map = pfc::run_dense(m, a, b, params, &seconds);
    if (!text.empty()) {
      std::string bytes;
      bytes.reserve(map.a_to_b.size() * 7);
      for (const pfc::SurfacePoint& p : map.a_to_b) bytes += std::to_string(p.vertex) + "\n";
      pfc::write_file_atomic(text, bytes);
    }
    pfc::write_map(output, map, stage.producer(pfc::to_json(params)));
    const int k_used = map.method["params"]["k_end"].get<int>();
    if (k_used < params.k_end)
      stage.log("note: --k-end " + std::to_string(params.k_end) + " lowered to " + std::to_string(k_used) +
                ", the smaller mesh's vertex count - 2");
    if (map.method.contains("components"))
      stage.log("largest components only: " +
                std::to_string(map.method["components"]["a"]["n_without_image"].get<int>()) + " vertices of a and " +
                std::to_string(map.method["components"]["b"]["n_without_image"].get<int>()) +
                " of b without an image");
    for (const auto& [phase, s] : seconds) {
      char line[160];
      std::snprintf(line, sizeof line, "%.3f s: %s", s, phase.c_str());
      stage.debug(line);
    }
    if (map.method.contains("contradicted_pairs") && map.method["contradicted_pairs"]["dropped"].get<bool>())
      stage.log(std::to_string(map.method["contradicted_pairs"]["pairs"].size()) +
                " Σ3 pairs dropped that the map contradicted; mapped again without them");
    stage.log(std::to_string(map.a_to_b.size()) + " + " + std::to_string(map.b_to_a.size()) +
              " vertices mapped from " + std::to_string(m.pairs.size()) + " pairs, orientation " + map.orientation);
    // Its own warnings (Σ3's were told by pfc-complete).
    for (size_t k = m.warnings.size(); k < map.warnings.size(); ++k) stage.warn(map.warnings[k]);
  });
}
