#!/usr/bin/env bash
# The per-job cost of SLURM itself on a cluster (SLURM_CONF as for sbatch):
#
#   pipelines/profiles/slurm/overhead.sh [N]    # N jobs, one after another (default 10)
#
# Submits N empty jobs (sbatch --wrap true) one at a time and prints, in
# seconds, the mean time sbatch takes to return and the mean time from
# submission until the job has left the queue (polled every 0.05 s): the
# scheduling overhead a job pays on top of its work. Pipelines' jobs pay
# Snakemake's start inside the job as well (see CLUSTER.md).
set -euo pipefail
n=${1:-10}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
sub=0 tot=0
for i in $(seq "$n"); do
  t0=$(date +%s.%N)
  id=$(sbatch --parsable --output=/dev/null --job-name=pfc-overhead --wrap true)
  t1=$(date +%s.%N)
  while [ -n "$(squeue -h -j "${id%%;*}" 2>/dev/null)" ]; do sleep 0.05; done
  t2=$(date +%s.%N)
  sub=$(awk -v a="$sub" -v x="$t0" -v y="$t1" 'BEGIN { print a + y - x }')
  tot=$(awk -v a="$tot" -v x="$t0" -v y="$t2" 'BEGIN { print a + y - x }')
done
awk -v s="$sub" -v t="$tot" -v n="$n" 'BEGIN { printf "jobs %d  sbatch_s %.3f  submit_to_done_s %.2f\n", n, s / n, t / n }'
