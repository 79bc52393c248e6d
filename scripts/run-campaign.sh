#!/usr/bin/env bash
# Campaigns on this machine for a bounded time: a server and one client per
# core on a local database, progress every minute, and at the end (time up,
# every campaign ended, or Ctrl-C) each record exported to results/NAME/ so
# it can be committed and continued later.
#
#   bash scripts/run-campaign.sh homo 60                 # new campaign, 60 minutes
#   bash scripts/run-campaign.sh homo 60 results/homo    # continue an exported record
#   bash scripts/run-campaign.sh --sweep tyrannosaurus 600
#       # the method's sensitivity set (extensor mass 2.5 and 7.5 % per joint,
#       # Vmax 4 and 12 fibre lengths/s), one campaign per variant, each
#       # continued from results/tyrannosaurus-VARIANT/ when that exists
#   SWEEP_VARIANTS='extensor-mass-percent=2.5 extensor-mass-percent=7.5' \
#     bash scripts/run-campaign.sh --sweep tyrannosaurus 90
#       # only those variants of the set, so each gets a larger share of the
#       # clients
#
# New campaigns use the settings in docs/campaigns.md (GA population 100,
# 150 generations a round, 1 ms step, fall penalty 1, seed 1); CAMPAIGN_ARGS,
# when set, replaces them with its own flags of `strider campaign create`,
# e.g. adding local CMA-ES morphing rounds (--morph-optimiser cmaes
# --morph-population 16 --morph-sigma0 0.05 --morph-generations 100
# --morph-restarts 0: about 10 times cheaper, measured good on Homo and
# worse on Tyrannosaurus; docs/campaigns.md "Rounds").
#
# When the time is up, a round that is running is let finish (at most
# GRACE_MINUTES more, default 30), because an exported record re-runs its
# open round from the start on import: stopping mid-round wastes that round.
#
# RECORD_OUT, when set, is the folder a single campaign's record is exported
# to instead of results/SPECIES, e.g. another seed of a species' campaign:
#   CAMPAIGN_ARGS='... --seed 2' RECORD_OUT=results/seed-spread/homo-seed-2 \
#     bash scripts/run-campaign.sh homo 60
#
# MAX_TRIES, when set, gives a record that ended in phase 1 without a
# good-quality gait more tries, up to MAX_TRIES in all (`strider campaign
# extend`; the method repeats runs until one is good quality):
#   MAX_TRIES=10 bash scripts/run-campaign.sh velociraptor 60 results/velociraptor
#
# BRIDGE_ROUNDS, when set, gives such a record bridging rounds instead (or
# as well: both are `strider campaign extend` flags): up to BRIDGE_ROUNDS
# morphing rounds from its farthest try that stays up at both steps, until
# one is good quality (not the method's; docs/campaigns.md "Bridging"):
#   BRIDGE_ROUNDS=10 bash scripts/run-campaign.sh velociraptor 60 results/velociraptor
#
# IMPORT_ARGS, when set, are flags of `strider campaign import` for the
# record: a branch of it, e.g. its tries (rounds 0-3) with morphing rounds of
# 50 generations, a comparison of round designs from the same tries:
#   IMPORT_ARGS='--rounds 4 --morph-generations 50' \
#     RECORD_OUT=results/experiments/dromaius-morph-50-generations \
#     bash scripts/run-campaign.sh dromaius 60 results/dromaius
#
# STRIDER_BIN_DIR, when set, is a folder holding strider, strider-server and
# strider-client to use as they are (nothing is installed or built): e.g. a
# copy, so the source tree can be rebuilt while a campaign runs.
set -euo pipefail
# The whole script is one block, read before it runs: bash otherwise reads a
# script as it goes, so editing it (a git pull) while a campaign runs for
# hours would make the running one execute the new file's bytes from where
# it was, and skip the grace period and the export's order.
{
usage="usage: run-campaign.sh [--sweep] SPECIES MINUTES [RECORD_DIR]"
sweep=0
if [ "${1:-}" = "--sweep" ]; then sweep=1; shift; fi
species=${1:?$usage}
minutes=${2:?$usage}
record=${3:-}
if [ "$sweep" = 1 ] && [ -n "${RECORD_OUT:-}" ]; then
  echo "run-campaign.sh: RECORD_OUT is for a single campaign; a sweep writes results/SPECIES-VARIANT/" >&2
  exit 2
fi
if [ -n "${MAX_TRIES:-}" ] && { [ "$sweep" = 1 ] || [ -z "$record" ]; }; then
  echo "run-campaign.sh: MAX_TRIES is for continuing a single record (RECORD_DIR); a new campaign takes --max-tries in CAMPAIGN_ARGS" >&2
  exit 2
fi
if [ -n "${BRIDGE_ROUNDS:-}" ] && { [ "$sweep" = 1 ] || [ -z "$record" ]; }; then
  echo "run-campaign.sh: BRIDGE_ROUNDS is for continuing a single record (RECORD_DIR); a new campaign takes --bridge-rounds in CAMPAIGN_ARGS" >&2
  exit 2
fi
if [ -n "${IMPORT_ARGS:-}" ] && { [ "$sweep" = 1 ] || [ -z "$record" ]; }; then
  echo "run-campaign.sh: IMPORT_ARGS are for importing a single record (RECORD_DIR)" >&2
  exit 2
fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
if [ -n "${STRIDER_BIN_DIR:-}" ]; then
  strider=$STRIDER_BIN_DIR/strider
  server_exe=$STRIDER_BIN_DIR/strider-server
  client_exe=$STRIDER_BIN_DIR/strider-client
else
  bash scripts/install-deps.sh
  cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DSTRIDER_WERROR=ON >/dev/null
  cmake --build build/release --target strider strider-server strider-client -j"$(nproc)"
  strider=build/release/cli/strider
  server_exe=build/release/server/strider-server
  client_exe=build/release/client/strider-client
fi
work=$(mktemp -d /tmp/strider-campaign-XXXXXX)
db=$work/campaign.db
# shellcheck disable=SC2206  # the flags are words
create_args=(${CAMPAIGN_ARGS:---population 100 --generations 150 --dt 0.001 --fall-penalty 1 --seed 1})
ids=()   # campaign ids in $db
outs=()  # the record folder of each
if [ "$sweep" = 1 ]; then
  for variant in ${SWEEP_VARIANTS:-extensor-mass-percent=2.5 extensor-mass-percent=7.5 vmax=4 vmax=12}; do
    name=$species-${variant/=/-}
    if [ -d "results/$name" ]; then
      ids+=("$($strider campaign import "results/$name" --db "$db")")
    else
      ids+=("$($strider sweep --db "$db" --species "$species" --vary "$variant" --models-dir "$work" "${create_args[@]}")")
    fi
    outs+=("results/$name")
  done
else
  if [ -n "$record" ]; then
    # shellcheck disable=SC2206  # the flags are words
    import_args=(${IMPORT_ARGS:-})
    ids+=("$($strider campaign import "$record" --db "$db" "${import_args[@]}")")
    extend_args=()
    if [ -n "${MAX_TRIES:-}" ]; then extend_args+=(--max-tries "$MAX_TRIES"); fi
    if [ -n "${BRIDGE_ROUNDS:-}" ]; then extend_args+=(--bridge-rounds "$BRIDGE_ROUNDS"); fi
    if [ ${#extend_args[@]} -gt 0 ]; then $strider campaign extend --db "$db" --campaign "${ids[0]}" "${extend_args[@]}"; fi
  else
    ids+=("$($strider campaign create --db "$db" --species "$species" "${create_args[@]}")")
  fi
  outs+=("${RECORD_OUT:-results/$species}")
fi
port=$((47000 + RANDOM % 2000))
$server_exe --db "$db" --listen 127.0.0.1:$port >"$work/server.log" 2>&1 &
pids=($!)
sleep 1
for i in $(seq "$(nproc)"); do
  $client_exe --connect 127.0.0.1:$port --client-id "local-$i" --threads 1 >"$work/client-$i.log" 2>&1 &
  pids+=($!)
done
finish() {
  kill "${pids[@]}" 2>/dev/null || true
  wait 2>/dev/null || true
  # Each client's last line: how much of the time its threads evaluated.
  grep -h "threads busy" "$work"/client-*.log || true
  for k in "${!ids[@]}"; do
    # Replace a record only once the new one is complete.
    $strider campaign export --db "$db" --campaign "${ids[$k]}" -o "$work/record-$k"
    rm -rf "${outs[$k]}"
    mkdir -p "$(dirname "${outs[$k]}")"
    cp -r "$work/record-$k" "${outs[$k]}"
    $strider campaign status --db "$db" --campaign "${ids[$k]}"
  done
  echo "database and logs: $work"
}
trap finish EXIT
any_running() {
  for id in "${ids[@]}"; do
    $strider campaign status --db "$db" --campaign "$id" --json | grep -q '"state":"running"' && return 0
  done
  return 1
}
end=$((SECONDS + minutes * 60))
while [ $SECONDS -lt $end ] && any_running; do
  $strider campaign list --db "$db" | tail -n +2
  for _ in $(seq 12); do
    sleep 5
    any_running || break 2
  done
done
# Rounds so far (the open one included) of every campaign still running.
rounds_now() {
  for id in "${ids[@]}"; do
    local status
    status=$($strider campaign status --db "$db" --campaign "$id" --json)
    if grep -q '"state":"running"' <<<"$status"; then
      grep -o '"round":' <<<"$status" | wc -l
    else
      echo done
    fi
  done
}
at_end=$(rounds_now)
grace_end=$((SECONDS + ${GRACE_MINUTES:-30} * 60))
if any_running; then echo "time is up: letting the open rounds finish (at most ${GRACE_MINUTES:-30} min)"; fi
while any_running && [ $SECONDS -lt $grace_end ]; do
  now=$(rounds_now)
  # Stop once no campaign is still in the round it was in at the deadline.
  still_open=0
  while read -r before && read -r after <&3; do
    if [ "$after" != done ] && [ "$after" = "$before" ]; then still_open=1; fi
  done <<<"$at_end" 3<<<"$now"
  [ $still_open = 0 ] && break
  sleep 5
done
exit
}
