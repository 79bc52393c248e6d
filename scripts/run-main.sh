#!/usr/bin/env bash
# The README's main job: build the release binaries and optimise the default
# species (homo) on this machine with `strider local` and its defaults (GA,
# population 100, search step 1 ms, a fall costing a whole run at the start
# speed, at most 8 minutes), ending with the best gait's speed and metrics
# and its re-simulation at half the step.
# Extra arguments go to `strider local`, e.g. --budget minutes=2 or --clients 2.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DSTRIDER_WERROR=ON
cmake --build build/release --target strider strider-server strider-client -j"$(nproc)"
exec build/release/cli/strider local --species homo "$@"
