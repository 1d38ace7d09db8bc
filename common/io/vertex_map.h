#pragma once
// Vertex-map text files (ground truth, symmetry, degradation and decimation
// maps): one 0-based vertex index per line, line i = the image of vertex i,
// -1 = none; blank lines and lines starting with '#' are skipped on reading.
#include <string>
#include <vector>

namespace pfc {

// Reads a vertex map. Refuses (pfc::Error) a file with other than
// `n_entries` entries or an index outside [-1, n_targets).
std::vector<int> read_vertex_map(const std::string& path, int n_entries, int n_targets);

// The text of a vertex map: one index per line.
std::string format_vertex_map(const std::vector<int>& vertex_map);

// format_vertex_map written atomically to `path` ("-" = stdout).
void write_vertex_map(const std::string& path, const std::vector<int>& vertex_map);

}  // namespace pfc
