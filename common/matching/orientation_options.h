#pragma once
// The command-line options and the echoed parameters of the orientation
// check (matching/orientation.h), shared by the stages that apply it.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "matching/orientation.h"
#include "matching/orientation_observers.h"

namespace pfc {

void add_orientation_options(CLI::App& app, OrientationParams& params);

// {"orientation": ..., "orientation_min_sin": ..., ...} merged into `params_json`.
void add_orientation_params(nlohmann::json& params_json, const OrientationParams& params);

// Options and echoed parameters of the observer check (matching/orientation_observers.h).
void add_observer_options(CLI::App& app, ObserverParams& params);
void add_observer_params(nlohmann::json& params_json, const ObserverParams& params);

}  // namespace pfc
