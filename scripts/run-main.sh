#!/usr/bin/env bash
# The README's main job: build the release binaries and optimise the default
# species (homo) on this machine with `strider local` and its default budget
# (population 100, 100 generations, at most 5 minutes; about 3 minutes on 2
# cores), ending with the best gait's speed and metrics.
# Extra arguments go to `strider local`, e.g. --budget minutes=2 or --clients 2.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DSTRIDER_WERROR=ON
cmake --build build/release --target strider strider-server strider-client -j"$(nproc)"
exec build/release/cli/strider local --species homo "$@"
