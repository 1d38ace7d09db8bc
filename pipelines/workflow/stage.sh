#!/usr/bin/env bash
# One job of pipelines/Snakefile: one match.mk target, timed.
#
#   stage.sh WHAT LOG TIMES DONE TARGET -- INPUT... -- make ARGS...
#
# WHAT names the job in messages ("pair cat0--cat1 stage kernel"). INPUTs are
# the files other jobs made: make must find them up to date (a job never
# remakes another job's file; if one is stale the job fails instead). When
# TARGET is up to date already (a resumed or retried study: make's own
# timestamps and command stamps decide) nothing runs; else `make ARGS TARGET`
# runs with its output appended to LOG and "wall_seconds max_rss_kib user_seconds sys_seconds" (GNU
# time: of the largest process, the stage) written to TIMES. DONE is touched
# on success: it is the job's declared output, so Snakemake's clean-up of a
# failed group job removes markers, never a finished stage's file. On failure
# prints one line naming WHAT (also kept in failed/<job>.txt for the study's
# final report) and exits with make's status.
set -uo pipefail
what=$1 log=$2 times=$3 done=$4 target=$5
shift 5
[ "${1:-}" = -- ] || { echo "stage.sh: error: usage: stage.sh WHAT LOG TIMES DONE TARGET -- INPUT... -- make ARGS..." >&2; exit 2; }
shift
inputs=()
while [ $# -gt 0 ] && [ "$1" != -- ]; do inputs+=("$1"); shift; done
shift
mkdir -p "$(dirname "$log")" "$(dirname "$times")" "$(dirname "$done")" failed
job=$(printf '%s' "$what" | tr ' /(),' '_____')

fail() {
  local msg="pfc-study: error: $what failed: $1; log $log"
  echo "$msg" >&2
  echo "$msg" > "failed/$job.txt"
  exit "$2"
}

# match.mk rewrites a stamp (meshes/.cmd/<stage>, pairs/<name>/.cmd/<stage>)
# while it reads the Makefile, when its command changed. Jobs that start
# together would all find the old stamp and rewrite it, one of them after
# another's stage finished (its output then older than the stamp): one job at
# a time brings the stamps up to date here, under a lock, and every later make
# run of this job finds them equal and leaves them.
mkdir -p meshes
flock meshes/.stamps.lock "$@" -q meshes > /dev/null 2>&1 || fail "match.mk does not run (make -q meshes)" 2

if [ ${#inputs[@]} -gt 0 ]; then
  "$@" -q "${inputs[@]}" > /dev/null 2>&1
  rc=$?
  [ $rc -eq 0 ] || fail "an input is out of date or missing for make (-q exit $rc): ${inputs[*]}" 1
fi
if "$@" -q "$target" > /dev/null 2>&1; then
  [ -s "$times" ] || echo "0 0" > "$times"
  rm -f "failed/$job.txt"
  touch "$done"
  exit 0
fi
printf '== %s: %s\n' "$(date -u +%FT%TZ)" "$what" >> "$log"
/usr/bin/time -f '%e %M %U %S' -o "$times.tmp" "$@" "$target" >> "$log" 2>&1
rc=$?
if [ $rc -ne 0 ]; then
  rm -f "$times.tmp"
  # The stage's own error line, else make's.
  last=$(grep -v -e '^== ' -e '^Command exited with non-zero status' -e '^make: \*\*\*' "$log" | tail -n 1)
  fail "exit $rc: ${last:-no output}" $rc
fi
tail -n 1 "$times.tmp" > "$times" && rm -f "$times.tmp"
rm -f "failed/$job.txt"
touch "$done"
