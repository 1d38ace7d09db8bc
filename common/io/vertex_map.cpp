#include "io/vertex_map.h"

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"

namespace pfc {

std::vector<int> read_vertex_map(const std::string& path, int n_entries, int n_targets) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open '" + path + "'");
  std::vector<int> map;
  map.reserve(n_entries > 0 ? n_entries : 0);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    long long v = 0;
    std::string rest;
    if (!(ls >> v) || (ls >> rest))
      throw Error("'" + path + "' line " + std::to_string(line_no) +
                  ": expected one integer vertex index");
    if (v < -1 || v >= n_targets)
      throw Error("'" + path + "' line " + std::to_string(line_no) + ": vertex index " +
                  std::to_string(v) + " outside [-1, " + std::to_string(n_targets) + ")");
    map.push_back(static_cast<int>(v));
  }
  if (static_cast<int>(map.size()) != n_entries)
    throw Error("'" + path + "' has " + std::to_string(map.size()) + " entries, expected " +
                std::to_string(n_entries) + " (one per vertex)");
  return map;
}

std::string format_vertex_map(const std::vector<int>& vertex_map) {
  std::string s;
  s.reserve(vertex_map.size() * 6);
  for (int v : vertex_map) {
    s += std::to_string(v);
    s += '\n';
  }
  return s;
}

void write_vertex_map(const std::string& path, const std::vector<int>& vertex_map) {
  write_file_atomic(path, format_vertex_map(vertex_map));
}

}  // namespace pfc
