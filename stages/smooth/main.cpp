// pfc-smooth: spike removal, then Taubin lambda|mu smoothing of a mesh that
// measures as noisy (see common/geometry/smooth.h), before curvature and geodesics
// see it.
#include "geometry/smooth.h"

#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "core/stage.h"

int main(int argc, char** argv) {
  pfc::Stage stage(
      "smooth",
      "Remove spikes (single vertices off the surface: shot noise, outliers), then smooth a noisy\n"
      "mesh (Taubin's lambda|mu filter, uniform weights); pass a clean one on.\n"
      "A spike: an interior vertex with |u_i| > --spike, > --spike-ratio x |u_j| of every neighbour\n"
      "j and > --spike-noise x the noise estimate; it moves to its neighbours' mean (rounds until\n"
      "none, --spike-rounds at most).\n"
      "The noise estimate is the median over interior vertices of |u_i - mean of u_j over the\n"
      "neighbours j|, u_i = n_i . (mean neighbour - p_i) / mean edge length: clean TOSCA meshes\n"
      "measure 0.004 - 0.04, Gaussian noise of sigma = 0.1 mean edge lengths about 0.1.\n"
      "At or above --min-noise the mesh gets --iterations lambda|mu pairs; below it the mesh is\n"
      "not smoothed (without spikes: a byte copy of the input when -o has the input's format).\n"
      "Boundary vertices stay put; vertex ids and faces never change, so ground-truth maps of\n"
      "the input hold for the output. Output format by extension of -o (.off .obj .ply .stl;\n"
      "'-' = OFF on stdout). --print-noise prints the estimate on stdout and writes no mesh.",
      argc, argv);
  std::string input = "-", output = "-";
  pfc::SmoothParams params;
  bool print_noise = false;
  stage.add_input(input, "mesh (OFF, OBJ, PLY, STL)");
  stage.add_output(output, "mesh, format by extension");
  CLI::App& app = stage.app();
  app.add_option("-n,--iterations", params.iterations, "INT >= 0: lambda|mu pairs (0: never smooth)")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  app.add_option("--lambda", params.lambda, "REAL in (0, 1): the shrinking step")->capture_default_str();
  app.add_option("--mu", params.mu, "REAL in (-1, -lambda): the inflating step")->capture_default_str();
  app.add_option("--min-noise", params.min_noise,
                 "REAL >= 0: smooth only at this noise estimate or above, in mean edge lengths (0: always)")
      ->capture_default_str();
  app.add_option("--threads", params.threads, "INT >= 0: threads (0 = all cores); same output for any")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--spike", params.spike,
                 "REAL >= 0: a vertex whose |u| exceeds this (mean edge lengths) and --spike-ratio\n"
                 "times every neighbour's is a spike, moved to its neighbours' mean (0: keep spikes)")
      ->capture_default_str();
  app.add_option("--spike-ratio", params.spike_ratio, "REAL >= 1: see --spike")->capture_default_str();
  app.add_option("--spike-noise", params.spike_noise, "REAL >= 0: see --spike")->capture_default_str();
  app.add_option("--spike-rounds", params.spike_rounds, "INT >= 0: rounds of spike removal at most")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_flag("--print-noise", print_noise,
               "print the noise estimate (after spike removal) on stdout, write no mesh");

  return stage.run([&] {
    pfc::check_smooth_params(params);
    const std::string out_format = print_noise ? std::string() : pfc::written_mesh_format(output);
    const std::string bytes = pfc::read_file(input);
    const pfc::SmoothResult r = pfc::run_smooth(pfc::parse_mesh(bytes, input).mesh, params, print_noise);
    if (print_noise) return pfc::write_file_atomic("-", pfc::format_noise(r.noise) + "\n");
    stage.log(pfc::smooth_summary(r, params));
    if (!r.changed() && out_format == pfc::mesh_format(bytes, input))
      pfc::write_file_atomic(output, bytes);  // a clean mesh passes on byte for byte
    else
      pfc::write_mesh(output, r.mesh);
  });
}
