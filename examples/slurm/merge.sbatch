#!/bin/bash
# merge.sbatch — the dependent job after array.sbatch (submit.sh submits it
# with --dependency=afterok:ARRAY_ID, so that it starts only when every
# shard ended with exit status 0): joins the shard folders into one results
# folder, the same bytes as the study run in one process, and draws the
# report from it (README, "Clusters: Slurm and MPI").
#
#SBATCH --job-name=geardyn-merge
#SBATCH --partition=compute
# The merge links (or copies) files and writes three JSON files; the report
# draws every figure on one core and renders nothing in 3D.
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --mem=4G
#SBATCH --time=00:30:00
#SBATCH --output=logs/geardyn-merge-%j.out
set -euo pipefail

# module load geardyn
GEARDYN=${GEARDYN:-geardyn}
: "${SHARDS:?set SHARDS, the folder of the shard-K folders (submit.sh does)}"
: "${RESULTS:?set RESULTS, the merged folder (submit.sh does)}"

# Refuses (exit 2, nothing written) a missing or duplicate shard, shards of
# another case file and a shard that did not finish: then rerun that task
# (sbatch --array=K array.sbatch) and this job again.
"$GEARDYN" merge "$SHARDS"/shard-* --out "$RESULTS"
exec "$GEARDYN" report --from "$RESULTS"
