#!/usr/bin/env bash
# Snakemake --cluster-status for SLURM: prints running | success | failed
# for the job id $1 (what sbatch --parsable printed; "id;cluster" accepted).
# Asks scontrol first (the controller keeps a finished job for MinJobAge),
# then sacct (accounting, where the cluster has it). While the controller does
# not answer (restarting) it says running: Snakemake asks again. A job the
# controller no longer knows and accounting cannot tell about counts as failed,
# so Snakemake resubmits it (restart-times) rather than waiting for ever.
id=${1%%;*}
out=$(scontrol show job -o "$id" 2>&1)
rc=$?
state=$(printf '%s\n' "$out" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
if [ -z "$state" ] && command -v sacct >/dev/null; then
  state=$(sacct -n -X -P -j "$id" -o State 2>/dev/null | head -n 1 | awk '{print $1}')
fi
if [ -z "$state" ]; then
  case $out in
    *"Invalid job id"*) state=UNKNOWN ;;
    *) [ $rc -ne 0 ] && state=UNREACHABLE ;;
  esac
fi
case $state in
  COMPLETED) echo success ;;
  PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED|REQUEUED|REQUEUE_HOLD|REQUEUE_FED|RESIZING|SIGNALING|STAGE_OUT|STOPPED|UNREACHABLE|"") echo running ;;
  *) echo failed ;;
esac
