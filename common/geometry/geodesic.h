#pragma once
// Geodesic distances on a triangle mesh behind one interface: an accurate
// default method and plain Dijkstra on edges for comparison.
#include <limits>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace pfc {

// Distance of a vertex no source can reach (another component).
constexpr double kUnreachable = std::numeric_limits<double>::infinity();

enum class GeodesicMethod {
  Dijkstra,     // "dijkstra": shortest paths along edges (fast, ~5-7% too long on TOSCA)
  FastMarching  // "fmm": fast marching, exact planar point-source update per triangle,
                // obtuse angles split by unfolding (~0.15-0.45% mean error on TOSCA)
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
  // vertex ids) to every vertex; kUnreachable where no source reaches. Several
  // sources propagate together in one pass. Throws pfc::Error on a bad id.
  std::vector<double> distances(const std::vector<int>& sources) const;
  // The same distances at `queries` only (mesh vertex ids): out[i] is
  // distances(sources)[queries[i]], bit for bit, without the #V field (for
  // callers that need a few values from many fields). Throws pfc::Error on
  // a bad id.
  void distances_at(const std::vector<int>& sources, const std::vector<int>& queries,
                    std::vector<double>& out) const;

  // Lowers `dist` (#V values, mesh units) to min(dist, distances({source})),
  // bit for bit, visiting only the vertices of the source's component closer
  // to it than the largest `dist` there (for farthest-point sampling).
  void add_source(int source, std::vector<double>& dist) const;
  // The same result, when the caller knows a `bound` >= the largest `dist`
  // over the source's component (saves the pass over it); appends to
  // `*lowered` (unless null) the mesh ids of the vertices the source reached,
  // a superset of those whose `dist` it lowered.
  void add_source(int source, std::vector<double>& dist, double bound, std::vector<int>* lowered) const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace pfc
