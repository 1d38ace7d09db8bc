#pragma once
// The command-line options and the echoed parameters of the orientation
// check (orientation.h), shared by the stages that apply it.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "orientation.h"

namespace pfc {

void add_orientation_options(CLI::App& app, OrientationParams& params);

// {"orientation": ..., "orientation_min_sin": ..., ...} merged into `params_json`.
void add_orientation_params(nlohmann::json& params_json, const OrientationParams& params);

}  // namespace pfc
