# Snakemake 7 profile: pfc's stages as SLURM jobs through sbatch (generic
# cluster mode; see pipelines/CLUSTER.md for why not --slurm).
#
#   snakemake -s pipelines/Snakefile --profile pipelines/profiles/slurm [--configfile my.yaml]
#
# Each sbatch job is a group: `mesh` = the per-mesh stages of several meshes,
# `pair` = the pair stages of several pairs (group-components below). The
# counts are sized so that a job of TOSCA full-resolution meshes runs about a
# minute or more (CLUSTER.md, "Per-job costs"); raise them for 5k meshes.
cluster: >-
  sbatch --parsable --job-name=pfc-{name}
  --cpus-per-task={threads} --mem={resources.mem_mb}M --time={resources.runtime}
  --output=logs/slurm/%j.log --open-mode=append
  --partition={resources.partition}
# (the Snakefile sets PFC_PIPELINES: Snakemake runs these in the study folder)
cluster-status: '"$PFC_PIPELINES/profiles/slurm/status.sh"'
cluster-cancel: scancel
jobscript: jobscript.sh
jobs: 50
# Cores of one node: a group job runs up to this many of its jobs at a time
# (and asks SLURM for this many CPUs).
cores: 2
local-cores: 1
group-components:
  - mesh=40
  - pair=40
default-resources:
  - mem_mb=200
  - runtime=10
  - partition=pfc
# A failed job (or group) is submitted again, with more memory and time
# (the Snakefile's resources grow with the attempt).
restart-times: 2
# Resume: an interrupted study's half-written outputs are redone.
rerun-incomplete: true
keep-going: true
# Shared file systems show a finished job's files late.
latency-wait: 30
max-jobs-per-second: 10
max-status-checks-per-second: 5
printshellcmds: false
