#!/bin/bash
#SBATCH --job-name=strider-client
#SBATCH --array=0-63            # 64 nodes' worth of clients
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=32      # one simulation thread per core
#SBATCH --time=2-00:00:00
#SBATCH --requeue               # a pre-empted client just comes back
# The server and the token file (mode 600, in the submitting user's home)
# can be overridden at submission: sbatch --export=ALL,STRIDER_SERVER=host:port
server=${STRIDER_SERVER:-strider-head.example.org:7878}
token=${STRIDER_TOKEN_FILE:-$HOME/.strider/strider.token}
# One client id per array task: a requeued task comes back as the same client.
# STRIDER_CLIENT_ARGS: extra strider-client flags, split on spaces.
# shellcheck disable=SC2086
exec strider-client --connect "$server" --token-file "$token" --threads "$SLURM_CPUS_PER_TASK" \
  --client-id "slurm-${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}" ${STRIDER_CLIENT_ARGS:-}
