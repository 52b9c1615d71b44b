#!/bin/sh
# mc_scale.sh GEARDYN [CASEFILE] — a Monte Carlo tolerance study
# (default examples/tolerances.ini) at 200 and 2000 samples: the ordinary
# run on one thread, and `mpirun -np 1` and `-np 2` of a geardyn built with
# -DGD_MPI=ON: samples per second, the speed-up over the ordinary run,
# each process's peak RSS (GNU time's %M, per rank) and CPU seconds. The
# Monte Carlo folders of the MPI runs are compared with the ordinary run's
# byte for byte (the script fails when they differ). The sample count is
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
  /usr/bin/time -f "%M %U %S" -o one$samples.txt "$geardyn" run mc$samples.ini \
    --out one$samples --jobs 1 --quiet
  t1=$(now)
  base=$(echo "$t1 - $t0" | bc -l)
  printf '%5d samples, 1 process, 1 thread: %6.2f s, %6.2f samples/s, peak RSS %s kB, CPU %s s\n' \
    $samples "$base" "$(echo "$samples / $base" | bc -l)" "$(cut -d' ' -f1 one$samples.txt)" \
    "$(awk '{print $2 + $3}' one$samples.txt)"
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
