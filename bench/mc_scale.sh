#!/bin/sh
# mc_scale.sh GEARDYN [CASEFILE] — a Monte Carlo tolerance study
# (default examples/tolerances.ini) at 200 and 2000 samples: the ordinary
# run on one thread with the samples on the scalar path (GD_BATCH_LANES=1)
# and in the lanes of the batched RK4 (the default), and `mpirun -np 1` and
# `-np 2` of a geardyn built with -DGD_MPI=ON: samples per second (and per
# CPU second), the speed-up over the ordinary run, each process's peak RSS
# (GNU time's %M, per rank) and CPU seconds. The Monte Carlo folders of the
# scalar and MPI runs are compared with the ordinary run's byte for byte
# (the script fails when they differ); MPI_RUNS=0 skips the MPI rows. The sample count is
# set by rewriting the section's `samples =` line. Time-based: run it on
# an idle machine, or read the CPU seconds beside the wall times.
set -eu
geardyn=$1
src=$(cd "$(dirname "$0")/.." && pwd)
casefile=${2:-$src/examples/tolerances.ini}
work=$(mktemp -d /tmp/gd_mc_scale.XXXXXX)
trap 'rm -rf "$work"' EXIT
root=""
[ "$(id -u)" -eq 0 ] && root=--allow-run-as-root
now() { date +%s.%N; }
cd "$work"
name=$(sed -n 's/^\[montecarlo \(.*\)\]$/\1/p' "$casefile" | head -1)
for samples in 200 2000; do
  sed "s/^samples = .*/samples = $samples/" "$casefile" > mc$samples.ini
  t0=$(now)
  GD_BATCH_LANES=1 /usr/bin/time -f "%M %U %S" -o scalar$samples.txt "$geardyn" run \
    mc$samples.ini --out scalar$samples --jobs 1 --quiet
  t1=$(now)
  w=$(echo "$t1 - $t0" | bc -l)
  cpu1=$(awk '{print $2 + $3}' scalar$samples.txt)
  printf '%5d samples, 1 thread, scalar:  %6.2f s, %6.2f samples/s, %6.2f samples per CPU s, peak RSS %s kB, CPU %s s\n' \
    $samples "$w" "$(echo "$samples / $w" | bc -l)" "$(echo "$samples / $cpu1" | bc -l)" \
    "$(cut -d' ' -f1 scalar$samples.txt)" "$cpu1"
  t0=$(now)
  env -u GD_BATCH_LANES /usr/bin/time -f "%M %U %S" -o one$samples.txt "$geardyn" run \
    mc$samples.ini --out one$samples --jobs 1 --quiet
  t1=$(now)
  base=$(echo "$t1 - $t0" | bc -l)
  cpu=$(awk '{print $2 + $3}' one$samples.txt)
  diff -r "scalar$samples/$name" "one$samples/$name"
  printf '%5d samples, 1 thread, batched: %6.2f s, %6.2f samples/s, %6.2f samples per CPU s, peak RSS %s kB, CPU %s s (%.2f x the scalar CPU rate)\n' \
    $samples "$base" "$(echo "$samples / $base" | bc -l)" "$(echo "$samples / $cpu" | bc -l)" \
    "$(cut -d' ' -f1 one$samples.txt)" "$cpu" "$(echo "$cpu1 / $cpu" | bc -l)"
  [ "${MPI_RUNS:-1}" = 0 ] && continue
  for np in 1 2; do
    t0=$(now)
    mpirun -np $np --oversubscribe $root /usr/bin/time -f "%M %U %S" -a -o mpi$np-$samples.txt \
      "$geardyn" run mc$samples.ini --out mpi$np-$samples --quiet
    t1=$(now)
    diff -r "mpi$np-$samples/$name" "one$samples/$name"
    w=$(echo "$t1 - $t0" | bc -l)
    printf '%5d samples, mpirun -np %d:      %6.2f s, %6.2f samples/s, speed-up %.2f, peak RSS per rank %s kB, CPU %s s\n' \
      $samples $np "$w" "$(echo "$samples / $w" | bc -l)" "$(echo "$base / $w" | bc -l)" \
      "$(cut -d' ' -f1 mpi$np-$samples.txt | tr '\n' ' ' | sed 's/ $//')" \
      "$(awk '{s += $2 + $3} END {print s}' mpi$np-$samples.txt)"
  done
done
