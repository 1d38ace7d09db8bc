// pfc-pair: Σ3 plus the feature pairs its dense map makes, of the features Σ3
// left unmatched, and Σ3's pairs the map does not confirm replaced by the
// map's (common/dense/pair.h). Output: pfc.matches, stage
// sigma3, the added pairs with origin "dense".
#include <string>

#include "core/stage.h"
#include "dense/pair.h"
#include "io/map.h"
#include "io/matches.h"
#include "io/mesh_io.h"

int main(int argc, char** argv) {
  pfc::Stage stage("pair",
                   "Adds to Σ3 the feature points it left unmatched that its dense map pairs: a\n"
                   "feature x of A and the feature y of B of its type nearest to x's image, kept\n"
                   "when the feature of A of that type nearest to y's image is x and both lie within\n"
                   "--radius x sqrt(area) of the other's image. The nearest feature is searched among\n"
                   "all features, so a feature whose nearest is already paired stays unmatched. Pairs\n"
                   "where the map turns against its own orientation (a mirrored region) are left out\n"
                   "(--orientation-radius). A kept Σ3 pair the map does not confirm (neither point\n"
                   "the other's nearest through it, within the radius) is replaced by the pair the\n"
                   "map makes of one of its points and an unmatched feature (--replace). The map\n"
                   "must be of the matches' meshes (pfc-dense).\n"
                   "Output: pfc.matches (stage sigma3) with the added pairs at the end, origin\n"
                   "\"dense\" (FORMATS.md).",
                   argc, argv);
  std::string input = "-", output = "-", map_path, mesh_a, mesh_b;
  pfc::PairParams params;
  stage.add_input(input, "pfc.matches (sigma3, the one the map was made from)");
  stage.add_output(output, "pfc.matches (sigma3)");
  stage.app().add_option("--map", map_path, "pfc.map of the matches (pfc-dense)")->required()->type_name("FILE");
  stage.app().add_option("--mesh-a", mesh_a, "mesh A (mesh a of the matches; fingerprint checked)")
      ->required()->type_name("FILE");
  stage.app().add_option("--mesh-b", mesh_b, "mesh B (mesh b of the matches; fingerprint checked)")
      ->required()->type_name("FILE");
  stage.app().add_option("--radius", params.radius,
                         "REAL > 0: how near a feature must lie to the other's image, x sqrt(surface area)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  stage.app().add_option("--orientation-radius", params.orientation_radius,
                         "REAL >= 0: add a pair only where the map turns as it does as a whole on more than\n"
                         "half the area within this distance (x sqrt(area)) of both features; 0: no check")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  stage.app().add_flag("--replace,!--no-replace", params.replace,
                       "replace a Σ3 pair the map does not confirm (neither point the other's nearest\n"
                       "feature through it, within --radius) by the pair the map makes of one of its\n"
                       "points and an unpaired feature")
      ->capture_default_str();
  return stage.run([&] {
    const pfc::Matches m = pfc::read_matches(input, "sigma3");
    const pfc::DenseMap map = pfc::read_map(map_path);
    const pfc::Mesh a = pfc::read_mesh(mesh_a);
    const pfc::Mesh b = pfc::read_mesh(mesh_b);
    pfc::check_mesh(m.a.mesh, pfc::mesh_info(a), input);
    pfc::check_mesh(m.b.mesh, pfc::mesh_info(b), input);
    const pfc::PairResult out = pfc::run_pair(m, map, a, b, params, map_path);
    pfc::write_matches(output, out.matches, stage.producer(pfc::to_json(params)));
    if (out.n_dropped > 0)
      stage.log(std::to_string(out.n_dropped) + " Σ3 pairs left out: the map contradicted them and was made without them");
    stage.log(std::to_string(m.pairs.size() - out.n_dropped) + " + " + std::to_string(out.n_added) + " pairs through the map" +
              (out.n_reversed > 0 ? ", " + std::to_string(out.n_reversed) + " left out where it turns over" : "") +
              (out.n_replaced > 0 ? "; " + std::to_string(out.n_replaced) + " Σ3 pairs replaced by the map's" : ""));
    // Its own warnings and the map's (Σ3's were told by pfc-complete).
    for (size_t k = m.warnings.size(); k < out.matches.warnings.size(); ++k) stage.warn(out.matches.warnings[k]);
  });
}
