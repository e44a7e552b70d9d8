#!/usr/bin/env bash
# A fuzz target's smoke run: every seed of CORPUS once, then RUNS fresh inputs from seed 1,
# the new ones kept in FOUND (emptied first). libFuzzer exits non-zero on a crash, a leak,
# an uncaught exception, a timeout (10 s an input) or more than 2 GiB.
#   smoke.sh TARGET CORPUS FOUND RUNS
set -euo pipefail
target=$1 corpus=$2 found=$3 runs=$4
rm -rf "$found"
mkdir -p "$found"
"$target" -runs=0 -timeout=10 -rss_limit_mb=2048 -max_len=65536 "$corpus"
"$target" -runs="$runs" -seed=1 -timeout=10 -rss_limit_mb=2048 -max_len=65536 "$found" "$corpus"
