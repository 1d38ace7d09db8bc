#pragma once
// pfc.samples files (from pfc-sample, read by pfc-features):
//   { envelope ..., "count": R, "samples": [R 0-based vertex ids],
//     "covering_radius": mesh units,
//     "proxy": {"vertices": [input ids, increasing], "faces": [3 indices into
//               "vertices" a face, flat]}   (only when sampled on a proxy) }
// producer.params: {"count", "geodesic", "proxy_vertices",
//                   "proxy": {"n_vertices", "n_faces"} | null}.
#include <string>

#include "geometry/sample.h"
#include "io/components.h"
#include "io/envelope.h"
#include "io/params.h"

namespace pfc {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SampleParams, count, geodesic, proxy_vertices)

// Writes `samples` of `mesh` (atomically; "-" = stdout); adds the proxy's
// counts to producer.params.
void write_samples(const std::string& path, const SampleResult& samples, const MeshInfo& mesh,
                   Producer producer);

// Reads a pfc.samples file made for `mesh`; refuses (pfc::Error) another
// mesh, a sample that is not a vertex of it, no samples, a malformed proxy.
SampleResult read_samples(const std::string& path, const MeshInfo& mesh);

}  // namespace pfc
