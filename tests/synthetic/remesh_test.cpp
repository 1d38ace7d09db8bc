// Tests of common/remesh and pfc-remesh: Loop counts, topology, geometry and
// numbering on built shapes; decimation and transfer maps; the command line;
// the TOSCA cat pair when the data is there.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "io/atomic_file.h"
#include "synthetic/degrade.h"
#include "core/error.h"
#include "eval/evaluate.h"
#include "core/mesh.h"
#include "io/mesh_io.h"
#include "synthetic/remesh.h"
#include "synthetic/shape.h"
#include "test_support.h"

#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>

namespace {

using pfc::Mesh;
using Tri = std::array<int, 3>;

std::vector<Tri> face_list(const Mesh& mesh) {
  std::vector<Tri> out;
  for (auto fh : mesh.faces()) {
    Tri t{};
    int k = 0;
    for (auto vh : mesh.fv_range(fh)) t[k++] = vh.idx();
    out.push_back(t);
  }
  return out;
}

int n_boundary_edges(const Mesh& mesh) {
  int n = 0;
  for (auto eh : mesh.edges())
    if (mesh.is_boundary(eh)) ++n;
  return n;
}

Mesh loop(const Mesh& mesh, int levels) {
  pfc::LoopParams p;
  p.levels = levels;
  return pfc::loop_subdivide(mesh, p);
}

// Largest |r - 1| over the vertices and face centroids (the flat faces count).
double sphere_deviation(const Mesh& mesh) {
  double d = 0;
  for (auto vh : mesh.vertices()) d = std::max(d, std::abs(mesh.point(vh).norm() - 1.0));
  for (auto fh : mesh.faces()) {
    Mesh::Point c(0, 0, 0);
    for (auto vh : mesh.fv_range(fh)) c += mesh.point(vh) / 3.0;
    d = std::max(d, std::abs(c.norm() - 1.0));
  }
  return d;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("pfc_remesh_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string bytes_of(const Mesh& mesh, const std::string& ext) {
  const std::string path = temp_path("bytes." + ext);
  pfc::write_mesh(path, mesh);
  std::string b = pfc::read_file(path);
  std::filesystem::remove(path);
  return b;
}

using pfc_test::data_available;

// The refusal contract: exit `code`, one line "pfc-remesh: <kind>...", no output, no .tmp.
void check_refused(const pfc_test::RunResult& r, int code, const std::string& dir, const std::string& out,
                   const std::string& where = "") {
  INFO("stderr: " << r.err);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.signal == 0);
  CHECK(r.code == code);
  const auto lines = pfc_test::lines_of(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].rfind(code == 1 ? "pfc-remesh: error: " : "pfc-remesh: usage error: ", 0) == 0);
  if (!where.empty()) CHECK(lines[0].find(where) != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir + "/" + out));
  CHECK_FALSE(pfc_test::tmp_left(dir));
}

}  // namespace

TEST_CASE("remesh: Loop on closed meshes gives V + E vertices, 4F faces per level and keeps Euler", "[remesh]") {
  for (const Mesh& base : {pfc::make_icosphere(1.0, 1), pfc::make_torus(2.0, 0.7, 12, 8)}) {
    const int chi = pfc::euler_characteristic(base);
    Mesh prev = base;
    for (int level = 1; level <= 3; ++level) {
      INFO("level " << level);
      const Mesh m = loop(base, level);
      CHECK(m.n_vertices() == prev.n_vertices() + prev.n_edges());
      CHECK(m.n_faces() == 4 * prev.n_faces());
      CHECK(m.n_edges() == 2 * prev.n_edges() + 3 * prev.n_faces());
      CHECK(pfc::euler_characteristic(m) == chi);
      CHECK(n_boundary_edges(m) == 0);
      CHECK(pfc::loop_vertex_count(base, level) == static_cast<std::int64_t>(m.n_vertices()));
      prev = m;
    }
  }
  const Mesh ico = pfc::make_icosphere(1.0, 0);
  CHECK(loop(ico, 0).n_vertices() == 12);
  CHECK(face_list(loop(ico, 0)) == face_list(ico));
}

