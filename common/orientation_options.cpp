#include "orientation_options.h"

namespace pfc {

void add_orientation_options(CLI::App& app, OrientationParams& params) {
  app.add_flag("--orientation,!--no-orientation", params.enabled,
               "refuse pairs whose geodesic bearings vote them mirrored against the kept pairs\n"
               "(the symmetric-inconsistency check; needs bearings from pfc-features)")
      ->capture_default_str();
  app.add_option("--orientation-min-sin", params.min_sin,
                 "REAL in [0, 1): |sin| between two bearings for a decisive vote")
      ->capture_default_str()->check(CLI::Range(0.0, 0.999));
  app.add_option("--orientation-max-disagree", params.max_disagree,
                 "REAL in [0, 1]: largest fraction of disagreeing decisive votes a pair may have")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--orientation-min-votes", params.min_votes,
                 "INT >= 0: decisive votes below which a pair is not judged by orientation")
      ->capture_default_str()->check(CLI::Range(0, 1000000));
}

void add_orientation_params(nlohmann::json& params_json, const OrientationParams& params) {
  params_json["orientation"] = params.enabled;
  params_json["orientation_min_sin"] = params.min_sin;
  params_json["orientation_max_disagree"] = params.max_disagree;
  params_json["orientation_min_votes"] = params.min_votes;
}

}  // namespace pfc
