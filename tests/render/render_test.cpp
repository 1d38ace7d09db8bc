// Tests of common/render/render.h on scenes built in code, and of pfc-render's command line.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"
#include "core/error.h"
#include "io/mesh_io.h"
#include "render/render.h"
#include "synthetic/shape.h"

using namespace pfc;

namespace {

// The vertex of `mesh` maximizing dot(p, d).
int extreme_vertex(const Mesh& mesh, const Eigen::Vector3d& d) {
  int best = -1;
  double best_v = -1e300;
  for (auto vh : mesh.vertices()) {
    const auto p = mesh.point(vh);
    const double v = p[0] * d.x() + p[1] * d.y() + p[2] * d.z();
    if (v > best_v) {
      best_v = v;
      best = vh.idx();
    }
  }
  return best;
}

Eigen::Vector3d pos(const Mesh& mesh, int v) {
  const auto p = mesh.point(Mesh::VertexHandle(v));
  return Eigen::Vector3d(p[0], p[1], p[2]);
}

bool near_color(const std::uint8_t* px, const Color& c, int tol) {
  const int want[3] = {int(std::lround(c.r * 255)), int(std::lround(c.g * 255)),
                       int(std::lround(c.b * 255))};
  for (int k = 0; k < 3; ++k)
    if (std::abs(int(px[k]) - want[k]) > tol) return false;
  return true;
}

int run(const std::string& command) {
  const int rc = std::system(command.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST_CASE("render: icosphere silhouette covers pi r^2 pixels", "[render]") {
  const double radius = 2.0;
  const Mesh mesh = make_icosphere(radius, 5);
  RenderParams params;
  params.width = params.height = 300;
  params.margin = 0.1;
  params.ambient = 1.0;  // flat colour: coverage = (background - pixel) / (background - grey)
  Scene scene;
  scene.meshes.push_back({&mesh, {}, {}});
  for (const char* view : {"side", "top", "1,2,3"}) {
    INFO("view " << view);
    params.view = parse_view(view);
    const Image img = render_scene(scene, params);
    REQUIRE(img.width == 300);
    REQUIRE(img.height == 300);
    const double scale =
        fit_cameras({&mesh}, {Viewport{0, 0, 300, 300}}, params.view, params.margin)[0].scale_;
    const double grey = img.pixel(150, 150)[0];  // centre: inside the disc
    REQUIRE(grey < 240);
    double covered = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) covered += (255.0 - img.pixel(x, y)[0]) / (255.0 - grey);
    const double expected = M_PI * radius * radius * scale * scale;
    CHECK(covered == Approx(expected).epsilon(0.02));
    // The disc spans the fitted viewport less the margins: its radius is about 120 pixels.
    CHECK(radius * scale == Approx(120).epsilon(0.03));
  }
}

TEST_CASE("render: background where nothing is", "[render]") {
  const Mesh mesh = make_icosphere(1.0, 3);
  RenderParams params;
  params.width = 200;
  params.height = 100;
  params.background = parse_color("#102030");
  Scene scene;
  scene.meshes.push_back({&mesh, {}, {}});
  const Image img = render_scene(scene, params);
  for (auto [x, y] : {std::pair<int, int>{0, 0}, {199, 0}, {0, 99}, {199, 99}, {20, 50}, {180, 50}}) {
    INFO("pixel " << x << ", " << y);
    CHECK(near_color(img.pixel(x, y), params.background, 0));
  }
  CHECK(!near_color(img.pixel(100, 50), params.background, 10));
}

TEST_CASE("render: a marked point's colour appears where it projects", "[render]") {
  const Mesh mesh = make_icosphere(1.0, 4);
  RenderParams params;
  params.width = params.height = 200;
  params.marker_radius = 6;
  params.view = parse_view("side");  // eye +x
  const Camera cam =
      fit_cameras({&mesh}, {Viewport{0, 0, 200, 200}}, params.view, params.margin)[0];
  // In front (nearest the eye), and behind (x < 0), off centre.
  const int front = extreme_vertex(mesh, Eigen::Vector3d(1, 0.3, 0.2));
  const int back = extreme_vertex(mesh, Eigen::Vector3d(-1, -0.8, -0.5));
  const Color green{0, 1, 0}, magenta{1, 0, 1};
  Scene scene;
  scene.meshes.push_back({&mesh, {}, {{front, MarkKind::Max, green}, {back, MarkKind::Min, magenta}}});
  const Eigen::Vector3d pf = cam.project(pos(mesh, front)), pb = cam.project(pos(mesh, back));
  REQUIRE((pf.head<2>() - pb.head<2>()).norm() > 20);

  params.hidden = HiddenMarks::Omit;
  Image img = render_scene(scene, params);
  CHECK(near_color(img.pixel(int(pf.x()), int(pf.y())), green, 2));
  CHECK(!near_color(img.pixel(int(pb.x()), int(pb.y())), magenta, 60));
  // The dark outline surrounds the fill.
  int darkest = 3 * 255;
  for (int dx = 5; dx <= 9; ++dx) {
    const std::uint8_t* ring = img.pixel(int(pf.x()) + dx, int(pf.y()));
    darkest = std::min(darkest, int(ring[0]) + ring[1] + ring[2]);
  }
  CHECK(darkest < 3 * 40);

  params.hidden = HiddenMarks::Show;
  img = render_scene(scene, params);
  CHECK(near_color(img.pixel(int(pb.x()), int(pb.y())), magenta, 2));

  params.hidden = HiddenMarks::Dim;  // blended: between the surface and the mark's colour
  img = render_scene(scene, params);
  const std::uint8_t* dim = img.pixel(int(pb.x()), int(pb.y()));
  CHECK(!near_color(dim, magenta, 30));
  CHECK(int(dim[0]) > int(dim[1]) + 20);  // magenta shows through
}

TEST_CASE("render: a link joins the marks of two meshes", "[render]") {
  const Mesh a = make_icosphere(1.0, 3), b = make_icosphere(1.0, 3);
  RenderParams params;
  params.width = 400;
  params.height = 200;
  params.view = parse_view("side");
  params.line_width = 4;
  const int va = extreme_vertex(a, Eigen::Vector3d(1, 0, 0));
  const Color c = pair_color(0);
  Scene scene;
  scene.meshes.push_back({&a, {}, {{va, MarkKind::Max, c}}});
  scene.meshes.push_back({&b, {}, {{va, MarkKind::Max, c}}});
  scene.links.push_back({0, 0, Color{0, 0, 1}});
  const Image img = render_scene(scene, params);
  const auto cams = fit_cameras({&a, &b}, {Viewport{0, 0, 200, 200}, Viewport{200, 0, 200, 200}},
                                params.view, params.margin);
  const Eigen::Vector3d pa = cams[0].project(pos(a, va)), pb = cams[1].project(pos(b, va));
  CHECK(pb.x() - pa.x() == Approx(200).margin(1e-6));
  // Between the spheres (background otherwise) the line is drawn in its colour.
  CHECK(near_color(img.pixel(200, int(pa.y())), Color{0, 0, 1}, 2));
  CHECK(near_color(img.pixel(200, int(pa.y()) + 30), params.background, 0));
  CHECK(near_color(img.pixel(int(pa.x()), int(pa.y())), c, 2));
  CHECK(near_color(img.pixel(int(pb.x()), int(pb.y())), c, 2));
}

TEST_CASE("render: same scene, same bytes", "[render]") {
  const Mesh mesh = make_torus(2, 0.7, 48, 24);
  std::vector<double> f;
  for (auto vh : mesh.vertices()) f.push_back(mesh.point(vh)[2]);
  Scene scene;
  scene.meshes.push_back({&mesh, field_colors(f, symmetric_range(f, 98)), {{0, MarkKind::Min, mark_color(MarkKind::Min)}}});
  scene.color_bar = true;
  RenderParams params;
  params.width = 320;
  params.height = 240;
  params.view = parse_view("1,1,1");
  const std::string png1 = encode_png(render_scene(scene, params));
  const std::string png2 = encode_png(render_scene(scene, params));
  REQUIRE(png1.size() > 8);
  CHECK(png1.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  CHECK(png1 == png2);
}

TEST_CASE("render: colour maps and ranges", "[render]") {
  const Color w = diverging_color(0), lo = diverging_color(-1), hi = diverging_color(5);
  CHECK(w.r > 0.9f);
  CHECK(w.g > 0.9f);
  CHECK(lo.b > lo.r + 0.4f);
  CHECK(hi.r > hi.b + 0.4f);
  std::vector<double> f;
  for (int i = 0; i <= 100; ++i) f.push_back(i % 2 ? -i : i);  // |f| = 0..100
  const FieldRange r = symmetric_range(f, 98);
  CHECK(r.hi == Approx(98));
  CHECK(r.lo == Approx(-98));
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < i; ++j) {
      const Color a = pair_color(i), b = pair_color(j);
      CHECK(std::fabs(a.r - b.r) + std::fabs(a.g - b.g) + std::fabs(a.b - b.b) > 0.1f);
    }
  CHECK_THROWS_AS(parse_color("nope"), pfc::Error);
  CHECK_THROWS_AS(parse_view("sideways"), pfc::Error);
  CHECK(parse_color("#ff8000").g == Approx(128 / 255.0));
}

TEST_CASE("render: pfc-render command line", "[render][cli]") {
  const std::string bin = std::string(PFC_BIN_DIR) + "/pfc-render";
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("pfc_render_cli_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  CHECK(run(bin + " --help > /dev/null") == 0);
  CHECK(run(bin + " field --help > /dev/null") == 0);
  CHECK(run(bin + " 2> /dev/null") == 2);
  CHECK(run(bin + " field --no-such-flag 2> /dev/null") == 2);
  CHECK(run(bin + " field " + dir + "/missing.ply -o " + dir + "/x.png 2> " + dir + "/err.txt") == 1);
  CHECK(read_file(dir + "/err.txt").rfind("pfc-render: error: ", 0) == 0);

  const Mesh mesh = make_icosphere(1.0, 3);
  std::vector<double> f;
  for (auto vh : mesh.vertices()) f.push_back(mesh.point(vh)[0] * mesh.point(vh)[1]);
  write_mesh_ply(dir + "/s.ply", mesh, {{"gauss_curv", f}}, "gauss_curv", false);
  REQUIRE(run(bin + " -q field " + dir + "/s.ply --size 64x48 -o " + dir + "/a.png --ply " + dir +
              "/a.ply") == 0);
  REQUIRE(run(bin + " -q field --size 64x48 < " + dir + "/s.ply > " + dir + "/b.png") == 0);
  CHECK(read_file(dir + "/a.png") == read_file(dir + "/b.png"));
  CHECK(read_file(dir + "/a.ply").rfind("ply\n", 0) == 0);
  CHECK(run(bin + " -q field --field nope " + dir + "/s.ply -o " + dir + "/c.png 2> /dev/null") == 1);
  CHECK(run(bin + " -q field --size 12 " + dir + "/s.ply -o " + dir + "/c.png 2> /dev/null") == 1);
  CHECK(!std::filesystem::exists(dir + "/c.png"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("render: marks and links of a matches file, coloured by evaluation", "[render]") {
  Matches m;
  m.stage = "sigma3";
  for (int i = 0; i < 3; ++i) {
    pfc::Feature f;
    f.vertex = 10 + i;
    f.type = i == 1 ? FeatureType::Min : FeatureType::Max;
    m.a.features.push_back(f);
    f.vertex = 20 + i;
    m.b.features.push_back(f);
  }
  for (int i = 0; i < 3; ++i) {
    MatchPair p;
    p.pair = FeaturePair{i, 2 - i};
    m.pairs.push_back(p);
  }
  MatchMarks mm = marks_from_matches(m, nullptr, "");
  REQUIRE(mm.a.size() == 3);
  CHECK(mm.a[0].vertex == 10);
  CHECK(mm.b[0].vertex == 22);
  CHECK(mm.a[1].kind == MarkKind::Min);
  CHECK(mm.links[2].color.r == pair_color(2).r);
  json ev = {{"pairs", json::array()}};
  const char* cls[] = {"correct", "symmetric", "mismatch"};
  for (int i = 0; i < 3; ++i)
    ev["pairs"].push_back({{"vertex_a", 10 + i}, {"vertex_b", 22 - i}, {"class", cls[i]}});
  mm = marks_from_matches(m, &ev, "ev.json");
  CHECK(mm.links[0].color.g == class_color("correct").g);
  CHECK(mm.links[1].color.g == class_color("symmetric").g);
  CHECK(mm.links[2].color.r == class_color("mismatch").r);
  CHECK(mm.a[0].color.r == pair_color(0).r);  // marks keep the pair's hue
  ev["pairs"][1]["vertex_b"] = 5;
  CHECK_THROWS_AS(marks_from_matches(m, &ev, "ev.json"), pfc::Error);
  ev["pairs"].erase(1);
  CHECK_THROWS_AS(marks_from_matches(m, &ev, "ev.json"), pfc::Error);
}