TEST_CASE("remesh: Loop of an icosphere stays close to the sphere, closer from a finer one, and converges", "[remesh]") {
  // Loop is approximating: the surface shrinks by O(h^2) of the coarse edge h, so
  // more levels converge to the limit surface rather than to the sphere; a finer
  // icosphere gives a surface about 4x closer per halving of h.
  double prev_dev = 1e9;
  for (int s = 1; s <= 3; ++s) {
    const Mesh coarse = pfc::make_icosphere(1.0, s);
    const double h = pfc::mean_edge_length(coarse);
    const Mesh fine = loop(coarse, 3);
    const double dev = sphere_deviation(fine);
    INFO("icosphere " << s << ": h " << h << ", deviation " << dev);
    CHECK(dev < 0.5 * h * h);
    CHECK(dev < prev_dev / 3);  // about 4x closer per halving of h
    prev_dev = dev;
  }
  // Convergence: the moves of the original vertices shrink level by level (x ~1/4).
  const Mesh coarse = pfc::make_icosphere(1.0, 2);
  std::vector<Mesh> levels;
  for (int l = 0; l <= 4; ++l) levels.push_back(loop(coarse, l));
  double prev_move = 1e9;
  for (int l = 1; l <= 4; ++l) {
    double move = 0;
    for (auto vh : coarse.vertices())
      move = std::max(move, (levels[l].point(vh) - levels[l - 1].point(vh)).norm());
    INFO("level " << l << ": largest move " << move);
    CHECK(move < 0.5 * prev_move);
    prev_move = move;
  }
  // Loop approximates: the limit surface lies a little inside the input's vertices, its
  // deviation from the sphere converges to well under twice the flat mesh's faceting error.
  CHECK(sphere_deviation(levels[4]) < 2 * sphere_deviation(coarse));
  CHECK(sphere_deviation(levels[4]) - sphere_deviation(levels[3]) < 0.1 * sphere_deviation(coarse));
}

TEST_CASE("remesh: Loop numbering depends on the faces only: two poses get identical face lists", "[remesh]") {
  const Mesh a = pfc::make_creature(0, 2);
  const Mesh b = pfc::make_creature(2, 2);
  Mesh c = a;
  pfc::jitter(c, 0.3, 7);
  REQUIRE(face_list(a) == face_list(b));
  for (int level = 1; level <= 2; ++level) {
    const Mesh la = loop(a, level), lb = loop(b, level), lc = loop(c, level);
    CHECK(face_list(la) == face_list(lb));
    CHECK(face_list(la) == face_list(lc));
    CHECK(la.n_vertices() == lb.n_vertices());
    bool moved = false;
    for (auto vh : la.vertices()) moved = moved || (la.point(vh) - lb.point(vh)).norm() > 1e-3;
    CHECK(moved);  // the positions are the poses' own
  }
  // Original vertices keep their ids: face 4f's first corner is corner 0 of face f, etc.
  const Mesh l1 = loop(a, 1);
  const auto f0 = face_list(a), f1 = face_list(l1);
  for (size_t f = 0; f < f0.size(); ++f)
    for (int k = 0; k < 3; ++k) REQUIRE(f1[4 * f + k][0] == f0[f][k]);
  // The even rule at a valence-5 vertex of the icosahedron: beta = (5/8 - (3/8 + cos(72 deg)/4)^2) / 5.
  const Mesh ico = pfc::make_icosphere(1.0, 0);
  const Mesh ico1 = loop(ico, 1);
  Mesh::Point sum(0, 0, 0);
  int n = 0;
  for (auto w : ico.vv_range(Mesh::VertexHandle(0))) {
    sum += ico.point(w);
    ++n;
  }
  REQUIRE(n == 5);
  const double cc = 3.0 / 8.0 + std::cos(2 * M_PI / 5) / 4, beta = (5.0 / 8.0 - cc * cc) / 5;
  const Mesh::Point want = ico.point(Mesh::VertexHandle(0)) * (1 - 5 * beta) + sum * beta;
  CHECK((ico1.point(Mesh::VertexHandle(0)) - want).norm() < 1e-12);
}

