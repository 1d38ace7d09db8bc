#pragma once
// Persistence of the extrema of a per-vertex field, in the total order of
// topology/critical.h (vertices by (value, id), cells by their vertices' keys):
//  - minima: sublevel sets, union-find over vertices and edges in increasing
//    order (elder rule: the component with the later minimum dies);
//  - maxima: superlevel sets, union-find over triangles across edges in
//    decreasing order; a boundary edge joins its triangle to an "outside"
//    node older than every triangle, so the saddle-max pairs equal the
//    1-dimensional pairs of the matrix-reduction persistence of the filtration.
// Two routes with the same pairs between critical cells: on the whole complex
// (compute_persistence(complex, field)) and on the Morse complex, i.e. the
// critical cells joined by their gradient paths (compute_persistence(morse)).
//
// Features: extrema whose persistence, relative to a robust scale of the field
// (difference of two quantiles, 99th minus 1st percentile by default), is above
// kappa. An essential class (the global minimum of a component, the global
// maximum of a closed component) has persistence component max - component min.
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "topology/critical.h"

namespace pfc {

// One persistence pair of an extremum.
struct PersistencePair {
  int type = 0;             // 0 = minimum (born at a vertex), 1 = maximum (born at a triangle)
  int birth_cell = -1;      // vertex id (minimum) or triangle id (maximum) in the complex
  int death_cell = -1;      // edge id of the saddle that kills the class; -1 = essential
  int birth_vertex = -1;    // highest vertex of the birth cell (0-based vertex id)
  int death_vertex = -1;    // highest vertex of the death edge; -1 = essential
  double birth_value = 0.0; // field at birth_vertex
  double death_value = 0.0; // field at death_vertex; 0 when essential (no death)
  bool essential = false;   // never dies (component's global min / closed component's global max)
  double persistence = 0.0; // |death_value - birth_value| (field units); essential:
                            // component max - component min
};

// A saddle edge creating a 1-cycle that never dies (genus, or one boundary loop too many).
struct EssentialSaddle {
  int edge = -1;       // edge id in the complex (Morse route: the critical cell's id)
  int vertex = -1;     // highest vertex of the edge (0-based vertex id)
  double value = 0.0;  // field at `vertex`
};

struct PersistenceResult {
  // Minimum pairs then maximum pairs; each by decreasing persistence, then
  // birth vertex id, then birth cell id.
  std::vector<PersistencePair> pairs;
  // Saddles whose 1-cycle never dies, 2 genus + (boundary loops - 1) per
  // component, in increasing key order.
  std::vector<EssentialSaddle> essential_saddles;
};

// Persistence on the whole complex. With `include_trivial`, also the pairs of
// two cells with the same highest vertex (persistence 0, the gradient pairs of
// ProcessLowerStars); without, only pairs of critical cells. O(n log n).
PersistenceResult compute_persistence(const CellComplex& complex, const std::vector<double>& field,
                                      bool include_trivial = false);
// Persistence on the Morse complex of `morse` (from process_lower_stars):
// union-find over the critical cells along the saddles' gradient paths.
PersistenceResult compute_persistence(const MorseResult& morse);

struct PersistenceParams {
  double kappa = 0.1;                // threshold on persistence / scale (dimensionless); keep > kappa
  double scale_low_quantile = 0.01;  // the scale is quantile(high) - quantile(low) of the field values
  double scale_high_quantile = 0.99; // (linear interpolation between order statistics)
  double min_separation = 0.0;       // mesh units; 0 = off: drop a feature closer (Euclidean) than
                                     // this to a more persistent kept feature of the same type
};

// The scale persistence is measured against: quantile(high) - quantile(low)
// of `field` (#V values). Falls back to max - min if that is 0, and to 1 if
// the field is constant. Throws pfc::Error on quantiles outside [0, 1] or low > high.
double field_scale(const std::vector<double>& field, const PersistenceParams& params);

struct PersistentFeature {
  int vertex = -1;           // 0-based vertex id (highest vertex of the extremum's cell)
  int type = 0;              // 0 = minimum, 1 = maximum
  double value = 0.0;        // field at `vertex`
  double persistence = 0.0;  // persistence / scale (dimensionless)
};

// Extrema whose relative persistence is > params.kappa, sorted by decreasing
// persistence, then vertex id. `positions` (#V points, mesh units; only the
// extrema's entries are read) is needed only when params.min_separation > 0.
std::vector<PersistentFeature> select_features(const PersistenceResult& persistence, double scale,
                                     const PersistenceParams& params,
                                     const std::vector<std::array<double, 3>>& positions = {});

// ---- pfc.persistence files (format major version 1) -----------------------
// Payload keys added to an envelope `doc` (see FORMATS.md):
//   "field": NAME,
//   "scale": {"value": s, "low_quantile": 0.01, "high_quantile": 0.99,
//             "definition": "..."},   relative persistence = persistence / s
//   "kappa": k,                        features: relative persistence > k
//   "pairs": [{"type": "min"|"max", "birth": {"vertex", "value"},
//              "death": {"vertex", "value"} | null, "essential": bool,
//              "persistence": absolute (field units), "relative_persistence": p / s}]
//   "essential_saddles": [{"vertex", "value"}],
//   "features": [{"vertex", "type": "min"|"max", "value", "persistence": relative}],
//   "counts": {"min_pairs", "max_pairs", "essential_saddles", "features",
//              "feature_minima", "feature_maxima"}
void add_persistence_payload(nlohmann::json& doc, const PersistenceResult& persistence,
                             const std::vector<PersistentFeature>& features, double scale,
                             const PersistenceParams& params, const std::string& field_name);

// ---- pfc-persistence -----------------------------------------------------------
struct PersistenceRun {
  PersistenceResult persistence;          // the pairs, on the Morse complex
  double scale = 1;                       // field_scale
  std::vector<PersistentFeature> features;  // select_features
};

// pfc-persistence: compute_persistence on the Morse complex of `critical`
// (read from a pfc.critical file), the scale of its field and the features.
PersistenceRun run_persistence(const CriticalDocument& critical, const PersistenceParams& params);

}  // namespace pfc
