#pragma once
// pfc-dense: a dense map between the two meshes of a Σ3 file, grown from its
// feature correspondences (the only source of correspondence).
//
// The method (docs/DESIGN.md, "The dense map"):
//  1. each mesh (a coarse proxy of it above `coarse_vertices` vertices,
//     geometry/proxy.h) scaled to unit area, its cotangent Laplacian with the
//     lumped mass and the k_end smallest eigenpairs (dense/laplacian.h);
//  2. landmark functions 1/(1 + g(x, p_l)/(s sqrt(area))) of the geodesic
//     distance from each Σ3 point p_l, for each scale s of `scales`;
//  3. the k_start x k_start functional map fitted to them with the
//     Laplacian commutativity term, one per direction, and its pointwise map
//     (global nearest neighbours in the k_start-dimensional embedding);
//  4. ZoomOut from k_start to k_end eigenfunctions over all (coarse)
//     vertices, the nearest neighbours searched locally (dense/functional_map.h),
//     both directions together, each map near the other's inverse (`bijective`),
//     each step's maps made one-to-one among each image's neighbours
//     (`zoomout_one_to_one`, dense/assignment.h);
//  5. every vertex: the nearest point of the faces of the target's spectral
//     embedding around its image, lifted from the coarse to the full target
//     mesh by the nearest surface point in space;
//  6. the vertex ids (`one_to_one`): a corner of each image's face, distinct
//     corners for distinct images, the assignment of least total squared
//     distance; an image whose corners are all taken keeps its nearest one.
// The orientation is that of the map: the share of the image area that turns
// the same way as the target's surface, in both directions (direct_share in
// dense/pair.h; "direct" when the two shares add to at least one).
// Then the Σ3 pairs the map contradicts on both meshes (`contradiction_radius`
// r): it turns against that orientation around them (local direct share
// below a half within r sqrt(area) on both meshes), or it carries each
// point more than r sqrt(area) from its partner, both ways. They are
// dropped and steps 2-6 run again without them, on the same bases;
// method.contradicted_pairs records them (their Σ3 index, features, local
// shares, distances and why), the first map's orientation and direct
// shares, and whether the map was made again ("dropped": false when none
// was contradicted, when fewer than min_pairs would be left, or when the map
// made again did not turn as the first in both directions: then the first
// map stays and "remade" records the other's orientation and shares). pfc-pair leaves
// the dropped ones out of the result. Dropping half of Σ3 or more adds the
// warning map_dropped_most (untrusted): the map, which turns as most of the
// surface does, outvoted most of Σ3.
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.h"
#include "io/map.h"
#include "io/matches.h"

namespace pfc {

struct DenseParams {
  int min_pairs = 4;               // fewest Σ3 pairs the fit accepts
  int coarse_vertices = 6000;      // a mesh with more vertices is computed on a proxy of this many
  int k_start = 20;                // eigenfunctions of the fitted map
  int k_end = 200;                 // eigenfunctions after ZoomOut
  int k_step = 5;                  // eigenfunctions added per ZoomOut iteration
  std::string init = "fit";        // initial pointwise map: "functions" (nearest landmark-function vector) | "fit" (fitted functional map)
  std::vector<double> scales{0.05, 0.2};  // landmark function scales, fractions of sqrt(area)
  double commutativity = 0.1;      // mu: weight of the Laplacian commutativity term (eigenvalues / lambda_k_start)
  int augment_rounds = 3;          // rounds of landmarks added from feature pairs the map makes mutually
  double augment_radius = 0.12;    // how near a feature must be to the image, x sqrt(area)
  double augment_orientation_radius = 0;  // a pair is added only where the map turns as it does as a whole
                                   // within this x sqrt(area) of both features (dense/pair.h; 0: no check)
  int augment_k_end = 60;          // ZoomOut's last size in the maps before the final one (they only pair features)
  bool bijective = true;           // ZoomOut of both directions together, each near the other's inverse
  bool zoomout_one_to_one = true;  // with bijective: each ZoomOut step's maps made one-to-one locally
                                   // (each vertex's image or one of its neighbours, a sparse auction)
  bool one_to_one = true;          // vertex ids: a corner of the image's face, distinct corners for
                                   // distinct images (least total squared distance) instead of the
                                   // nearest corner
  int descriptors = 0;             // wave kernel signatures added to the fit (energies; 0 = none)
  double descriptor_weight = 1;    // their weight against the landmark functions (per function, equal M-norms)
  int init_targets = 1000;         // the initial map's targets: this many farthest points of the target mesh
  double reject = 0;               // drop the Σ3 pairs the first map sends farther apart than this x sqrt(area) and map again (0: off)
  double contradiction_radius = 0.1;  // the Σ3 pairs the finished map contradicts on both meshes (turns
                                   // against its own orientation within this x sqrt(area) around them,
                                   // dense/pair.h, or carries each farther than this x sqrt(area) from its
                                   // partner) are dropped and the map made again without them (0: no check)
  double guide = 1000;             // weight of the landmark functions in ZoomOut's search (per function mean; with
                                   // augmentation only once landmarks were added)
  int threads = 0;                 // worker threads, 0 = all cores; the result does not depend on it
};

// A mesh of several connected components or with vertices without faces is
// mapped on its largest component by area (geometry/components.h): the map is
// computed on the submesh of its vertices (renumbered) and translated back to
// the input's ids; every other vertex gets "no image" (io/map.h), the result's
// method.components says how many, and sigma3's warnings are copied.
// A (largest component of a) mesh of fewer than k_end + 2 vertices gets a
// basis of #V - 2 eigenfunctions: k_end (and augment_k_end) are lowered,
// and the result's method.params.k_end says to what.
// Throws pfc::Error (one line) on fewer than min_pairs pairs (on the kept
// components), meshes whose fingerprints are not those recorded in `sigma3`,
// a largest component of fewer than k_start + 2 vertices, parameters out of range.
// `timings` (unless null) receives the wall seconds of each phase, in order
// (pfc-dense -v prints them).
using DenseTimings = std::vector<std::pair<std::string, double>>;
DenseMap run_dense(const Matches& sigma3, const Mesh& a, const Mesh& b, const DenseParams& params,
                   DenseTimings* timings = nullptr);

// The params block echoed into the output (producer.params).
json to_json(const DenseParams& params);

}  // namespace pfc