TEST_CASE("remesh: Loop output is byte-identical for the same input", "[remesh]") {
  const Mesh a = pfc::make_creature(1, 2);
  for (const char* ext : {"off", "ply"}) {
    INFO(ext);
    CHECK(bytes_of(loop(a, 2), ext) == bytes_of(loop(a, 2), ext));
  }
}

TEST_CASE("remesh: Loop on meshes with boundaries (a grid, a holed sphere) keeps creases and topology", "[remesh]") {
  const Mesh grid = pfc::make_grid(1.0, 5);
  const Mesh g2 = loop(grid, 2);
  CHECK(static_cast<std::int64_t>(g2.n_vertices()) == pfc::loop_vertex_count(grid, 2));
  CHECK(pfc::euler_characteristic(g2) == 1);
  CHECK(n_boundary_edges(g2) == 4 * n_boundary_edges(grid));
  for (auto vh : g2.vertices()) {
    const auto p = g2.point(vh);
    REQUIRE(std::abs(p[2]) < 1e-12);  // flat stays flat
    REQUIRE(p[0] >= -1e-12);
    REQUIRE(p[0] <= 1 + 1e-12);
    REQUIRE(p[1] >= -1e-12);
    REQUIRE(p[1] <= 1 + 1e-12);
  }
  // On a straight boundary side, vertices stay on it (crease rule); interior grid vertices stay put.
  const Mesh g1 = loop(grid, 1);
  for (auto vh : grid.vertices()) {
    const auto p = grid.point(vh), q = g1.point(vh);
    const bool corner = (p[0] == 0 || p[0] == 1) && (p[1] == 0 || p[1] == 1);
    if (corner) continue;
    if (p[1] == 0) CHECK(q[1] == Approx(0.0).margin(1e-12));
    if (!grid.is_boundary(vh)) CHECK((q - p).norm() < 1e-12);
  }
  // A holed sphere.
  pfc::DegradeParams dp;
  dp.type = pfc::DegradeType::Holes;
  dp.hole_count = 5;
  const Mesh holed = pfc::degrade(pfc::make_icosphere(1.0, 3), dp).mesh;
  REQUIRE(n_boundary_edges(holed) > 0);
  const Mesh h2 = loop(holed, 2);
  CHECK(pfc::euler_characteristic(h2) == pfc::euler_characteristic(holed));
  CHECK(n_boundary_edges(h2) == 4 * n_boundary_edges(holed));
  CHECK(sphere_deviation(h2) < 0.05);
}

TEST_CASE("remesh: Loop gives the points of OpenMesh's LoopT, with and without boundary", "[remesh]") {
  pfc::DegradeParams dp;
  dp.type = pfc::DegradeType::Holes;
  dp.hole_count = 3;
  for (const Mesh& base : {pfc::make_icosphere(1.0, 1), pfc::degrade(pfc::make_icosphere(1.0, 2), dp).mesh}) {
    const Mesh mine = loop(base, 2);
    Mesh ref = base;
    OpenMesh::Subdivider::Uniform::LoopT<Mesh, double> subdivider;
    subdivider.attach(ref);
    subdivider(2);
    subdivider.detach();
    REQUIRE(mine.n_vertices() == ref.n_vertices());
    for (auto vh : base.vertices())  // both keep the original ids
      REQUIRE((mine.point(vh) - ref.point(vh)).norm() < 1e-12);
    double worst = 0;  // every point of mine is one of LoopT's (another numbering)
    for (auto vh : mine.vertices()) {
      double best = 1e300;
      for (auto wh : ref.vertices()) best = std::min(best, (mine.point(vh) - ref.point(wh)).sqrnorm());
      worst = std::max(worst, best);
    }
    CHECK(std::sqrt(worst) < 1e-12);
  }
}

