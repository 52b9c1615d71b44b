#!/bin/bash
# array.sbatch — one shard of a geardyn study per task of a Slurm job
# array (README, "Clusters: Slurm and MPI"). submit.sh submits it with
# --array=0-(N-1) and the case file in CASEFILE; each task runs
#   geardyn run CASEFILE --shard slurm --out SHARDS/shard-K
# where --shard slurm takes K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN
# and N = SLURM_ARRAY_TASK_COUNT. Every task writes its own folder; merge.sbatch
# joins them. Edit the #SBATCH lines for your cluster.
#
#SBATCH --job-name=geardyn-shard
# The partition (queue) of short CPU jobs: `sinfo -s` lists yours.
#SBATCH --partition=compute
# One task, its cores for geardyn's threads (--jobs below).
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
# Memory per task: a case of the paper's pair holds a few MB; a long
# t_end or fine --stride needs more (geardyn refuses a case that does not
# fit, exit 2, before it solves).
#SBATCH --mem=4G
# Wall-time limit per shard: the items of one shard, about 1/N of the
# one-process time of the study (time it once with N = 1 on a login node,
# or from provenance.json of a smaller study).
#SBATCH --time=01:00:00
# Slurm's log of each task, %A the array's job id, %a the task.
#SBATCH --output=logs/geardyn-%A_%a.out
set -euo pipefail

# The module that provides geardyn (or a path: GEARDYN=/opt/geardyn/bin/geardyn).
# module load geardyn
GEARDYN=${GEARDYN:-geardyn}
: "${CASEFILE:?set CASEFILE (submit.sh does)}"
# A shared filesystem every node and the merge job see (scratch, not $HOME:
# a study's response.csv files can be large).
SHARDS=${SHARDS:-${GEARDYN_SCRATCH:-/scratch/$USER/geardyn}/$SLURM_ARRAY_JOB_ID/shards}

K=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
mkdir -p "$SHARDS"
exec "$GEARDYN" run "$CASEFILE" --shard slurm --out "$SHARDS/shard-$K" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}"
