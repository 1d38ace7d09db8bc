// libFuzzer target: the mesh readers (OFF, OBJ, PLY, STL) through
// pfc::parse_mesh. The first byte picks the format by a fake path (its
// extension), the rest is the file; "-" sniffs the format from the content.
#include <cstddef>
#include <cstdint>
#include <string>

#include "error.h"
#include "mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kPaths[] = {"-", "f.off", "f.obj", "f.ply", "f.stl"};
  const std::string path = kPaths[data[0] % 5];
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    pfc::parse_mesh(bytes, path);
  } catch (const pfc::Error&) {
  }
  return 0;
}
