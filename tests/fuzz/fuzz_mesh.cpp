// libFuzzer target: the mesh readers (OFF, OBJ, PLY, STL) through
// pfc::parse_mesh. The first byte picks the format by a fake path (its
// extension), the rest is the file; "-" sniffs the format from the content.
// Whatever the reader accepts also goes through pfc-smooth's noise estimate
// and one Taubin iteration, which must not crash on any mesh it can return.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "io/mesh_io.h"
#include "geometry/smooth.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kPaths[] = {"-", "f.off", "f.obj", "f.ply", "f.stl"};
  const std::string path = kPaths[data[0] % 5];
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const pfc::MeshFile file = pfc::parse_mesh(bytes, path);
    if (file.mesh.n_vertices() <= 4096) {
      pfc::estimate_noise(file.mesh);
      pfc::SmoothParams params;
      params.iterations = 1;
      params.threads = 1;
      pfc::taubin_smooth(file.mesh, params);
    }
  } catch (const pfc::Error&) {
  }
  return 0;
}
