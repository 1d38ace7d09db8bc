#include "matching/orientation_options.h"

#include <cmath>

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

void add_observer_options(CLI::App& app, ObserverParams& params) {
  app.add_flag("--observers,!--no-observers", params.enabled,
               "also refuse pairs that observers located by the kept pairs see at a mirrored\n"
               "angle (needs observers from pfc-features; off with --no-orientation too)")
      ->capture_default_str();
  app.add_option("--observer-max-residual", params.max_residual,
                 "REAL in (0, pi]: radians between a view and the observer's rotation for a bad view")
      ->capture_default_str()->check(CLI::Range(1e-6, M_PI));
  app.add_option("--observer-max-bad", params.max_bad_fraction,
                 "REAL in [0, 1]: largest fraction of bad views a pair may have")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--observer-min-kept", params.min_kept,
                 "INT >= 1: kept pairs needed before observers are located")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  app.add_option("--observer-min-views", params.min_views,
                 "INT >= 0: views below which a pair is not judged by observers")
      ->capture_default_str()->check(CLI::Range(0, 1000000));
  app.add_option("--observer-min-distance", params.min_distance,
                 "REAL >= 0: views from observers nearer than this (fraction of s) are skipped")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  app.add_option("--observer-strict-residual", params.strict_residual,
                 "REAL in (0, pi]: bad-view residual once --observer-strict-kept pairs are kept")
      ->capture_default_str()->check(CLI::Range(1e-6, M_PI));
  app.add_option("--observer-strict-bad", params.strict_max_bad,
                 "REAL in [0, 1]: largest fraction of bad views once --observer-strict-kept pairs\n"
                 "are kept")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--observer-strict-kept", params.strict_min_kept,
                 "INT >= 0: kept pairs from which the strict level applies (0: never)")
      ->capture_default_str()->check(CLI::Range(0, 1000000));
}

void add_observer_params(nlohmann::json& params_json, const ObserverParams& params) {
  params_json["observers"] = params.enabled;
  params_json["observer_max_residual"] = params.max_residual;
  params_json["observer_max_bad"] = params.max_bad_fraction;
  params_json["observer_min_kept"] = params.min_kept;
  params_json["observer_min_views"] = params.min_views;
  params_json["observer_min_distance"] = params.min_distance;
  params_json["observer_strict_residual"] = params.strict_residual;
  params_json["observer_strict_bad"] = params.strict_max_bad;
  params_json["observer_strict_kept"] = params.strict_min_kept;
}

}  // namespace pfc
