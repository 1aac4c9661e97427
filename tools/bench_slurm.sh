#!/usr/bin/env bash
# nacre bench as a Slurm array job: shard K of N is array task K-1 (sbatch --array=0-(N-1)),
# each writes OUT/shard-K/; once all are done (sbatch --wait) they are merged into OUT/merged/
# with the summary and plots. docs/performance.md ("Beyond one machine") has the details.
#
# usage: tools/bench_slurm.sh [-n N] [-o OUT] [--nacre PATH] [--sbatch ARGS] [--] [BENCH OPTIONS]
#   -n N          shards (array tasks), default 4
#   -o OUT        output folder, default bench-slurm (on a file system every node sees)
#   --nacre PATH  the nacre binary the tasks run (default: build/nacre, else nacre on PATH)
#   --sbatch ARGS more sbatch options, split on spaces (partition, GPUs, time: "-p gpu --gres=gpu:1")
# The tasks run in this folder with this environment (sbatch's default --export=ALL).
set -euo pipefail

n=4 out=bench-slurm nacre="" extra=""
while [ $# -gt 0 ]; do
  case $1 in
    -n) n=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    --nacre) nacre=$2; shift 2 ;;
    --sbatch) extra=$2; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,/^set -e/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) break ;;
  esac
done
case $n in ''|*[!0-9]*) echo "bench_slurm: -n wants a number of shards, got \"$n\"" >&2; exit 2 ;; esac
[ "$n" -ge 1 ] || { echo "bench_slurm: -n wants at least 1" >&2; exit 2; }
if [ -z "$nacre" ]; then
  if [ -x build/nacre ]; then nacre=$PWD/build/nacre; else nacre=$(command -v nacre || true); fi
fi
[ -n "$nacre" ] && [ -x "$nacre" ] || { echo "bench_slurm: no nacre binary (build it, or pass --nacre PATH)" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "bench_slurm: sbatch not found (Debian: slurm-wlm)" >&2; exit 2; }

mkdir -p "$out"
out=$(cd "$out" && pwd)
# The job script: the shard from the array index, the rest of the command line as given.
{
  echo '#!/usr/bin/env bash'
  echo 'set -eu'
  printf 'exec %q bench' "$nacre"
  for a in "$@"; do printf ' %q' "$a"; done
  printf ' --shard "$((SLURM_ARRAY_TASK_ID + 1))/%d" -o %q/shard-"$((SLURM_ARRAY_TASK_ID + 1))"\n' "$n" "$out"
} >"$out/job.sh"
chmod +x "$out/job.sh"

start=$(date +%s)
# shellcheck disable=SC2086 # --sbatch's options are meant to split
if ! sbatch --wait --array="0-$((n - 1))" --job-name=nacre-bench --chdir="$PWD" --output="$out/shard-%a.log" \
  $extra "$out/job.sh"; then
  echo "bench_slurm: a shard failed; its log is $out/shard-<task>.log (task = shard - 1)" >&2
  exit 1
fi
echo "bench_slurm: $n shards took $(( $(date +%s) - start )) s"

dirs=()
for k in $(seq 1 "$n"); do dirs+=("$out/shard-$k"); done
merge=()
for a in "$@"; do [ "$a" = --no-plots ] && merge+=(--no-plots); done
"$nacre" bench --from "${dirs[@]}" -o "$out/merged" "${merge[@]}"
