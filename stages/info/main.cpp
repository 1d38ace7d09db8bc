// pfc-info: what a pfc file or a mesh holds, for people inspecting results.
#include <iostream>

#include "io/info.h"
#include "core/stage.h"

int main(int argc, char** argv) {
  pfc::Stage stage("info",
                   "Print what a pfc JSON file (format, producer, parameters, payload) or a mesh\n"
                   "(counts, topology, bounding box, vertex fields) holds.",
                   argc, argv);
  std::vector<std::string> inputs;
  stage.app().add_option("files", inputs, "pfc JSON files or meshes; '-' = stdin")->required()->type_name("FILE...");
  return stage.run([&] {
    bool first = true;
    for (const auto& path : inputs) {
      if (inputs.size() > 1) std::cout << (first ? "" : "\n") << "== " << path << "\n";
      first = false;
      std::cout << pfc::describe_file(path);
    }
  });
}
