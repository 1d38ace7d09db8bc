#pragma once
// Output files that appear whole or not at all: bytes go to "<path>.<pid>.tmp",
// which is renamed onto <path> once complete. A stage killed mid-write leaves
// only the .tmp file, which no stage reads as its input.
#include <string>

namespace pfc {

// Writes `bytes` to `path` atomically, or to stdout when `path` is "-".
// Throws pfc::Error (e.g. "cannot write 'x.json': No space left on device").
void write_file_atomic(const std::string& path, const std::string& bytes);

// Reads a whole file, or stdin when `path` is "-". Throws pfc::Error.
std::string read_file(const std::string& path);

}  // namespace pfc