TEST_CASE("remesh: the subdivided mesh has the halfedge structure add_face builds", "[remesh]") {
  pfc::DegradeParams dp;
  dp.type = pfc::DegradeType::Holes;
  dp.hole_count = 4;
  Mesh with_isolated = pfc::make_icosphere(1.0, 1);
  with_isolated.add_vertex(Mesh::Point(3, 0, 0));
  for (const Mesh& base : {pfc::make_icosphere(1.0, 1), pfc::make_grid(1.0, 4),
                           pfc::degrade(pfc::make_icosphere(1.0, 2), dp).mesh, with_isolated}) {
    const Mesh m = loop(base, 2);
    Mesh ref;
    for (auto vh : m.vertices()) ref.add_vertex(m.point(vh));
    for (const Tri& t : face_list(m))
      REQUIRE(ref.add_face(Mesh::VertexHandle(t[0]), Mesh::VertexHandle(t[1]), Mesh::VertexHandle(t[2])).is_valid());
    REQUIRE(m.n_edges() == ref.n_edges());
    REQUIRE(m.n_halfedges() == ref.n_halfedges());
    for (auto fh : m.faces()) {
      std::vector<int> a, b;
      for (auto h : m.fh_range(fh)) a.push_back(h.idx());
      for (auto h : ref.fh_range(Mesh::FaceHandle(fh.idx()))) b.push_back(h.idx());
      REQUIRE(a == b);
    }
    for (auto h : m.halfedges()) {
      REQUIRE(m.next_halfedge_handle(m.prev_halfedge_handle(h)) == h);
      REQUIRE(m.to_vertex_handle(h) == m.from_vertex_handle(m.next_halfedge_handle(h)));
      REQUIRE(m.to_vertex_handle(h) == ref.to_vertex_handle(h));
      REQUIRE(m.is_boundary(h) == ref.is_boundary(h));
    }
    for (auto vh : m.vertices()) {
      REQUIRE(m.is_boundary(vh) == ref.is_boundary(vh));
      REQUIRE(m.valence(vh) == ref.valence(vh));
    }
    CHECK(pfc::euler_characteristic(m) == pfc::euler_characteristic(base));
  }
}

TEST_CASE("remesh: Loop refuses negative levels and results above the vertex limit", "[remesh]") {
  const Mesh ico = pfc::make_icosphere(1.0, 1);
  pfc::LoopParams p;
  p.levels = -1;
  CHECK_THROWS_AS(pfc::loop_subdivide(ico, p), pfc::Error);
  p.levels = 3;
  p.max_vertices = 1000;
  CHECK_THROWS_WITH(pfc::loop_subdivide(ico, p), Catch::Contains("limit"));
  p.max_vertices = pfc::loop_vertex_count(ico, 3);
  CHECK(pfc::loop_subdivide(ico, p).n_vertices() == static_cast<size_t>(p.max_vertices));
}

