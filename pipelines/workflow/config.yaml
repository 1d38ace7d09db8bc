# Defaults of pipelines/Snakefile; a --configfile (or --config key=value)
# overrides any of them. Stage parameters are NOT here: their defaults are
# pipelines/params.mk's (the one source), and `params:` only overrides them.

# The pairs manifest (TSV or CSV: a, b, optional truth, sym, name), relative to
# the directory snakemake runs in.
manifest: pipelines/manifests/tosca_5k.tsv
# The data root the manifest's paths are relative to; a relative root is
# relative to the repository (so ../shared/data is the shared data beside it).
data: ../shared/data
# The study folder (relative to the directory snakemake runs in): pairs/<name>/
# (match.mk's OUT of each pair), meshes/ (the shared MESH_DIR), report/, logs/.
out: out/snake
# Overrides of pipelines/params.mk, e.g. {KAPPA: 0.2, TAU: 0.7}.
params: {}
# match.mk's RENDER (1: correspondences.png for every pair; empty: match.mk's default).
render: ""
# Where the stage programs are (empty: match.mk's default, build/bin).
bin: ""
# More match.mk arguments for every job, e.g. ["KERNEL_FLAGS=--foo"].
make_args: []
