#!/usr/bin/env bash
# Installs pfc's dependencies (Debian 12 packages; run as root), builds pfc
# into build/, and runs the demo: two generated near-isometric surfaces
# matched end to end (out/demo/).
set -euo pipefail
cd "$(dirname "$0")/.."
PACKAGES=(build-essential cmake make libopenmesh-dev libeigen3-dev nlohmann-json3-dev
          libcli11-dev catch2 libpng-dev gnuplot-nox python3 clang-14 libclang-rt-14-dev time
          snakemake slurm-wlm munge libspectra-dev libnanoflann-dev)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing packages ${missing[*]}; run as root (or: sudo apt-get install ${missing[*]})" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
[ "${PFC_SKIP_DEMO:-0}" = 1 ] || make -f pipelines/demo.mk -j"$(nproc)"
