#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/*.cpp) with clang++-14 and
# -fsanitize=fuzzer,address,undefined into build-fuzz/, then runs each for a
# bounded time (FUZZ_SECONDS, default 45 s; FUZZ_SEED, default 1; two targets: ~1.5 min plus the
# build) from the seed corpus: tests/corpus/mesh (the bad-input meshes, each
# prefixed with the byte that selects its reader) and tests/corpus/json.
# Fails if a target finds a crash, leak or timeout; the input is kept in
# build-fuzz/artifacts/ (add it to tests/corpus/ once fixed).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-fuzz}
SECONDS_EACH=${FUZZ_SECONDS:-45}
CXX=${CXX:-clang++-14} cmake -S . -B "$BUILD" -DPFC_FUZZ=ON -DPFC_BUILD_TESTS=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target pfc-fuzz-mesh pfc-fuzz-json

seeds="$BUILD/fuzz-seeds"
rm -rf "$seeds"
mkdir -p "$seeds/mesh" "$seeds/json" "$BUILD/artifacts" "$BUILD/fuzz-work/mesh" "$BUILD/fuzz-work/json"
# The first byte of a mesh input picks the reader: 0 sniff, 1 OFF, 2 OBJ, 3 PLY, 4 STL.
for f in tests/corpus/mesh/*; do
  case "$f" in *.off) b='\001' ;; *.obj) b='\002' ;; *.ply) b='\003' ;; *.stl) b='\004' ;; *) continue ;; esac
  { printf "$b"; cat "$f"; } > "$seeds/mesh/$(basename "$f")"
  { printf '\000'; cat "$f"; } > "$seeds/mesh/sniff-$(basename "$f")"
done
# Inputs that once crashed a target (already prefixed with the selector byte).
for f in tests/corpus/fuzz-crashes/*; do
  [ -f "$f" ] || continue
  case "$(basename "$f")" in mesh-*) cp "$f" "$seeds/mesh/" ;; json-*) cp "$f" "$seeds/json/" ;; esac
done
# The first byte of a JSON input picks the reader: 0 critical, 1 descriptors, 2 matches, 3 samples.
for f in tests/corpus/json/*.json; do
  case "$(basename "$f")" in
    *crit*) b='\000' ;; *desc*) b='\001' ;; *sigma*) b='\002' ;; *) b='\003' ;;
  esac
  { printf "$b"; cat "$f"; } > "$seeds/json/$(basename "$f")"
done

# FUZZ_RUNS=N bounds each target by N inputs instead of by time: with the
# fixed seed that run is the same everywhere (CI uses it).
if [ -n "${FUZZ_RUNS:-}" ]; then bound="-runs=$FUZZ_RUNS"; else bound="-max_total_time=$SECONDS_EACH"; fi
rm -rf "$BUILD/fuzz-work"
mkdir -p "$BUILD/fuzz-work/mesh" "$BUILD/fuzz-work/json"
status=0
for target in mesh json; do
  echo "fuzz: pfc-fuzz-$target ($bound)" >&2
  if ! "$BUILD/bin/pfc-fuzz-$target" "$bound" -seed="${FUZZ_SEED:-1}" -timeout=25 -rss_limit_mb=2048 \
       -max_len=65536 -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/$target-" \
       "$BUILD/fuzz-work/$target" "$seeds/$target" 2> "$BUILD/fuzz-$target.log"; then
    echo "fuzz: pfc-fuzz-$target FAILED (see $BUILD/fuzz-$target.log, input in $BUILD/artifacts/)" >&2
    tail -n 40 "$BUILD/fuzz-$target.log" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$BUILD/fuzz-$target.log" | sed "s/^/fuzz: $target /" >&2 || true
done
exit $status
