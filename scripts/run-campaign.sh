#!/usr/bin/env bash
# A campaign on this machine for a bounded time: a server and one client per
# core on a local database, the campaign's progress every minute, and at the
# end (time up, campaign ended, or Ctrl-C) its record exported to
# results/NAME/ so it can be committed and continued later.
#
#   bash scripts/run-campaign.sh homo 60                 # new campaign, 60 minutes
#   bash scripts/run-campaign.sh homo 60 results/homo    # continue an exported record
#
# New campaigns use the settings in docs/campaigns.md (GA population 100,
# 150 generations a round, 1 ms step, fall penalty 1, seed 1); CAMPAIGN_ARGS,
# when set, replaces them with its own flags of `strider campaign create`.
set -euo pipefail
species=${1:?usage: run-campaign.sh SPECIES MINUTES [RECORD_DIR]}
minutes=${2:?usage: run-campaign.sh SPECIES MINUTES [RECORD_DIR]}
record=${3:-}
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DSTRIDER_WERROR=ON >/dev/null
cmake --build build/release --target strider strider-server strider-client -j"$(nproc)"
bin=build/release
work=$(mktemp -d /tmp/strider-campaign-XXXXXX)
db=$work/campaign.db
if [ -n "$record" ]; then
  id=$($bin/cli/strider campaign import "$record" --db "$db")
else
  # shellcheck disable=SC2086  # the flags are words
  id=$($bin/cli/strider campaign create --db "$db" --species "$species" \
       ${CAMPAIGN_ARGS:---population 100 --generations 150 --dt 0.001 --fall-penalty 1 --seed 1})
fi
out=results/$species
port=$((47000 + RANDOM % 2000))
$bin/server/strider-server --db "$db" --listen 127.0.0.1:$port >"$work/server.log" 2>&1 &
pids=($!)
sleep 1
for i in $(seq "$(nproc)"); do
  $bin/client/strider-client --connect 127.0.0.1:$port --client-id "local-$i" --threads 1 >"$work/client-$i.log" 2>&1 &
  pids+=($!)
done
finish() {
  kill "${pids[@]}" 2>/dev/null || true
  wait 2>/dev/null || true
  # Replace the record only once the new one is complete.
  $bin/cli/strider campaign export --db "$db" --campaign "$id" -o "$work/record"
  rm -rf "$out"
  mkdir -p "$(dirname "$out")"
  cp -r "$work/record" "$out"
  $bin/cli/strider campaign status --db "$db" --campaign "$id"
  echo "database and logs: $work"
}
trap finish EXIT
end=$((SECONDS + minutes * 60))
while [ $SECONDS -lt $end ]; do
  state=$($bin/cli/strider campaign status --db "$db" --campaign "$id" --json | grep -o '"state":"[a-z]*"' | head -1)
  $bin/cli/strider campaign list --db "$db" | tail -n +2
  [ "$state" = '"state":"running"' ] || break
  for _ in $(seq 12); do
    sleep 5
    $bin/cli/strider campaign status --db "$db" --campaign "$id" --json | grep -q '"state":"running"' || break 2
  done
done
