// libFuzzer target: the pfc JSON readers. The bytes go to a temporary file
// (pfc::read_document takes a path), then through the envelope checks and
// each format's payload reader: critical_from_json (pfc.critical),
// read_descriptors (pfc.descriptors), read_matches (pfc.matches), and
// check_mesh. The first byte picks the reader.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "io/atomic_file.h"
#include "io/envelope.h"
#include "core/error.h"
#include "io/matches.h"
#include "topology/critical.h"

namespace {
std::string temp_path() {
  static const std::string path = "/tmp/pfc-fuzz-json." + std::to_string(::getpid()) + ".json";
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int which = data[0] % 4;
  const std::string path = temp_path();
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data + 1, 1, size - 1, f);
    std::fclose(f);
  }
  try {
    switch (which) {
      case 0: {
        const pfc::json doc = pfc::read_document(path, "pfc.critical", 1);
        pfc::critical_from_json(doc, path);
        break;
      }
      case 1:
        pfc::read_descriptors(path);
        break;
      case 2:
        pfc::read_matches(path);
        break;
      default: {
        const pfc::json doc = pfc::read_document(path, "pfc.samples", 1);
        pfc::MeshInfo info;
        pfc::check_mesh(doc, info, path);
        pfc::require(doc, "samples", path);
        break;
      }
    }
  } catch (const pfc::Error&) {
  }
  std::remove(path.c_str());  // none left in /tmp when the run ends
  return 0;
}
