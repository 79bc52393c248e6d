#!/usr/bin/env bash
# The test command (README): installs dependencies, builds Release with
# warnings as errors, runs the fuzz targets briefly, then the whole ctest suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/install-deps.sh
mkdir -p build
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DSTRIDER_WERROR=ON > build/release.configure.log 2>&1 \
  || { cat build/release.configure.log; exit 1; }
cmake --build build/release -j"$(nproc)"
bash scripts/fuzz.sh "${STRIDER_FUZZ_SECONDS:-20}"
cd build/release
ctest --output-on-failure -j"$(nproc)" --timeout 600
