#!/usr/bin/env bash
# The Slurm recipe of docs/sweeps.md, as written, on a one-node cluster of this machine
# (scripts/slurm-local): a 4-task job array over a small study and its afterok merge; the
# merge must equal an unsharded run but for the timing columns. Then a study whose every
# shard fails: its merge must be cancelled (--kill-on-invalid-dep), not left pending. The
# cluster is torn down however the test ends. Exit 77 (skipped) when not run as root.
#
#   recipe_test.sh SOURCE_DIR OMNIPITCH_BINARY WORK_DIR
set -euo pipefail
src=$1 bin=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
export OMNIPITCH_SLURM_DIR=$work/cluster OMNIPITCH_SLURM_PORT=16827
if [ "$(id -u)" -ne 0 ]; then
  echo "recipe_test: needs root (to install Slurm, and for slurmd to run jobs); skipped"
  exit 77
fi
trap '"$src/scripts/slurm-local" down' EXIT
"$src/scripts/slurm-local" up
eval "$("$src/scripts/slurm-local" env)"

# The recipe runs from a repository root: this one's scripts and scenes, the binary under
# test where the README's build puts it.
root=$work/root
mkdir -p "$root/build/bin"
ln -s "$src/scripts" "$src/scenes" "$root/"
ln -s "$bin" "$root/build/bin/omnipitch"
cd "$root"
printf '{"scene": "%s", "params": ["calib.degree=5:8:4"], "frames": 2}\n' \
  "$src/scenes/lab6x4.json" >small.json
printf '{"scene": "missing.json", "params": ["calib.degree=5:8:4"], "frames": 2}\n' >broken.json

# The block of docs/sweeps.md, its first line (what to sweep, where to) replaced.
recipe=$(awk '/<!-- slurm recipe/ {on = 1; next} on && /^```sh/ {next} on && /^```/ {exit} on' \
  "$src/docs/sweeps.md")
[ -n "$recipe" ] || { echo "recipe_test: no slurm recipe block in docs/sweeps.md" >&2; exit 1; }
run_recipe() {  # STUDY OUT: prints the recipe's last line (the job ids)
  printf 'study=%s out=%s shards=4\n%s\n' "$1" "$2" "$(tail -n +2 <<<"$recipe")" | bash -euo pipefail
}

# Waits (90 s at most) until none of the jobs is pending or running.
wait_jobs() {
  for _ in $(seq 900); do
    [ -z "$(squeue -h -j "$1" -o %i 2>/dev/null)" ] && return 0
    sleep 0.1
  done
  echo "recipe_test: jobs $1 still queued after 90 s:" >&2
  squeue -j "$1" >&2 || true
  return 1
}
state() { scontrol show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1; }

start=$SECONDS
read -r array merge < <(run_recipe small.json out/small | sed -n 's/^array \([0-9]*\), merge \([0-9]*\).*/\1 \2/p')
echo "recipe_test: array $array, merge $merge submitted"
wait_jobs "$array,$merge"
if [ "$(state "$merge")" != COMPLETED ]; then
  echo "recipe_test: the merge ended $(state "$merge"); the logs:" >&2
  tail -n 20 out/small/logs/*.log >&2
  exit 1
fi
echo "recipe_test: shards and merge done in $((SECONDS - start)) s"
"$bin" sweep --study small.json --out out/whole
# sweep.csv without the timing columns.
untimed() {
  awk -F, 'NR == 1 {for (i = 1; i <= NF; ++i) keep[i] = $i !~ /^(wall_s|render_ms|localize_ms)$/}
           {line = ""; for (i = 1; i <= NF; ++i) if (keep[i]) line = line $i ","; print line}' "$1"
}
if ! diff <(untimed out/whole/sweep.csv) <(untimed out/small/sweep.csv); then
  echo "recipe_test: the merged sweep differs from the unsharded run (above)" >&2
  exit 1
fi
echo "recipe_test: merged = unsharded, timing aside ($(($(wc -l <out/small/sweep.csv) - 1)) points)"

read -r array merge < <(run_recipe broken.json out/broken | sed -n 's/^array \([0-9]*\), merge \([0-9]*\).*/\1 \2/p')
wait_jobs "$array,$merge"
if [ "$(state "$merge")" != CANCELLED ] || [ -e out/broken/sweep.csv ]; then
  echo "recipe_test: after failed shards the merge ended $(state "$merge"), expected CANCELLED" >&2
  exit 1
fi
echo "recipe_test: failed shards: the merge was cancelled, not left pending"
