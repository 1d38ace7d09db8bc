// Tests of common/degrade and pfc-degrade: vertex maps, levels, seeds and
// topology on built shapes, and the same on TOSCA cat0 when the data is there.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "test_support.h"

#include "io/atomic_file.h"
#include "synthetic/degrade.h"
#include "core/error.h"
#include "core/mesh.h"
#include "io/mesh_io.h"
#include "synthetic/shape.h"

namespace {

using pfc::Degraded;
using pfc::DegradeParams;
using pfc::DegradeType;
using pfc::Mesh;

DegradeParams params_for(DegradeType type, int level, std::uint64_t seed = 1) {
  DegradeParams p;
  p.type = type;
  p.level = level;
  p.seed = seed;
  return p;
}

int n_boundary_edges(const Mesh& mesh) {
  int n = 0;
  for (auto eh : mesh.edges())
    if (mesh.is_boundary(eh)) ++n;
  return n;
}

// Connected components of the faces.
int n_components(const Mesh& mesh) {
  std::vector<int> comp(mesh.n_faces(), -1);
  int n = 0;
  for (auto start : mesh.faces()) {
    if (comp[start.idx()] >= 0) continue;
    std::vector<Mesh::FaceHandle> stack{start};
    comp[start.idx()] = n;
    while (!stack.empty()) {
      auto f = stack.back();
      stack.pop_back();
      for (auto g : mesh.ff_range(f))
        if (comp[g.idx()] < 0) {
          comp[g.idx()] = n;
          stack.push_back(g);
        }
    }
    ++n;
  }
  return n;
}

// Every mapped vertex of `out` sits where its original in `original` was
// (within `tol`, mesh units); the map has one entry per vertex, ids in range.
void check_map_positions(const Degraded& out, const Mesh& original, double tol) {
  REQUIRE(out.vertex_map.size() == out.mesh.n_vertices());
  int n_mapped = 0;
  for (auto vh : out.mesh.vertices()) {
    const int o = out.vertex_map[vh.idx()];
    if (o < 0) continue;
    REQUIRE(o < static_cast<int>(original.n_vertices()));
    ++n_mapped;
    const double d = (out.mesh.point(vh) - original.point(Mesh::VertexHandle(o))).norm();
    if (d > tol) FAIL("vertex " << vh.idx() << " (original " << o << ") moved by " << d);
  }
  CHECK(n_mapped > 0);
}

// Removal-type maps: strictly increasing (renumbered in the original order), no -1.
void check_increasing_map(const Degraded& out) {
  for (size_t i = 0; i < out.vertex_map.size(); ++i) {
    REQUIRE(out.vertex_map[i] >= 0);
    if (i > 0) REQUIRE(out.vertex_map[i] > out.vertex_map[i - 1]);
  }
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("pfc_degrade_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// The bytes pfc would write for `out`: mesh file (by extension) and map.
std::string written_bytes(const Degraded& out, const std::string& ext) {
  const std::string path = temp_path("bytes." + ext);
  pfc::write_mesh(path, out.mesh);
  std::string bytes = pfc::read_file(path) + "\n--map--\n" + pfc::format_vertex_map(out.vertex_map);
  std::filesystem::remove(path);
  return bytes;
}

// Writes `mesh` as OFF and reads it back with pfc's reader.
pfc::MeshFile round_trip(const Mesh& mesh) {
  const std::string path = temp_path("round.off");
  pfc::write_mesh(path, mesh);
  pfc::MeshFile file = pfc::read_mesh_file(path);
  std::filesystem::remove(path);
  return file;
}

double extent(const Mesh& mesh, int axis) {
  double lo = 1e300, hi = -1e300;
  for (auto vh : mesh.vertices()) {
    lo = std::min(lo, mesh.point(vh)[axis]);
    hi = std::max(hi, mesh.point(vh)[axis]);
  }
  return hi - lo;
}

double max_edge_length(const Mesh& mesh) {
  double m = 0;
  for (auto eh : mesh.edges()) m = std::max(m, mesh.calc_edge_length(eh));
  return m;
}

using pfc_test::data_available;

int run(const std::string& args) {
  const std::string cmd = std::string(PFC_BIN_DIR) + "/pfc-degrade " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("degrade: noise keeps the identity map and has sigma = level x 0.1 mean edge length") {
  const Mesh sphere = pfc::make_icosphere(1.0, 4);
  const double edge = pfc::mean_edge_length(sphere);
  for (int level = 1; level <= 3; ++level) {
    const Degraded out = pfc::degrade(sphere, params_for(DegradeType::Noise, level, 7));
    REQUIRE(out.mesh.n_vertices() == sphere.n_vertices());
    REQUIRE(out.mesh.n_faces() == sphere.n_faces());
    for (size_t i = 0; i < out.vertex_map.size(); ++i) REQUIRE(out.vertex_map[i] == static_cast<int>(i));
    const double sigma = level * 0.1 * edge;
    double sum2 = 0;
    for (auto vh : sphere.vertices()) sum2 += (out.mesh.point(vh) - sphere.point(vh)).sqrnorm();
    const double rms_per_coordinate = std::sqrt(sum2 / (3.0 * sphere.n_vertices()));
    CHECK(rms_per_coordinate == Approx(sigma).epsilon(0.05));
    // Mapped vertices are the originals before noise: within 6 sigma in every coordinate.
    check_map_positions(out, sphere, 6 * std::sqrt(3.0) * sigma);
    CHECK(pfc::euler_characteristic(out.mesh) == 2);
  }
}

TEST_CASE("degrade: outliers move about 0.4% of the vertices along the normal by level x 1% of the diagonal") {
  const Mesh sphere = pfc::make_icosphere(2.0, 5);  // 10242 vertices: about 41 outliers
  const double diag = 2 * std::sqrt(3.0) * 2.0;     // bounding box [-2, 2]^3
  std::vector<int> moved_at_level1;
  for (int level = 1; level <= 3; ++level) {
    const Degraded out = pfc::degrade(sphere, params_for(DegradeType::Outliers, level, 3));
    REQUIRE(out.mesh.n_vertices() == sphere.n_vertices());
    std::vector<int> moved;
    for (auto vh : sphere.vertices()) {
      const Mesh::Point d = out.mesh.point(vh) - sphere.point(vh);
      if (d.norm() == 0) continue;
      moved.push_back(vh.idx());
      CHECK(d.norm() == Approx(level * 0.01 * diag).epsilon(1e-9));
      const Mesh::Point radial = sphere.point(vh).normalized();
      CHECK(OpenMesh::dot(d.normalized(), radial) > 0.999);  // outward
    }
    CHECK(moved.size() >= 15);
    CHECK(moved.size() <= 75);
    if (level == 1) moved_at_level1 = moved;
    CHECK(moved == moved_at_level1);  // the same vertices at every level, only the offset grows
  }
}

TEST_CASE("degrade: holes grow with the level and keep the vertex map") {
  const Mesh sphere = pfc::make_icosphere(1.0, 4);
  size_t prev_faces = sphere.n_faces();
  int prev_boundary = 0;
  for (int level = 1; level <= 3; ++level) {
    const Degraded out = pfc::degrade(sphere, params_for(DegradeType::Holes, level, 5));
    check_map_positions(out, sphere, 0.0);
    check_increasing_map(out);
    const int nb = n_boundary_edges(out.mesh);
    CHECK(out.mesh.n_faces() < prev_faces);
    CHECK(nb > prev_boundary);
    // 20 disjoint disk-shaped holes in a sphere: chi = 2 - 20, one component.
    CHECK(pfc::euler_characteristic(out.mesh) == 2 - 20);
    CHECK(n_components(out.mesh) == 1);
    prev_faces = out.mesh.n_faces();
    prev_boundary = nb;
    const pfc::MeshFile back = round_trip(out.mesh);
    CHECK(back.mesh.n_faces() == out.mesh.n_faces());
  }
  // Level 1 removes exactly the one-rings of the 20 centres (valence 5 or 6 on an icosphere).
  const Degraded l1 = pfc::degrade(sphere, params_for(DegradeType::Holes, 1, 5));
  CHECK(sphere.n_vertices() - l1.mesh.n_vertices() == 20);
  CHECK(sphere.n_faces() - l1.mesh.n_faces() >= 20 * 5);
  CHECK(sphere.n_faces() - l1.mesh.n_faces() <= 20 * 6);
}

TEST_CASE("degrade: partial removes 17 / 33 / 50 % of the bounding box along x") {
  const Mesh creature = pfc::make_creature(0, 3);
  const double ex = extent(creature, 0);
  const double h = max_edge_length(creature);
  const double fractions[3] = {0.17, 0.33, 0.50};
  for (int level = 1; level <= 3; ++level) {
    const Degraded out = pfc::degrade(creature, params_for(DegradeType::Partial, level));
    check_map_positions(out, creature, 0.0);
    check_increasing_map(out);
    const double kept = extent(out.mesh, 0);
    INFO("level " << level << ": kept extent " << kept << " of " << ex);
    CHECK(kept <= (1 - fractions[level - 1]) * ex + 1e-12);
    CHECK(kept >= (1 - fractions[level - 1]) * ex - 2 * h);
    CHECK(round_trip(out.mesh).mesh.n_faces() == out.mesh.n_faces());
  }
  // The low side, on another axis.
  DegradeParams p = params_for(DegradeType::Partial, 2);
  p.partial_axis = 2;
  p.partial_remove_high = false;
  const Degraded low = pfc::degrade(creature, p);
  double zmin = 1e300, zmin_all = 1e300;
  for (auto vh : low.mesh.vertices()) zmin = std::min(zmin, low.mesh.point(vh)[2]);
  for (auto vh : creature.vertices()) zmin_all = std::min(zmin_all, creature.point(vh)[2]);
  CHECK(zmin >= zmin_all + 0.33 * extent(creature, 2) - 1e-12);
}

TEST_CASE("degrade: partial with a reference pose removes the same vertices from every pose") {
  const Mesh pose0 = pfc::make_creature(0, 3);
  const Mesh pose2 = pfc::make_creature(2, 3);
  const DegradeParams p = params_for(DegradeType::Partial, 2);
  const Degraded ref = pfc::degrade(pose0, p);
  const Degraded bent = pfc::degrade(pose2, p, &pose0);
  CHECK(bent.vertex_map == ref.vertex_map);
  CHECK(bent.mesh.n_faces() == ref.mesh.n_faces());
  check_map_positions(bent, pose2, 0.0);
  const Mesh small = pfc::make_icosphere(1.0, 1);
  CHECK_THROWS_AS(pfc::degrade(pose2, p, &small), pfc::Error);
}

TEST_CASE("degrade: the same seed gives byte-identical output, another seed another") {
  const Mesh creature = pfc::make_creature(1, 3);
  for (DegradeType type : {DegradeType::Noise, DegradeType::Outliers, DegradeType::Holes, DegradeType::Partial,
                           DegradeType::Topology}) {
    INFO(pfc::to_string(type));
    const std::string a = written_bytes(pfc::degrade(creature, params_for(type, 2, 11)), "off");
    const std::string b = written_bytes(pfc::degrade(creature, params_for(type, 2, 11)), "off");
    CHECK(a == b);
    CHECK(written_bytes(pfc::degrade(creature, params_for(type, 2, 11)), "ply") ==
          written_bytes(pfc::degrade(creature, params_for(type, 2, 11)), "ply"));
    if (type == DegradeType::Noise || type == DegradeType::Holes) {
      const std::string c = written_bytes(pfc::degrade(creature, params_for(type, 2, 12)), "off");
      CHECK(a != c);
    }
  }
}

TEST_CASE("degrade: topological noise lowers the Euler characteristic by 2 per handle and nothing else") {
  const Mesh shapes[] = {pfc::make_icosphere(1.0, 4), pfc::make_creature(2, 3), pfc::make_torus(1.0, 0.4, 48, 24)};
  for (const Mesh& mesh : shapes) {
    const int chi = pfc::euler_characteristic(mesh);
    const int boundary = n_boundary_edges(mesh);
    for (int level = 1; level <= 3; ++level) {
      INFO("shape with " << mesh.n_vertices() << " vertices, level " << level);
      const Degraded out = pfc::degrade(mesh, params_for(DegradeType::Topology, level, 2));
      CHECK(pfc::euler_characteristic(out.mesh) == chi - 2 * level);
      CHECK(n_boundary_edges(out.mesh) == boundary);
      CHECK(n_components(out.mesh) == n_components(mesh));
      // Original vertices keep their ids and positions; tube vertices are new (-1).
      REQUIRE(out.mesh.n_vertices() >= mesh.n_vertices());
      for (auto vh : mesh.vertices()) {
        REQUIRE(out.vertex_map[vh.idx()] == vh.idx());
        REQUIRE(out.mesh.point(vh) == mesh.point(vh));
      }
      for (size_t i = mesh.n_vertices(); i < out.vertex_map.size(); ++i) REQUIRE(out.vertex_map[i] == -1);
      // All but 2 faces per handle are kept as they were.
      std::set<std::array<int, 3>> before, after;
      auto key = [](const Mesh& m, Mesh::FaceHandle f) {
        std::array<int, 3> t{};
        int k = 0;
        for (auto v : m.fv_range(f)) t[k++] = v.idx();
        std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
        return t;
      };
      for (auto f : mesh.faces()) before.insert(key(mesh, f));
      for (auto f : out.mesh.faces()) after.insert(key(out.mesh, f));
      int lost = 0;
      for (const auto& t : before) lost += after.count(t) == 0;
      CHECK(lost == 2 * level);
      // A manifold, consistently oriented mesh that pfc's reader accepts as it is.
      const pfc::MeshFile back = round_trip(out.mesh);
      CHECK(back.mesh.n_vertices() == out.mesh.n_vertices());
      CHECK(back.mesh.n_faces() == out.mesh.n_faces());
      CHECK(back.report.n_flipped_faces == 0);
      CHECK(back.report.n_dropped_faces == 0);
      CHECK(pfc::euler_characteristic(back.mesh) == chi - 2 * level);
    }
  }
}

TEST_CASE("degrade: every type and level on TOSCA cat0 gives a mesh the reader accepts", "[tosca]") {
  const std::string dir = pfc_test::data_path("tosca/");
  if (!data_available({dir + "cat0.off", dir + "cat6.off"})) return;
  const Mesh cat0 = pfc::read_mesh(dir + "cat0.off");
  const Mesh cat6 = pfc::read_mesh(dir + "cat6.off");
  const int chi = pfc::euler_characteristic(cat0);
  size_t prev_faces = cat0.n_faces();
  for (int level = 1; level <= 3; ++level) {
    INFO("level " << level);
    const Degraded holes = pfc::degrade(cat6, params_for(DegradeType::Holes, level));
    check_map_positions(holes, cat6, 0.0);
    CHECK(holes.mesh.n_faces() < prev_faces);
    prev_faces = holes.mesh.n_faces();
    CHECK(round_trip(holes.mesh).mesh.n_faces() == holes.mesh.n_faces());

    const Degraded part = pfc::degrade(cat6, params_for(DegradeType::Partial, level), &cat0);
    check_map_positions(part, cat6, 0.0);
    const Degraded part0 = pfc::degrade(cat0, params_for(DegradeType::Partial, level));
    CHECK(part.vertex_map == part0.vertex_map);
    const double fractions[3] = {0.17, 0.33, 0.50};
    CHECK(extent(part0.mesh, 0) == Approx((1 - fractions[level - 1]) * extent(cat0, 0)).epsilon(0.02));
    CHECK(round_trip(part.mesh).mesh.n_faces() == part.mesh.n_faces());

    const Degraded topo = pfc::degrade(cat6, params_for(DegradeType::Topology, level));
    CHECK(pfc::euler_characteristic(topo.mesh) == chi - 2 * level);
    check_map_positions(topo, cat6, 0.0);
    const pfc::MeshFile back = round_trip(topo.mesh);
    CHECK(back.report.n_flipped_faces == 0);
    CHECK(pfc::euler_characteristic(back.mesh) == chi - 2 * level);

    for (DegradeType type : {DegradeType::Noise, DegradeType::Outliers}) {
      const Degraded out = pfc::degrade(cat6, params_for(type, level));
      CHECK(out.mesh.n_vertices() == cat6.n_vertices());
      CHECK(round_trip(out.mesh).mesh.n_vertices() == cat6.n_vertices());
    }
  }
}

TEST_CASE("degrade: pfc-degrade command line") {
  const std::string mesh_in = temp_path("cli_in.off");
  const std::string mesh_out = temp_path("cli_out.off");
  const std::string map_out = temp_path("cli_out.map");
  const std::string err = temp_path("cli.err");
  pfc::write_mesh(mesh_in, pfc::make_icosphere(1.0, 3));
  CHECK(run("--help > /dev/null") == 0);
  CHECK(run(mesh_in + " -t holes -l 2 -o " + mesh_out + " --map " + map_out + " -q") == 0);
  const Mesh out = pfc::read_mesh(mesh_out);
  std::ifstream map(map_out);
  int n = 0, id = 0;
  while (map >> id) ++n;
  CHECK(n == static_cast<int>(out.n_vertices()));
  // stdin equals file input.
  CHECK(run("-t noise -s 4 -o " + mesh_out + ".a.off -q < " + mesh_in) == 0);
  CHECK(run(mesh_in + " -t noise -s 4 -o " + mesh_out + ".b.off -q") == 0);
  CHECK(pfc::read_file(mesh_out + ".a.off") == pfc::read_file(mesh_out + ".b.off"));
  // Usage errors: exit 2.
  CHECK(run(mesh_in + " -t blur -o " + mesh_out + " 2> /dev/null") == 2);
  CHECK(run(mesh_in + " -t noise -l 4 -o " + mesh_out + " 2> /dev/null") == 2);
  CHECK(run(mesh_in + " -o " + mesh_out + " 2> /dev/null") == 2);  // --type is required
  CHECK(run(mesh_in + " -t noise --map - 2> /dev/null > /dev/null") == 2);
  CHECK(run(mesh_in + " -t noise --reference " + mesh_in + " -o " + mesh_out + " 2> /dev/null") == 2);
  // Data errors: exit 1 with one line.
  CHECK(run("/nonexistent/x.off -t noise -o " + mesh_out + " 2> " + err) == 1);
  const std::string msg = pfc::read_file(err);
  CHECK(msg.rfind("pfc-degrade: error: ", 0) == 0);
  CHECK(std::count(msg.begin(), msg.end(), '\n') == 1);
  for (const std::string& p : {mesh_in, mesh_out, map_out, err, mesh_out + ".a.off", mesh_out + ".b.off"})
    std::filesystem::remove(p);
}
