#!/usr/bin/env bash
# Runs every pfc test (Catch2 through CTest). Builds first if needed.
# Tests that need ../shared/data fail (not skip) when CI=true and it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release ${PFC_CMAKE_FLAGS:-} >/dev/null
cmake --build "$BUILD" -j"$(nproc)"
ctest --test-dir "$BUILD" --output-on-failure -j"$(nproc)" "$@"
