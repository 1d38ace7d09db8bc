#pragma once
// Stage parameters as echoed into a file's producer.params. Each output
// format's header (io/<format>.h) gives its stage's params struct a to_json,
// by nlohmann's type macros where the struct's members are the keys
// (NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE), so `stage.producer(params)` echoes
// them; pfc::json sorts keys, so member order does not matter. Enums held by
// params structs are echoed as their names (the command-line spelling).
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/geodesic.h"

namespace pfc {

inline void to_json(nlohmann::json& j, GeodesicMethod method) { j = to_string(method); }
inline void from_json(const nlohmann::json& j, GeodesicMethod& method) {
  method = parse_geodesic_method(j.get<std::string>());
}

}  // namespace pfc
