# Parameters of the pfc pipelines. Override any of them on the command line
# (make -f pipelines/match.mk ... KAPPA=0.03 TAU=0.7); a changed value reruns
# exactly the stages it affects (each stage's command line is kept in a stamp
# file under $(OUT)/.cmd/ that its outputs depend on).

# pfc-smooth: first moves spikes (single vertices off the surface) back, then
# gives a mesh whose noise estimate is at least SMOOTH_NOISE mean edge lengths
# (clean TOSCA meshes: at most 0.03, pfc-degrade noise level 1: about 0.09)
# SMOOTH Taubin lambda|mu iterations; a mesh with neither passes unchanged.
# SMOOTH=0 drops the stage (the other stages read the input meshes).
SMOOTH ?= 10
SMOOTH_NOISE ?= 0.06
# pfc-curvature: neighbourhood radius, fraction of sqrt(surface area).
RADIUS ?= 0.02
# pfc-persistence: persistence threshold, relative to the robust range of the
# curvature (see pfc-persistence --help).
KAPPA ?= 0.1
# pfc-sample: number of geodesic farthest-point samples R.
SAMPLES ?= 800
# Geodesic distance method of every stage that needs one: fmm | dijkstra.
GEODESIC ?= fmm
# pfc-kernel and pfc-complete: stretch tolerance tau, 0 < tau < 1.
TAU ?= 0.75
# pfc-dense: eigenfunctions of the final functional map (after ZoomOut from
# 20), and the vertex count above which a mesh is computed on a coarse proxy
# of that many vertices (the map lifted to the full mesh).
DENSE_K ?= 200
DENSE_COARSE ?= 6000
# pfc-pair: a feature Σ3 left unmatched pairs with the feature of its type
# nearest to its image through the dense map (and back) within this fraction
# of sqrt(surface area).
PAIR_RADIUS ?= 0.0075