TEST_CASE("remesh: decimation reaches the target, keeps positions, Euler characteristic and a valid map", "[remesh]") {
  struct Case {
    Mesh mesh;
    int target;
  };
  const std::vector<Case> cases = {{pfc::make_icosphere(1.0, 4), 500},
                                   {pfc::make_torus(2.0, 0.7, 48, 24), 300},
                                   {pfc::make_creature(1, 4), 1000},
                                   {pfc::make_grid(1.0, 30), 200}};
  for (const Case& c : cases) {
    INFO(c.mesh.n_vertices() << " -> " << c.target);
    pfc::DecimateParams p;
    p.target_vertices = c.target;
    const pfc::Decimated d = pfc::decimate(c.mesh, p);
    CHECK(std::abs(static_cast<int>(d.mesh.n_vertices()) - c.target) <= 3);
    CHECK(pfc::euler_characteristic(d.mesh) == pfc::euler_characteristic(c.mesh));
    REQUIRE(d.vertex_map.size() == d.mesh.n_vertices());
    for (size_t i = 0; i < d.vertex_map.size(); ++i) {
      REQUIRE(d.vertex_map[i] >= 0);
      REQUIRE(d.vertex_map[i] < static_cast<int>(c.mesh.n_vertices()));
      if (i > 0) REQUIRE(d.vertex_map[i] > d.vertex_map[i - 1]);
      REQUIRE(d.mesh.point(Mesh::VertexHandle(static_cast<int>(i))) ==
              c.mesh.point(Mesh::VertexHandle(d.vertex_map[i])));
    }
    // Same input, same output.
    const pfc::Decimated again = pfc::decimate(c.mesh, p);
    CHECK(again.vertex_map == d.vertex_map);
    CHECK(face_list(again.mesh) == face_list(d.mesh));
  }
  // The decimated sphere is still a sphere (quadrics keep the shape).
  pfc::DecimateParams p;
  p.target_vertices = 200;
  CHECK(sphere_deviation(pfc::decimate(pfc::make_icosphere(1.0, 4), p).mesh) < 0.1);
  // A target at or above the size keeps the mesh.
  p.target_vertices = 5000;
  const Mesh ico = pfc::make_icosphere(1.0, 2);
  const pfc::Decimated same = pfc::decimate(ico, p);
  CHECK(same.mesh.n_vertices() == ico.n_vertices());
  CHECK(face_list(same.mesh) == face_list(ico));
  p.target_vertices = 3;
  CHECK_THROWS_AS(pfc::decimate(ico, p), pfc::Error);
}

namespace {
// The mirror x -> -x of a mesh symmetric under it, by brute force: vertex i -> j.
std::vector<int> mirror_map(const Mesh& m) {
  std::vector<int> out(m.n_vertices(), -1);
  for (auto a : m.vertices()) {
    Mesh::Point q = m.point(a);
    q[0] = -q[0];
    double best = 1e300;
    for (auto b : m.vertices()) {
      const double d = (m.point(b) - q).sqrnorm();
      if (d < best) {
        best = d;
        out[static_cast<size_t>(a.idx())] = b.idx();
      }
    }
  }
  return out;
}
}  // namespace

TEST_CASE("remesh: a symmetry map carried through Loop maps every vertex to its mirror image", "[remesh]") {
  const Mesh ico = pfc::make_icosphere(1.0, 2);
  const std::vector<int> sym = mirror_map(ico);
  for (size_t i = 0; i < sym.size(); ++i) {
    const auto p = ico.point(Mesh::VertexHandle(static_cast<int>(i)));
    const auto q = ico.point(Mesh::VertexHandle(sym[i]));
    REQUIRE(std::abs(p[0] + q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) < 1e-9);  // really symmetric
  }
  pfc::LoopParams lp;
  lp.levels = 2;
  const Mesh fine = pfc::loop_subdivide(ico, lp);
  const std::vector<int> fine_sym = pfc::loop_subdivide_map(ico, sym, 2);
  REQUIRE(fine_sym.size() == fine.n_vertices());
  for (size_t i = 0; i < fine_sym.size(); ++i) {
    INFO("vertex " << i);
    REQUIRE(fine_sym[i] >= 0);
    const auto p = fine.point(Mesh::VertexHandle(static_cast<int>(i)));
    const auto q = fine.point(Mesh::VertexHandle(fine_sym[i]));
    REQUIRE(std::abs(p[0] + q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) < 1e-9);
  }
  // The identity stays the identity; -1 stays -1 and spreads to the edges it touches.
  std::vector<int> id(ico.n_vertices());
  for (size_t i = 0; i < id.size(); ++i) id[i] = static_cast<int>(i);
  const std::vector<int> fine_id = pfc::loop_subdivide_map(ico, id, 1);
  for (size_t i = 0; i < fine_id.size(); ++i) REQUIRE(fine_id[i] == static_cast<int>(i));
  id[0] = -1;
  const std::vector<int> holed = pfc::loop_subdivide_map(ico, id, 1);
  CHECK(std::count(holed.begin(), holed.end(), -1) == 1 + static_cast<long>(ico.valence(Mesh::VertexHandle(0))));
  CHECK_THROWS_AS(pfc::loop_subdivide_map(ico, std::vector<int>(3, 0), 1), pfc::Error);
}

