#pragma once
// Test surfaces with known answers, built in code (no downloaded data).
#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace pfc {

// Icosahedron subdivided `subdivisions` times, projected on a sphere of `radius`.
// Vertices of level k are the first vertices of level k+1 (same ids).
Mesh make_icosphere(double radius, int subdivisions);

// Ellipsoid with semi-axes a, b, c: an icosphere scaled per axis.
Mesh make_ellipsoid(double a, double b, double c, int subdivisions);

// Torus (R + r cos v) (cos u, sin u) + r sin v ẑ, nu × nv quads split in two.
// Gaussian curvature cos v / (r (R + r cos v)).
Mesh make_torus(double major_radius, double minor_radius, int nu, int nv);

// A flat square [0, size]² grid of n × n vertices.
Mesh make_grid(double size, int n);

// "creature": an elongated body with five protrusions of different sizes
// (no mirror symmetry), a near-isometric test pair: pose 0 is straight,
// pose p bends the body about its middle by p × 25 degrees (bending keeps
// lengths along the body's axis; same vertex ids in every pose, so the
// ground truth is the identity).
Mesh make_creature(int pose, int subdivisions);

// Moves every vertex by a random offset of length up to `fraction` × mean
// edge length (uniform in the ball), seeded.
void jitter(Mesh& mesh, double fraction, std::uint64_t seed);

// Mean edge length, mesh units.
double mean_edge_length(const Mesh& mesh);

// Names accepted by make_shape.
std::vector<std::string> shape_names();

// ---- pfc-shape ---------------------------------------------------------------
struct ShapeParams {
  std::string shape;                     // one of shape_names()
  double radius = 1;                     // icosphere
  std::vector<double> axes{1.5, 1.0, 0.7};  // ellipsoid semi-axes (3 values)
  double major = 2, minor = 0.7;         // torus radii R > r
  int nu = 96, nv = 48;                  // torus segments around the axis / the tube
  double size = 1;                       // grid side length
  int n = 33;                            // grid vertices per side
  int subdivisions = 4;                  // icosphere, ellipsoid, creature
  int pose = 0;                          // creature pose
  double jitter = 0;                     // jitter fraction (0 = none)
  unsigned long long seed = 1;           // jitter seed
};

// pfc-shape: the shape `params.shape`, jittered if params.jitter > 0. Throws
// pfc::Error on non-positive axes or a torus with minor >= major.
Mesh run_shape(const ShapeParams& params);

}  // namespace pfc
