#!/usr/bin/env bash
# One job of pipelines/Snakefile: one match.mk target, timed.
#
#   stage.sh WHAT LOG TIMES -- make ARGS...
#
# WHAT names the job in messages ("pair cat0--cat1 stage kernel"); LOG gets
# make's stdout and stderr (appended: a retry keeps the failed attempt's
# lines); TIMES gets "wall_seconds max_rss_kib" of the run (GNU time; the RSS is
# that of the largest process, i.e. the stage). On failure prints one line
# naming WHAT, records it in failed/<job>.txt (read by the Snakefile's onerror)
# and exits with make's status.
set -uo pipefail
what=$1 log=$2 times=$3
shift 3
[ "${1:-}" = -- ] && shift
mkdir -p "$(dirname "$log")" "$(dirname "$times")" failed
job=$(printf '%s' "$what" | tr ' /' '__')
{ printf '== %s: %s\n' "$(date -u +%FT%TZ)" "$what"; } >> "$log"
/usr/bin/time -f '%e %M' -o "$times.tmp" "$@" >> "$log" 2>&1
rc=$?
if [ $rc -ne 0 ]; then
  last=$(grep -v '^== ' "$log" | grep -v 'Command exited with non-zero status' | tail -n 1)
  msg="pfc-study: error: $what failed (exit $rc): ${last:-no output}; log $log"
  echo "$msg" >&2
  echo "$msg" > "failed/$job.txt"
  rm -f "$times.tmp"
  exit $rc
fi
# GNU time prints "Command exited ..." lines only on failure: the last line is ours.
tail -n 1 "$times.tmp" > "$times" && rm -f "$times.tmp"
rm -f "failed/$job.txt"
