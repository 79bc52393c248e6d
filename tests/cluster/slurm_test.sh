#!/usr/bin/env bash
# A real Slurm job array of strider clients (docs/cluster.md): a one-node
# Slurm cluster of its own (munged, slurmctld, slurmd; everything in a
# temporary directory through SLURM_CONF, ports on 127.0.0.1), a
# strider-server on 127.0.0.1 with a token file, and the shipped sbatch
# script submitted as an N-task array. The tasks' clients must finish a small
# run on the test biped, each of them with evaluations of its own, and every
# task must end COMPLETED with exit code 0. The cluster is stopped whatever
# happens. Exit 77 (ctest: skipped) without root or without the packages.
#
#   slurm_test.sh SBATCH_SCRIPT STRIDER STRIDER_SERVER STRIDER_CLIENT MODEL
set -euo pipefail
# Absolute paths: the tasks run in another directory.
sbatch_script=$(realpath "$1") strider=$(realpath "$2") server_bin=$(realpath "$3")
client_bin=$(realpath "$4") model=$(realpath "$5")
tasks=${STRIDER_SLURM_TASKS:-4}

skip() { echo "SKIP: $*"; exit 77; }
[ "$EUID" -eq 0 ] || skip "not root: slurmd must run as root to launch jobs (and this cluster's SlurmUser is root)"
PATH=$PATH:/usr/sbin:/sbin
for c in munged mungekey slurmctld slurmd slurmstepd sbatch squeue scontrol scancel sinfo sqlite3 ss; do
  command -v "$c" > /dev/null || skip "$c not found (scripts/install-deps.sh installs slurm-wlm, munge, sqlite3, iproute2)"
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/strider-slurm.XXXXXX")
chmod 755 "$tmp"   # slurmstepd and munge clients must reach the munge socket
conf=$tmp/slurm.conf
slurm_pids=()      # daemons started here, stopped by pid in cleanup
job=""
ok=0

# stop_pid PID: SIGTERM, then SIGKILL if it is still there after 5 s.
stop_pid() {
  [ -n "$1" ] || return 0
  kill "$1" 2> /dev/null || return 0
  for _ in $(seq 50); do kill -0 "$1" 2> /dev/null || return 0; sleep 0.1; done
  kill -9 "$1" 2> /dev/null
}

log_tails() {
  for f in "$tmp"/*.log "$tmp"/task-*.out; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 25 "$f"; }
  done
}

cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  trap '' PIPE   # a closed stdout must not stop the cleanup half-way
  set +e
  [ "$ok" = 1 ] || log_tails
  [ -n "$job" ] && SLURM_CONF=$conf timeout 5 scancel "$job" 2> /dev/null
  stop_pid "${server_pid:-}"
  SLURM_CONF=$conf timeout 5 scontrol shutdown > /dev/null 2>&1
  # slurmctld and slurmd first (they shut down through munge), munged last.
  for p in "${slurm_pids[@]}" "${munged_pid:-}"; do stop_pid "$p"; done
  # slurmstepd and the tasks' clients are not our children and may outlive
  # slurmd: find them by the slurm.conf they inherited, which is this test's.
  for e in $(grep -lzxF "SLURM_CONF=$conf" /proc/[0-9]*/environ 2> /dev/null); do
    p=${e#/proc/}
    p=${p%/environ}
    [ "$p" != $$ ] && kill -9 "$p" 2> /dev/null
  done
  wait 2> /dev/null
  echo "slurm: cluster stopped after $SECONDS s in all, $tmp removed"
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP PIPE

# wait_until SECONDS WHAT COMMAND...: polls COMMAND every 0.2 s.
wait_until() {
  local limit=$1 what=$2
  shift 2
  local end=$((SECONDS + limit))
  until "$@"; do
    [ "$SECONDS" -lt "$end" ] || { echo "FAIL: $what within ${limit} s"; exit 1; }
    sleep 0.2
  done
}

# A free port below the ephemeral range (32768 and up on Linux by default),
# so that no port-0 listener or outgoing connection takes it meanwhile.
free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 12000))
    [ -z "$(ss -Hltn "sport = :$p")" ] && { echo "$p"; return; }
  done
}

sql() { sqlite3 -readonly -cmd '.timeout 5000' "$tmp/strider.db" "$@"; }

# --- munge: a key and socket of this test only (--force: munged distrusts
# keys and sockets below a world-writable directory such as /tmp).
mkdir -m 755 "$tmp/munge"
mungekey --create --keyfile="$tmp/munge/munge.key"
munged -F --force --socket="$tmp/munge/socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/seed" --log-file="$tmp/munged.log" 2> /dev/null &
munged_pid=$!
wait_until 10 "munged to create its socket" test -S "$tmp/munge/socket"

# --- Slurm: the node as slurmd sees this machine (CPUs, sockets, memory), so
# it registers without being drained; proctrack/linuxproc and task/none need
# no cgroups; no accounting daemon; batch_sched_delay=0 starts the array at
# once; OverSubscribe lets all N one-CPU tasks run together on fewer cores.
hw=$(slurmd -C | head -n 1 | sed 's/^NodeName=[^ ]* //')
mkdir "$tmp/state" "$tmp/spool"
ctld_port=$(free_port)
slurmd_port=$(free_port)
while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
cat > "$conf" << EOF
ClusterName=strider-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
NodeName=strider-node NodeAddr=127.0.0.1 $hw State=UNKNOWN
PartitionName=test Nodes=strider-node Default=YES MaxTime=INFINITE OverSubscribe=FORCE:$tasks State=UP
EOF
export SLURM_CONF=$conf
started=$SECONDS
slurmctld -D -i > /dev/null 2>&1 &
slurm_pids+=($!)
slurmd -D -N strider-node > /dev/null 2>&1 &
slurm_pids+=($!)
node_idle() { [ "$(sinfo -h -n strider-node -o %t 2> /dev/null)" = idle ]; }
wait_until 20 "the Slurm node to be idle" node_idle
echo "slurm: cluster up in $((SECONDS - started)) s: $(sinfo -h -o '%P %a %D %t %N %c')"

