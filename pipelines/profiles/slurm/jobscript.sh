#!/bin/bash
# properties = {properties}
# pfc's SLURM job (Snakemake's jobscript template; braces doubled for its
# formatting). The job's own Snakemake runs with --keep-going, so one failing
# pair of a group job does not stop the group's other pairs: they finish, and
# only the failed ones are redone when the group is submitted again.
pfc_cmd=$(cat <<'PFC_EXEC_JOB'
{exec_job}
PFC_EXEC_JOB
)
eval "${{pfc_cmd/ -m snakemake / -m snakemake --keep-going }}"
