// pfc-bench-render: speed of pfc::render_scene and encode_png on a pair of
// meshes at 1600x800 (prints figures; not a test).
//   pfc-bench-render [DATA_DIR]   (default: the TOSCA directory of the source tree)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "io/mesh_io.h"
#include "render/render.h"
#include "synthetic/shape.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void bench(const char* name, const pfc::Mesh& a, const pfc::Mesh& b) {
  pfc::Scene scene;
  pfc::SceneMesh ma{&a, {}, {}}, mb{&b, {}, {}};
  // 30 marks and links, as a matches picture has.
  for (int i = 0; i < 30; ++i) {
    const int va = int((i * 7919L) % a.n_vertices()), vb = int((i * 7919L) % b.n_vertices());
    ma.marks.push_back({va, i % 2 ? pfc::MarkKind::Min : pfc::MarkKind::Max, pfc::pair_color(i)});
    mb.marks.push_back({vb, i % 2 ? pfc::MarkKind::Min : pfc::MarkKind::Max, pfc::pair_color(i)});
    scene.links.push_back({i, i, pfc::pair_color(i)});
  }
  scene.meshes = {ma, mb};
  pfc::RenderParams params;
  params.width = 1600;
  params.height = 800;
  for (int ss : {2, 3}) {
    params.supersample = ss;
    double best_render = 1e300, best_png = 1e300;
    size_t bytes = 0;
    for (int rep = 0; rep < 3; ++rep) {
      auto t0 = std::chrono::steady_clock::now();
      const pfc::Image img = pfc::render_scene(scene, params);
      best_render = std::min(best_render, seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      bytes = pfc::encode_png(img).size();
      best_png = std::min(best_png, seconds_since(t0));
    }
    std::printf("%-22s %7zu triangles  1600x800 ss %dx%d  render %.3f s  png %.3f s  total %.3f s  (%zu bytes)\n",
                name, a.n_faces() + b.n_faces(), ss, ss, best_render, best_png,
                best_render + best_png, bytes);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : PFC_DATA_DIR_DEFAULT;
  const pfc::Mesh s1 = pfc::make_icosphere(1.0, 6), s2 = pfc::make_icosphere(1.0, 6);
  bench("icosphere(6) pair", s1, s2);
  const std::string a = dir + "/cat0.off", b = dir + "/cat6.off";
  if (std::filesystem::exists(a) && std::filesystem::exists(b)) {
    bench("cat0 + cat6", pfc::read_mesh(a), pfc::read_mesh(b));
  } else {
    std::printf("(no %s: TOSCA pair skipped)\n", a.c_str());
  }
  return 0;
}
