// Tests of common/render/render.h on scenes built in code, and of pfc-render's command line.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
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

namespace {

// A dense map between `a` and `b` sending vertex j of b to vertex image[j] of
// a (as the corner of a face holding it), and a to b by vertex id.
DenseMap vertex_map_between(const Mesh& a, const Mesh& b, const std::vector<int>& image) {
  DenseMap m;
  m.a = mesh_info(a);
  m.b = mesh_info(b);
  m.orientation = "direct";
  const auto tri = mesh_triangles(a);
  std::vector<SurfacePoint> corner(a.n_vertices());
  for (size_t f = 0; f < tri.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      corner[tri[f][k]] = {tri[f][k], static_cast<int>(f), {0, 0, 0}};
      corner[tri[f][k]].bary[k] = 1;
    }
  for (int v : image) m.b_to_a.push_back(corner[v]);
  for (size_t v = 0; v < a.n_vertices(); ++v) m.a_to_b.push_back({static_cast<int>(v % b.n_vertices()), 0, {1, 0, 0}});
  return m;
}

}  // namespace

TEST_CASE("render: transfer colours b through the map, by barycentric blend", "[render][transfer]") {
  const Mesh a = make_ellipsoid(1.5, 1.0, 0.7, 3);
  const TransferPattern pat = transfer_pattern(a, 8);
  CHECK(pat.longest == Approx(3.0));
  CHECK(pat.extent.x() == Approx(1.0));
  const auto ua = transfer_coordinates(a, pat);
  // The pattern: the base colour follows the position, alternate cells darker.
  const Color lo = pattern_color(Eigen::Vector3d(0.01, 0.01, 0.01), pat);
  const Color next = pattern_color(Eigen::Vector3d(0.01 + 1.0 / 8, 0.01, 0.01), pat);
  CHECK(next.r < lo.r + 0.85f * 0.125f);  // darker cell
  CHECK(lo.r == Approx(0.15 + 0.85 * 0.01).epsilon(0.01));
  // A face's barycentric blend of its corners' coordinates.
  const auto tri = mesh_triangles(a);
  const SurfacePoint mid{tri[5][0], 5, {0.2, 0.3, 0.5}};
  const auto ub = coordinates_through_map(ua, tri, {mid});
  const Eigen::Vector3d want = 0.2 * ua[tri[5][0]] + 0.3 * ua[tri[5][1]] + 0.5 * ua[tri[5][2]];
  CHECK((ub[0] - want).norm() < 1e-12);
  CHECK_THROWS_AS(coordinates_through_map(ua, tri, {{0, static_cast<int>(tri.size()), {1, 0, 0}}}), Error);

  // The scene: b's vertex j gets the colour of a's vertex image[j].
  const Mesh b = make_ellipsoid(1.5, 1.0, 0.7, 2);
  std::vector<int> image;
  for (size_t j = 0; j < b.n_vertices(); ++j) image.push_back(static_cast<int>((j * 7) % a.n_vertices()));
  const Scene scene = run_render_transfer(vertex_map_between(a, b, image), "m.json", a, b, 8);
  REQUIRE(scene.meshes.size() == 2);
  REQUIRE(scene.meshes[1].colors.size() == b.n_vertices());
  for (size_t j = 0; j < b.n_vertices(); j += 17) {
    const Color want_c = scene.meshes[0].colors[image[j]];
    CHECK(scene.meshes[1].colors[j].r == want_c.r);
    CHECK(scene.meshes[1].colors[j].g == want_c.g);
    CHECK(scene.meshes[1].colors[j].b == want_c.b);
  }
  // A map made for other meshes is refused.
  CHECK_THROWS_AS(run_render_transfer(vertex_map_between(a, b, image), "m.json", b, b, 8), Error);
}

TEST_CASE("render: the transfer picture of the identity shows b as a", "[render][transfer]") {
  const Mesh a = make_ellipsoid(1.5, 1.0, 0.7, 3);
  std::vector<int> identity;
  for (size_t j = 0; j < a.n_vertices(); ++j) identity.push_back(static_cast<int>(j));
  RenderParams p;
  p.width = 200;
  p.height = 100;
  p.view = parse_view("top");
  const Image same = render_scene(run_render_transfer(vertex_map_between(a, a, identity), "m.json", a, a, 6), p);
  // Left half (a) and right half (b) are the same picture.
  int differ = 0, coloured = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) {
      const std::uint8_t* l = same.pixel(x, y);
      const std::uint8_t* r = same.pixel(x + 100, y);
      coloured += !(l[0] == 255 && l[1] == 255 && l[2] == 255);
      for (int k = 0; k < 3; ++k) differ += std::abs(int(l[k]) - int(r[k])) > 2;
    }
  CHECK(coloured > 2000);
  CHECK(differ == 0);
  // Through the mirror x -> -x, b's picture is a's mirrored: many pixels differ.
  std::vector<int> mirror(a.n_vertices());
  std::map<std::array<long, 3>, int> at;
  auto key = [](const Mesh::Point& q) {
    return std::array<long, 3>{std::lround(q[0] * 1e6), std::lround(q[1] * 1e6), std::lround(q[2] * 1e6)};
  };
  for (auto vh : a.vertices()) at[key(a.point(vh))] = vh.idx();
  for (auto vh : a.vertices()) {
    Mesh::Point q = a.point(vh);
    q[0] = -q[0];
    mirror[vh.idx()] = at.at(key(q));
  }
  const Image flipped = render_scene(run_render_transfer(vertex_map_between(a, a, mirror), "m.json", a, a, 6), p);
  int differ_flip = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x)
      differ_flip += std::abs(int(flipped.pixel(x, y)[0]) - int(flipped.pixel(x + 100, y)[0])) > 20;
  CHECK(differ_flip > coloured / 4);
}

TEST_CASE("render: pfc-render transfer draws a PNG and refuses a map of other meshes", "[render][transfer][cli]") {
  const std::string bin = std::string(PFC_BIN_DIR) + "/pfc-render";
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("pfc_render_transfer_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  const Mesh a = make_ellipsoid(1.5, 1.0, 0.7, 2), b = make_ellipsoid(1.5, 1.0, 0.6, 2);
  write_mesh(dir + "/a.off", a);
  write_mesh(dir + "/b.off", b);
  std::vector<int> identity;
  for (size_t j = 0; j < b.n_vertices(); ++j) identity.push_back(static_cast<int>(j));
  write_map(dir + "/map.json", vertex_map_between(a, b, identity), Producer{"test", {}, json::object()});
  CHECK(run(bin + " transfer --help > /dev/null") == 0);
  REQUIRE(run(bin + " -q transfer " + dir + "/map.json --mesh-a " + dir + "/a.off --mesh-b " + dir +
              "/b.off --size 160x80 -o " + dir + "/t.png") == 0);
  CHECK(read_file(dir + "/t.png").substr(1, 3) == "PNG");
  CHECK(run(bin + " -q transfer " + dir + "/map.json --mesh-a " + dir + "/b.off --mesh-b " + dir +
            "/b.off -o " + dir + "/bad.png 2> " + dir + "/err.txt") == 1);
  const std::string err = read_file(dir + "/err.txt");
  CHECK(err.rfind("pfc-render: error: ", 0) == 0);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK(!std::filesystem::exists(dir + "/bad.png"));
  std::filesystem::remove_all(dir);
}
