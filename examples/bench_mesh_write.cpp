// pfc-bench-mesh-write: pfc's own OFF writer (pfc::write_mesh to .off)
// beside OpenMesh's OFF writer, and pfc's PLY writing (through OpenMesh,
// binary and ascii, with the fields pfc-curvature writes) for scale
// (prints figures; not a test).
//   pfc-bench-mesh-write [--reps N] [--dir DIR] [--no-ascii] MESH
//   pfc-bench-mesh-write --only pfc-off|openmesh-off|ply-binary|ply-ascii [--reps N] [--dir DIR] MESH
// Every writer writes a file in DIR (default /tmp) as the stages do
// (atomically: OUT.tmp, rename). Prints whether OpenMesh's OFF file has the
// bytes of pfc's and reads back to the same positions, then the median time of
// each writer over N runs (default 7), pfc's OFF writer and OpenMesh's run in
// turn (A B A B) with the median of the pair-by-pair ratios. --only runs one
// writer N times (for timing whole processes from outside). --no-ascii
// leaves out ascii PLY (minutes on millions of vertices).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include "core/mesh.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

namespace {

using Clock = std::chrono::steady_clock;

double time_once(const std::function<void()>& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// OpenMesh's OFF writer, as write_mesh calls it for the other formats
// (precision 10 digits), or with 17 digits (every double reads back exactly).
void openmesh_off(const pfc::Mesh& mesh, const std::string& path, int precision) {
  std::ostringstream os;
  if (!OpenMesh::IO::write_mesh(mesh, os, "off", OpenMesh::IO::Options(), precision)) std::exit(1);
  pfc::write_file_atomic(path, os.str());
}

// The fields pfc-curvature writes: two curvature fields, quality = the first.
void ply(const pfc::Mesh& mesh, const std::vector<double>& f, const std::string& path, bool ascii) {
  pfc::write_mesh_ply(path, mesh, {{"gauss_curv", f}, {"mean_curv", f}}, "gauss_curv", ascii);
}

bool same_positions(const pfc::Mesh& a, const pfc::Mesh& b) {
  if (a.n_vertices() != b.n_vertices()) return false;
  for (auto vh : a.vertices())
    if (a.point(vh) != b.point(vh)) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 7;
  std::string only, dir = "/tmp", input;
  bool no_ascii = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--reps" && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (arg == "--no-ascii") {
      no_ascii = true;
    } else if (arg == "--dir" && i + 1 < argc) {
      dir = argv[++i];
    } else {
      input = arg;
    }
  }
  if (input.empty()) {
    std::fprintf(stderr, "usage: pfc-bench-mesh-write [--only pfc-off|openmesh-off|ply-binary|ply-ascii]"
                         " [--reps N] [--dir DIR] [--no-ascii] MESH\n");
    return 2;
  }
  const pfc::Mesh mesh = pfc::read_mesh(input);
  std::vector<double> field(mesh.n_vertices());
  for (size_t i = 0; i < field.size(); ++i) field[i] = mesh.point(pfc::Mesh::VertexHandle(int(i)))[2];
  const std::string stem = dir + "/pfc-bench-mesh-write." + std::to_string(getpid());
  const std::string a = stem + ".a.off", b = stem + ".b.off", p = stem + ".ply";
  auto pfc_off = [&] { pfc::write_mesh(a, mesh); };
  auto om_off = [&] { openmesh_off(mesh, b, 10); };
  if (!only.empty()) {
    for (int i = 0; i < reps; ++i) {
      if (only == "pfc-off") {
        pfc_off();
      } else if (only == "openmesh-off") {
        om_off();
      } else if (only == "ply-binary" || only == "ply-ascii") {
        ply(mesh, field, p, only == "ply-ascii");
      } else {
        std::fprintf(stderr, "pfc-bench-mesh-write: error: unknown --only '%s'\n", only.c_str());
        return 2;
      }
    }
    for (const auto& f : {a, b, p}) std::remove(f.c_str());
    return 0;
  }

  std::printf("%s: %zu vertices, %zu faces\n", input.c_str(), mesh.n_vertices(), mesh.n_faces());
  pfc_off();
  for (int precision : {10, 17}) {
    openmesh_off(mesh, b, precision);
    const std::string ba = pfc::read_file(a), bb = pfc::read_file(b);
    size_t at = 0;
    while (at < ba.size() && at < bb.size() && ba[at] == bb[at]) ++at;
    const size_t line_start = ba.rfind('\n', at) + 1;
    std::printf("  OpenMesh OFF (precision %d): %zu bytes vs pfc's %zu; same bytes: %s; reads back to the"
                " same positions: %s\n",
                precision, bb.size(), ba.size(), ba == bb ? "yes" : "no",
                same_positions(pfc::read_mesh(a), pfc::read_mesh(b)) ? "yes" : "no");
    if (ba != bb)
      std::printf("    first difference, line \"%s\" (pfc) vs \"%s\" (OpenMesh)\n",
                  ba.substr(line_start, ba.find('\n', at) - line_start).c_str(),
                  bb.substr(line_start, bb.find('\n', at) - line_start).c_str());
  }
  std::vector<double> ta, tb, r;
  for (int i = 0; i < reps; ++i) {
    ta.push_back(time_once(pfc_off));
    tb.push_back(time_once(om_off));
    r.push_back(ta.back() / tb.back());
  }
  std::printf("  OFF: pfc %.1f ms, OpenMesh (precision 10) %.1f ms; pfc/OpenMesh %.3f (median of %d pairs)\n",
              1e3 * median(ta), 1e3 * median(tb), median(r), reps);
  for (bool ascii : {false, true}) {
    if (ascii && no_ascii) break;
    std::vector<double> t;
    for (int i = 0; i < reps; ++i) t.push_back(time_once([&] { ply(mesh, field, p, ascii); }));
    std::printf("  PLY %-6s (OpenMesh, 2 fields + quality, as pfc-curvature writes): %.1f ms (median of %d)\n",
                ascii ? "ascii" : "binary", 1e3 * median(t), reps);
  }
  for (const auto& f : {a, b, p}) std::remove(f.c_str());
  return 0;
}
