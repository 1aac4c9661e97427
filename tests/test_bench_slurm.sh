#!/usr/bin/env bash
# The sweep through a real scheduler: a single-node Slurm started here (tests/slurm_local.sh),
# tools/bench_slurm.sh submits the tiny plan as 3 shards (sbatch --array=0-2), waits and
# merges; the merged bench.csv must equal the one-process run's but for the timing columns.
# Exit 77 (skipped) where Slurm cannot run: not root, slurm-wlm or munge missing, or the
# daemons do not come up within SLURM_LOCAL_TIMEOUT seconds.
set -u
NACRE=$1 SAME=$2
HERE=$(dirname "$0")
. "$HERE/bench_tiny.sh"
. "$HERE/slurm_local.sh"
T=$(mktemp -d)
export SLURM_LOCAL_DIR=$T/slurm
trap 'slurm_local_stop; rm -rf "$T"' EXIT
# The munge user must reach its folders inside.
chmod 755 "$T" && mkdir -p "$SLURM_LOCAL_DIR"
slurm_local_start
rc=$?
[ $rc -eq 0 ] || exit $rc
echo "single-node Slurm up: $(sinfo -h -o '%P %D %c %t')"
fail=0
start=$(date +%s)
"$NACRE" bench "${TINY[@]}" -o "$T/single" >"$T/single.log" 2>&1 ||
  { echo "FAIL: the one-process run failed" >&2; sed 's/^/  | /' "$T/single.log" >&2; exit 1; }
echo "one process: $(( $(date +%s) - start )) s"
start=$(date +%s)
if ! bash tools/bench_slurm.sh -n 3 -o "$T/slurm-run" --nacre "$NACRE" -- "${TINY[@]}"; then
  echo "FAIL: tools/bench_slurm.sh failed" >&2
  for f in "$T"/slurm-run/shard-*.log "$SLURM_LOCAL_DIR"/slurmd.log; do [ -f "$f" ] && sed "s|^|  $(basename "$f") | |" "$f" >&2; done
  exit 1
fi
echo "sharded through Slurm (3 array tasks, submit to merged): $(( $(date +%s) - start )) s"
n=$(ls -d "$T"/slurm-run/shard-[0-9] | wc -l)
[ "$n" -eq 3 ] || { echo "FAIL: $n shard folders, wanted 3" >&2; fail=1; }
"$SAME" "$T/single/bench.csv" "$T/slurm-run/merged/bench.csv" || fail=1
grep -q "merged from 3 shards" "$T/slurm-run/merged/summary.md" || { echo "FAIL: no merged summary" >&2; fail=1; }
exit $fail
