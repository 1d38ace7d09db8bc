#!/usr/bin/env bash
# The Snakemake study end to end, locally and on a real one-node SLURM
# (tests/slurm/cluster.sh), on three tosca_5k pairs (CTest label `slurm`):
#   1. a manifest with a missing file, and one with a malformed row, are
#      refused before anything runs, naming the line;
#   2. a local run (--cores 2) equals match.mk's for the same pairs, byte for byte;
#   3. the SLURM profile's run equals the local run, byte for byte, although
#      slurmctld is stopped and restarted while it runs;
#   4. faults on SLURM: a job failing once is retried and its pair completes;
#      a job failing always is reported with its pair name, the others finish;
#   5. a local run killed (SIGKILL) midway resumes and loses no finished pair.
# Without snakemake, SLURM, munge, root or the data it skips (exit 77); with
# CI=true it fails instead. Stdout stays empty; failures are one line on stderr.
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${PFC_BIN_DIR:-$REPO/build/bin}
DATA=${PFC_DATA_DIR:-$REPO/../shared/data}
export PATH=$PATH:/usr/sbin

fail() { echo "slurm_test: FAIL: $*" >&2; exit 1; }
skip() {
  [ "${CI:-}" = true ] && fail "$* (CI=true: not skipping)"
  echo "slurm_test: skipped: $*" >&2; exit 77
}
for p in snakemake make sbatch scontrol squeue sinfo slurmctld slurmd munged /usr/bin/time; do
  command -v "$p" >/dev/null || skip "'$p' not installed (pipelines/setup.sh installs it)"
done
[ "$(id -u)" -eq 0 ] || skip "needs root (slurmd, munged)"
[ -d "$DATA/tosca_5k" ] || skip "no data at $DATA/tosca_5k"
for s in pfc-smooth pfc-complete pfc-kernel; do [ -x "$BIN/$s" ] || fail "no $BIN/$s (build first)"; done

T=$(mktemp -d /tmp/pfc-slurm-test.XXXXXX)
cleanup() {
  local rc=$?
  [ -n "${SM_PID:-}" ] && kill -KILL -- "-$SM_PID" 2>/dev/null || true
  [ -n "${SLURM_RUN:-}" ] && kill -TERM "$SLURM_RUN" 2>/dev/null || true
  "$REPO/tests/slurm/cluster.sh" stop "$T/cluster" || true
  if [ $rc -eq 0 ]; then rm -rf "$T"; else echo "slurm_test: files kept in $T" >&2; fi
}
trap cleanup EXIT
trap 'exit 1' INT TERM
cd "$REPO"
DATA=$(cd "$DATA" && pwd)