TEST_CASE("remesh: a symmetry map restricted to decimated vertices takes the kept image or the nearest", "[remesh]") {
  const Mesh ico = pfc::make_icosphere(1.0, 3);
  const std::vector<int> sym = mirror_map(ico);
  pfc::DecimateParams dp;
  dp.target_vertices = 150;
  const pfc::Decimated d = pfc::decimate(ico, dp);
  const std::vector<int> out = pfc::restrict_map_nearest(ico, sym, d.vertex_map);
  REQUIRE(out.size() == d.vertex_map.size());
  int n_exact = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    const auto target = ico.point(Mesh::VertexHandle(sym[static_cast<size_t>(d.vertex_map[i])]));
    double best = 1e300;
    for (size_t k = 0; k < d.vertex_map.size(); ++k)
      best = std::min(best, (ico.point(Mesh::VertexHandle(d.vertex_map[k])) - target).sqrnorm());
    REQUIRE(out[i] >= 0);
    REQUIRE((ico.point(Mesh::VertexHandle(d.vertex_map[static_cast<size_t>(out[i])])) - target).sqrnorm() == best);
    if (d.vertex_map[static_cast<size_t>(out[i])] == sym[static_cast<size_t>(d.vertex_map[i])]) ++n_exact;
  }
  INFO(n_exact << " of " << out.size() << " images kept exactly");
  CHECK(n_exact > 0);
}

TEST_CASE("remesh: transfer puts the decimated connectivity on another pose", "[remesh]") {
  const Mesh a = pfc::make_creature(0, 4), b = pfc::make_creature(2, 4);
  pfc::DecimateParams p;
  p.target_vertices = 600;
  const pfc::Decimated d = pfc::decimate(a, p);
  const Mesh t = pfc::transfer_connectivity(d.mesh, d.vertex_map, b);
  CHECK(face_list(t) == face_list(d.mesh));
  REQUIRE(t.n_vertices() == d.mesh.n_vertices());
  for (auto vh : t.vertices()) REQUIRE(t.point(vh) == b.point(Mesh::VertexHandle(d.vertex_map[vh.idx()])));
  // Onto pose 0 itself: the decimated mesh back.
  const Mesh t0 = pfc::transfer_connectivity(d.mesh, d.vertex_map, a);
  for (auto vh : t0.vertices()) REQUIRE(t0.point(vh) == d.mesh.point(vh));
  // Mismatched maps are refused.
  std::vector<int> short_map(d.vertex_map.begin(), d.vertex_map.end() - 1);
  CHECK_THROWS_AS(pfc::transfer_connectivity(d.mesh, short_map, b), pfc::Error);
  std::vector<int> bad_map = d.vertex_map;
  bad_map[3] = static_cast<int>(b.n_vertices());
  CHECK_THROWS_AS(pfc::transfer_connectivity(d.mesh, bad_map, b), pfc::Error);
  bad_map[3] = -1;
  CHECK_THROWS_AS(pfc::transfer_connectivity(d.mesh, bad_map, b), pfc::Error);
}