# --- the server, on loopback with a token.
head -c 32 /dev/urandom | base64 > "$tmp/strider.token"
chmod 600 "$tmp/strider.token"
"$server_bin" --db "$tmp/strider.db" --listen 127.0.0.1:0 --token-file "$tmp/strider.token" > "$tmp/server.log" 2>&1 &
server_pid=$!
listening() { grep -q 'listening on ' "$tmp/server.log"; }
wait_until 10 "strider-server to listen" listening
address=$(sed -n 's/.*listening on \([0-9.]*:[0-9]*\).*/\1/p' "$tmp/server.log" | head -n 1)
echo "server: $address"

# --- the array: the shipped script, as docs/cluster.md submits it, sized for
# this node; batch 1 spreads a small run over all the tasks.
PATH=$(dirname "$client_bin"):$PATH
job=$(STRIDER_SERVER=$address STRIDER_TOKEN_FILE=$tmp/strider.token STRIDER_CLIENT_ARGS="--batch 1" \
  sbatch --parsable --export=ALL --array=0-$((tasks - 1)) --cpus-per-task=1 \
  --chdir="$tmp" --output="$tmp/task-%a.out" "$sbatch_script")
echo "slurm: submitted array job $job ($tasks tasks)"
array_gone() { [ -z "$(squeue -h -j "$job" 2> /dev/null)" ]; }
connected() { [ "$(sql 'SELECT clients_connected FROM server_heartbeat' 2> /dev/null)" = "$tasks" ]; }
wait_until 60 "all $tasks array tasks' clients to connect" eval 'connected || array_gone'
array_gone && { echo "FAIL: the array tasks ended before their clients connected"; exit 1; }
echo "slurm: $tasks clients connected after $((SECONDS - started)) s"

# The run starts only now, so that every task is there to take part.
run=$("$strider" run create --db "$tmp/strider.db" --model "$model" --population 16 --generations 3 \
  --seed 7 --stall-generations 0 --name slurm-array)
done_state() { [ "$(sql "SELECT state FROM runs WHERE id = $run")" = done ]; }
wait_until 120 "run $run to finish" eval 'done_state || array_gone'
done_state || { echo "FAIL: the array tasks ended before run $run was done"; exit 1; }
# Stop the clients as a user would, but gracefully: SIGTERM to each task's
# batch process (the client itself, exec'd), without cancelling the jobs; a
# client stopped so says goodbye and exits 0, so each task must be COMPLETED.
scancel --batch --signal=TERM "$job"
wait_until 30 "the array tasks to exit after SIGTERM" array_gone
echo "slurm: run $run done and the array finished after $((SECONDS - started)) s"

# --- checks
fail=0
echo "evaluations by client:"
sql "SELECT c.name || ' ' || count(*) FROM individuals i JOIN clients c ON c.id = i.evaluated_by
                    WHERE i.run = $run GROUP BY c.name ORDER BY c.name" | sed 's/^/  /'
for ((t = 0; t < tasks; t++)); do
  name="slurm-${job}_$t"
  n=$(sql "SELECT count(*) FROM individuals i JOIN clients c ON c.id = i.evaluated_by
           WHERE i.run = $run AND c.name = '$name'")
  [ "$n" -gt 0 ] || { echo "FAIL: array task $t (client $name) evaluated nothing"; fail=1; }
  line=$(scontrol -o show job "${job}_$t")
  grep -q 'JobState=COMPLETED' <<< "$line" && grep -q 'ExitCode=0:0' <<< "$line" \
    || { echo "FAIL: array task $t: $(grep -o 'JobState=[^ ]*\|ExitCode=[^ ]*' <<< "$line" | tr '\n' ' ')"; fail=1; }
done
# The array did all the work: every individual evaluated, each one not
# carried over as an elite (those keep their fitness) by one of its tasks.
bad=$(sql "SELECT count(*) FROM individuals i LEFT JOIN clients c ON c.id = i.evaluated_by
           WHERE i.run = $run AND (i.status NOT IN ('done', 'verified')
                 OR (i.carried = 0 AND coalesce(c.name, '') NOT LIKE 'slurm-${job}\_%' ESCAPE '\'))")
[ "$bad" = 0 ] || { echo "FAIL: $bad individuals not evaluated by the array's clients"; fail=1; }
# A best is verified by a second client: here, another array task.
verified=$(sql "SELECT count(*) FROM individuals i JOIN clients c ON c.id = i.verified_by
                WHERE i.run = $run AND i.status = 'verified' AND c.name LIKE 'slurm-${job}\_%' ESCAPE '\'
                  AND i.verified_by <> i.evaluated_by")
[ "$verified" -gt 0 ] || { echo "FAIL: no result of run $run was verified by a second array task"; fail=1; }
echo "run $run: $(sql "SELECT 'generation ' || generation || ', evaluations ' || evaluations || ', best fitness '
                             || best_fitness FROM runs WHERE id = $run"), $verified verified by a second task"
[ "$fail" = 0 ] || exit 1
ok=1
echo "PASS: $tasks Slurm array tasks finished run $run, each with evaluations of its own ($((SECONDS - started)) s)"
