#!/bin/bash
# mpi.sbatch — one geardyn study over MPI ranks on several nodes (geardyn
# built with -DGD_MPI=ON; README, "Clusters: Slurm and MPI"):
#   CASEFILE=study.ini sbatch examples/slurm/mpi.sbatch
# Rank 0 hands the study's items to the ranks as they finish (dynamic load
# balancing) and solves items itself; RESULTS is the same bytes as the
# study run in one process (provenance.json apart). One rank per core:
# every rank solves on one thread.
#
#SBATCH --job-name=geardyn-mpi
#SBATCH --partition=compute
# 4 nodes of 32 cores: 128 ranks. The items are cases and sweeps: more
# ranks than items leave ranks idle.
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=1G
#SBATCH --time=02:00:00
#SBATCH --output=logs/geardyn-mpi-%j.out
set -euo pipefail

# The MPI the geardyn build was linked with (Open MPI 4.1 here).
# module load openmpi/4.1 geardyn-mpi
GEARDYN=${GEARDYN:-geardyn}
: "${CASEFILE:?set CASEFILE}"
# On a filesystem every node sees: each rank writes RESULTS/.rank-R/ and
# rank 0 moves the folders into RESULTS at the end.
RESULTS=${RESULTS:-${GEARDYN_SCRATCH:-/scratch/$USER/geardyn}/$SLURM_JOB_ID/results}
mkdir -p "$(dirname "$RESULTS")" logs

# mpirun takes the nodes and ranks from Slurm's allocation (srun --mpi=pmix
# works too where Open MPI was built with PMIx).
mpirun "$GEARDYN" run "$CASEFILE" --out "$RESULTS"
exec "$GEARDYN" report --from "$RESULTS"
