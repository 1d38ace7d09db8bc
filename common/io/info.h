#pragma once
// What a pfc file or a mesh holds, as text for people (pfc-info).
#include <string>

namespace pfc {

// A mesh (by content sniffing/extension) or a pfc JSON document; throws pfc::Error.
std::string describe_file(const std::string& path);

}  // namespace pfc