TEST_CASE("remesh: pfc-remesh command line", "[remesh]") {
  using pfc_test::run;
  pfc_test::TempDir dir;
  const std::string tool = pfc_test::bin("remesh");
  pfc::write_mesh(dir.path + "/a.off", pfc::make_creature(0, 3));
  pfc::write_mesh(dir.path + "/b.off", pfc::make_creature(2, 3));
  pfc::write_mesh(dir.path + "/small.off", pfc::make_icosphere(1.0, 1));
  auto ok = [&](const std::vector<std::string>& args, const std::string& out_path = "/dev/null") {
    std::vector<std::string> argv{tool};
    argv.insert(argv.end(), args.begin(), args.end());
    const pfc_test::RunResult r = run(argv, dir.path, 120, out_path);
    INFO("stderr: " << r.err);
    CHECK(r.code == 0);
    return r;
  };
  auto fails = [&](const std::vector<std::string>& args) {
    std::vector<std::string> argv{tool};
    argv.insert(argv.end(), args.begin(), args.end());
    return run(argv, dir.path, 120);
  };
  ok({"--help"});
  ok({"-q", "loop", "--levels", "2", "a.off", "-o", "a.L2.off"});
  const Mesh a = pfc::read_mesh(dir.path + "/a.off");
  const Mesh l2 = pfc::read_mesh(dir.path + "/a.L2.off");
  CHECK(static_cast<std::int64_t>(l2.n_vertices()) == pfc::loop_vertex_count(a, 2));
  ok({"loop", "-q", "-l", "2", "b.off", "-o", "b.L2.ply"});  // -q after the subcommand too
  CHECK(face_list(pfc::read_mesh(dir.path + "/b.L2.ply")) == face_list(l2));
  // stdin equals file input; the same input gives the same bytes.
  ok({"-q", "loop", "a.off", "-o", "s1.off"});
  CHECK(run({"/bin/sh", "-c", tool + " -q loop - -o s2.off < a.off"}, dir.path).code == 0);
  ok({"-q", "loop", "a.off"}, dir.path + "/s3.off");
  CHECK(pfc::read_file(dir.path + "/s1.off") == pfc::read_file(dir.path + "/s2.off"));
  CHECK(pfc::read_file(dir.path + "/s1.off") == pfc::read_file(dir.path + "/s3.off"));
  // With -q, stderr stays empty whatever the output format (OpenMesh's OBJ and
  // STL writers log to stderr unless pfc turns their log off).
  for (const char* out : {"q.obj", "q.stl", "q.ply", "q.off"}) {
    INFO(out);
    CHECK(ok({"-q", "loop", "a.off", "-o", out}).err.empty());
  }

  ok({"-q", "decimate", "--vertices", "500", "a.off", "-o", "a.500.off", "--map", "a.500.map"});
  const Mesh d = pfc::read_mesh(dir.path + "/a.500.off");
  CHECK(std::abs(static_cast<int>(d.n_vertices()) - 500) <= 3);
  const std::vector<int> map = pfc::read_vertex_map(dir.path + "/a.500.map", static_cast<int>(d.n_vertices()),
                                                    static_cast<int>(a.n_vertices()));
  ok({"-q", "transfer", "--like", "a.500.off", "--map", "a.500.map", "b.off", "-o", "b.500.off"});
  const Mesh b = pfc::read_mesh(dir.path + "/b.off");
  const Mesh t = pfc::read_mesh(dir.path + "/b.500.off");
  CHECK(face_list(t) == face_list(d));
  for (auto vh : t.vertices())
    REQUIRE((t.point(vh) - b.point(Mesh::VertexHandle(map[vh.idx()]))).norm() < 1e-6);

  // Usage errors: exit 2, one line.
  check_refused(fails({"loop", "--levels", "-1", "a.off", "-o", "x.off"}), 2, dir.path, "x.off");
  check_refused(fails({"loop", "--levels", "9", "a.off", "-o", "x.off"}), 2, dir.path, "x.off");
  check_refused(fails({"loop", "--levels", "two", "a.off", "-o", "x.off"}), 2, dir.path, "x.off");
  check_refused(fails({"a.off", "-o", "x.off"}), 2, dir.path, "x.off");  // no subcommand
  check_refused(fails({"decimate", "a.off", "-o", "x.off"}), 2, dir.path, "x.off");  // --vertices required
  check_refused(fails({"decimate", "-n", "3", "a.off", "-o", "x.off"}), 2, dir.path, "x.off");
  check_refused(fails({"decimate", "-n", "50", "a.off", "--map", "-"}), 2, dir.path, "x.off");
  check_refused(fails({"transfer", "--like", "a.500.off", "b.off", "-o", "x.off"}), 2, dir.path, "x.off");

  // Data errors: exit 1, one line, no output.
  check_refused(fails({"loop", "missing.off", "-o", "x.off"}), 1, dir.path, "x.off", "missing.off");
  check_refused(fails({"loop", "--levels", "8", "--max-vertices", "1000000", "a.off", "-o", "x.off"}), 1, dir.path,
                "x.off", "limit");
  check_refused(fails({"loop", "--levels", "3", "--max-vertices", "100", "small.off", "-o", "x.off"}), 1,
                dir.path, "x.off", "limit");
  check_refused(fails({"transfer", "--like", "a.500.off", "--map", "none.map", "b.off", "-o", "x.off"}), 1,
                dir.path, "x.off", "none.map");
  // A map with one entry too few / for a mesh other than --like.
  const std::string map_text = pfc::read_file(dir.path + "/a.500.map");
  pfc_test::spit(dir.path + "/short.map", map_text.substr(0, map_text.rfind('\n', map_text.size() - 2) + 1));
  check_refused(fails({"transfer", "--like", "a.500.off", "--map", "short.map", "b.off", "-o", "x.off"}), 1,
                dir.path, "x.off", "short.map");
  // A pose with fewer vertices than the map refers to.
  check_refused(fails({"transfer", "--like", "a.500.off", "--map", "a.500.map", "small.off", "-o", "x.off"}), 1,
                dir.path, "x.off", "a.500.map");
  // A map with -1 entries (from pfc-degrade topology, say).
  std::string with_none = map_text;
  with_none.replace(0, with_none.find('\n'), "-1");
  pfc_test::spit(dir.path + "/none1.map", with_none);
  check_refused(fails({"transfer", "--like", "a.500.off", "--map", "none1.map", "b.off", "-o", "x.off"}), 1,
                dir.path, "x.off", "none1.map");
}

