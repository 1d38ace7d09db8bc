#pragma once
// The one exception type of pfc: a data or runtime error a stage reports as
// "pfc-<stage>: error: <message>" and exit code 1.
#include <stdexcept>
#include <string>

namespace pfc {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// How a message names the file it is about: 'path' in quotes, or stdin for "-".
inline std::string file_name(const std::string& path) {
  return path == "-" ? std::string("stdin") : "'" + path + "'";
}

}  // namespace pfc
