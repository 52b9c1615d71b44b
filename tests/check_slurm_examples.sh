#!/bin/sh
# check_slurm_examples.sh GEARDYN SOURCE_DIR — examples/slurm/submit.sh run
# against a stand-in sbatch (no Slurm here) that runs each job at once as
# Slurm would (an array's tasks with SLURM_ARRAY_JOB_ID, _TASK_ID, _MIN,
# _COUNT; a dependent job after them): a 3-shard study of a short paper
# case merged and reported. Fails unless every shard folder has its
# shard.json, the results folder has index.html, and the results equal the
# one shard of N = 1 merged alone, byte for byte (provenance.json, the
# report's own files apart).
set -eu
geardyn=$1
src=$2
work=$(mktemp -d /tmp/gd_slurm.XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bin"
cat > "$work/bin/sbatch" <<'FAKE'
#!/bin/sh
# the stand-in: --parsable --export=ALL [--array=A-B] [--dependency=...] SCRIPT
array="" script=""
for a in "$@"; do
  case $a in
    --array=*) array=${a#--array=} ;;
    -*) ;;
    *) script=$a ;;
  esac
done
n=$(cat "$FAKE_SLURM_IDS" 2>/dev/null || echo 100)
n=$((n + 1)); echo $n > "$FAKE_SLURM_IDS"
if [ -n "$array" ]; then
  lo=${array%-*} hi=${array#*-} i=$lo
  while [ "$i" -le "$hi" ]; do
    SLURM_ARRAY_JOB_ID=$n SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_MIN=$lo \
    SLURM_ARRAY_TASK_COUNT=$((hi - lo + 1)) SLURM_CPUS_PER_TASK=1 \
      bash "$script" >"$FAKE_SLURM_LOG" 2>&1 || exit 1
    i=$((i + 1))
  done
else
  SLURM_JOB_ID=$n bash "$script" >>"$FAKE_SLURM_LOG" 2>&1 || exit 1
fi
echo $n
FAKE
chmod +x "$work/bin/sbatch"
{
  awk '/^\[study /{exit} {print}' "$src/examples/paper.ini" |
    sed 's/^t_end_s = .*/t_end_s = 0.04/; s/^t_steady_s = .*/t_steady_s = 0.02/'
  printf '\n[study torque]\noperation.pinion_torque_N_m = 100, 200, 300\n'
  printf 'ids = t100, t200, t300\n'
} > "$work/s.ini"
cd "$work"
PATH="$work/bin:$PATH" GEARDYN=$geardyn GEARDYN_SCRATCH=$work/scratch \
  FAKE_SLURM_IDS=$work/ids FAKE_SLURM_LOG=$work/log \
  sh "$src/examples/slurm/submit.sh" s.ini 3 "$work/results" > out.txt
grep -q '^shards: job array 101 (N = 3)' out.txt
for k in 0 1 2; do test -f "$work/scratch/101/shards/shard-$k/shard.json"; done
test -f "$work/results/index.html"
"$geardyn" run s.ini --shard 0/1 --out one --quiet
"$geardyn" merge one --out one-merged --quiet
diff -r -x provenance.json -x index.html -x figures -x report.css -x review.csv \
  -x review.json -x animation "$work/results" one-merged
echo "slurm examples: 3 shards, merged and reported"
