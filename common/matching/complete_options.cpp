#include "matching/complete_options.h"

#include <cmath>
#include <string>

namespace pfc {

void add_verification_options(CLI::App& app, VerificationParams& params) {
  app.add_flag("--verify,!--no-verify", params.enabled,
               "then drop, one at a time, the pair most contradicted by the others (leave-one-out:\n"
               "some point farther than --verify-exclusion fits its vectors w.r.t. the other pairs\n"
               "better than its partner does; see common/matching/verification.h); default on")
      ->capture_default_str();
  app.add_option("--verify-exclusion", params.exclusion,
                 "REAL >= 0, fraction of s: alternatives this near the pair's point don't contradict it")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  app.add_option("--verify-ratio", params.ratio,
                 "REAL > 0: a pair is contradicted when its Psi exceeds this times the best alternative's")
      ->capture_default_str()->check(CLI::Range(1e-6, 1e6));
  app.add_option("--verify-min-pairs", params.min_pairs,
                 "INT >= 2: the verification never leaves fewer pairs than this")
      ->capture_default_str()->check(CLI::Range(2, 1000000));
}

void add_selection_options(CLI::App& app, SelectionParams& params) {
  app.add_flag("--select,!--no-select", params.select,
               "complete and verify every kernel the kernel stage proposed (\"proposals\" in\n"
               "the input) besides Σ2, and keep the one that ends with the most pairs (Σ2\n"
               "first, see --select-margin)")
      ->capture_default_str();
  app.add_option("--threads", params.threads,
                 "INT >= 0: threads for the kernels tried, 0 = all cores (does not change the output)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  app.add_option("--select-margin", params.margin,
                 "REAL >= 1: a later kernel replaces the one chosen so far only when it ends with\n"
                 "more than this times as many pairs")
      ->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  app.add_flag("--select-agreement,!--no-select-agreement", params.agreement,
               "when a result within --select-margin of the chosen one's size contradicts it (a pair\n"
               "near at one end, far at the other: --verify-exclusion), keep the result of comparable\n"
               "size the others confirm most (common/matching/selection.h)")
      ->capture_default_str();
  app.add_flag("--extend,!--no-extend", params.extend,
               "after the choice, complete the chosen result once more with its pairs as anchors and\n"
               "the tau test's distances lengthened by --extend-slack, then verify and judge the whole\n"
               "again (common/matching/selection.h); kept when it ends with more pairs")
      ->capture_default_str();
  app.add_flag("--extend-confirm,!--no-extend-confirm", params.extend_confirm,
               "the extension adds a pair only if it lies near a pair kept so far on both surfaces and\n"
               "its two points are each other's best fit to the chosen result's pairs\n"
               "(common/matching/complete.h: confirm)")
      ->capture_default_str();
  auto set_scale = [&params](const std::string& name) { params.scale = parse_scale_mode(name); };
  app.add_option_function<std::string>("--scale", set_scale,
                 "the s of f = 1/(1 + g/s) in the completion and verification: own = each side\n"
                 "its own sqrt(area) | common = the mean of the two (the kernel's tau test\n"
                 "compares raw geodesic lengths too; a partial surface's own s is smaller) |\n"
                 "auto = own, and common when the result chosen with own is unverified\n"
                 "(\"scale\" in the summary says which was used)")
      ->default_str(to_string(params.scale))->check(CLI::IsMember({"auto", "common", "own"}));
  ResultOrientationParams& o = params.orientation;
  app.add_flag("--resolve-orientation,!--no-resolve-orientation", o.enabled,
               "judge each verified result as a whole, direct or mirrored (observers located by all\n"
               "its pairs, both models; triple votes), drop the pairs of the minority orientation and\n"
               "rank the kernels by what is left (summary \"orientation\"; off with --no-orientation too)")
      ->capture_default_str();
  app.add_option("--resolve-residual", o.residual,
                 "REAL in (0, pi], radians: a view farther than this from the observer's fit is bad")
      ->capture_default_str()->check(CLI::Range(1e-6, M_PI));
  app.add_option("--resolve-max-bad", o.max_bad,
                 "REAL in [0, 1]: only a pair with a larger fraction of bad views may be dropped ...")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--resolve-ratio", o.ratio,
                 "REAL > 0: ... and more than this times the least fraction of its alternatives (other\n"
                 "feature points farther than --resolve-exclusion from its points: a pair seen no better\n"
                 "than a pair of far points is not explained by the orientation kept)")
      ->capture_default_str()->check(CLI::Range(1e-6, 1e6));
  app.add_option("--resolve-exclusion", o.exclusion,
                 "REAL >= 0, fraction of s: the alternatives of a pair are feature points farther than\n"
                 "this from its points")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  app.add_option("--resolve-min-views", o.min_view_fraction,
                 "REAL in [0, 1]: a pair is judged only when seen by this fraction of the located observers")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
}

}  // namespace pfc
