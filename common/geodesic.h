#pragma once
// Geodesic distances on a triangle mesh behind one interface: an accurate
// default method and plain Dijkstra on edges for comparison.
#include <limits>
#include <string>
#include <vector>

#include "mesh.h"

namespace pfc {

// Distance of a vertex no source can reach (another component).
constexpr double kUnreachable = std::numeric_limits<double>::infinity();

enum class GeodesicMethod {
  Dijkstra,     // shortest paths along edges (fast, ~5% too long)
  FastMarching  // placeholder name for the accurate default; the implementer may rename/add
};

// "dijkstra", "fmm", ... ; throws pfc::Error on an unknown name.
GeodesicMethod parse_geodesic_method(const std::string& name);
std::string to_string(GeodesicMethod method);
std::vector<std::string> geodesic_method_names();

struct GeodesicParams {
  GeodesicMethod method = GeodesicMethod::FastMarching;  // the accurate default
};

// A solver prepared once for a mesh (precomputes what every query needs);
// queries are const and safe to run from several threads at once.
class GeodesicSolver {
 public:
  explicit GeodesicSolver(const Mesh& mesh, const GeodesicParams& params = {});
  ~GeodesicSolver();
  GeodesicSolver(GeodesicSolver&&) noexcept;

  int n_vertices() const;
  const GeodesicParams& params() const;

  // Distances (mesh units, #V values) from the nearest of `sources` (0-based
  // vertex ids) to every vertex; kUnreachable where no source reaches.
  std::vector<double> distances(const std::vector<int>& sources) const;

  // Lowers `dist` (#V values) to min(dist, distance from `source`), touching
  // only the vertices whose distance decreases (for farthest-point sampling).
  void add_source(int source, std::vector<double>& dist) const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace pfc
