#!/bin/sh
# submit.sh — a geardyn study on a Slurm cluster in N shards and a merge:
#   sh examples/slurm/submit.sh CASEFILE N [RESULTS]
# submits array.sbatch as a job array of N tasks (shards 0..N-1) and
# merge.sbatch after it (--dependency=afterok: only when every shard
# succeeded), and prints both job ids. The folders go under GEARDYN_SCRATCH
# (default /scratch/$USER/geardyn: a filesystem every node sees), RESULTS
# defaulting to GEARDYN_SCRATCH/<array job id>/results. Run it from the
# folder that holds logs/ (created here). README, "Clusters: Slurm and MPI".
set -eu
[ $# -ge 2 ] || { echo "usage: sh submit.sh CASEFILE N [RESULTS]" >&2; exit 2; }
CASEFILE=$(realpath "$1")
N=$2
here=$(dirname "$(realpath "$0")")
mkdir -p logs
# --parsable: sbatch prints the job id alone.
array_id=$(CASEFILE="$CASEFILE" GEARDYN_SCRATCH="${GEARDYN_SCRATCH:-}" sbatch --parsable --export=ALL --array="0-$((N - 1))" \
    "$here/array.sbatch")
array_id=${array_id%%;*} # --parsable prints "id;cluster" on a federation
scratch=${GEARDYN_SCRATCH:-/scratch/$USER/geardyn}
SHARDS=$scratch/$array_id/shards
RESULTS=${3:-$scratch/$array_id/results}
# the array's tasks were given SHARDS from the same job id (array.sbatch)
merge_id=$(SHARDS="$SHARDS" RESULTS="$RESULTS" sbatch --parsable --export=ALL \
    --dependency="afterok:$array_id" "$here/merge.sbatch")
merge_id=${merge_id%%;*}
echo "shards: job array $array_id (N = $N) into $SHARDS"
echo "merge and report: job $merge_id into $RESULTS (after every shard succeeded)"
