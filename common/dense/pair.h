#pragma once
// Feature correspondences read off a dense map (pfc-pair, and pfc-dense's
// rounds that add landmarks).
//
// Two features pair when each is the other's nearest feature of its type
// through the map: the feature y of B nearest to the image of x, the feature
// of A nearest to the image of y is x, and both lie within a radius (x
// sqrt(area) of their mesh) of the other's image. The nearest feature is
// searched among all of a mesh's features; a pair is made only of features
// that are still open (not already paired).
//
// pfc-pair adds such pairs, of the features Σ3 left unmatched, to Σ3: the
// dense map places a feature far from every Σ3 pair about as well as one near
// them, which distances to the Σ3 points do not (docs/DESIGN.md, "Pairs read
// off the dense map"). It also replaces the Σ3 pairs the map does not
// confirm where it pairs one of their points otherwise ("Σ3's pairs the map
// places better").
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.h"
#include "io/map.h"
#include "io/matches.h"

namespace pfc {

// One feature as the pairing sees it.
struct PairingPoint {
  Mesh::Point at;              // its position on its own mesh
  FeatureType type = FeatureType::Min;
  bool has_image = false;      // whether the map sends it anywhere
  Mesh::Point image;           // its image on the other mesh (when has_image)
  bool open = true;            // whether it may be paired
};

// The mutual-nearest pairs of `a` and `b` (indices into them, in a's order):
// a[i] and b[j] open, b[j] the nearest point of b of a[i]'s type to a[i]'s
// image and within radius_b of it, a[i] the nearest point of a of that type
// to b[j]'s image and within radius_a of it (mesh units).
std::vector<std::pair<int, int>> mutual_nearest_features(const std::vector<PairingPoint>& a,
                                                         const std::vector<PairingPoint>& b, double radius_a,
                                                         double radius_b);

// The position of a surface point on `points`/`triangles` (its face's corners
// weighted by its barycentrics).
Mesh::Point surface_position(const std::vector<Mesh::Point>& points, const std::vector<Triangle>& triangles,
                             const SurfacePoint& p);

// The sign of the volume `points`/`triangles` enclose (+1: faces wound
// counter-clockwise seen from outside, and for an open surface the sign of
// the same sum).
double enclosed_volume_sign(const std::vector<Mesh::Point>& points, const std::vector<Triangle>& triangles);

// How a map turns. Each face of the source counts with the area of its image
// triangle (its three corners' images), signed by whether that triangle turns
// as the target's surface there ("direct": its normal and the target faces'
// normals, both outward by the sign of the enclosed volume, point the same
// way). Weighting by the image's area rather than counting faces keeps the
// measure at the map's own scale: a source much finer than the target has
// faces smaller than the map's error, whose tiny images turn either way and
// cancel, while the regions the map carries coherently add up. Faces with a
// corner without image are left out.
//
// direct_share: the direct share of all the image area (0.5 when none).
double direct_share(const std::vector<Mesh::Point>& own, const std::vector<Triangle>& own_tris,
                    const std::vector<SurfacePoint>& to_other, const std::vector<Mesh::Point>& other,
                    const std::vector<Triangle>& other_tris);

// local_direct_share: the same around points, for each of `centres` (vertex
// ids of the source) over the faces within `radius` of it (mesh units,
// shortest paths along edges; 0.5 where none). A mirrored map has shares near
// 0; a map that is direct as a whole but mirrors a region (a leg sent to the
// other side's leg, turned over) has shares near 0 there.
std::vector<double> local_direct_share(const std::vector<Mesh::Point>& own, const std::vector<Triangle>& own_tris,
                                       const std::vector<SurfacePoint>& to_other,
                                       const std::vector<Mesh::Point>& other,
                                       const std::vector<Triangle>& other_tris, const std::vector<int>& centres,
                                       double radius);

// Whether a map turns direct as a whole: its direct shares both ways
// (direct_share, A to B and B to A) add to at least one.
inline bool turns_direct(double share_ab, double share_ba) { return share_ab + share_ba >= 1; }

// Whether a local direct share turns against the map's whole orientation
// (`direct`: below one half; mirrored: above).
inline bool turns_against(double local_share, bool direct) {
  return direct ? local_share < 0.5 : local_share > 0.5;
}

struct PairParams {
  double radius = 0.0075;  // how near a feature must be to the other's image, x sqrt(area of its mesh)
  // A pair is added only where the map turns as it does as a whole, on more
  // than half the area within this distance (x sqrt(area)) of both features;
  // 0: no check.
  double orientation_radius = 0.1;
  // A kept Σ3 pair the map does not confirm is replaced by the pair the map
  // makes of one of its points and an open feature (run_pair).
  bool replace = true;
};

// What run_pair added.
struct PairResult {
  Matches matches;  // Σ3 with the added pairs (origin "dense") at the end
  int n_added = 0;
  int n_replaced = 0;         // Σ3 pairs replaced by the map's pair of one of their points
  int n_reversed = 0;         // mutual pairs left out where the map turns the other way
  int n_sigma3_reversed = 0;  // Σ3 pairs (kept) in such a region
  int n_dropped = 0;          // Σ3 pairs left out because the map was made without them
  int n_withheld = 0;         // pairs not added because the map disagrees with Σ3 as a whole
};

// Σ3, less the pairs the map was made without (pfc-dense's contradicted_pairs,
// whose features are then open), each kept pair the map does not confirm
// replaced (with `replace`) by the pair the map makes of one of its points and
// an open feature (confirmed: y is the nearest feature of its type to x's
// image, or x to y's, within the radius; the map's pair: mutual_nearest_features
// among all features, the other point open; the nearer of the two when both;
// in the pair's place, origin dense, its other point then open; listed in
// summary.map_pairs.replaced), plus the pairs the map makes of the features Σ3 left unmatched
// (mutual_nearest_features among all of each mesh's features, the map's
// surface points as images, features without an image skipped), except
// those around which the map turns against its own orientation
// (local_direct_share at orientation_radius on either side: below a half
// for a direct map, above a half for a mirrored one). Nothing is added when
// the map disagrees with Σ3 as a whole: most of the kept Σ3 where it turns
// over (map_turns_over, warned here), or pfc-dense's map_orientation_differs
// (which pfc-dense leaves out when the map was made without most of Σ3: the
// orientation record is then that of the pairs it left out); those pairs are
// withheld (summary.map_pairs.n_withheld, withheld, withheld_because).
// history["pair"] = to_json(params), summary gains "map_pairs" (n_sigma3,
// n_added, radius, the map's orientation, the pairs left out by that check
// and the Σ3 pairs that lie where the map turns the other way; n_dropped and
// dropped: the pairs left out, as the map names them) and n_pairs is
// updated; warnings are carried. A pair's cost is the larger of its two distances to the other's
// image, / sqrt(area). Throws pfc::Error (one line) when the map or a mesh is
// not the one the matches were made on (fingerprints), or radius <= 0.
PairResult run_pair(const Matches& sigma3, const DenseMap& map, const Mesh& a, const Mesh& b,
                    const PairParams& params, const std::string& map_path = "map");

json to_json(const PairParams& params);

}  // namespace pfc
