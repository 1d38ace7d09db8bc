#pragma once
// Taubin's lambda|mu smoothing (Taubin 1995, "A signal processing approach to
// fair surface design"): a low-pass filter on vertex positions that removes
// high-frequency noise without the shrinking of plain Laplacian smoothing.
//
// One iteration is two passes over all vertices, each
//   p_i <- p_i + w (mean of p_j over the edge neighbours j of i - p_i)
// with w = lambda (> 0, smoothing) and then w = mu (< -lambda, inflating);
// the pair passes frequencies below k_pb = 1/lambda + 1/mu and damps those
// above it. Every pass reads the positions of the previous pass only, so the
// result does not depend on vertex order or thread count.
//
// Why pfc has it: Gaussian noise on the positions lengthens every geodesic
// (on TOSCA cat1 with noise of 0.3 mean edge lengths per coordinate, fast
// marching distances grow by a median of 7 %, the 90th percentile by 20 %),
// which eats the stretch tolerance tau, and it floods the curvature field with
// extrema. Ten iterations bring those distances back to within 0.3 % (90th
// percentile 1.2 %) and change the clean mesh's by 0.1 %.
//
// Boundary vertices and vertices without neighbours stay where they are (a
// hole or a cut keeps its rim). Vertex ids, connectivity and the face list
// are unchanged, so ground-truth vertex maps stay valid.
//
// Smoothing a clean mesh is not free: it rounds off claws and ears and moves
// feature points, and the matching is sensitive to that (on the 22 TOSCA
// pairs, smoothing both clean sides raises the mean C from 0.0054 to 0.0176).
// So pfc smooths only what measures as noisy: estimate_noise separates the
// smooth part of the surface from white noise by a second difference.
//   u_i = n_i . (mean of p_j over the neighbours j of i - p_i) / e
// (n_i the unit area-weighted normal, e the mean edge length) is the normal
// part of the umbrella Laplacian; on a smooth surface it follows the mean
// curvature and varies slowly, noise makes it jump from vertex to vertex. The
// estimate is the median over interior vertices of |u_i - mean of u_j|, in
// mean edge lengths. Measured: clean TOSCA meshes 0.004 - 0.027 (decimated to
// 5,000 vertices up to 0.042, Loop-subdivided to 110,000 at most 0.005);
// Gaussian noise of sigma = 0.1 / 0.2 / 0.3 mean edge lengths per coordinate
// (pfc-degrade noise 1 / 2 / 3) gives 0.09 - 0.11 / 0.17 - 0.21 / 0.23 - 0.27
// at every one of those resolutions. Outliers (0.4 % of the vertices), holes,
// cuts and handles leave it at the clean value.
#include <string>

#include "core/mesh.h"

namespace pfc {

struct SmoothParams {
  int iterations = 10;   // lambda|mu pairs, >= 0 (0: positions unchanged)
  double lambda = 0.5;   // the shrinking step, 0 < lambda < 1
  double mu = -0.53;     // the inflating step, -1 < mu < -lambda
  double min_noise = 0.06;  // smooth only if estimate_noise >= this (mean edge lengths); 0 = always
  double spike = 1.0;       // remove_spikes: |u| above this (mean edge lengths) ... (0: no spike removal)
  double spike_ratio = 3;   // ... and above this many times every neighbour's |u| makes a spike (>= 1)
  double spike_noise = 8;   // ... and above this many times the mesh's noise estimate (>= 0)
  int spike_rounds = 5;     // remove_spikes: at most this many rounds (>= 0)
  int threads = 0;       // 0 = all cores; the result is the same for any count
};

// Throws pfc::Error naming the parameter if `params` is out of range.
void check_smooth_params(const SmoothParams& params);

// The noise estimate above, in mean edge lengths (0 for a mesh without an
// interior vertex or without edges).
double estimate_noise(const Mesh& mesh);

// Whether `params` smooths a mesh with noise estimate `noise`:
// iterations > 0 and noise >= min_noise.
bool should_smooth(const SmoothParams& params, double noise);

// Shot noise (outliers: single vertices pushed off the surface, as scanners
// make them and pfc-degrade's outliers do) is not white noise: the median
// above does not see 0.4 % of the vertices, and Taubin smoothing would only
// spread each spike into a bump. A spike is an interior vertex whose |u_i|
//   - exceeds params.spike (1 mean edge length),
//   - exceeds params.spike_ratio (3) times the |u_j| of each of its
//     neighbours (a spike's neighbours see about a sixth of it; pfc-degrade's
//     level-1 outliers: a median ratio of about 5, 95 % above 3; of the clean
//     TOSCA meshes one vertex of cat9 and one of horse7 pass 2.5, none 3),
//   - and exceeds params.spike_noise (8) times the mesh's noise estimate,
//     taken before any spike moves (on a noisy mesh the largest noise samples
//     look like small spikes: pfc-degrade's noise 3 has 90 vertices past the
//     first test and twice their neighbours, none past 8 x its estimate of
//     about 0.2; Taubin smoothing takes care of them, and moving them changed
//     the noise results by chance: cat's mean C at noise 3 0.023 -> 0.033).
// A spike moves to the mean of its neighbours. Rounds repeat (normals and u
// recomputed) until none is found or params.spike_rounds have run.
// Measured at the defaults: no vertex of the clean TOSCA meshes, of their
// hole, partial and topology versions, or of them decimated to 5,000 vertices
// is a spike; pfc-degrade outliers level 1 on cat1: 107 moves. But a tip made
// of one vertex is one: the 642-vertex creature of pfc-shape (--subdivisions
// 3) loses a tip; from 2,562 vertices on none. Set spike = 0 for such coarse
// meshes. Returns the number of moves. Throws pfc::Error on bad parameters.
int remove_spikes(Mesh& mesh, const SmoothParams& params);
// The same with the mesh's estimate_noise already known (a caller that needs
// it anyway saves a pass); `noise` must be estimate_noise(mesh) as given.
int remove_spikes(Mesh& mesh, const SmoothParams& params, double noise);

// A copy of `mesh` with smoothed positions (uniform weights over the edge
// neighbours), whatever its noise estimate. Throws pfc::Error on bad
// parameters.
Mesh taubin_smooth(const Mesh& mesh, const SmoothParams& params);

// ---- pfc-smooth --------------------------------------------------------------
struct SmoothResult {
  Mesh mesh;            // spikes removed, then smoothed if `smoothed`
  int spikes = 0;       // remove_spikes moves
  double noise = 0;     // estimate_noise after spike removal, mean edge lengths
  bool smoothed = false;  // should_smooth(params, noise): taubin_smooth ran
  bool changed() const { return smoothed || spikes > 0; }
};

// pfc-smooth: remove_spikes, then taubin_smooth if should_smooth (never when
// `measure_only`: the noise estimate is all the caller wants).
SmoothResult run_smooth(Mesh mesh, const SmoothParams& params, bool measure_only = false);

// The noise estimate as printed, "%.4f".
std::string format_noise(double noise);
// The log line: spikes removed, the noise estimate against params.min_noise, what was done.
std::string smooth_summary(const SmoothResult& result, const SmoothParams& params);

}  // namespace pfc