M=$T/pairs.tsv
printf 'name\ta\tb\ttruth\tsym\n' > "$M"
for pb in cat0:cat1 cat0:cat2 horse0:horse5; do
  a=${pb%%:*} b=${pb#*:}
  printf '%s--%s\ttosca_5k/%s.off\ttosca_5k/%s.off\ttosca_5k/%s.truth.txt\ttosca_5k/%s0.sym.txt\n' \
    "$a" "$b" "$a" "$b" "$b" "${a%0}" >> "$M"
done
PAIRS="cat0--cat1 cat0--cat2 horse0--horse5"
JSONS="sigma1.json sigma2.json correspondences.json evaluation.json"
SM=(snakemake -s pipelines/Snakefile --config "data=$DATA" "bin=$BIN" render=0)

same_pairs() { # $1 $2 study folders, $3 what
  local p f
  for p in $PAIRS; do for f in $JSONS; do
    cmp -s "$1/pairs/$p/$f" "$2/pairs/$p/$f" || fail "$3: $p/$f differs ($1 vs $2)"
  done; done
}

# 1. Refusals, before anything runs.
refused() { # $1 manifest, $2 expected message part
  local out=$T/refused rc=0
  "${SM[@]}" "manifest=$1" "out=$out" --cores 1 > "$T/refused.out" 2> "$T/refused.err" || rc=$?
  [ $rc -ne 0 ] || fail "manifest $1 was not refused"
  [ ! -e "$out" ] || fail "manifest $1: something ran before the refusal ($out exists)"
  [ ! -s "$T/refused.out" ] || fail "manifest $1: stdout not empty"
  grep -q "^pfc-study: error: .*$2" "$T/refused.err" || fail "manifest $1: no '$2' in: $(tail -n 1 "$T/refused.err")"
}
{ head -n 2 "$M"; printf 'x\ttosca_5k/cat0.off\ttosca_5k/cat99.off\t\t\n'; } > "$T/missing.tsv"
refused "$T/missing.tsv" "line 3: b file 'tosca_5k/cat99.off' not found"
{ head -n 1 "$M"; printf 'tosca_5k/cat0.off\ttosca_5k/cat1.off\n'; } > "$T/malformed.tsv"
refused "$T/malformed.tsv" "line 2: 2 fields, the header has 5"

# 2. Local run = match.mk run, byte for byte (same relative invocation).
L=$T/local
"${SM[@]}" "manifest=$M" "out=$L" --cores 2 > "$T/local.out" 2> "$T/local.err" || fail "local run failed: see $T/local.err"
[ ! -s "$T/local.out" ] || fail "local run: stdout not empty"
for f in report/results.csv report/results.json report/SUMMARY.md report/plots/C.png; do
  [ -s "$L/$f" ] || fail "local run: no $f"
done
[ "$(grep -c ',ok,' "$L/report/results.csv")" -eq 3 ] || fail "local run: not 3 ok rows in results.csv"
R=$T/ref
mkdir -p "$R"
for p in cat0--cat2 horse0--horse5; do
  a=${p%%--*} b=${p#*--}
  (cd "$R" && make -s -f "$REPO/pipelines/match.mk" BIN="$BIN" RENDER=0 \
     A="$DATA/tosca_5k/$a.off" B="$DATA/tosca_5k/$b.off" TRUTH="$DATA/tosca_5k/$b.truth.txt" \
     SYM="$DATA/tosca_5k/${a%0}0.sym.txt" OUT="pairs/$p" MESH_DIR=meshes 2> /dev/null) || fail "match.mk $p failed"
  for f in $JSONS; do
    cmp -s "$R/pairs/$p/$f" "$L/pairs/$p/$f" || fail "snakemake's $p/$f differs from match.mk's"
  done
done

# 3. The SLURM profile; Snakemake 7 polls job states every 10 s, every 1 s under CI=true.
"$REPO/tests/slurm/cluster.sh" start "$T/cluster" > "$T/cluster.out" || fail "cannot start SLURM"
export SLURM_CONF=$T/cluster/slurm.conf
S=$T/slurm
# slurmctld is stopped for a while once the first job is submitted: the study
# waits for it and completes.
CI=true "${SM[@]}" "manifest=$M" "out=$S" --profile pipelines/profiles/slurm \
  > "$T/slurm.out" 2> "$T/slurm.err" &
SLURM_RUN=$!
for _ in $(seq 600); do
  grep -q "Submitted group job" "$T/slurm.err" 2>/dev/null && break
  kill -0 "$SLURM_RUN" 2>/dev/null || break
  sleep 0.1
done
"$REPO/tests/slurm/cluster.sh" restart-controller "$T/cluster" || fail "cannot restart slurmctld"
wait "$SLURM_RUN" || { SLURM_RUN=; fail "SLURM run (slurmctld restarted midway) failed: see $T/slurm.err"; }
SLURM_RUN=
[ ! -s "$T/slurm.out" ] || fail "SLURM run: stdout not empty"
n=$(grep -c "Submitted group job" "$T/slurm.err" || true)
[ "$n" -ge 2 ] || fail "SLURM run: $n group jobs submitted, expected >= 2 (mesh, pair)"
ls "$S"/logs/slurm/*.log > /dev/null 2>&1 || fail "SLURM run: no job logs in $S/logs/slurm"
same_pairs "$L" "$S" "SLURM run"
cmp -s <(cut -d, -f1-20 "$L/report/results.csv") <(cut -d, -f1-20 "$S/report/results.csv") \
  || fail "SLURM results.csv differs from the local one (columns 1-20)"

# 4. Faults on SLURM: cat0--cat2's kernel fails once, horse0--horse5's always.
cat > "$T/flaky-kernel" <<EOF
#!/bin/sh
case "\$*" in
  *pairs/cat0--cat2/*) [ -e "$T/flaky.once" ] || { touch "$T/flaky.once"; echo "pfc-kernel: error: injected once" >&2; exit 1; } ;;
  *pairs/horse0--horse5/*) echo "pfc-kernel: error: injected always" >&2; exit 1 ;;
esac
exec "$BIN/pfc-kernel" "\$@"
EOF
chmod +x "$T/flaky-kernel"
printf 'make_args: ["PFC_KERNEL=%s"]\n' "$T/flaky-kernel" > "$T/fault.yaml"
# In the SLURM run's folder: the kernel's command changed, so the kernel and
# what follows it rerun (make redoes them; every other job finds its file
# up to date).
F=$S
rc=0
CI=true "${SM[@]}" "manifest=$M" "out=$F" --profile pipelines/profiles/slurm --configfile "$T/fault.yaml" \
  --config "data=$DATA" "bin=$BIN" render=0 "manifest=$M" "out=$F" \
  > "$T/fault.out" 2> "$T/fault.err" || rc=$?
[ $rc -ne 0 ] || fail "fault run: succeeded with an always-failing job"
grep -q "pfc-study: error: pair horse0--horse5 stage kernel failed.*injected always" "$T/fault.err" \
  || fail "fault run: horse0--horse5's failure not reported by pair name (see $T/fault.err)"
! grep -q "pair cat0--cat2 stage kernel failed" "$T/fault.err" || fail "fault run: cat0--cat2 reported failed after its retry"
n=$(grep -c '^== ' "$F/logs/pair/cat0--cat2/kernel.log")
[ "$n" -eq 3 ] || fail "fault run: cat0--cat2's kernel ran $n times, expected 3 (SLURM run, failure, retry)"
n=$(grep -c '^== ' "$F/logs/pair/horse0--horse5/kernel.log")
[ "$n" -eq 4 ] || fail "fault run: horse0--horse5's kernel ran $n times, expected 4 (SLURM run, 3 attempts)"
for p in cat0--cat1 cat0--cat2; do for f in $JSONS; do
  cmp -s "$L/pairs/$p/$f" "$F/pairs/$p/$f" || fail "fault run: $p/$f differs from the local run"
done; done
[ ! -e "$F/done/pair/horse0--horse5/kernel" ] || fail "fault run: horse0--horse5's kernel is marked done"
[ "$(ls "$F/failed" | wc -l)" -eq 1 ] || fail "fault run: not exactly one failed job in $F/failed"
"$REPO/tests/slurm/cluster.sh" stop "$T/cluster"
unset SLURM_CONF

# 5. Kill a local run (the whole process group, SIGKILL) once a pair is done; resume.
K=$T/kill
setsid "${SM[@]}" "manifest=$M" "out=$K" --cores 1 > "$T/kill.out" 2> "$T/kill.err" &
SM_PID=$!
for _ in $(seq 600); do
  compgen -G "$K/pairs/*/status" > /dev/null && break
  kill -0 "$SM_PID" 2>/dev/null || break
  sleep 0.1
done
kill -KILL -- "-$SM_PID" 2>/dev/null || fail "kill run: finished before a pair was done (too fast to test)"
wait "$SM_PID" 2>/dev/null || true
SM_PID=
done_before=$(cd "$K/pairs" && ls -d */status 2>/dev/null | cut -d/ -f1 | tr '\n' ' ')
[ -n "$done_before" ] || fail "kill run: no pair finished before the kill"
[ "$(echo $done_before | wc -w)" -lt 3 ] || fail "kill run: every pair finished before the kill"
declare -A stamp
for p in $done_before; do stamp[$p]=$(stat -c %y "$K/pairs/$p/correspondences.json"); done
"${SM[@]}" "manifest=$M" "out=$K" --unlock > /dev/null 2> "$T/unlock.err" || fail "kill run: --unlock failed"
"${SM[@]}" "manifest=$M" "out=$K" --cores 2 --rerun-incomplete > "$T/resume.out" 2> "$T/resume.err" \
  || fail "kill run: the resumed run failed (see $T/resume.err)"
for p in $done_before; do
  [ "${stamp[$p]}" = "$(stat -c %y "$K/pairs/$p/correspondences.json")" ] || fail "kill run: finished pair $p was redone"
done
same_pairs "$L" "$K" "resumed run"
