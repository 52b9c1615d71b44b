#!/bin/sh
# mpi_scale.sh GEARDYN [CASEFILE [CASES]] — the study of CASEFILE on 1 and
# 2 MPI ranks (a geardyn built with -DGD_MPI=ON) and as 2 shards merged:
# items per second, the speed-up over one process, and each process's peak
# RSS (GNU time's %M, per rank). Without CASEFILE: the paper's pair at
# t_end 0.2 s in a torque study of CASES cases (default 24), written to a
# temporary folder. Prints one line per run; the folders are compared with
# the one-process study byte for byte (provenance.json apart) and the
# script fails when they differ. GD_BENCH_T_END sets t_end (default 0.2 s;
# the window opens at half of it).
# Time-based: run it on an idle machine, or
# read the CPU seconds beside the wall time. (A Monte Carlo section's
# samples, once the case file has one, are items like the cases.)
set -eu
geardyn=$1
src=$(dirname "$0")/..
work=$(mktemp -d /tmp/gd_mpi_scale.XXXXXX)
trap 'rm -rf "$work"' EXIT
if [ $# -ge 2 ]; then
  casefile=$(realpath "$2")
else
  n=${3:-24}
  casefile=$work/study.ini
  {
    awk '/^\[study /{exit} {print}' "$src/examples/paper.ini" |
      sed "s/^t_end_s = .*/t_end_s = ${GD_BENCH_T_END:-0.2}/; s/^t_steady_s = .*/t_steady_s = $(echo "${GD_BENCH_T_END:-0.2} / 2" | bc -l)/"
    printf '\n[study torque]\noperation.pinion_torque_N_m = '
    i=1; while [ $i -le "$n" ]; do printf '%s%d' "$([ $i -gt 1 ] && echo ', ')" $((50 + 10 * i)); i=$((i + 1)); done
    printf '\nids = '
    i=1; while [ $i -le "$n" ]; do printf '%st%d' "$([ $i -gt 1 ] && echo ', ')" $i; i=$((i + 1)); done
    printf '\n'
  } > "$casefile"
fi
root=""
[ "$(id -u)" -eq 0 ] && root=--allow-run-as-root
cd "$work"
now() { date +%s.%N; }
# one process: shard 0 of 1 (the whole study), one thread
t0=$(now)
/usr/bin/time -f "%M %U %S" -o rss1.txt "$geardyn" run "$casefile" --shard 0/1 --out one \
  --jobs 1 --quiet
t1=$(now)
"$geardyn" merge one --out ref --quiet
items=$(sed -n 's/.*"items":[[:space:]]*\([0-9]*\).*/\1/p' one/shard.json | head -1)
base=$(echo "$t1 - $t0" | bc -l)
printf '1 process:   %s items in %.2f s, %.2f items/s, peak RSS %s kB, CPU %s s\n' "$items" \
  "$base" "$(echo "$items / $base" | bc -l)" "$(cut -d' ' -f1 rss1.txt)" \
  "$(awk '{print $2 + $3}' rss1.txt)"
for np in 1 2; do
  t0=$(now)
  mpirun -np $np --oversubscribe $root /usr/bin/time -f "%M %U %S" -a -o rss_mpi$np.txt \
    "$geardyn" run "$casefile" --out mpi$np --quiet
  t1=$(now)
  diff -r -x provenance.json mpi$np ref
  w=$(echo "$t1 - $t0" | bc -l)
  printf 'mpirun -np %d: %.2f s, %.2f items/s, speed-up %.2f, peak RSS per rank %s kB, CPU %s s\n' \
    $np "$w" "$(echo "$items / $w" | bc -l)" "$(echo "$base / $w" | bc -l)" \
    "$(cut -d' ' -f1 rss_mpi$np.txt | tr '\n' ' ' | sed 's/ $//')" \
    "$(awk '{s += $2 + $3} END {print s}' rss_mpi$np.txt)"
done
t0=$(now)
"$geardyn" run "$casefile" --shard 0/2 --out s0 --jobs 1 --quiet &
"$geardyn" run "$casefile" --shard 1/2 --out s1 --jobs 1 --quiet
wait
"$geardyn" merge s0 s1 --out merged --quiet
t1=$(now)
diff -r -x provenance.json merged ref
w=$(echo "$t1 - $t0" | bc -l)
printf '2 shards + merge: %.2f s, speed-up %.2f\n' "$w" "$(echo "$base / $w" | bc -l)"
