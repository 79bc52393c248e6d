#!/usr/bin/env bash
# Builds every libFuzzer target with clang (ASan + UBSan) and runs each for
# SECONDS (default 20) on a scratch copy of its seed corpus in
# tests/fuzz/corpus/NAME/, so the run never writes into the repository.
# Exits non-zero if any target finds a crash, leak or sanitizer error.
set -euo pipefail
seconds=${1:-20}
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/fuzz"
mkdir -p "$root/build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DSTRIDER_FUZZ=ON -DSTRIDER_TESTS=OFF -DSTRIDER_BENCH=OFF > "$build.configure.log" 2>&1 \
  || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" --target fuzz_all -j"$(nproc)"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
status=0
while read -r name exe; do
  [ -n "$name" ] || continue
  corpus="$scratch/$name"
  mkdir -p "$corpus"
  short=${name#fuzz_}
  [ -d "$root/tests/fuzz/corpus/$short" ] && cp -r "$root/tests/fuzz/corpus/$short/." "$corpus/"
  echo "fuzz: $name for ${seconds}s"
  if ! (cd "$scratch" && "$exe" -max_total_time="$seconds" -print_final_stats=1 "$corpus" > "$scratch/$name.log" 2>&1); then
    echo "fuzz: $name FAILED"; tail -60 "$scratch/$name.log"; status=1
  else
    grep -E "stat::number_of_executed_units|Done" "$scratch/$name.log" | sed "s/^/fuzz: $name: /"
  fi
done < "$build/fuzz_targets.txt"
exit $status
