#include "io/components.h"

#include "core/error.h"

namespace pfc {

json to_json(const ComponentSummary& s) {
  return json{{"n", s.n_components},
              {"kept", s.n_kept},
              {"kept_lowest_vertex", s.kept_lowest_vertex},
              {"n_vertices", s.n_vertices},
              {"n_vertices_kept", s.n_vertices_kept},
              {"n_stray_vertices", s.n_stray_vertices},
              {"area_kept", s.area_kept},
              {"area_share_kept", s.area_share_kept},
              {"largest_ignored_ratio", s.largest_ignored_ratio},
              {"rule", "largest_by_area"}};
}

std::optional<ComponentSummary> components_from_document(const json& doc, const std::string& path) {
  if (!doc.is_object() || !doc.contains("mesh_components")) return std::nullopt;
  const json& c = doc["mesh_components"];
  auto bad = [&](const std::string& what) -> Error {
    return Error(file_name(path) + ": bad \"mesh_components\": " + what);
  };
  if (!c.is_object()) throw bad("not an object");
  auto integer = [&](const char* key) {
    if (!c.contains(key) || !c[key].is_number_integer()) throw bad(std::string("\"") + key + "\" is not an integer");
    return c[key].get<int>();
  };
  auto number = [&](const char* key) {
    if (!c.contains(key) || !c[key].is_number()) throw bad(std::string("\"") + key + "\" is not a number");
    return c[key].get<double>();
  };
  ComponentSummary s;
  s.n_components = integer("n");
  s.n_kept = integer("kept");
  s.kept_lowest_vertex = integer("kept_lowest_vertex");
  s.n_vertices = integer("n_vertices");
  s.n_vertices_kept = integer("n_vertices_kept");
  s.n_stray_vertices = integer("n_stray_vertices");
  s.area_kept = number("area_kept");
  s.area_share_kept = number("area_share_kept");
  s.largest_ignored_ratio = number("largest_ignored_ratio");
  if (s.n_components < 0 || s.n_kept < 0 || s.n_kept > s.n_components || s.n_stray_vertices < 0 ||
      s.n_vertices_kept + s.n_stray_vertices > s.n_vertices)
    throw bad("inconsistent counts");
  return s;
}

}  // namespace pfc