TEST_CASE("remesh: TOSCA cat0 / cat6 series keeps the identity ground truth", "[remesh][tosca]") {
  const std::string dir = pfc_test::data_path("tosca/");
  if (!data_available({dir + "cat0.off", dir + "cat6.off"})) return;
  const Mesh cat0 = pfc::read_mesh(dir + "cat0.off");
  const Mesh cat6 = pfc::read_mesh(dir + "cat6.off");
  REQUIRE(face_list(cat0) == face_list(cat6));
  const Mesh l0 = loop(cat0, 1), l6 = loop(cat6, 1);
  CHECK(l0.n_vertices() == cat0.n_vertices() + cat0.n_edges());
  CHECK(face_list(l0) == face_list(l6));
  CHECK(pfc::euler_characteristic(l0) == pfc::euler_characteristic(cat0));
  pfc::DecimateParams p;
  p.target_vertices = 5000;
  const pfc::Decimated d = pfc::decimate(cat0, p);
  CHECK(std::abs(static_cast<int>(d.mesh.n_vertices()) - 5000) <= 3);
  CHECK(pfc::euler_characteristic(d.mesh) == pfc::euler_characteristic(cat0));
  const Mesh t6 = pfc::transfer_connectivity(d.mesh, d.vertex_map, cat6);
  CHECK(face_list(t6) == face_list(d.mesh));
  // Written and read back, both meshes keep the one face list.
  const std::string p0 = temp_path("cat0.5k.off"), p6 = temp_path("cat6.5k.off");
  pfc::write_mesh(p0, d.mesh);
  pfc::write_mesh(p6, t6);
  const pfc::MeshFile r0 = pfc::read_mesh_file(p0), r6 = pfc::read_mesh_file(p6);
  CHECK(r0.report.n_flipped_faces == 0);
  CHECK(r6.report.n_dropped_faces == 0);
  CHECK(face_list(r0.mesh) == face_list(r6.mesh));
  std::filesystem::remove(p0);
  std::filesystem::remove(p6);
}
